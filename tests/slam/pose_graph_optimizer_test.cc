// Tests of Levenberg-Marquardt (slam/pose_graph_optimizer.h): the sparse normal equations
// against a dense oracle (H from stacked numeric Jacobians, step from Eigen's LDLT), graphs
// with known optima, the gauge, the iteration bound, errors, and determinism on the fixture.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include "slam/pose_graph_io.h"
#include "slam/pose_graph_optimizer.h"
#include "graph_test_util.h"

namespace adit::slam {
namespace {

using testing::MakeRing;

// Dense J (stacked residuals x free coordinates) by central differences, and the residuals.
void DenseNumericSystem(const PoseGraph& graph, Eigen::MatrixXd* hessian, Eigen::VectorXd* gradient) {
  const std::int64_t n = 3 * (static_cast<std::int64_t>(graph.vertices.size()) - 1);
  const std::int64_t m = 3 * static_cast<std::int64_t>(graph.edges.size());
  Eigen::MatrixXd J(m, n);
  Eigen::VectorXd residuals(m);
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(m, m);
  const auto residual_of = [](const PoseGraph& g, std::size_t k) {
    const GraphEdge& edge = g.edges[k];
    return EdgeResidual(g.vertices[edge.from].T_world_vertex, g.vertices[edge.to].T_world_vertex, edge, nullptr);
  };
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    residuals.segment<3>(3 * k) = residual_of(graph, k);
    weights.block<3, 3>(3 * k, 3 * k) = graph.edges[k].information;
  }
  constexpr double kStep = 1e-6;
  for (std::int64_t col = 0; col < n; ++col) {
    PoseGraph plus = graph;
    PoseGraph minus = graph;
    double* plus_value[3] = {&plus.vertices[col / 3 + 1].T_world_vertex.x_m, &plus.vertices[col / 3 + 1].T_world_vertex.y_m,
                             &plus.vertices[col / 3 + 1].T_world_vertex.yaw_rad};
    double* minus_value[3] = {&minus.vertices[col / 3 + 1].T_world_vertex.x_m,
                              &minus.vertices[col / 3 + 1].T_world_vertex.y_m,
                              &minus.vertices[col / 3 + 1].T_world_vertex.yaw_rad};
    *plus_value[col % 3] += kStep;
    *minus_value[col % 3] -= kStep;
    for (std::size_t k = 0; k < graph.edges.size(); ++k) {
      J.block<3, 1>(3 * k, col) = (residual_of(plus, k) - residual_of(minus, k)) / (2.0 * kStep);
    }
  }
  *hessian = J.transpose() * weights * J;
  *gradient = J.transpose() * weights * residuals;
}

TEST_CASE("sparse normal equations and CHOLMOD step equal the dense oracle") {
  std::vector<GraphPose> truth;
  PoseGraph graph = MakeRing(7, 0.4, 0.05, &truth);
  for (std::size_t v = 1; v < graph.vertices.size(); ++v) {  // move away from the optimum
    graph.vertices[v].T_world_vertex.x_m += 0.1 * std::sin(static_cast<double>(v));
    graph.vertices[v].T_world_vertex.yaw_rad += 0.05 * std::cos(static_cast<double>(v));
  }
  const Outcome<NormalEquations> equations = SolveNormalEquations(graph);
  REQUIRE(equations.ok());
  Eigen::MatrixXd hessian;
  Eigen::VectorXd gradient;
  DenseNumericSystem(graph, &hessian, &gradient);
  const NormalEquations& sparse = equations.value();
  CHECK((sparse.hessian_dense - hessian).cwiseAbs().maxCoeff() < 1e-5 * hessian.cwiseAbs().maxCoeff());
  CHECK((sparse.gradient - gradient).cwiseAbs().maxCoeff() < 1e-5 * gradient.cwiseAbs().maxCoeff());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(sparse.hessian_dense);
  REQUIRE(ldlt.info() == Eigen::Success);
  const Eigen::VectorXd dense_step = ldlt.solve(-sparse.gradient);
  CHECK((sparse.step_sparse - dense_step).norm() < 1e-10 * dense_step.norm());
}

TEST_CASE("the optimizer's residuals are EdgeResidual's, to the bit") {
  // The optimizer computes residuals with its cached rotations (one sincos per vertex); the
  // gradient it assembles and the chi2 it reports must be exactly those of EdgeResidual/Chi2.
  std::vector<GraphPose> truth;
  PoseGraph graph = MakeRing(9, 2.9, 0.05, &truth);  // yaws across +-pi
  for (std::size_t v = 1; v < graph.vertices.size(); ++v) {
    graph.vertices[v].T_world_vertex.x_m += 0.2 * std::sin(1.7 * static_cast<double>(v));
    graph.vertices[v].T_world_vertex.yaw_rad += 0.3 * std::cos(static_cast<double>(v));
  }
  const Outcome<NormalEquations> equations = SolveNormalEquations(graph);
  REQUIRE(equations.ok());
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(3 * (static_cast<std::int64_t>(graph.vertices.size()) - 1));
  for (const GraphEdge& edge : graph.edges) {
    EdgeJacobians J;
    const Vector3 e =
        EdgeResidual(graph.vertices[edge.from].T_world_vertex, graph.vertices[edge.to].T_world_vertex, edge, &J);
    const Matrix3 Jt_omega_a = J.J_residual_pose_a.transpose() * edge.information;
    const Matrix3 Jt_omega_b = J.J_residual_pose_b.transpose() * edge.information;
    if (edge.from != 0) gradient.segment<3>(3 * (edge.from - 1)) += Jt_omega_a * e;
    if (edge.to != 0) gradient.segment<3>(3 * (edge.to - 1)) += Jt_omega_b * e;
  }
  for (std::int64_t k = 0; k < gradient.size(); ++k) CHECK(equations.value().gradient[k] == gradient[k]);
  OptimizerParams params;
  params.iterations_max = 3;
  const Outcome<OptimizeResult> result = OptimizePoseGraph(graph, params);
  REQUIRE(result.ok());
  CHECK(result.value().chi2_initial == Chi2(graph));
  CHECK(result.value().chi2_final == Chi2(result.value().graph));
}

TEST_CASE("two parallel edges: the optimum is their weighted mean") {
  PoseGraph graph;
  graph.vertices = {GraphVertex{0, GraphPose{}}, GraphVertex{1, GraphPose{3.0, -1.0, 0.4}}};
  GraphEdge near;
  near.from = 0;
  near.to = 1;
  near.T_a_b = GraphPose{1.0, 0.0, 0.0};
  near.information = Vector3(1.0, 1.0, 1.0).asDiagonal();
  GraphEdge far = near;
  far.T_a_b = GraphPose{2.0, 0.0, 0.0};
  far.information = Vector3(3.0, 1.0, 1.0).asDiagonal();
  graph.edges = {near, far};
  const Outcome<OptimizeResult> result = OptimizePoseGraph(graph, OptimizerParams{});
  REQUIRE(result.ok());
  const GraphPose& b = result.value().graph.vertices[1].T_world_vertex;
  // Converged to chi2's relative tolerance 1e-12: poses to about its square root.
  CHECK(b.x_m == Approx(1.75).epsilon(1e-6));
  CHECK(std::abs(b.y_m) < 1e-6);
  CHECK(std::abs(b.yaw_rad) < 1e-6);
  CHECK(result.value().chi2_final == Approx(1.0 * 0.75 * 0.75 + 3.0 * 0.25 * 0.25).epsilon(1e-9));
  // The anchor did not move.
  CHECK(result.value().graph.vertices[0].T_world_vertex.x_m == 0.0);
}

TEST_CASE("a consistent ring is recovered exactly from a poor start, the anchor kept") {
  std::vector<GraphPose> truth;
  PoseGraph graph = MakeRing(12, 2.5, 0.0, &truth);
  for (std::size_t v = 1; v < graph.vertices.size(); ++v) {
    graph.vertices[v].T_world_vertex = GraphPose{truth[v].x_m + 0.5, truth[v].y_m - 0.3, truth[v].yaw_rad + 0.2};
  }
  const Outcome<OptimizeResult> result = OptimizePoseGraph(graph, OptimizerParams{});
  REQUIRE(result.ok());
  CHECK(result.value().chi2_initial > 100.0);
  CHECK(result.value().chi2_final < 1e-12);
  CHECK(result.value().termination != Termination::kIterationsMax);
  for (std::size_t v = 0; v < truth.size(); ++v) {
    const GraphPose& p = result.value().graph.vertices[v].T_world_vertex;
    CHECK(std::abs(p.x_m - truth[v].x_m) < 1e-7);
    CHECK(std::abs(p.y_m - truth[v].y_m) < 1e-7);
    CHECK(std::abs(std::remainder(p.yaw_rad - truth[v].yaw_rad, 2.0 * 3.14159265358979323846)) < 1e-7);
  }
}

TEST_CASE("iterations_max bounds the loop; chi2 never increases") {
  const Outcome<PoseGraph> fixture = ReadPoseGraph("fixtures/graphs/ring.g2o");
  REQUIRE(fixture.ok());
  OptimizerParams params;
  params.iterations_max = 2;
  const Outcome<OptimizeResult> bounded = OptimizePoseGraph(fixture.value(), params);
  REQUIRE(bounded.ok());
  CHECK(bounded.value().iterations == 2);
  CHECK(bounded.value().termination == Termination::kIterationsMax);
  const Outcome<OptimizeResult> full = OptimizePoseGraph(fixture.value(), OptimizerParams{});
  REQUIRE(full.ok());
  double previous = full.value().chi2_initial;
  for (const IterationSummary& summary : full.value().history) {
    CHECK(summary.chi2 <= previous);
    previous = summary.chi2;
  }
  CHECK(full.value().chi2_final < 0.01 * full.value().chi2_initial);
  CHECK(full.value().linear_solver == "cholmod simplicial, AMD ordering");
}

TEST_CASE("lambda_decrease_min: Nielsen's 1/3 and the default 1/10 reach the same optimum") {
  // A 300-pose ring with a slow drift: the damping holds back the long-wavelength
  // correction, so the faster decrease needs fewer linear solves (6 vs 8) to the same chi2.
  std::vector<GraphPose> truth;
  const int n = 300;
  PoseGraph graph = MakeRing(n, 2.5, 0.01, &truth);
  for (std::size_t v = 1; v < graph.vertices.size(); ++v) {
    const double f = static_cast<double>(v) / n;  // one slow wave along the ring: a drift
    graph.vertices[v].T_world_vertex = GraphPose{truth[v].x_m + 1.5 * std::sin(3.14159 * f), truth[v].y_m + f,
                                                 truth[v].yaw_rad + 0.5 * std::sin(3.14159 * f)};
  }
  OptimizerParams nielsen;
  nielsen.lambda_decrease_min = 1.0 / 3.0;
  const Outcome<OptimizeResult> slow = OptimizePoseGraph(graph, nielsen);
  const Outcome<OptimizeResult> fast = OptimizePoseGraph(graph, OptimizerParams{});
  REQUIRE(slow.ok());
  REQUIRE(fast.ok());
  CHECK(fast.value().termination == Termination::kChi2Converged);
  CHECK(fast.value().chi2_final == Approx(slow.value().chi2_final).epsilon(1e-9));
  CHECK(fast.value().iterations < slow.value().iterations);
}

TEST_CASE("a rejected step that changes chi2 by round-off only ends the run") {
  // From the optimum every step is round-off: the run must stop on the first solve (as
  // Ceres's function tolerance does), not spend solves raising lambda to lambda_max.
  const Outcome<PoseGraph> fixture = ReadPoseGraph("fixtures/graphs/ring.g2o");
  REQUIRE(fixture.ok());
  const Outcome<OptimizeResult> first = OptimizePoseGraph(fixture.value(), OptimizerParams{});
  REQUIRE(first.ok());
  const Outcome<OptimizeResult> again = OptimizePoseGraph(first.value().graph, OptimizerParams{});
  REQUIRE(again.ok());
  CHECK(again.value().iterations <= 2);
  CHECK(again.value().termination != Termination::kLambdaMax);
  CHECK(again.value().termination != Termination::kIterationsMax);
  CHECK(again.value().chi2_final <= first.value().chi2_final);
}

TEST_CASE("two runs on the fixture give the same bytes") {
  const Outcome<PoseGraph> fixture = ReadPoseGraph("fixtures/graphs/ring.g2o");
  REQUIRE(fixture.ok());
  const Outcome<OptimizeResult> first = OptimizePoseGraph(fixture.value(), OptimizerParams{});
  const Outcome<OptimizeResult> second = OptimizePoseGraph(fixture.value(), OptimizerParams{});
  REQUIRE(first.ok());
  REQUIRE(second.ok());
  CHECK(WritePoseGraph(first.value().graph, GraphFormat::kG2o) == WritePoseGraph(second.value().graph, GraphFormat::kG2o));
}

TEST_CASE("errors: a disconnected vertex, too few vertices, invalid params") {
  std::vector<GraphPose> truth;
  PoseGraph graph = MakeRing(6, 0.0, 0.0, &truth);
  graph.vertices.push_back(GraphVertex{99, GraphPose{}});
  const Outcome<OptimizeResult> disconnected = OptimizePoseGraph(graph, OptimizerParams{});
  REQUIRE_FALSE(disconnected.ok());
  CHECK(disconnected.error().message == "vertex 99 is not connected to vertex 0 (the anchor)");
  PoseGraph single;
  single.vertices = {GraphVertex{0, GraphPose{}}};
  CHECK_FALSE(OptimizePoseGraph(single, OptimizerParams{}).ok());
  OptimizerParams params;
  params.lambda_initial = 0.0;
  std::string why;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "lambda_initial must be finite and > 0");
  params = OptimizerParams{};
  params.lambda_decrease_min = 0.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "lambda_decrease_min must be in (0, 1]");
  params.lambda_decrease_min = 1.5;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(OptimizerParams{}.IsValid(&why));
}

}  // namespace
}  // namespace adit::slam
