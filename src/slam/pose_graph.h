// A 2-D pose graph: vertices are poses T_world_vertex (in adit, local maps), edges are
// Gaussian potentials on the relative pose of two vertices (Groundhog paper, eq. (1)-(2);
// docs/pose_graph.md). Everything here is a pure function of its inputs.
//
// Conventions (those of g2o, so chi2 values compare with g2o, Ceres and published tables):
//   - an edge (a, b) measures z = T_a_b, the pose of b seen from a, with information Omega
//     in the frame of the measurement;
//   - residual e = Vec(z^-1 * (T_world_a^-1 * T_world_b)), angle wrapped to [-pi, pi);
//     e_xy = R_z^T (R_a^T (t_b - t_a) - t_z), e_yaw = wrap(yaw_b - yaw_a - yaw_z);
//   - chi2 = sum over edges of e^T Omega e (no factor 1/2);
//   - the state update is additive on (x, y, yaw) in the world frame, as g2o's VertexSE2.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/pose2.h"

namespace adit::slam {

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;
using Vector2 = Eigen::Matrix<double, 2, 1>;
using Matrix2 = Eigen::Matrix<double, 2, 2>;

// (x_m, y_m, yaw_rad) of a vertex in the world frame: T_world_vertex.
struct GraphPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// The same pose as the rest of the code's Pose2 (slam2d, scan_refinement, the tree).
inline GraphPose ToGraph(const Pose2& pose) { return {pose.x_m, pose.y_m, pose.yaw_rad}; }
inline Pose2 FromGraph(const GraphPose& pose) { return {pose.x_m, pose.y_m, pose.yaw_rad}; }

// An edge information of independent axes: sigma_m on x and y, sigma_rad on yaw.
inline Matrix3 DiagonalInformation(double sigma_m, double sigma_rad) {
  Matrix3 information = Matrix3::Zero();
  information(0, 0) = 1.0 / (sigma_m * sigma_m);
  information(1, 1) = 1.0 / (sigma_m * sigma_m);
  information(2, 2) = 1.0 / (sigma_rad * sigma_rad);
  return information;
}

struct GraphVertex {
  std::int64_t id = 0;  // the id in the file; vertices are addressed by index elsewhere
  GraphPose T_world_vertex;
};

struct GraphEdge {
  std::int64_t from = 0;  // vertex index (not id) of a
  std::int64_t to = 0;    // vertex index of b
  GraphPose T_a_b;        // the measurement z
  Matrix3 information = Matrix3::Identity();  // Omega, symmetric positive definite, (x, y, yaw)
};

struct PoseGraph {
  std::vector<GraphVertex> vertices;  // in file order (sorted by id when the file had none)
  std::vector<GraphEdge> edges;       // in file order
  // False when the file had no VERTEX lines: the poses are zeros and need an initial guess
  // (slam/chordal_init.h).
  bool has_initial_poses = true;
};

// Residual of one edge and its Jacobians with respect to the additive (x, y, yaw) update of
// a and of b. Jacobian pointers may be null.
struct EdgeJacobians {
  Matrix3 J_residual_pose_a = Matrix3::Zero();
  Matrix3 J_residual_pose_b = Matrix3::Zero();
};
Vector3 EdgeResidual(const GraphPose& T_world_a, const GraphPose& T_world_b, const GraphEdge& edge,
                     EdgeJacobians* jacobians);

// e^T Omega e of one edge, and the sum over the graph (g2o convention: no 1/2).
double EdgeChi2(const PoseGraph& graph, const GraphEdge& edge);
double Chi2(const PoseGraph& graph);

// SE-Sync's objective (Rosen et al., IJRR 2019, Problem 1) with its g2o loader's weights:
//   sum kappa ||R_b - R_a R_z||_F^2 + tau ||t_b - t_a - R_a t_z||^2,
//   kappa = Omega_yaw_yaw, tau = 2 / trace((Omega_xy_xy)^-1).
// Lets our optimum be compared with the published, certified optima.
double SeSyncObjective(const PoseGraph& graph);

// The same graph with information diag(tau, tau, 2 kappa): its chi2 equals SE-Sync's
// objective up to O(angle error^4) (8 kappa sin^2(d/2) = 2 kappa d^2 (1 - d^2/12 + ...);
// the translation term is exact). Minimising it from our chi2 optimum and evaluating
// SeSyncObjective there checks that our optimum lies in the basin of SE-Sync's certified
// global optimum (docs/pose_graph.md).
PoseGraph SeSyncSurrogate(const PoseGraph& graph);

}  // namespace adit::slam
