// The subcommands of `adit`. Each returns the process exit code and prints its own errors
// to stderr; results go to stdout or to files. Exit codes: 0 success, 1 the input is bad
// or incomplete (a finding), 2 usage or I/O problems.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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

int RunParamsPrint(const std::string& params_path, bool map);  // map: adit map's tree

struct OptimizeArgs {
  std::string graph;              // g2o or TORO text
  std::string out;                // empty: do not write the optimised graph
  std::string init = "auto";      // auto (file poses if any, else chordal), file, chordal
  std::int64_t iterations_max = 100;
  bool sesync_check = false;      // also minimise SE-Sync's objective from the optimum
};
int RunOptimize(const OptimizeArgs& args);

struct MapArgs {
  std::string log;               // frame log, ROS 1 bag (.bag) or CARMEN log
  std::string out_dir;
  bool no_odometry = false;      // map from the laser alone
  bool odometry_only = false;    // write the raw odometry at the scan stamps, no SLAM
  bool no_loop_closure = false;
  bool no_grid = false;          // skip the occupancy grid
  bool quiet = false;            // no progress on stderr
  std::string params_path;       // adit map's params YAML (cli/params_file.h; empty: defaults)
  bool refine_scans = false;     // force the scan-level refinement on (slam/scan_refinement.h)
  bool no_refine_scans = false;  // switch it off (it is on by default)
  std::string laser_mount;       // "X,Y,YAW" (m, m, rad): the horizontal laser's mount, replacing the log's
  std::vector<std::string> refine_params;  // NAME=VALUE overrides of ScanRefinementParams
};
int RunMap(const MapArgs& args);

struct EvalRelationsArgs {
  std::string trajectory;        // TUM
  std::string relations;         // Kuemmerle et al. 2009 relations file
  double max_duration_s = 0.0;   // > 0: only relations no longer than this
};
int RunEvalRelations(const EvalRelationsArgs& args);

struct EvalTrajectoryArgs {
  std::string estimated;               // TUM
  std::string truth;                   // TUM (the simulator's truth.tum)
  double stamp_tolerance_s = 0.05;     // nearest-stamp association window
};
int RunEvalTrajectory(const EvalTrajectoryArgs& args);

struct RunArgs {
  std::string scenario;                // a scenario file (docs/scenarios.md)
  std::string out_dir;
  std::optional<std::int64_t> seed;    // empty: the scenario's seed
  bool quiet = false;                  // no progress on stderr
};
// Exit 0 when every expectation passes, 1 when one fails or the scenario is bad, 2 on I/O.
int RunRun(const RunArgs& args);

struct CertifyArgs {
  std::string catalogue;               // a folder of scenario files
  std::string out_dir;
  std::int64_t seeds = 1;              // seeds 1..N per scenario
  std::string requirements = "docs/requirements.md";
  std::int64_t jobs = 1;               // runs at once (threads); the report is the same for any
  bool frames = false;                 // keep each run's frame log (remade exactly by its reproduce line)
  bool quiet = false;
};
int RunCertify(const CertifyArgs& args);

#ifdef ADIT_HAVE_RENDER
struct RenderArgs {
  std::string input;                   // a PLY (cloud or mesh) or a P5 PGM map
  std::string out;                     // the PNG to write
  std::string camera = "iso";          // iso, top, side, along (3-D only)
  int width_px = 1280;
  int height_px = 720;
  std::string eye, target;             // explicit camera "X,Y,Z" (both, or neither)
  std::string up = "0,0,1";
  double fov_deg = 40.0;
  float point_size_px = 1.0f;
  int scale = 1;                       // PGM: pixels per cell
  bool report = false;                 // input is a run's or map's folder: write its report.md
  bool quiet = false;
};
// Exit 0 on success, 1 when the input is bad (unknown camera, empty cloud, ...), 2 on I/O.
int RunRender(const RenderArgs& args);
#endif

// `adit run ... --seed N --out DIR  # commit <hash>`: the line that reproduces a run.
std::string ReproduceLine(const std::string& scenario_path, std::uint64_t seed, const std::string& out_dir);

}  // namespace adit::cli
