// Dynamic Covariance Scaling against false loop closures: on a ring with exact odometry and
// true loops plus gross false loops, plain least squares is pulled off the truth while DCS
// rejects exactly the false loops and lands on the truth.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "graph_test_util.h"
#include "slam/robust_optimizer.h"

namespace adit::slam {
namespace {

double PositionRms(const PoseGraph& graph, const std::vector<GraphPose>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    sum += std::pow(graph.vertices[i].T_world_vertex.x_m - truth[i].x_m, 2) +
           std::pow(graph.vertices[i].T_world_vertex.y_m - truth[i].y_m, 2);
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

struct Spoilt {
  PoseGraph graph;
  std::vector<GraphPose> truth;
  std::vector<bool> is_false;  // per edge
};

Spoilt RingWithFalseLoops() {
  Spoilt s;
  s.graph = testing::MakeRing(40, 0.3, 0.0, &s.truth);
  s.is_false.assign(s.graph.edges.size(), false);
  const int pairs[][2] = {{5, 25}, {10, 30}, {15, 33}, {8, 20}};
  const double offsets[][3] = {{3.0, -2.0, 0.5}, {-2.5, 2.0, -0.4}, {1.5, 2.5, 1.0}, {-3.0, -1.0, -0.8}};
  for (int k = 0; k < 4; ++k) {
    GraphEdge edge;
    edge.from = pairs[k][0];
    edge.to = pairs[k][1];
    edge.T_a_b = testing::Relative(s.truth[edge.from], s.truth[edge.to]);
    edge.T_a_b.x_m += offsets[k][0];
    edge.T_a_b.y_m += offsets[k][1];
    edge.T_a_b.yaw_rad += offsets[k][2];
    edge.information << 50.0, 5.0, 0.0, 5.0, 80.0, 1.0, 0.0, 1.0, 400.0;
    s.graph.edges.push_back(edge);
    s.is_false.push_back(true);
  }
  for (std::size_t i = 1; i < s.graph.vertices.size(); ++i) {  // vertex 0 is the gauge
    s.graph.vertices[i].T_world_vertex.x_m += 0.2 * std::sin(0.7 * i);
    s.graph.vertices[i].T_world_vertex.y_m += 0.2 * std::cos(1.3 * i);
  }
  return s;
}

}  // namespace

TEST_CASE("false loops pull plain least squares off the truth") {
  const Spoilt s = RingWithFalseLoops();
  auto plain = OptimizePoseGraph(s.graph, OptimizerParams{});
  REQUIRE(plain.ok());
  CHECK(PositionRms(plain.value().graph, s.truth) > 0.1);
}

TEST_CASE("DCS rejects exactly the false loops and recovers the truth") {
  const Spoilt s = RingWithFalseLoops();
  auto robust = OptimizeRobust(s.graph, OptimizerParams{}, RobustParams{});
  REQUIRE(robust.ok());
  const RobustResult& r = robust.value();
  CHECK(r.loops == 7);  // the closing edge, two chords, four false loops
  for (std::size_t i = 0; i < s.graph.edges.size(); ++i) {
    INFO("edge " << i << " " << s.graph.edges[i].from << " -> " << s.graph.edges[i].to);
    CHECK(r.loop_accepted[i] == !s.is_false[i]);
    if (s.is_false[i]) CHECK(r.loop_scale[i] < 0.1);
  }
  CHECK(r.loops_accepted == 3);
  CHECK(PositionRms(r.optimized.graph, s.truth) < 0.01);
}

TEST_CASE("without false loops DCS changes nothing") {
  std::vector<GraphPose> truth;
  const PoseGraph graph = testing::MakeRing(30, 0.0, 0.01, &truth);
  auto plain = OptimizePoseGraph(graph, OptimizerParams{});
  auto robust = OptimizeRobust(graph, OptimizerParams{}, RobustParams{});
  REQUIRE(plain.ok());
  REQUIRE(robust.ok());
  CHECK(robust.value().loops_accepted == robust.value().loops);
  CHECK(PositionRms(robust.value().optimized.graph, truth) ==
        Approx(PositionRms(plain.value().graph, truth)).margin(1e-6));
}

TEST_CASE("robust params are validated") {
  RobustParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.phi = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "phi must be finite and > 0");
}

}  // namespace adit::slam
