#include "slam/pose_graph.h"

#include <cmath>

#include <Eigen/LU>

#include "base/check.h"
#include "base/pose2.h"

namespace adit::slam {
namespace {

// R(yaw) and its transpose, fixed-size.
Matrix2 Rotation(double yaw_rad) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  Matrix2 R;
  R << c, -s, s, c;
  return R;
}

}  // namespace

Vector3 EdgeResidual(const GraphPose& T_world_a, const GraphPose& T_world_b, const GraphEdge& edge,
                     EdgeJacobians* jacobians) {
  const Matrix2 R_world_a = Rotation(T_world_a.yaw_rad);
  const Matrix2 R_a_b_measured = Rotation(edge.T_a_b.yaw_rad);
  const Vector2 t_delta_world(T_world_b.x_m - T_world_a.x_m, T_world_b.y_m - T_world_a.y_m);
  const Vector2 t_a_b_measured(edge.T_a_b.x_m, edge.T_a_b.y_m);
  const Vector2 t_a_b = R_world_a.transpose() * t_delta_world;
  const Vector2 residual_xy = R_a_b_measured.transpose() * (t_a_b - t_a_b_measured);
  Vector3 residual;
  residual << residual_xy, WrapAngle(T_world_b.yaw_rad - T_world_a.yaw_rad - edge.T_a_b.yaw_rad);
  if (jacobians != nullptr) {
    const double c = std::cos(T_world_a.yaw_rad);
    const double s = std::sin(T_world_a.yaw_rad);
    Matrix2 dRt_dyaw;  // d(R_world_a^T) / d(yaw_a)
    dRt_dyaw << -s, c, -c, -s;
    const Matrix2 J_xy_t_b = R_a_b_measured.transpose() * R_world_a.transpose();
    const Vector2 J_xy_yaw_a = R_a_b_measured.transpose() * (dRt_dyaw * t_delta_world);
    jacobians->J_residual_pose_a.setZero();
    jacobians->J_residual_pose_a.block<2, 2>(0, 0) = -J_xy_t_b;
    jacobians->J_residual_pose_a.block<2, 1>(0, 2) = J_xy_yaw_a;
    jacobians->J_residual_pose_a(2, 2) = -1.0;
    jacobians->J_residual_pose_b.setZero();
    jacobians->J_residual_pose_b.block<2, 2>(0, 0) = J_xy_t_b;
    jacobians->J_residual_pose_b(2, 2) = 1.0;
  }
  return residual;
}

double EdgeChi2(const PoseGraph& graph, const GraphEdge& edge) {
  ADIT_CHECK(edge.from >= 0 && edge.from < static_cast<std::int64_t>(graph.vertices.size()));
  ADIT_CHECK(edge.to >= 0 && edge.to < static_cast<std::int64_t>(graph.vertices.size()));
  const Vector3 residual = EdgeResidual(graph.vertices[edge.from].T_world_vertex,
                                        graph.vertices[edge.to].T_world_vertex, edge, nullptr);
  return residual.dot(edge.information * residual);
}

double Chi2(const PoseGraph& graph) {
  double chi2 = 0.0;
  for (const GraphEdge& edge : graph.edges) chi2 += EdgeChi2(graph, edge);
  return chi2;
}

double SeSyncObjective(const PoseGraph& graph) {
  double objective = 0.0;
  for (const GraphEdge& edge : graph.edges) {
    const GraphPose& T_world_a = graph.vertices[edge.from].T_world_vertex;
    const GraphPose& T_world_b = graph.vertices[edge.to].T_world_vertex;
    const Matrix2 R_world_a = Rotation(T_world_a.yaw_rad);
    const Matrix2 R_world_b = Rotation(T_world_b.yaw_rad);
    const Matrix2 R_a_b_measured = Rotation(edge.T_a_b.yaw_rad);
    const Vector2 t_world_a(T_world_a.x_m, T_world_a.y_m);
    const Vector2 t_world_b(T_world_b.x_m, T_world_b.y_m);
    const Vector2 t_a_b_measured(edge.T_a_b.x_m, edge.T_a_b.y_m);
    const Matrix2 information_xy = edge.information.block<2, 2>(0, 0);
    const double tau = 2.0 / information_xy.inverse().trace();
    const double kappa = edge.information(2, 2);
    const Matrix2 rotation_error = R_world_b - R_world_a * R_a_b_measured;
    const Vector2 translation_error = t_world_b - t_world_a - R_world_a * t_a_b_measured;
    objective += kappa * rotation_error.squaredNorm() + tau * translation_error.squaredNorm();
  }
  return objective;
}

PoseGraph SeSyncSurrogate(const PoseGraph& graph) {
  PoseGraph surrogate = graph;
  for (GraphEdge& edge : surrogate.edges) {
    const Matrix2 information_xy = edge.information.block<2, 2>(0, 0);
    const double tau = 2.0 / information_xy.inverse().trace();
    const double kappa = edge.information(2, 2);
    edge.information = Vector3(tau, tau, 2.0 * kappa).asDiagonal();
  }
  return surrogate;
}

}  // namespace adit::slam
