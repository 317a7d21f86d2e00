// Tests of the pose graph model (slam/pose_graph.h): analytic Jacobians against central
// differences at yaw 0, 1e-8, a generic yaw and across +-pi; residual laws (a measurement
// that agrees gives zero, angles wrap); chi2 and SE-Sync's objective on hand-computed edges.
#include <catch2/catch.hpp>

#include <cmath>

#include "slam/pose_graph.h"

namespace adit::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

GraphEdge MakeEdge(double dx, double dy, double dyaw) {
  GraphEdge edge;
  edge.from = 0;
  edge.to = 1;
  edge.T_a_b = GraphPose{dx, dy, dyaw};
  edge.information << 40.0, 3.0, 1.0, 3.0, 90.0, -2.0, 1.0, -2.0, 700.0;
  return edge;
}

GraphPose Perturb(const GraphPose& pose, int k, double step) {
  GraphPose perturbed = pose;
  if (k == 0) perturbed.x_m += step;
  if (k == 1) perturbed.y_m += step;
  if (k == 2) perturbed.yaw_rad += step;
  return perturbed;
}

// Central differences of the residual in each coordinate of a (which_b false) or b.
Matrix3 NumericJacobian(const GraphPose& a, const GraphPose& b, const GraphEdge& edge, bool which_b) {
  constexpr double kStep = 1e-6;
  Matrix3 J;
  for (int k = 0; k < 3; ++k) {
    const Vector3 plus = which_b ? EdgeResidual(a, Perturb(b, k, kStep), edge, nullptr)
                                 : EdgeResidual(Perturb(a, k, kStep), b, edge, nullptr);
    const Vector3 minus = which_b ? EdgeResidual(a, Perturb(b, k, -kStep), edge, nullptr)
                                  : EdgeResidual(Perturb(a, k, -kStep), b, edge, nullptr);
    J.col(k) = (plus - minus) / (2.0 * kStep);
  }
  return J;
}

void CheckJacobians(const GraphPose& a, const GraphPose& b, const GraphEdge& edge) {
  EdgeJacobians J;
  EdgeResidual(a, b, edge, &J);
  const Matrix3 numeric_a = NumericJacobian(a, b, edge, false);
  const Matrix3 numeric_b = NumericJacobian(a, b, edge, true);
  INFO("analytic a\n" << J.J_residual_pose_a << "\nnumeric a\n" << numeric_a);
  CHECK((J.J_residual_pose_a - numeric_a).cwiseAbs().maxCoeff() < 1e-7);
  INFO("analytic b\n" << J.J_residual_pose_b << "\nnumeric b\n" << numeric_b);
  CHECK((J.J_residual_pose_b - numeric_b).cwiseAbs().maxCoeff() < 1e-7);
}

TEST_CASE("analytic Jacobians equal numeric ones at yaw 0, 1e-8, generic and across +-pi") {
  const GraphEdge edge = MakeEdge(1.3, -0.4, 0.3);
  for (const double yaw_a : {0.0, 1e-8, 0.7, -2.1, kPi - 1e-9, -kPi + 1e-9}) {
    INFO("yaw_a " << yaw_a);
    const GraphPose a{2.0, -1.0, yaw_a};
    // b close to where the edge puts it, so the yaw residual is far from the wrap.
    const GraphPose b{2.0 + 1.5 * std::cos(yaw_a + 0.2), -1.0 + 1.5 * std::sin(yaw_a + 0.2), yaw_a + 0.35};
    CheckJacobians(a, b, edge);
  }
  // b's yaw written on the other side of +-pi from a's.
  CheckJacobians(GraphPose{0.0, 0.0, kPi - 1e-3}, GraphPose{-1.0, 0.2, -kPi + 0.25}, edge);
}

TEST_CASE("a measurement that agrees with the poses has zero residual, also across +-pi") {
  const GraphPose a{1.0, 2.0, 3.1};
  const GraphEdge edge = MakeEdge(0.5, 0.25, 2.0 * kPi - 6.2);
  const double c = std::cos(3.1);
  const double s = std::sin(3.1);
  const GraphPose b{1.0 + c * 0.5 - s * 0.25, 2.0 + s * 0.5 + c * 0.25, -3.1};
  const Vector3 residual = EdgeResidual(a, b, edge, nullptr);
  CHECK(residual.norm() < 1e-12);
}

TEST_CASE("chi2 is e^T Omega e without a factor 1/2, in the measurement frame") {
  PoseGraph graph;
  graph.vertices = {GraphVertex{0, GraphPose{0.0, 0.0, 0.0}}, GraphVertex{1, GraphPose{1.0, 0.0, 0.1}}};
  GraphEdge edge;
  edge.from = 0;
  edge.to = 1;
  edge.T_a_b = GraphPose{1.0, 0.0, kPi / 2.0};  // the measured b is turned by 90 degrees
  edge.information = Vector3(4.0, 9.0, 100.0).asDiagonal();
  graph.vertices[1].T_world_vertex.x_m = 1.0 + 0.5;  // 0.5 m further along world x
  graph.edges = {edge};
  // e_xy = R_z^T (0.5, 0) = (0, -0.5); e_yaw = 0.1 - pi/2.
  const double yaw_error = 0.1 - kPi / 2.0;
  CHECK(Chi2(graph) == Approx(9.0 * 0.25 + 100.0 * yaw_error * yaw_error).epsilon(1e-14));
}

TEST_CASE("SE-Sync's objective uses tau = 2 / tr(Omega_xy^-1), kappa = Omega_yaw_yaw and chordal rotations") {
  PoseGraph graph;
  graph.vertices = {GraphVertex{0, GraphPose{0.0, 0.0, 0.3}}, GraphVertex{1, GraphPose{0.0, 0.0, 0.5}}};
  GraphEdge edge;
  edge.from = 0;
  edge.to = 1;
  edge.T_a_b = GraphPose{1.0, 0.0, 0.1};
  edge.information = Vector3(2.0, 6.0, 10.0).asDiagonal();
  graph.edges = {edge};
  const double tau = 2.0 / (1.0 / 2.0 + 1.0 / 6.0);
  // ||R_b - R_a R_z||_F^2 = 4 (1 - cos(0.5 - 0.3 - 0.1)); t_b - t_a - R_a t_z has norm 1.
  const double expected = 10.0 * 4.0 * (1.0 - std::cos(0.1)) + tau * 1.0;
  CHECK(SeSyncObjective(graph) == Approx(expected).epsilon(1e-13));
  // The surrogate's chi2 agrees to O(d^4) in the angle error.
  CHECK(Chi2(SeSyncSurrogate(graph)) == Approx(expected).epsilon(1e-4));
}

}  // namespace
}  // namespace adit::slam
