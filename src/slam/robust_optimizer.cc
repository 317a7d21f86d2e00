#include "slam/robust_optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

Outcome<RobustResult> OptimizeRobust(const PoseGraph& graph, const OptimizerParams& optimizer,
                                     const RobustParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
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

}  // namespace adit::slam
