// Evaluation (run by hand; figures go to docs/results.md): robustness of the pose-graph
// optimiser to false loop closures by the Vertigo protocol (Suenderhauf & Protzel, IROS
// 2012): Olson's Manhattan M3500 (../shared/data/posegraph/vertigo/manhattan/) with N seeded
// false loops, N in {0, 10, 100, 1000}, placed at random or in locally grouped runs of 10;
// each false measurement x, y ~ N(0, 0.3 m), yaw ~ N(0, 10 deg) with the information of the
// file's first loop edge. For plain least squares and for DCS (slam/robust_optimizer.h):
// precision and recall of accepted loop closures (a true loop is one of the file's) and the
// RMS position error against the ground-truth poses. Usage: robust_eval [SEED]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "slam/pose_graph_io.h"
#include "slam/robust_optimizer.h"
#include "vertigo_outliers.h"

namespace {

using namespace adit;
using namespace adit::slam;

double RmsError(const PoseGraph& graph, const std::vector<GraphPose>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += std::pow(graph.vertices[i].T_world_vertex.x_m - truth[i].x_m, 2) +
           std::pow(graph.vertices[i].T_world_vertex.y_m - truth[i].y_m, 2);
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

void Row(const char* method, const char* placement, int count, const PoseGraph& spoilt, std::size_t true_edges,
         const std::vector<bool>& accepted, const PoseGraph& result, const std::vector<GraphPose>& truth) {
  std::int64_t true_loops = 0, true_accepted = 0, false_accepted = 0;
  for (std::size_t i = 0; i < spoilt.edges.size(); ++i) {
    if (!IsLoopEdge(spoilt.edges[i])) continue;
    const bool is_true = i < true_edges;
    true_loops += is_true ? 1 : 0;
    if (accepted[i]) (is_true ? true_accepted : false_accepted) += 1;
  }
  const double precision = true_accepted + false_accepted > 0
                               ? 100.0 * true_accepted / static_cast<double>(true_accepted + false_accepted) : 100.0;
  const double recall = 100.0 * true_accepted / static_cast<double>(true_loops);
  std::printf("| %s | %s | %d | %.2f %% | %.2f %% | %.3f |\n", method, placement, count, precision, recall,
              RmsError(result, truth));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const std::string dir = std::string(ADIT_SOURCE_DIR) + "/../shared/data/posegraph/vertigo/manhattan/";
  auto graph = ReadPoseGraph(dir + "manhattanOlson3500.g2o");
  if (!graph.ok()) {
    std::fprintf(stderr, "%s\n", graph.error().message.c_str());
    return 2;
  }
  const std::vector<GraphPose> truth = bench::ReadVertigoTruth(dir + "manhattanOlson3500_nodes_groundTruth.dat");
  std::printf("| method | false loops placed | false loops | precision | recall | RMS position error (m) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  const OptimizerParams optimizer;
  for (int count : {0, 10, 100, 1000}) {
    for (bool grouped : {false, true}) {
      if (count == 0 && grouped) continue;
      const char* placement = count == 0 ? "-" : grouped ? "grouped" : "random";
      const PoseGraph spoilt = bench::AddVertigoOutliers(graph.value(), count, grouped, seed);
      auto plain = OptimizePoseGraph(spoilt, optimizer);
      if (plain.ok()) {
        // Plain least squares accepts every loop it is given.
        Row("least squares", placement, count, spoilt, graph.value().edges.size(),
            std::vector<bool>(spoilt.edges.size(), true), plain.value().graph, truth);
      }
      auto robust = OptimizeRobust(spoilt, optimizer, RobustParams{});
      if (!robust.ok()) {
        std::printf("| DCS | %s | %d | failed: %s |\n", placement, count, robust.error().message.c_str());
        continue;
      }
      Row("DCS", placement, count, spoilt, graph.value().edges.size(), robust.value().loop_accepted,
          robust.value().optimized.graph, truth);
      std::fprintf(stderr, "DCS %s %d: %lld reweightings, last LM %lld iterations (%s)\n", placement, count,
                   static_cast<long long>(robust.value().reweightings),
                   static_cast<long long>(robust.value().optimized.iterations),
                   TerminationName(robust.value().optimized.termination));
    }
  }
  return 0;
}
