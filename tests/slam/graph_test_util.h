// Small synthetic pose graphs for the slam tests: a ring of poses with exact (or slightly
// inconsistent) measurements. Deterministic: no random numbers.
#pragma once

#include <cmath>

#include "slam/pose_graph.h"

namespace adit::slam::testing {

inline GraphPose Relative(const GraphPose& a, const GraphPose& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  return GraphPose{c * dx + s * dy, -s * dx + c * dy, b.yaw_rad - a.yaw_rad};
}

// n poses on a circle of radius 5 m, each facing along the circle, the whole ring turned by
// ring_yaw_rad; consecutive edges, a closing edge n-1 -> 0 and two chords. `noise` adds a
// fixed, deterministic inconsistency to each measurement.
inline PoseGraph MakeRing(int n, double ring_yaw_rad, double noise, std::vector<GraphPose>* truth) {
  PoseGraph graph;
  truth->clear();
  for (int k = 0; k < n; ++k) {
    const double phi = ring_yaw_rad + 2.0 * 3.14159265358979323846 * k / n;
    const GraphPose pose{5.0 * std::cos(phi), 5.0 * std::sin(phi), std::remainder(phi + 1.5707963267948966, 2.0 * 3.14159265358979323846)};
    truth->push_back(pose);
    graph.vertices.push_back(GraphVertex{k, pose});
  }
  const auto add = [&](int a, int b, int salt) {
    GraphEdge edge;
    edge.from = a;
    edge.to = b;
    edge.T_a_b = Relative((*truth)[a], (*truth)[b]);
    edge.T_a_b.x_m += noise * std::sin(1.0 + salt);
    edge.T_a_b.y_m += noise * std::cos(2.0 + salt);
    edge.T_a_b.yaw_rad += 0.1 * noise * std::sin(3.0 + 2.0 * salt);
    edge.information << 50.0, 5.0, 0.0, 5.0, 80.0, 1.0, 0.0, 1.0, 400.0;
    graph.edges.push_back(edge);
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1, k);
  add(n - 1, 0, n);
  add(n / 2, 1, n + 1);  // i > j, as in real files
  add(2, n - 2, n + 2);
  return graph;
}

}  // namespace adit::slam::testing
