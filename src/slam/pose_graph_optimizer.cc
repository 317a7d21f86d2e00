#include "slam/pose_graph_optimizer.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "base/pose2.h"
#include "slam/block_sparse_matrix.h"
#include "slam/sparse_cholesky.h"

namespace adit::slam {
namespace {

using Matrix3Blocks = BlockSparseMatrix<3>;
constexpr std::int64_t kFixed = -1;

// Where one edge's terms go: the free-block index of a and b (kFixed for vertex 0), and
// the slot of the off-diagonal block when both are free.
struct EdgePlacement {
  std::int64_t block_a = kFixed;
  std::int64_t block_b = kFixed;
  Matrix3Blocks::Slot slot;
  Matrix2 R_a_b_measured;  // R(z_yaw), fixed: computed once, not per linearisation
};

Matrix2 Rotation(double c, double s) {
  Matrix2 R;
  R << c, -s, s, c;
  return R;
}

// (cos, sin) of every vertex's yaw: one sincos per vertex instead of two or three per edge.
void VertexTrig(const std::vector<GraphVertex>& vertices, std::vector<Vector2>* trig) {
  trig->resize(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    (*trig)[v] = Vector2(std::cos(vertices[v].T_world_vertex.yaw_rad), std::sin(vertices[v].T_world_vertex.yaw_rad));
  }
}

// EdgeResidual (slam/pose_graph.cc) with its rotations given: the same expressions on the
// same cos and sin values, so the same bits (pose_graph_optimizer_test compares the two).
Vector3 Residual(const GraphPose& T_world_a, const Vector2& trig_a, const GraphPose& T_world_b, const GraphEdge& edge,
                 const Matrix2& R_a_b_measured, EdgeJacobians* jacobians) {
  const double c = trig_a[0];
  const double s = trig_a[1];
  const Matrix2 R_world_a = Rotation(c, s);
  const Vector2 t_delta_world(T_world_b.x_m - T_world_a.x_m, T_world_b.y_m - T_world_a.y_m);
  const Vector2 t_a_b_measured(edge.T_a_b.x_m, edge.T_a_b.y_m);
  const Vector2 t_a_b = R_world_a.transpose() * t_delta_world;
  const Vector2 residual_xy = R_a_b_measured.transpose() * (t_a_b - t_a_b_measured);
  Vector3 residual;
  residual << residual_xy, WrapAngle(T_world_b.yaw_rad - T_world_a.yaw_rad - edge.T_a_b.yaw_rad);
  if (jacobians != nullptr) {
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

// Step 1: vertex v is free block v - 1; vertex 0 is the anchor.
std::int64_t FreeBlock(std::int64_t vertex) { return vertex == 0 ? kFixed : vertex - 1; }

std::vector<EdgePlacement> PlaceEdges(const PoseGraph& graph, Matrix3Blocks* hessian) {
  std::vector<EdgePlacement> placements;
  placements.reserve(graph.edges.size());
  for (const GraphEdge& edge : graph.edges) {
    EdgePlacement placement;
    placement.block_a = FreeBlock(edge.from);
    placement.block_b = FreeBlock(edge.to);
    placement.R_a_b_measured = Rotation(std::cos(edge.T_a_b.yaw_rad), std::sin(edge.T_a_b.yaw_rad));
    if (placement.block_a != kFixed && placement.block_b != kFixed && placement.block_a != placement.block_b) {
      placement.slot = hessian->OffDiagonalSlot(std::min(placement.block_a, placement.block_b),
                                                std::max(placement.block_a, placement.block_b));
    }
    placements.push_back(placement);
  }
  return placements;
}

// Step 2: fills H (upper blocks) and g = J^T Omega e at the poses of `graph`.
void Linearise(const PoseGraph& graph, const std::vector<EdgePlacement>& placements, std::vector<Vector2>* trig,
               Matrix3Blocks* hessian, Eigen::VectorXd* gradient) {
  hessian->SetZero();
  gradient->setZero();
  VertexTrig(graph.vertices, trig);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& edge = graph.edges[k];
    const EdgePlacement& placement = placements[k];
    EdgeJacobians J;
    const Vector3 residual = Residual(graph.vertices[edge.from].T_world_vertex, (*trig)[edge.from],
                                      graph.vertices[edge.to].T_world_vertex, edge, placement.R_a_b_measured, &J);
    const Matrix3 Jt_omega_a = J.J_residual_pose_a.transpose() * edge.information;
    const Matrix3 Jt_omega_b = J.J_residual_pose_b.transpose() * edge.information;
    if (placement.block_a != kFixed) {
      const Matrix3 H_aa = Jt_omega_a * J.J_residual_pose_a;
      hessian->AddDiagonal(placement.block_a, H_aa);
      gradient->segment<3>(3 * placement.block_a) += Jt_omega_a * residual;
    }
    if (placement.block_b != kFixed) {
      const Matrix3 H_bb = Jt_omega_b * J.J_residual_pose_b;
      hessian->AddDiagonal(placement.block_b, H_bb);
      gradient->segment<3>(3 * placement.block_b) += Jt_omega_b * residual;
    }
    if (placement.block_a != kFixed && placement.block_b != kFixed) {
      const Matrix3 H_ab = Jt_omega_a * J.J_residual_pose_b;
      if (placement.block_a < placement.block_b) {
        hessian->AddOffDiagonal(placement.slot, H_ab);
      } else {
        const Matrix3 H_ba = H_ab.transpose();
        hessian->AddOffDiagonal(placement.slot, H_ba);
      }
    }
  }
}

// x + h on the free vertices, yaw wrapped (g2o's VertexSE2::oplusImpl), written into
// `candidate` (the graph's vertices, overwritten: no iteration allocates or copies edges).
void Update(const PoseGraph& graph, const Eigen::VectorXd& step, std::vector<GraphVertex>* candidate) {
  (*candidate)[0] = graph.vertices[0];
  for (std::size_t v = 1; v < graph.vertices.size(); ++v) {
    const GraphPose& pose = graph.vertices[v].T_world_vertex;
    GraphPose& updated = (*candidate)[v].T_world_vertex;
    const std::int64_t offset = 3 * (static_cast<std::int64_t>(v) - 1);
    updated.x_m = pose.x_m + step[offset];
    updated.y_m = pose.y_m + step[offset + 1];
    updated.yaw_rad = WrapAngle(pose.yaw_rad + step[offset + 2]);
  }
}

// Chi2 (slam/pose_graph.h) of the graph's edges at the poses `vertices`: the same sum in
// the same order on the same residuals, so the same bits as Chi2 of the updated graph.
double Chi2At(const PoseGraph& graph, const std::vector<EdgePlacement>& placements,
              const std::vector<GraphVertex>& vertices, std::vector<Vector2>* trig) {
  VertexTrig(vertices, trig);
  double chi2 = 0.0;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& edge = graph.edges[k];
    const Vector3 residual = Residual(vertices[edge.from].T_world_vertex, (*trig)[edge.from],
                                      vertices[edge.to].T_world_vertex, edge, placements[k].R_a_b_measured, nullptr);
    chi2 += residual.dot(edge.information * residual);
  }
  return chi2;
}

double StateNorm(const PoseGraph& graph) {
  double sum = 0.0;
  for (const GraphVertex& vertex : graph.vertices) {
    const GraphPose& p = vertex.T_world_vertex;
    sum += p.x_m * p.x_m + p.y_m * p.y_m + p.yaw_rad * p.yaw_rad;
  }
  return std::sqrt(sum);
}

}  // namespace

bool OptimizerParams::IsValid(std::string* why) const {
  const auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (iterations_max < 0) return fail("iterations_max must be >= 0");
  if (!(chi2_relative_decrease_min >= 0.0)) return fail("chi2_relative_decrease_min must be >= 0");
  if (!(step_relative_min >= 0.0)) return fail("step_relative_min must be >= 0");
  if (!(lambda_initial > 0.0) || !std::isfinite(lambda_initial)) return fail("lambda_initial must be finite and > 0");
  if (!(lambda_max >= lambda_initial) || !std::isfinite(lambda_max)) return fail("lambda_max must be finite and >= lambda_initial");
  if (!(lambda_decrease_min > 0.0 && lambda_decrease_min <= 1.0)) return fail("lambda_decrease_min must be in (0, 1]");
  return true;
}

const char* TerminationName(Termination termination) {
  switch (termination) {
    case Termination::kChi2Converged: return "chi2_converged";
    case Termination::kStepConverged: return "step_converged";
    case Termination::kIterationsMax: return "iterations_max";
    case Termination::kLambdaMax: return "lambda_max";
  }
  return "unknown";
}

Status CheckConnected(const PoseGraph& graph) {
  const std::size_t n = graph.vertices.size();
  if (n == 0) return std::nullopt;
  // Union-find with path halving: one array, no adjacency lists (each call of the optimizer
  // runs this, and fresh memory is a large part of the set-up time on large graphs).
  std::vector<std::int64_t> parent(n);
  for (std::size_t v = 0; v < n; ++v) parent[v] = static_cast<std::int64_t>(v);
  const auto root = [&parent](std::int64_t v) {
    while (parent[static_cast<std::size_t>(v)] != v) {  // bounded: each step halves the path
      parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
      v = parent[static_cast<std::size_t>(v)];
    }
    return v;
  };
  for (const GraphEdge& edge : graph.edges) {
    const std::int64_t a = root(edge.from);
    const std::int64_t b = root(edge.to);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
  const std::int64_t anchor = root(0);
  for (std::size_t v = 0; v < n; ++v) {
    if (root(static_cast<std::int64_t>(v)) != anchor) {
      return Error{"vertex " + std::to_string(graph.vertices[v].id) + " is not connected to vertex " +
                   std::to_string(graph.vertices[0].id) + " (the anchor)"};
    }
  }
  return std::nullopt;
}

Outcome<OptimizeResult> OptimizePoseGraph(const PoseGraph& graph, const OptimizerParams& params) {
  std::string why;
  if (!params.IsValid(&why)) return Error{"optimizer params: " + why};
  if (graph.vertices.size() < 2) return Error{"pose graph has fewer than two vertices"};
  if (Status status = CheckConnected(graph)) return *status;

  // Step 1 and the symbolic analysis, once.
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (const GraphEdge& edge : graph.edges) {
    if (edge.from != 0 && edge.to != 0) pairs.emplace_back(FreeBlock(edge.from), FreeBlock(edge.to));
  }
  Matrix3Blocks hessian(static_cast<std::int64_t>(graph.vertices.size()) - 1, pairs);
  const std::vector<EdgePlacement> placements = PlaceEdges(graph, &hessian);
  SparseCholesky cholesky;
  if (Status status = cholesky.Analyze(hessian.pattern(), 3)) return *status;

  OptimizeResult result;
  result.linear_solver = SparseCholesky::Mode();
  result.graph = graph;
  result.graph.has_initial_poses = true;
  double chi2 = Chi2(result.graph);
  result.chi2_initial = chi2;
  const std::int64_t dimension = hessian.pattern().dimension;
  Eigen::VectorXd gradient(dimension);
  Eigen::VectorXd step(dimension);
  Eigen::VectorXd damping(dimension);
  std::vector<Vector2> trig;  // (cos, sin) of each vertex's yaw, reused
  Linearise(result.graph, placements, &trig, &hessian, &gradient);  // Step 2
  double lambda = params.lambda_initial;
  double nu = 2.0;
  result.termination = Termination::kIterationsMax;
  std::vector<double> damped_values;
  std::vector<GraphVertex> candidate = result.graph.vertices;  // overwritten by each step
  for (std::int64_t iteration = 0; iteration < params.iterations_max; ++iteration) {
    // Step 3.
    damped_values = hessian.values();
    for (std::int64_t k = 0; k < dimension; ++k) {
      const std::int64_t index = hessian.DiagonalIndex(k);
      damping[k] = std::clamp(hessian.values()[index], 1e-6, 1e32);
      damped_values[index] += lambda * damping[k];
    }
    ++result.iterations;
    bool accepted = false;
    if (!cholesky.Factorize(damped_values)) {
      const Eigen::VectorXd minus_gradient = -gradient;
      if (Status status = cholesky.Solve(minus_gradient, &step)) return *status;
      if (step.norm() <= params.step_relative_min * (StateNorm(result.graph) + params.step_relative_min)) {
        result.termination = Termination::kStepConverged;
        result.history.push_back({chi2, lambda, false});
        break;
      }
      Update(result.graph, step, &candidate);
      const double chi2_candidate = Chi2At(result.graph, placements, candidate, &trig);
      // Step 4.
      const double predicted = -gradient.dot(step) + lambda * step.dot(damping.cwiseProduct(step));
      const double rho = predicted > 0.0 ? (chi2 - chi2_candidate) / predicted : -1.0;
      // Step 6, before the decision (as Ceres's function tolerance): a change of chi2 at the
      // round-off level ends the run whether or not the step is taken.
      const bool converged = std::isfinite(chi2_candidate) &&
                             std::abs(chi2 - chi2_candidate) <= params.chi2_relative_decrease_min * chi2;
      if (rho > 0.0 && std::isfinite(chi2_candidate)) {  // Step 5: accept.
        accepted = true;
        std::swap(result.graph.vertices, candidate);
        chi2 = chi2_candidate;
        ++result.steps_accepted;
        result.history.push_back({chi2, lambda, true});
        lambda *= std::max(params.lambda_decrease_min, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        if (converged) {
          result.termination = Termination::kChi2Converged;
          break;
        }
        Linearise(result.graph, placements, &trig, &hessian, &gradient);
      } else if (converged) {
        result.termination = Termination::kChi2Converged;
        result.history.push_back({chi2, lambda, false});
        break;
      }
    }
    if (!accepted) {  // Step 5: reject (also when the damped system was not positive definite).
      result.history.push_back({chi2, lambda, false});
      lambda *= nu;
      nu *= 2.0;
      if (lambda > params.lambda_max) {
        result.termination = Termination::kLambdaMax;
        break;
      }
    }
  }
  result.chi2_final = chi2;
  return result;
}

Outcome<NormalEquations> SolveNormalEquations(const PoseGraph& graph) {
  if (graph.vertices.size() < 2) return Error{"pose graph has fewer than two vertices"};
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (const GraphEdge& edge : graph.edges) {
    if (edge.from != 0 && edge.to != 0) pairs.emplace_back(FreeBlock(edge.from), FreeBlock(edge.to));
  }
  Matrix3Blocks hessian(static_cast<std::int64_t>(graph.vertices.size()) - 1, pairs);
  const std::vector<EdgePlacement> placements = PlaceEdges(graph, &hessian);
  NormalEquations equations;
  equations.gradient.resize(hessian.pattern().dimension);
  std::vector<Vector2> trig;
  Linearise(graph, placements, &trig, &hessian, &equations.gradient);
  equations.hessian_dense = hessian.ToDense();
  SparseCholesky cholesky;
  if (Status status = cholesky.Analyze(hessian.pattern(), 3)) return *status;
  if (Status status = cholesky.Factorize(hessian.values())) return *status;
  const Eigen::VectorXd minus_gradient = -equations.gradient;
  if (Status status = cholesky.Solve(minus_gradient, &equations.step_sparse)) return *status;
  return equations;
}

}  // namespace adit::slam
