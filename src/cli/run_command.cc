// `adit run SCENARIO [--seed N] --out DIR`: one closed-loop run of a scenario file
// (run/runner.h). DIR gets the frame log, the trace, the truth, the resolved params and the
// summary -- the same bytes for the same seed. Progress and wall-clock speed go to stderr,
// never into DIR; the last line printed reproduces the run (scenario, seed, commit).
#include <chrono>
#include <cstdio>
#include <string>

#ifdef ADIT_HAVE_RENDER
#include "render/report.h"
#endif
#include "cli/commands.h"
#include "run/runner.h"
#include "run/scenario_yaml.h"

#ifndef ADIT_GIT_COMMIT
#define ADIT_GIT_COMMIT "unknown"
#endif

namespace adit::cli {

const char* GitCommit() { return ADIT_GIT_COMMIT; }

std::string ReproduceLine(const std::string& scenario_path, std::uint64_t seed, const std::string& out_dir) {
  return "adit run " + scenario_path + " --seed " + std::to_string(seed) + " --out " + out_dir + "  # commit " +
         GitCommit();
}

int RunRun(const RunArgs& args) {
  Outcome<run::Scenario> scenario = run::LoadScenario(args.scenario);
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
  run::RunOptions options;
  options.out_dir = args.out_dir;
  options.seed = args.seed ? static_cast<std::uint64_t>(*args.seed) : s.seed;
  const auto wall_start = std::chrono::steady_clock::now();
  if (!args.quiet) {
    options.progress = [&](const run::RunProgress& p) {
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      std::fprintf(stderr, "\rrun %s: %7.1f of %.0f s  %-8s  driven %7.1f m  %lld frames  %.0fx real time ",
                   s.name.c_str(), UsToSeconds(p.time_us), UsToSeconds(p.time_limit_us), MissionStateName(p.state),
                   p.driven_m, static_cast<long long>(p.frames), wall_s > 0 ? UsToSeconds(p.time_us) / wall_s : 0.0);
      std::fflush(stderr);
    };
  }
  Outcome<run::RunResult> result = run::RunScenario(s, world.value(), options);
  if (!args.quiet) std::fprintf(stderr, "\n");
  if (!result.ok()) {
    std::fprintf(stderr, "adit: %s\n", result.error().message.c_str());
    return 2;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
#ifdef ADIT_HAVE_RENDER
  // DIR/report.md with its pictures (docs/render.md); after the timing, so the speed figure
  // is the closed loop's alone. Not part of the golden comparison.
  render::ReportRequest report = render::FindReportInputs(args.out_dir);
  report.title = "adit run " + s.name + ", seed " + std::to_string(options.seed);
  if (Status st = render::WriteMissionReport(report)) {
    std::fprintf(stderr, "adit: %s\n", st->message.c_str());
    return 2;
  }
#endif
  const run::RunFacts& f = result.value().facts;
  const double mission_s = UsToSeconds(f.end_us);
  std::printf("run %s (seed %llu): %s, final state %s after %.1f s and %.1f m; %lld frames; %s\n", s.name.c_str(),
              static_cast<unsigned long long>(options.seed), f.outcome.c_str(), MissionStateName(f.final_state),
              mission_s, f.driven_m, static_cast<long long>(result.value().frames),
              f.collided ? ("collided: " + f.collision_what).c_str() : "no collision");
  int failed = 0;
  for (const run::ExpectationResult& x : result.value().expectations) {
    std::printf("  %s %-24s %-7s %s -- %s\n", x.pass ? "PASS" : "FAIL", x.id.c_str(), x.requirement.c_str(),
                x.expected.c_str(), x.measured.c_str());
    failed += x.pass ? 0 : 1;
  }
  if (!args.quiet) {
    std::fprintf(stderr, "wall %.2f s for %.1f s of mission (%.0fx real time)\n", wall_s, mission_s,
                 wall_s > 0 ? mission_s / wall_s : 0.0);
  }
  std::printf("%s\n", ReproduceLine(args.scenario, options.seed, args.out_dir).c_str());
  return failed > 0 ? 1 : 0;
}

}  // namespace adit::cli
