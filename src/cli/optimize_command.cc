// `adit optimize GRAPH [--out FILE] [--init auto|file|chordal] [--iterations-max N]`:
// reads a g2o or TORO pose graph, optimises it (slam/pose_graph_optimizer.h) and prints one
// JSON line: the graph's size, chi2 before and after (g2o convention: sum e^T Omega e), the
// iterations, SE-Sync's objective of the solution, the linear solver's mode and the wall-clock
// times. Timing lives here, not in src/slam: the library never reads a clock.
#include <chrono>
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "io/file.h"
#include "io/json_writer.h"
#include "slam/chordal_init.h"
#include "slam/pose_graph_io.h"
#include "slam/pose_graph_optimizer.h"

namespace adit::cli {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "adit: %s\n", message.c_str());
  return 1;
}

}  // namespace

int RunOptimize(const OptimizeArgs& args) {
  Outcome<slam::PoseGraph> read = slam::ReadPoseGraph(args.graph);
  if (!read.ok()) return Fail(read.error().message);
  const slam::PoseGraph& graph = read.value();
  if (args.init != "auto" && args.init != "file" && args.init != "chordal") {
    std::fprintf(stderr, "adit: --init must be auto, file or chordal, not '%s'\n", args.init.c_str());
    return 2;
  }
  slam::OptimizerParams params;
  params.iterations_max = args.iterations_max;
  std::string why;
  if (!params.IsValid(&why)) {
    std::fprintf(stderr, "adit: %s\n", why.c_str());
    return 2;
  }
  // The file's poses when it has them (unless --init chordal), else the chordal relaxation.
  const bool chordal = args.init == "chordal" || (args.init == "auto" && !graph.has_initial_poses);
  if (args.init == "file" && !graph.has_initial_poses) {
    return Fail(args.graph + ": has no VERTEX lines; use --init chordal or auto");
  }

  const Clock::time_point init_start = Clock::now();
  slam::PoseGraph initial = graph;
  if (chordal) {
    Outcome<slam::PoseGraph> initialised = slam::ChordalInitialize(graph);
    if (!initialised.ok()) return Fail(args.graph + ": " + initialised.error().message);
    initial = std::move(initialised.value());
  }
  const double init_time_s = SecondsSince(init_start);
  const Clock::time_point optimize_start = Clock::now();
  Outcome<slam::OptimizeResult> optimized = slam::OptimizePoseGraph(initial, params);
  const double optimize_time_s = SecondsSince(optimize_start);
  if (!optimized.ok()) return Fail(args.graph + ": " + optimized.error().message);
  const slam::OptimizeResult& result = optimized.value();

  if (!args.out.empty()) {
    if (Status status = WriteFileAtomic(args.out, slam::WritePoseGraph(result.graph, slam::GraphFormat::kG2o))) {
      std::fprintf(stderr, "adit: %s\n", status->message.c_str());
      return 2;
    }
  }
  // SE-Sync check: refine SE-Sync's objective (its chi2 surrogate) from our optimum.
  double sesync_refined = 0.0;
  if (args.sesync_check) {
    Outcome<slam::OptimizeResult> refined = slam::OptimizePoseGraph(slam::SeSyncSurrogate(result.graph), params);
    if (!refined.ok()) return Fail(args.graph + ": SE-Sync check: " + refined.error().message);
    slam::PoseGraph refined_graph = result.graph;  // the file's information, the refined poses
    refined_graph.vertices = refined.value().graph.vertices;
    sesync_refined = slam::SeSyncObjective(refined_graph);
  }
  JsonLine json;
  json.Str("graph", args.graph)
      .Int("vertices", static_cast<std::int64_t>(graph.vertices.size()))
      .Int("edges", static_cast<std::int64_t>(graph.edges.size()))
      .Str("init", chordal ? "chordal" : "file")
      .Num("chi2_initial", result.chi2_initial)
      .Num("chi2_final", result.chi2_final)
      .Int("iterations", result.iterations)
      .Int("steps_accepted", result.steps_accepted)
      .Str("termination", slam::TerminationName(result.termination))
      .Num("sesync_objective", slam::SeSyncObjective(result.graph));
  if (args.sesync_check) json.Num("sesync_objective_refined", sesync_refined);
  json.Str("linear_solver", result.linear_solver)
      .Num("init_time_s", init_time_s)
      .Num("optimize_time_s", optimize_time_s)
      .Num("solve_time_s", init_time_s + optimize_time_s);
  std::fputs(json.Finish().c_str(), stdout);
  return 0;
}

}  // namespace adit::cli
