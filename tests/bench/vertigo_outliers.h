// The Vertigo outlier protocol (Suenderhauf & Protzel, "Switchable constraints for robust
// pose graph SLAM", IROS 2012), shared by the robustness evaluations (robust_eval.cc,
// data_association_eval.cc): N false loop closures added to a pose graph, at random or in
// locally grouped runs of 10 consecutive pairs, each measuring x, y ~ N(0, 0.3 m),
// yaw ~ N(0, 10 deg) with the information of the graph's first loop edge. Drawn from the
// project's own seeded generator (sim::Rng: its Gaussian is its own, no std::*_distribution),
// so the same seed gives the same graph on every compiler and standard library.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "sim/random.h"
#include "slam/pose_graph.h"
#include "slam/robust_optimizer.h"

namespace adit::bench {

// Manhattan's ground truth: one "x y yaw" line per vertex.
inline std::vector<slam::GraphPose> ReadVertigoTruth(const std::string& path) {
  std::vector<slam::GraphPose> truth;
  std::ifstream in(path);
  slam::GraphPose p;
  while (in >> p.x_m >> p.y_m >> p.yaw_rad) truth.push_back(p);
  return truth;
}

// `graph` with `count` false loops appended after its own edges (so an edge index at or above
// the original edge count marks a false loop). Pairs (i, j) are uniform over the vertices
// (leaving room for a run of 10) and at least 20 apart; grouped: (i + k, j + k), k < 10.
inline slam::PoseGraph AddVertigoOutliers(slam::PoseGraph graph, int count, bool grouped, std::uint64_t seed) {
  constexpr double kPi = 3.14159265358979323846;
  sim::Rng rng(seed);
  slam::Matrix3 information = slam::Matrix3::Identity();
  for (const slam::GraphEdge& e : graph.edges) {
    if (slam::IsLoopEdge(e)) {
      information = e.information;
      break;
    }
  }
  const auto n = static_cast<std::uint64_t>(graph.vertices.size());
  int added = 0;
  while (added < count) {
    const auto i = static_cast<std::int64_t>(rng.UniformIndex(n - 10));
    const auto j = static_cast<std::int64_t>(rng.UniformIndex(n - 10));
    if (std::llabs(i - j) < 20) continue;
    const int run = grouped ? 10 : 1;
    for (int k = 0; k < run && added < count; ++k, ++added) {
      slam::GraphEdge edge;
      edge.from = i + k;
      edge.to = j + k;
      edge.T_a_b = slam::GraphPose{rng.Gaussian(0.0, 0.3), rng.Gaussian(0.0, 0.3), rng.Gaussian(0.0, 10.0 * kPi / 180.0)};
      edge.information = information;
      graph.edges.push_back(edge);
    }
  }
  return graph;
}

}  // namespace adit::bench
