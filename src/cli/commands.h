// The subcommands of `adit`. Each returns the process exit code and prints its own errors
// to stderr; results go to stdout or to files. Exit codes: 0 success, 1 the input is bad
// or incomplete (a finding), 2 usage or I/O problems.
#pragma once

#include <cstdint>
#include <string>

namespace adit::cli {

struct ImportArgs {
  std::string input;
  std::string output;
  std::string laser_topic;
  std::string odom_topic;
};
int RunImport(const ImportArgs& args);

int RunLogCheck(const std::string& log_path);
int RunLogCat(const std::string& log_path);

struct ReplayArgs {
  std::string log;
  std::string out_dir;
  std::string params_path;  // empty: defaults
  bool start = false;       // inject an operator start before the first frame
  bool quiet = false;       // no progress on stderr
};
int RunReplay(const ReplayArgs& args);

int RunParamsPrint(const std::string& params_path);

struct OptimizeArgs {
  std::string graph;              // g2o or TORO text
  std::string out;                // empty: do not write the optimised graph
  std::string init = "auto";      // auto (file poses if any, else chordal), file, chordal
  std::int64_t iterations_max = 100;
  bool sesync_check = false;      // also minimise SE-Sync's objective from the optimum
};
int RunOptimize(const OptimizeArgs& args);

}  // namespace adit::cli
