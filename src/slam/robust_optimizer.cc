#include "slam/robust_optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "base/check.h"

namespace adit::slam {
namespace {

// Step 3: the DCS scale of each edge at the poses of `at`.
std::vector<double> DcsScales(const PoseGraph& at, const PoseGraph& original, double phi) {
  std::vector<double> scales(original.edges.size(), 1.0);
  for (std::size_t i = 0; i < original.edges.size(); ++i) {
    const GraphEdge& edge = original.edges[i];
    if (!IsLoopEdge(edge)) continue;
    const double chi2 = EdgeChi2(at, edge);
    scales[i] = std::min(1.0, 2.0 * phi / (phi + chi2));
  }
  return scales;
}

// `original` with each edge's information scaled by s^2 and the poses of `poses`.
PoseGraph Reweighted(const PoseGraph& original, const PoseGraph& poses, const std::vector<double>& scales) {
  PoseGraph graph = original;
  graph.vertices = poses.vertices;
  graph.has_initial_poses = true;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) graph.edges[i].information *= scales[i] * scales[i];
  return graph;
}

}  // namespace

bool RobustParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(phi > 0 && std::isfinite(phi))) return fail("phi must be finite and > 0");
  if (reweightings_max < 1 || reweightings_max > 1000) return fail("reweightings_max must be in 1..1000");
  if (!(scale_tolerance > 0 && scale_tolerance < 1)) return fail("scale_tolerance must be in (0, 1)");
  if (!(accept_chi2 > 0 && std::isfinite(accept_chi2))) return fail("accept_chi2 must be finite and > 0");
  if (!(information_scale_max >= 1.0 && std::isfinite(information_scale_max))) {
    return fail("information_scale_max must be finite and >= 1");
  }
  if (calibration_redundancy_min < 0) return fail("calibration_redundancy_min must be >= 0");
  if (!(calibration_ratio_min >= 1.0 && std::isfinite(calibration_ratio_min))) {
    return fail("calibration_ratio_min must be finite and >= 1");
  }
  if (vce_iterations < 0 || vce_iterations > 100) return fail("vce_iterations must be in 0..100");
  if (vce_rounds_max < 1 || vce_rounds_max > 100) return fail("vce_rounds_max must be in 1..100");
  if (!(vce_stop_variance_factor >= 0.0 && std::isfinite(vce_stop_variance_factor))) {
    return fail("vce_stop_variance_factor must be finite and >= 0");
  }
  return true;
}

bool IsLoopEdge(const GraphEdge& edge) { return std::llabs(edge.to - edge.from) != 1; }  // step 1

namespace {

// Steps 2-5 on `graph` (its information as given).
Outcome<RobustResult> DcsPass(const PoseGraph& graph, const OptimizerParams& optimizer, const RobustParams& params) {
  Outcome<OptimizeResult> run = OptimizePoseGraph(graph, optimizer);  // step 2
  if (!run.ok()) return run.error();
  RobustResult result;
  std::vector<double> scales(graph.edges.size(), 1.0);
  for (result.reweightings = 0; result.reweightings < params.reweightings_max; ++result.reweightings) {
    const std::vector<double> next = DcsScales(run.value().graph, graph, params.phi);  // step 3
    double change = 0.0;
    for (std::size_t i = 0; i < next.size(); ++i) change = std::max(change, std::fabs(next[i] - scales[i]));
    scales = next;
    if (change <= params.scale_tolerance && result.reweightings > 0) break;
    run = OptimizePoseGraph(Reweighted(graph, run.value().graph, scales), optimizer);  // step 4
    if (!run.ok()) return run.error();
  }
  result.optimized = std::move(run).value();
  result.loop_scale = scales;
  result.loop_accepted.assign(graph.edges.size(), true);
  PoseGraph final_poses = graph;  // unscaled information at the final poses (step 5)
  final_poses.vertices = result.optimized.graph.vertices;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (!IsLoopEdge(graph.edges[i])) continue;
    ++result.loops;
    result.loop_accepted[i] = EdgeChi2(final_poses, graph.edges[i]) <= params.accept_chi2;
    result.loops_accepted += result.loop_accepted[i] ? 1 : 0;
  }
  return result;
}

// Step 6's ratio redundancy / chi2 at the final poses of `pass`, over the odometry and the
// accepted loops that stay consistent at the largest scale (information_scale_max x chi2_e
// <= accept_chi2): a false group the first pass accepted under the pessimistic information
// would otherwise lower the ratio by its own chi2 and hide the miscalibration that let it
// in. 0 when the redundancy is below the minimum.
double VarianceFactorRatio(const PoseGraph& graph, const RobustResult& pass, const RobustParams& params) {
  PoseGraph at = graph;
  at.vertices = pass.optimized.graph.vertices;
  double chi2 = 0.0;
  std::int64_t constraints = 0;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (!pass.loop_accepted[i]) continue;
    const double chi2_e = EdgeChi2(at, graph.edges[i]);
    if (IsLoopEdge(graph.edges[i]) && params.information_scale_max * chi2_e > params.accept_chi2) continue;
    chi2 += chi2_e;
    ++constraints;
  }
  const std::int64_t redundancy = 3 * (constraints - (static_cast<std::int64_t>(graph.vertices.size()) - 1));
  if (redundancy <= 0 || redundancy < params.calibration_redundancy_min) return 0.0;
  return chi2 > 0.0 ? static_cast<double>(redundancy) / chi2 : std::numeric_limits<double>::infinity();
}

}  // namespace

namespace {

// Step 7's estimate on `graph` (the odometry and the loops to use, at their current
// weights; its vertices the input's initial poses): `iterations` times, the least-squares
// optimum of the graph with the groups weighted so far, each group's s2 = chi2 / r there,
// its weight divided by it. Appends each iteration to *log; returns the weights (odometry,
// loops) and, in *first_s2_loops, the first iteration's s2_loops (0 when it failed).
std::pair<double, double> VarianceComponents(PoseGraph graph, std::int64_t iterations, std::int64_t round,
                                             std::vector<VarianceComponentIteration>* log, double* first_s2_loops) {
  double w_odometry = 1.0, w_loops = 1.0;
  *first_s2_loops = 0.0;
  const auto n = static_cast<std::int64_t>(graph.vertices.size()) - 1;  // free vertices
  for (std::int64_t it = 0; it < iterations; ++it) {
    PoseGraph weighted = graph;
    for (GraphEdge& e : weighted.edges) e.information *= IsLoopEdge(e) ? w_loops : w_odometry;
    auto solved = OptimizePoseGraph(weighted, OptimizerParams{});
    if (!solved.ok()) break;
    graph.vertices = solved.value().graph.vertices;
    weighted.vertices = graph.vertices;
    std::vector<Eigen::Triplet<double>> triplets;
    std::vector<std::pair<EdgeJacobians, std::size_t>> loop_jacobians;
    double chi2_loops = 0.0, chi2_odometry = 0.0;
    std::int64_t loops = 0, odometry = 0;
    for (std::size_t i = 0; i < weighted.edges.size(); ++i) {
      const GraphEdge& e = weighted.edges[i];
      EdgeJacobians J;
      const Vector3 r = EdgeResidual(weighted.vertices[e.from].T_world_vertex, weighted.vertices[e.to].T_world_vertex, e, &J);
      const double chi2 = r.dot(e.information * r);
      if (IsLoopEdge(e)) {
        chi2_loops += chi2;
        ++loops;
        loop_jacobians.emplace_back(J, i);
      } else {
        chi2_odometry += chi2;
        ++odometry;
      }
      const std::int64_t v[2] = {e.from - 1, e.to - 1};  // vertex 0 fixed
      const Matrix3* Jv[2] = {&J.J_residual_pose_a, &J.J_residual_pose_b};
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          if (v[a] < 0 || v[b] < 0) continue;
          const Matrix3 block = Jv[a]->transpose() * e.information * *Jv[b];
          for (int r3 = 0; r3 < 3; ++r3) {
            for (int c3 = 0; c3 < 3; ++c3) triplets.emplace_back(3 * v[a] + r3, 3 * v[b] + c3, block(r3, c3));
          }
        }
      }
    }
    Eigen::SparseMatrix<double> H(3 * n, 3 * n);
    H.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
    if (ldlt.info() != Eigen::Success) break;
    // tr(H^-1 H_loops) = sum over loops of tr(J H^-1 J^T Omega): 3 solves per loop.
    double trace_loops = 0.0;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(3 * n);
    for (const auto& [J, i] : loop_jacobians) {
      const GraphEdge& e = weighted.edges[i];
      const std::int64_t v[2] = {e.from - 1, e.to - 1};
      const Matrix3* Jv[2] = {&J.J_residual_pose_a, &J.J_residual_pose_b};
      for (int c = 0; c < 3; ++c) {
        rhs.setZero();
        for (int a = 0; a < 2; ++a) {
          if (v[a] >= 0) rhs.segment<3>(3 * v[a]) = Jv[a]->transpose() * e.information.col(c);
        }
        const Eigen::VectorXd x = ldlt.solve(rhs);
        for (int a = 0; a < 2; ++a) {
          if (v[a] >= 0) trace_loops += (*Jv[a] * x.segment<3>(3 * v[a]))(c);
        }
      }
    }
    VarianceComponentIteration record;
    record.round = round;
    record.iteration = it;
    record.loops = loops;
    record.chi2_loops = chi2_loops;
    record.redundancy_loops = 3.0 * static_cast<double>(loops) - trace_loops;
    record.chi2_odometry = chi2_odometry;
    record.redundancy_odometry =
        3.0 * static_cast<double>(loops + odometry) - 3.0 * static_cast<double>(n) - record.redundancy_loops;
    record.s2_loops = chi2_loops / record.redundancy_loops;
    record.s2_odometry = chi2_odometry / record.redundancy_odometry;
    log->push_back(record);
    if (!(record.s2_loops > 0.0 && record.s2_odometry > 0.0 && record.redundancy_loops > 0.0 &&
          record.redundancy_odometry > 0.0)) {
      break;
    }
    if (it == 0) *first_s2_loops = record.s2_loops;
    w_loops /= record.s2_loops;
    w_odometry /= record.s2_odometry;
  }
  return {w_odometry, w_loops};
}

// Steps 2-6.
Outcome<RobustResult> OptimizeCalibrated(const PoseGraph& graph, const OptimizerParams& optimizer,
                                         const RobustParams& params) {
  Outcome<RobustResult> first = DcsPass(graph, optimizer, params);
  if (!first.ok() || params.information_scale_max <= 1.0) return first;
  const double ratio = VarianceFactorRatio(graph, first.value(), params);  // step 6
  first.value().variance_factor_ratio = ratio;
  if (!(ratio >= params.calibration_ratio_min)) return first;
  const double scale = std::min(ratio, params.information_scale_max);
  PoseGraph scaled = graph;  // the input's initial poses
  for (GraphEdge& edge : scaled.edges) edge.information *= scale;
  Outcome<RobustResult> second = DcsPass(scaled, optimizer, params);
  if (!second.ok()) return second;
  second.value().information_scale = scale;
  second.value().variance_factor_ratio = ratio;
  second.value().passes = 2;
  second.value().reweightings += first.value().reweightings;
  return second;
}

}  // namespace

double VceStopVarianceFactor(double accept_chi2) {
  // chi2 CDFs for 3 and 5 dof in closed form: F_3(x) = erf(sqrt(x/2)) - sqrt(2x/pi) e^(-x/2),
  // F_5(x) = F_3(x) - (x/2)^(3/2) e^(-x/2) / Gamma(5/2).
  const double x = accept_chi2;
  const double pi = 3.14159265358979323846;
  const double f3 = std::erf(std::sqrt(x / 2.0)) - std::sqrt(2.0 * x / pi) * std::exp(-x / 2.0);
  const double f5 = f3 - std::pow(x / 2.0, 1.5) * std::exp(-x / 2.0) / (0.75 * std::sqrt(pi));
  return f5 / f3;
}

Outcome<RobustResult> OptimizeRobust(const PoseGraph& graph, const OptimizerParams& optimizer,
                                     const RobustParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
  Outcome<RobustResult> pass = OptimizeCalibrated(graph, optimizer, params);  // steps 2-6
  if (!pass.ok() || params.vce_iterations == 0) return pass;
  // Step 7: rounds of variance components on the accepted set, the loops reweighted, 2-6 again.
  double loop_weight = 1.0;
  PoseGraph weighted = graph;  // the input with the loops at loop_weight
  std::vector<VarianceComponentIteration> log;
  std::vector<double> round_weights;
  bool stopped = false;
  std::int64_t rounds = 0;
  const double threshold = !params.vce_stop                         ? 0.0
                           : params.vce_stop_variance_factor > 0.0 ? params.vce_stop_variance_factor
                                                                   : VceStopVarianceFactor(params.accept_chi2);
  for (std::int64_t round = 0; round < params.vce_rounds_max; ++round) {
    PoseGraph kept = graph;  // the odometry and the accepted loops at their current weight
    kept.edges.clear();
    for (std::size_t i = 0; i < graph.edges.size(); ++i) {
      if (pass.value().loop_accepted[i]) kept.edges.push_back(weighted.edges[i]);
    }
    double first_s2_loops = 0.0;
    const auto [w_odometry, w_loops] = VarianceComponents(kept, params.vce_iterations, round, &log, &first_s2_loops);
    if (params.vce_stop && round > 0 && first_s2_loops >= threshold) {
      stopped = true;
      break;
    }
    loop_weight *= w_loops / w_odometry;
    round_weights.push_back(loop_weight);
    weighted = graph;
    for (GraphEdge& e : weighted.edges) {
      if (IsLoopEdge(e)) e.information *= loop_weight;
    }
    Outcome<RobustResult> next = OptimizeCalibrated(weighted, optimizer, params);
    if (!next.ok()) return next;
    pass = std::move(next);
    ++rounds;
  }
  RobustResult& result = pass.value();
  result.vce_rounds = rounds;
  result.vce_stopped = stopped;
  result.vce_stop_threshold = threshold;
  result.loop_weight = round_weights.empty() ? 1.0 : round_weights.back();
  result.round_loop_weight = std::move(round_weights);
  result.vce = std::move(log);
  return pass;
}

}  // namespace adit::slam
