// Dynamic Covariance Scaling against false loop closures: on a ring with exact odometry and
// true loops plus gross false loops, plain least squares is pulled off the truth while DCS
// rejects exactly the false loops and lands on the truth.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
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
  params = RobustParams{};
  params.information_scale_max = 0.5;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "information_scale_max must be finite and >= 1");
  params = RobustParams{};
  params.calibration_ratio_min = 0.0;
  CHECK_FALSE(params.IsValid(&why));
}

}  // namespace adit::slam

namespace adit::slam {
namespace {

// A deterministic pseudo-Gaussian (sum of 12 uniforms from a 64-bit LCG, minus 6): the test
// owns its noise, the same on every platform.
struct Noise {
  std::uint64_t state;
  double Uniform() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
  double Gaussian(double sigma) {
    double sum = -6.0;
    for (int k = 0; k < 12; ++k) sum += Uniform();
    return sigma * sum;
  }
};

Matrix3 DiagonalInformation(double sigma_xy, double sigma_yaw) {
  Matrix3 information = Matrix3::Zero();
  information(0, 0) = information(1, 1) = 1.0 / (sigma_xy * sigma_xy);
  information(2, 2) = 1.0 / (sigma_yaw * sigma_yaw);
  return information;
}

// `laps` laps of a 10 m x 10 m square, one pose per metre (40 per lap), odometry and loops
// (every pose of laps 2.. against the same place on lap 1) measured with noise sigma_xy /
// sigma_yaw, their information claiming `inflation` times those sigmas (the covariances are
// inflation^2 too large). Then a Vertigo-style group of `group` false loops (i + k -> j + k,
// each measuring a small random pose) between two far apart places of the last lap and lap 1.
struct Pessimistic {
  PoseGraph graph;
  std::vector<GraphPose> truth;
  std::vector<bool> is_false;  // per edge
};

// loop_noise: the true loops' noise is loop_noise times the odometry's (their information
// still claims the odometry's sigmas times inflation: > 1 makes the loops overconfident).
Pessimistic MakePessimistic(int laps, double inflation, int group, int group_from, double shift_m, int gap,
                            double loop_noise = 1.0) {
  Pessimistic p;
  constexpr double kSigmaXy = 0.01, kSigmaYaw = 0.002;
  Noise noise{12345};
  GraphPose pose;
  const int n = 40 * laps;
  for (int k = 0; k < n; ++k) {
    p.truth.push_back(pose);
    pose.x_m += std::cos(pose.yaw_rad);
    pose.y_m += std::sin(pose.yaw_rad);
    if ((k + 1) % 10 == 0) pose.yaw_rad = std::remainder(pose.yaw_rad + 1.5707963267948966, 2.0 * 3.14159265358979323846);
  }
  const Matrix3 information = DiagonalInformation(inflation * kSigmaXy, inflation * kSigmaYaw);
  const auto measured = [&](int a, int b) {
    GraphEdge edge;
    edge.from = a;
    edge.to = b;
    edge.T_a_b = testing::Relative(p.truth[a], p.truth[b]);
    const double f = b == a + 1 ? 1.0 : loop_noise;
    edge.T_a_b.x_m += f * noise.Gaussian(kSigmaXy);
    edge.T_a_b.y_m += f * noise.Gaussian(kSigmaXy);
    edge.T_a_b.yaw_rad += f * noise.Gaussian(kSigmaYaw);
    edge.information = information;
    p.graph.edges.push_back(edge);
    p.is_false.push_back(false);
  };
  for (int k = 0; k + 1 < n; ++k) measured(k, k + 1);
  for (int k = 40; k < n; ++k) {
    if (k >= group_from - gap && k < group_from + group + gap) continue;
    measured(k, k % 40);
  }
  for (int k = 0; k < group; ++k) {
    GraphEdge edge;
    edge.from = group_from + k;
    edge.to = (group_from + k) % 40;
    edge.T_a_b = testing::Relative(p.truth[edge.from], p.truth[edge.to]);
    edge.T_a_b.x_m += shift_m;
    edge.information = information;
    p.graph.edges.push_back(edge);
    p.is_false.push_back(true);
  }
  // The initial guess: dead reckoning of the odometry.
  GraphPose at;
  for (int k = 0; k < n; ++k) {
    p.graph.vertices.push_back(GraphVertex{k, at});
    if (k + 1 < n) {
      const GraphPose& d = p.graph.edges[k].T_a_b;
      const double c = std::cos(at.yaw_rad), s = std::sin(at.yaw_rad);
      at = GraphPose{at.x_m + c * d.x_m - s * d.y_m, at.y_m + s * d.x_m + c * d.y_m, at.yaw_rad + d.yaw_rad};
    }
  }
  p.graph.has_initial_poses = true;
  return p;
}

struct Counts {
  int false_accepted = 0, true_accepted = 0, true_loops = 0;
};
Counts Count(const Pessimistic& p, const RobustResult& r) {
  Counts c;
  for (std::size_t i = 0; i < p.graph.edges.size(); ++i) {
    if (!IsLoopEdge(p.graph.edges[i])) continue;
    if (p.is_false[i]) {
      c.false_accepted += r.loop_accepted[i] ? 1 : 0;
    } else {
      ++c.true_loops;
      c.true_accepted += r.loop_accepted[i] ? 1 : 0;
    }
  }
  return c;
}

TEST_CASE("the calibration recovers a known inflation of the covariances") {
  // No false loop: 3 laps, 119 odometry edges and 80 loops (redundancy 240), every sigma
  // claimed 5 times too large, so redundancy / chi2 should be near 25 (a little lower: the
  // accepted set is the consistent subset).
  const Pessimistic p = MakePessimistic(3, 5.0, 0, 85, 0.0, 0);
  RobustParams params;
  params.information_scale_max = 100.0;
  params.calibration_redundancy_min = 200;
  auto r = OptimizeRobust(p.graph, OptimizerParams{}, params);
  REQUIRE(r.ok());
  CHECK(r.value().passes == 2);
  CHECK(r.value().information_scale > 18.0);
  CHECK(r.value().information_scale < 32.0);
  // (The second pass then has about the true covariances, where DCS with phi = 1 rejects a
  // few true loops, 72 of 80 here: hence the cap of 4 by default.)
  // Claimed sigmas equal to the noise: the ratio is ~1, below the minimum of 10, no second pass.
  const Pessimistic honest = MakePessimistic(3, 1.0, 0, 85, 0.0, 0);
  auto h = OptimizeRobust(honest.graph, OptimizerParams{}, params);
  REQUIRE(h.ok());
  CHECK(h.value().passes == 1);
  CHECK(h.value().information_scale == 1.0);
  CHECK(h.value().variance_factor_ratio < 3.0);
  // Below the redundancy minimum nothing is estimated.
  params.calibration_redundancy_min = 300;
  auto low = OptimizeRobust(p.graph, OptimizerParams{}, params);
  REQUIRE(low.ok());
  CHECK(low.value().passes == 1);
  CHECK(low.value().variance_factor_ratio == 0.0);
}

TEST_CASE("a false group accepted under pessimistic covariances is rejected once calibrated") {
  // Six false loops on lap 3 (poses 85-90 against 5-10, each aliased by 0.3 m, the true
  // loops of those poses left out) with every sigma claimed 5 times too large: bending lap 3
  // by 0.3 m costs the odometry little chi2, so DCS with the file's information accepts the
  // group. The first pass's consistent edges say the covariances are pessimistic (ratio
  // above 10, so the cap of 4 applies); the second pass rejects it. Without the trimming of
  // step 6 the group's own chi2 would bring the ratio below 10 (6.2 at the time of writing).
  const Pessimistic p = MakePessimistic(3, 5.0, 6, 85, 0.3, 0);
  RobustParams off;
  off.information_scale_max = 1.0;
  auto uncalibrated = OptimizeRobust(p.graph, OptimizerParams{}, off);
  REQUIRE(uncalibrated.ok());
  CHECK(Count(p, uncalibrated.value()).false_accepted >= 3);
  RobustParams on;
  on.calibration_redundancy_min = 200;  // the case has 74 true loops: 222
  auto calibrated = OptimizeRobust(p.graph, OptimizerParams{}, on);
  REQUIRE(calibrated.ok());
  CHECK(calibrated.value().passes == 2);
  CHECK(calibrated.value().information_scale == on.information_scale_max);
  const Counts c = Count(p, calibrated.value());
  CHECK(c.false_accepted == 0);
  CHECK(c.true_accepted == c.true_loops);
  CHECK(PositionRms(calibrated.value().optimized.graph, p.truth) <
        PositionRms(uncalibrated.value().optimized.graph, p.truth));
  // The default minimum redundancy (300) is not reached here: no calibration.
  auto defaults = OptimizeRobust(p.graph, OptimizerParams{}, RobustParams{});
  REQUIRE(defaults.ok());
  CHECK(defaults.value().passes == 1);
  CHECK(Count(p, defaults.value()).false_accepted == Count(p, uncalibrated.value()).false_accepted);
}

// Step 7 (variance components). The B25b pattern: the odometry's covariances pessimistic
// (sigmas claimed 2x the noise), the loops' optimistic (their noise 4x the odometry's, so
// 2x their claimed sigmas), and a group of 6 false loops aliased by 0.4 m on lap 4. DCS
// with the file's information rejects a third of the true loops; the variance components
// of its accepted set weaken the loops against the odometry (the truth: x 1/16) and the
// rounds take every true loop in, the false group still out.
TEST_CASE("variance components raise the recall of loops whose covariances are too optimistic") {
  const Pessimistic p = MakePessimistic(4, 2.0, 6, 120, 0.4, 0, 4.0);
  auto dcs = OptimizeRobust(p.graph, OptimizerParams{}, RobustParams{});
  REQUIRE(dcs.ok());
  const Counts before = Count(p, dcs.value());
  CHECK(before.true_loops == 114);
  CHECK(before.true_accepted < 0.7 * before.true_loops);  // 72 at the time of writing
  CHECK(before.false_accepted == 0);
  CHECK(dcs.value().vce_rounds == 0);
  RobustParams params;
  params.vce_iterations = 3;  // 6 rounds, the stop at the gate's value: the defaults
  auto vce = OptimizeRobust(p.graph, OptimizerParams{}, params);
  REQUIRE(vce.ok());
  const Counts after = Count(p, vce.value());
  CHECK(after.true_accepted == after.true_loops);
  CHECK(after.false_accepted == 0);
  CHECK(vce.value().vce_rounds == 6);
  CHECK_FALSE(vce.value().vce_stopped);
  CHECK(vce.value().loop_weight > 1.0 / 16.0 / 2.0);  // 0.109 at the time of writing
  CHECK(vce.value().loop_weight < 0.25);
  REQUIRE(vce.value().round_loop_weight.size() == 6);
  CHECK(vce.value().round_loop_weight.back() == vce.value().loop_weight);
  CHECK(vce.value().vce.size() == 18);  // 3 iterations in each of 6 rounds
  CHECK(PositionRms(vce.value().optimized.graph, p.truth) <= PositionRms(dcs.value().optimized.graph, p.truth));
}

// A miss, kept as one: with honest odometry the accepted loops (the subset that passed the
// chi2 gate) look better than the odometry, so the ratio strengthens them although their
// covariances are 2x too optimistic, and recall falls; the stop rule fires (the loops'
// variance factor at their grown weight reaches 1) but later than it would need to.
TEST_CASE("variance components strengthen optimistic loops when the odometry is honest") {
  const Pessimistic p = MakePessimistic(4, 1.0, 0, 125, 0.0, 0, 2.0);
  auto dcs = OptimizeRobust(p.graph, OptimizerParams{}, RobustParams{});
  REQUIRE(dcs.ok());
  RobustParams unstopped;
  unstopped.vce_iterations = 3;
  unstopped.vce_stop = false;
  auto vce = OptimizeRobust(p.graph, OptimizerParams{}, unstopped);
  REQUIRE(vce.ok());
  CHECK(vce.value().loop_weight > 1.0);  // 18.5 at the time of writing
  CHECK(Count(p, vce.value()).true_accepted <= Count(p, dcs.value()).true_accepted);  // 62 vs 66 of 120
  RobustParams stopped;
  stopped.vce_iterations = 3;
  auto s = OptimizeRobust(p.graph, OptimizerParams{}, stopped);
  REQUIRE(s.ok());
  CHECK(s.value().vce_stopped);
  CHECK(s.value().vce_stop_threshold == VceStopVarianceFactor(11.345));
  CHECK(s.value().vce_rounds < 6);  // 3
  CHECK(Count(p, s.value()).true_accepted < Count(p, dcs.value()).true_accepted);  // 49
}

TEST_CASE("the stop rule's gate value and step 7's params") {
  // E[chi2_3 | chi2_3 <= 11.345] / 3 = P(chi2_5 <= 11.345) / 0.99.
  CHECK(VceStopVarianceFactor(11.345) == Approx(0.96469).epsilon(1e-4));
  CHECK(VceStopVarianceFactor(1e3) == Approx(1.0).epsilon(1e-9));
  CHECK(VceStopVarianceFactor(1.0) < VceStopVarianceFactor(11.345));
  RobustParams params;
  std::string why;
  params.vce_iterations = -1;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "vce_iterations must be in 0..100");
  params = RobustParams{};
  params.vce_rounds_max = 0;
  CHECK_FALSE(params.IsValid(&why));
  params = RobustParams{};
  params.vce_stop_variance_factor = -1.0;
  CHECK_FALSE(params.IsValid(&why));
}

}  // namespace
}  // namespace adit::slam
