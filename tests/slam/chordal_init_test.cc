// Tests of the chordal initialisation (slam/chordal_init.h): a consistent ring, turned so its
// yaws cross +-pi, is recovered exactly from zero poses; a noisy one lands close enough for LM
// to reach the same optimum as from the truth; a disconnected graph is an error.
#include <catch2/catch.hpp>

#include "slam/chordal_init.h"
#include "slam/pose_graph_optimizer.h"
#include "graph_test_util.h"

namespace adit::slam {
namespace {

using testing::MakeRing;
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

TEST_CASE("chordal init recovers a consistent rotated ring from zero poses") {
  for (const double ring_yaw_rad : {0.0, 1e-8, 2.0, -3.0}) {
    INFO("ring yaw " << ring_yaw_rad);
    std::vector<GraphPose> truth;
    PoseGraph graph = MakeRing(10, ring_yaw_rad, 0.0, &truth);
    for (std::size_t v = 1; v < graph.vertices.size(); ++v) graph.vertices[v].T_world_vertex = GraphPose{};
    graph.has_initial_poses = false;
    const Outcome<PoseGraph> initialised = ChordalInitialize(graph);
    REQUIRE(initialised.ok());
    CHECK(initialised.value().has_initial_poses);
    for (std::size_t v = 0; v < truth.size(); ++v) {
      const GraphPose& p = initialised.value().vertices[v].T_world_vertex;
      CHECK(std::abs(p.x_m - truth[v].x_m) < 1e-9);
      CHECK(std::abs(p.y_m - truth[v].y_m) < 1e-9);
      CHECK(std::abs(std::remainder(p.yaw_rad - truth[v].yaw_rad, kTwoPi)) < 1e-9);
    }
  }
}

TEST_CASE("on a noisy ring, LM from chordal init reaches the optimum found from the truth") {
  std::vector<GraphPose> truth;
  PoseGraph graph = MakeRing(16, 1.0, 0.2, &truth);
  const Outcome<OptimizeResult> from_truth = OptimizePoseGraph(graph, OptimizerParams{});
  for (std::size_t v = 1; v < graph.vertices.size(); ++v) graph.vertices[v].T_world_vertex = GraphPose{};
  const Outcome<PoseGraph> initialised = ChordalInitialize(graph);
  REQUIRE(initialised.ok());
  const Outcome<OptimizeResult> from_chordal = OptimizePoseGraph(initialised.value(), OptimizerParams{});
  REQUIRE(from_truth.ok());
  REQUIRE(from_chordal.ok());
  CHECK(from_chordal.value().chi2_initial < 10.0 * from_truth.value().chi2_final + 1.0);
  CHECK(from_chordal.value().chi2_final == Approx(from_truth.value().chi2_final).epsilon(1e-9));
}

TEST_CASE("chordal init rejects a disconnected graph") {
  std::vector<GraphPose> truth;
  PoseGraph graph = MakeRing(5, 0.0, 0.0, &truth);
  graph.vertices.push_back(GraphVertex{42, GraphPose{}});
  const Outcome<PoseGraph> initialised = ChordalInitialize(graph);
  REQUIRE_FALSE(initialised.ok());
  CHECK(initialised.error().message == "vertex 42 is not connected to vertex 0 (the anchor)");
}

}  // namespace
}  // namespace adit::slam
