// `adit certify CATALOGUE --seeds N --out DIR`: every scenario file of the catalogue
// folder over seeds 1..N (each run in DIR/runs/<scenario>/seed-<n>/, as `adit run` writes
// it), then DIR/report.md and DIR/report.json, requirement by requirement
// (run/certify.h). Exit 0 only when every check passes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "io/file.h"
#include "run/certify.h"
#include "run/scenario_yaml.h"

namespace adit::cli {

const char* GitCommit();

namespace {

std::vector<std::string> ScenarioFiles(const std::string& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());  // directory order is not stable across file systems
  return files;
}

}  // namespace

int RunCertify(const CertifyArgs& args) {
  Outcome<std::string> req_text = ReadFile(args.requirements);
  if (!req_text.ok()) {
    std::fprintf(stderr, "adit: %s\n", req_text.error().message.c_str());
    return 2;
  }
  Outcome<std::vector<run::Requirement>> reqs = run::ParseRequirements(req_text.value(), args.requirements);
  if (!reqs.ok()) {
    std::fprintf(stderr, "adit: %s\n", reqs.error().message.c_str());
    return 1;
  }
  const std::vector<std::string> files = ScenarioFiles(args.catalogue);
  if (files.empty()) {
    std::fprintf(stderr, "adit: %s: no scenario files (*.yaml)\n", args.catalogue.c_str());
    return 2;
  }
  run::CertifyInput input;
  input.catalogue = args.catalogue;
  input.commit = GitCommit();
  input.seeds = args.seeds;
  input.requirements = reqs.value();
  const auto wall_start = std::chrono::steady_clock::now();
  for (const std::string& file : files) {
    Outcome<run::Scenario> scenario = run::LoadScenario(file);
    if (!scenario.ok()) {
      std::fprintf(stderr, "adit: %s\n", scenario.error().message.c_str());
      return 1;
    }
    const run::Scenario& s = scenario.value();
    Outcome<sim::World> world = run::BuildScenarioWorld(s);
    if (!world.ok()) {
      std::fprintf(stderr, "adit: %s\n", world.error().message.c_str());
      return 1;
    }
    for (std::int64_t seed = 1; seed <= args.seeds; ++seed) {
      run::RunOptions options;
      options.out_dir = args.out_dir + "/runs/" + s.name + "/seed-" + std::to_string(seed);
      options.seed = static_cast<std::uint64_t>(seed);
      Outcome<run::RunResult> result = run::RunScenario(s, world.value(), options);
      if (!result.ok()) {
        std::fprintf(stderr, "adit: %s\n", result.error().message.c_str());
        return 2;
      }
      std::int64_t failed = 0;
      for (const run::ExpectationResult& x : result.value().expectations) failed += x.pass ? 0 : 1;
      if (!args.quiet) {
        const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        std::fprintf(stderr, "certify: %-16s seed %lld: %-14s %lld of %zu expectations fail  (%.1f s wall so far)\n",
                     s.name.c_str(), static_cast<long long>(seed), result.value().facts.outcome.c_str(),
                     static_cast<long long>(failed), result.value().expectations.size(), wall_s);
      }
      input.runs.push_back({s.name, s.description, ReproduceLine(file, options.seed, options.out_dir), result.value()});
    }
  }
  const run::CertifyReport report = run::BuildCertifyReport(input);
  for (const auto& [name, text] : {std::pair<const char*, const std::string*>{"report.md", &report.markdown},
                                   {"report.json", &report.json}}) {
    if (Status st = WriteFileAtomic(args.out_dir + "/" + name, *text)) {
      std::fprintf(stderr, "adit: %s\n", st->message.c_str());
      return 2;
    }
  }
  std::printf("certify: %zu scenarios x %lld seeds; %lld checks fail; report %s/report.md\n", files.size(),
              static_cast<long long>(args.seeds), static_cast<long long>(report.checks_failed), args.out_dir.c_str());
  return report.checks_failed > 0 ? 1 : 0;
}

}  // namespace adit::cli
