#include "slam/chordal_init.h"

#include <cmath>
#include <utility>
#include <vector>

#include "slam/block_sparse_matrix.h"
#include "slam/pose_graph_optimizer.h"
#include "slam/sparse_cholesky.h"

namespace adit::slam {
namespace {

constexpr std::int64_t kFixed = -1;

// One edge of a linear least-squares problem in 2-vectors: r = J_a x_a + J_b x_b + r_const,
// cost r^T W r. A fixed vertex's term is folded into r_const and its block is kFixed.
struct LinearEdge {
  std::int64_t block_a = kFixed;
  std::int64_t block_b = kFixed;
  Matrix2 J_a = Matrix2::Zero();
  Matrix2 J_b = Matrix2::Zero();
  Vector2 r_const = Vector2::Zero();
  Matrix2 weight = Matrix2::Identity();
};

Matrix2 Rotation(double yaw_rad) {
  Matrix2 R;
  R << std::cos(yaw_rad), -std::sin(yaw_rad), std::sin(yaw_rad), std::cos(yaw_rad);
  return R;
}

// Vertex 0 is the anchor: free block v - 1.
std::int64_t FreeBlock(std::int64_t vertex) { return vertex == 0 ? kFixed : vertex - 1; }

// Minimises sum r^T W r over the free 2-vectors: H x = -g with CHOLMOD.
Outcome<Eigen::VectorXd> SolveLinear(std::int64_t block_count, const std::vector<LinearEdge>& edges) {
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (const LinearEdge& edge : edges) {
    if (edge.block_a != kFixed && edge.block_b != kFixed) pairs.emplace_back(edge.block_a, edge.block_b);
  }
  BlockSparseMatrix<2> hessian(block_count, pairs);
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(2 * block_count);
  for (const LinearEdge& edge : edges) {
    const Matrix2 Jt_w_a = edge.J_a.transpose() * edge.weight;
    const Matrix2 Jt_w_b = edge.J_b.transpose() * edge.weight;
    if (edge.block_a != kFixed) {
      const Matrix2 H_aa = Jt_w_a * edge.J_a;
      hessian.AddDiagonal(edge.block_a, H_aa);
      gradient.segment<2>(2 * edge.block_a) += Jt_w_a * edge.r_const;
    }
    if (edge.block_b != kFixed) {
      const Matrix2 H_bb = Jt_w_b * edge.J_b;
      hessian.AddDiagonal(edge.block_b, H_bb);
      gradient.segment<2>(2 * edge.block_b) += Jt_w_b * edge.r_const;
    }
    if (edge.block_a != kFixed && edge.block_b != kFixed && edge.block_a != edge.block_b) {
      const Matrix2 H_ab = Jt_w_a * edge.J_b;
      const bool a_first = edge.block_a < edge.block_b;
      const Matrix2 H_upper = a_first ? H_ab : Matrix2(H_ab.transpose());
      hessian.AddOffDiagonal(hessian.OffDiagonalSlot(std::min(edge.block_a, edge.block_b),
                                                     std::max(edge.block_a, edge.block_b)),
                             H_upper);
    }
  }
  SparseCholesky cholesky;
  if (Status status = cholesky.Analyze(hessian.pattern())) return *status;
  if (Status status = cholesky.Factorize(hessian.values())) return Error{"chordal init: " + status->message};
  Eigen::VectorXd solution;
  const Eigen::VectorXd minus_gradient = -gradient;
  if (Status status = cholesky.Solve(minus_gradient, &solution)) return *status;
  return solution;
}

// Folds the fixed vertex 0's value into r_const.
void Place(const GraphEdge& edge, const Vector2& x_fixed, LinearEdge* linear) {
  linear->block_a = FreeBlock(edge.from);
  linear->block_b = FreeBlock(edge.to);
  if (linear->block_a == kFixed) linear->r_const += linear->J_a * x_fixed;
  if (linear->block_b == kFixed) linear->r_const += linear->J_b * x_fixed;
}

}  // namespace

Outcome<PoseGraph> ChordalInitialize(const PoseGraph& graph) {
  if (graph.vertices.size() < 2) return Error{"pose graph has fewer than two vertices"};
  if (Status status = CheckConnected(graph)) return *status;
  const std::int64_t block_count = static_cast<std::int64_t>(graph.vertices.size()) - 1;
  const GraphPose& anchor = graph.vertices[0].T_world_vertex;

  // Step 1: u_b - R_z u_a = 0, weight kappa.
  std::vector<LinearEdge> rotation_edges(graph.edges.size());
  const Vector2 u_anchor(std::cos(anchor.yaw_rad), std::sin(anchor.yaw_rad));
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& edge = graph.edges[k];
    LinearEdge& linear = rotation_edges[k];
    linear.J_a = -Rotation(edge.T_a_b.yaw_rad);
    linear.J_b = Matrix2::Identity();
    linear.weight = edge.information(2, 2) * Matrix2::Identity();
    Place(edge, u_anchor, &linear);
  }
  Outcome<Eigen::VectorXd> u = SolveLinear(block_count, rotation_edges);
  if (!u.ok()) return u.error();

  // Step 2.
  PoseGraph result = graph;
  result.has_initial_poses = true;
  for (std::int64_t v = 1; v <= block_count; ++v) {
    const Vector2 u_v = u.value().segment<2>(2 * (v - 1));
    result.vertices[v].T_world_vertex.yaw_rad = std::atan2(u_v.y(), u_v.x());
  }

  // Step 3: R_z^T R_a^T (t_b - t_a) - R_z^T t_z = 0, weight Omega_xy.
  std::vector<LinearEdge> translation_edges(graph.edges.size());
  const Vector2 t_anchor(anchor.x_m, anchor.y_m);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& edge = graph.edges[k];
    LinearEdge& linear = translation_edges[k];
    const Matrix2 R_z_transpose = Rotation(edge.T_a_b.yaw_rad).transpose();
    const Matrix2 R_a_transpose = Rotation(result.vertices[edge.from].T_world_vertex.yaw_rad).transpose();
    linear.J_b = R_z_transpose * R_a_transpose;
    linear.J_a = -linear.J_b;
    linear.r_const = -R_z_transpose * Vector2(edge.T_a_b.x_m, edge.T_a_b.y_m);
    linear.weight = edge.information.block<2, 2>(0, 0);
    Place(edge, t_anchor, &linear);
  }
  Outcome<Eigen::VectorXd> t = SolveLinear(block_count, translation_edges);
  if (!t.ok()) return t.error();
  for (std::int64_t v = 1; v <= block_count; ++v) {
    result.vertices[v].T_world_vertex.x_m = t.value()[2 * (v - 1)];
    result.vertices[v].T_world_vertex.y_m = t.value()[2 * (v - 1) + 1];
  }
  return result;
}

}  // namespace adit::slam
