#include "slam/scan_refinement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "base/check.h"

namespace adit::slam {
namespace {

Matrix3 SequentialInformation(const Pose2& step, const ScanRefinementParams& p) {
  const double d = std::hypot(step.x_m, step.y_m);
  const double a = std::abs(step.yaw_rad);
  const double sigma_m = p.sequential_sigma_m + p.sequential_sigma_m_per_m * d;
  const double sigma_rad = p.sequential_sigma_rad + p.sequential_sigma_rad_per_m * d + p.sequential_sigma_rad_per_rad * a;
  return DiagonalInformation(sigma_m, sigma_rad);
}

using Cell = std::pair<std::int64_t, std::int64_t>;

Cell CellOf(const Pose2& pose, double size_m) {
  return {static_cast<std::int64_t>(std::floor(pose.x_m / size_m)), static_cast<std::int64_t>(std::floor(pose.y_m / size_m))};
}

struct CrossStats {
  std::int64_t candidates = 0;
  std::int64_t rejected_match = 0;
  std::int64_t rejected_inliers = 0;
  std::int64_t rejected_correction = 0;
};

// Step 3 at the estimate `pose`: appends the cross-pass edges to graph->edges.
template <class Prepare>
void AddCrossEdges(const std::vector<Pose2>& pose, const std::vector<double>& path_m, const ScanRefinementParams& params,
                   Prepare& prepare, const std::vector<PointCloud2>& clouds, const std::vector<ScanLines>& lines,
                   const std::vector<TimeUs>& key_time_us, std::int64_t base, PoseGraph* graph, CrossStats* cs, std::vector<CrossEdgeRecord>* records) {
  const std::size_t n = pose.size();
  // Key scans binned in cells of the pair distance (an ordered map: deterministic).
  const double cell_m = params.pair_distance_m_max;
  std::map<Cell, std::vector<std::size_t>> cells;
  for (std::size_t k = 0; k < n; ++k) cells[CellOf(pose[k], cell_m)].push_back(k);
  const double pass_gap = params.pass_path_m_min;
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(params.match_every)) {
    // Candidates j < i of earlier passes, best first (distance plus weighted heading difference).
    std::vector<std::pair<double, std::size_t>> candidates;
    const Cell c = CellOf(pose[i], cell_m);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        auto it = cells.find({c.first + dx, c.second + dy});
        if (it == cells.end()) continue;
        for (std::size_t j : it->second) {
          if (j >= i || path_m[i] - path_m[j] < pass_gap) continue;
          const double d = std::hypot(pose[i].x_m - pose[j].x_m, pose[i].y_m - pose[j].y_m);
          if (d > params.pair_distance_m_max) continue;
          const double dyaw = std::abs(WrapAngle(pose[i].yaw_rad - pose[j].yaw_rad));
          if (dyaw > params.pair_yaw_rad_max) continue;
          candidates.push_back({d + params.pair_yaw_weight_m_per_rad * dyaw, j});
        }
      }
    }
    if (candidates.empty()) continue;
    std::sort(candidates.begin(), candidates.end());
    std::vector<std::size_t> tried;  // one attempt per pass
    std::int64_t linked = 0;
    for (const auto& [d, j] : candidates) {
      if (linked >= params.edges_per_scan_max || static_cast<std::int64_t>(tried.size()) >= params.candidates_per_scan_max) break;
      bool same_pass = false;
      for (std::size_t t : tried) same_pass = same_pass || std::abs(path_m[t] - path_m[j]) < pass_gap;
      if (same_pass) continue;
      tried.push_back(j);
      ++cs->candidates;
      prepare(i);
      const std::size_t lo = j >= static_cast<std::size_t>(params.reference_neighbors) ? j - params.reference_neighbors : 0;
      const std::size_t hi = std::min(n - 1, j + static_cast<std::size_t>(params.reference_neighbors));
      std::vector<PlacedScanLines> parts;
      for (std::size_t m = lo; m <= hi; ++m) {
        prepare(m);
        parts.push_back({&lines[m], Between(pose[j], pose[m])});
      }
      const ScanReference reference(parts, params.matcher);
      const Pose2 guess = Between(pose[j], pose[i]);
      const ScanMatchResult match = MatchScansWithPrior(reference, clouds[i], guess, Matrix3::Zero(), params.matcher);
      if (!match.ok() || !match.converged) {
        ++cs->rejected_match;
        continue;
      }
      if (match.inlier_fraction < params.inlier_fraction_min) {
        ++cs->rejected_inliers;
        continue;
      }
      const Pose2 correction = Between(guess, match.T_ref_scan);
      if (std::hypot(correction.x_m, correction.y_m) > params.correction_m_max ||
          std::abs(correction.yaw_rad) > params.correction_rad_max) {
        ++cs->rejected_correction;
        continue;
      }
      Matrix3 information = params.information_scale * match.information;
      information = 0.5 * (information + information.transpose()).eval();
      graph->edges.push_back({base + static_cast<std::int64_t>(j), base + static_cast<std::int64_t>(i), ToGraph(match.T_ref_scan), information});
      records->push_back({key_time_us[j], key_time_us[i], std::hypot(correction.x_m, correction.y_m),
                          std::abs(correction.yaw_rad), match.inlier_fraction, match.degenerate});
      ++linked;
    }
  }
}

}  // namespace

ScanRefinementParams::ScanRefinementParams() {
  // A local refinement from an estimate good to centimetres: no correlative search (its
  // coarse optimum in a corridor may be another place), a tighter first gate.
  matcher.correlative_on_poor_fit = false;
  matcher.correlative_always = false;
  matcher.correspondence_m_max = 0.3;
  // The sigma model of step 2 is the point; the robust optimiser must not rescale it.
  robust_params.information_scale_max = 1.0;
  // DCS's phi = 1 (its paper's choice for loop closures between places) down-weights the
  // true cross-pass corrections too: they are several sigma of the chain at the input
  // estimate. phi = 10 gave Intel 0.0329 m, as plain LM; phi = 1, in an earlier
  // configuration, 0.0394 m against plain LM's 0.0373 m (docs/notes-slam-accuracy.md, session 11).
  robust_params.phi = 10.0;
  // Each reweighting is an LM run; 3 gave Intel 0.0326 m against 0.0329 m at 10.
  robust_params.reweightings_max = 3;
}

bool ScanRefinementParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(key_distance_m >= 0.0) || !(key_yaw_rad >= 0.0)) return fail("scan_refinement key thresholds must be >= 0");
  if (!(sequential_sigma_m > 0.0) || !(sequential_sigma_rad > 0.0) || !(sequential_sigma_m_per_m >= 0.0) ||
      !(sequential_sigma_rad_per_m >= 0.0) || !(sequential_sigma_rad_per_rad >= 0.0)) {
    return fail("scan_refinement sequential sigmas must be > 0 (proportional parts >= 0)");
  }
  if (match_every < 1) return fail("scan_refinement.match_every must be >= 1");
  if (rounds < 1 || rounds > 10) return fail("scan_refinement.rounds must be in 1..10");
  if (!(pass_path_m_min > 0.0)) return fail("scan_refinement.pass_path_m_min must be > 0");
  if (!(pair_distance_m_max > 0.0) || !(pair_yaw_rad_max >= 0.0) || !(pair_yaw_weight_m_per_rad >= 0.0)) return fail("scan_refinement pair bounds must be > 0");
  if (reference_neighbors < 0 || reference_neighbors > 20) return fail("scan_refinement.reference_neighbors must be in 0..20");
  if (edges_per_scan_max < 1 || candidates_per_scan_max < 1) return fail("scan_refinement edge bounds must be >= 1");
  if (!(inlier_fraction_min >= 0.0 && inlier_fraction_min <= 1.0)) return fail("scan_refinement.inlier_fraction_min must be in [0, 1]");
  if (!(correction_m_max > 0.0) || !(correction_rad_max > 0.0)) return fail("scan_refinement correction bounds must be > 0");
  if (!(information_scale > 0.0)) return fail("scan_refinement.information_scale must be > 0");
  if (!(prior_sigma_m >= 0.0) || !(prior_sigma_rad > 0.0)) return fail("scan_refinement prior sigmas must be >= 0 (rad: > 0)");
  if (!matcher.IsValid(why)) return false;
  if (!optimizer.IsValid(why)) return false;
  return robust_params.IsValid(why);
}

ScanRefinementResult RefineScans(const std::vector<StampedPose>& trajectory, const std::vector<RefinementScan>& scans,
                                 const ScanRefinementParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
  ADIT_CHECK(trajectory.size() == scans.size());
  ScanRefinementResult result;
  result.trajectory = trajectory;
  ScanRefinementStats& st = result.stats;
  if (trajectory.empty()) return result;

  // Step 1: key scans, and each scan's key scan (the nearest preceding one).
  std::vector<std::size_t> key;         // index into trajectory
  std::vector<std::size_t> owner(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    bool is_key = key.empty();
    if (!is_key) {
      const Pose2 moved = Between(trajectory[key.back()].T_map_base, trajectory[i].T_map_base);
      is_key = std::hypot(moved.x_m, moved.y_m) >= params.key_distance_m || std::abs(moved.yaw_rad) >= params.key_yaw_rad;
    }
    if (is_key) key.push_back(i);
    owner[i] = key.size() - 1;
  }
  const std::size_t n = key.size();
  st.key_scans = static_cast<std::int64_t>(n);
  if (n < 2) return result;
  std::vector<Pose2> pose(n);
  std::vector<double> path_m(n, 0.0);
  std::vector<TimeUs> key_time_us(n);
  for (std::size_t k = 0; k < n; ++k) {
    pose[k] = trajectory[key[k]].T_map_base;
    key_time_us[k] = trajectory[key[k]].time_us;
    if (k > 0) path_m[k] = path_m[k - 1] + std::hypot(pose[k].x_m - pose[k - 1].x_m, pose[k].y_m - pose[k - 1].y_m);
  }

  // With priors, vertex 0 is the world origin (held fixed) and key scan k is vertex k + 1.
  const bool priors = params.prior_sigma_m > 0.0;
  const std::int64_t base = priors ? 1 : 0;
  PoseGraph graph;
  graph.vertices.resize(n + static_cast<std::size_t>(base));
  for (std::size_t v = 0; v < graph.vertices.size(); ++v) graph.vertices[v].id = static_cast<std::int64_t>(v);
  // Step 2.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Pose2 step = Between(pose[k], pose[k + 1]);
    graph.edges.push_back({base + static_cast<std::int64_t>(k), base + static_cast<std::int64_t>(k + 1), ToGraph(step),
                           SequentialInformation(step, params)});
  }
  // Step 2b: each key scan's input pose as a weak prior (an edge from the origin), so the
  // global shape the local-map graph's loops and odometry edges gave is kept where no
  // cross-pass edge says otherwise.
  if (priors) {
    const Matrix3 information = DiagonalInformation(params.prior_sigma_m, params.prior_sigma_rad);
    for (std::size_t k = 0; k < n; ++k) graph.edges.push_back({0, base + static_cast<std::int64_t>(k), ToGraph(pose[k]), information});
  }
  st.sequential_edges = static_cast<std::int64_t>(n - 1);

  // Clouds and their line normals, made when first needed (most key scans are used).
  std::vector<PointCloud2> clouds(n);
  std::vector<ScanLines> lines(n);
  std::vector<unsigned char> made(n, 0);
  auto prepare = [&](std::size_t k) {
    if (made[k]) return;
    made[k] = 1;
    const RefinementScan& s = scans[key[k]];
    if (s.scan != nullptr) clouds[k] = ScanToPointCloud(*s.scan, s.T_base_sensor);
    lines[k] = FitScanLines(clouds[k], params.matcher);
    st.cloud_points += clouds[k].size();
  };
  const std::size_t sequential_count = graph.edges.size();
  std::vector<Pose2> current = pose;  // the estimate the matches start from
  bool any = false;
  for (std::int64_t round = 0; round < params.rounds; ++round) {
    graph.edges.resize(sequential_count);
    for (std::size_t k = 0; k < n; ++k) graph.vertices[static_cast<std::size_t>(base) + k].T_world_vertex = ToGraph(current[k]);
    CrossStats cs;
    result.cross_edges.clear();
    AddCrossEdges(current, path_m, params, prepare, clouds, lines, key_time_us, base, &graph, &cs, &result.cross_edges);
    st.candidates = cs.candidates;
    st.rejected_match = cs.rejected_match;
    st.rejected_inliers = cs.rejected_inliers;
    st.rejected_correction = cs.rejected_correction;
    st.cross_edges = static_cast<std::int64_t>(graph.edges.size() - sequential_count);
    if (st.cross_edges == 0) break;
    // Step 4.
    PoseGraph optimized;
    if (params.robust) {
      Outcome<RobustResult> robust = OptimizeRobust(graph, params.optimizer, params.robust_params);
      if (!robust.ok()) {
        st.failure = robust.error().message;
        break;
      }
      st.cross_accepted = 0;
      for (std::size_t e = sequential_count; e < graph.edges.size(); ++e) st.cross_accepted += robust.value().loop_accepted[e] ? 1 : 0;
      st.optimizer_iterations += robust.value().optimized.iterations;  // the last LM run's
      st.reweightings += robust.value().reweightings;
      st.chi2_initial = robust.value().optimized.chi2_initial;
      st.chi2_final = robust.value().optimized.chi2_final;
      optimized = std::move(robust.value().optimized.graph);
    } else {
      Outcome<OptimizeResult> plain = OptimizePoseGraph(graph, params.optimizer);
      if (!plain.ok()) {
        st.failure = plain.error().message;
        break;
      }
      st.cross_accepted = st.cross_edges;
      st.optimizer_iterations += plain.value().iterations;
      st.chi2_initial = plain.value().chi2_initial;
      st.chi2_final = plain.value().chi2_final;
      optimized = std::move(plain.value().graph);
    }
    for (std::size_t k = 0; k < n; ++k) {
      current[k] = FromGraph(optimized.vertices[static_cast<std::size_t>(base) + k].T_world_vertex);
      current[k].yaw_rad = WrapAngle(current[k].yaw_rad);
    }
    any = true;
    st.rounds = round + 1;
  }
  if (!any) return result;

  // Step 5.
  const std::vector<Pose2>& refined = current;
  for (std::size_t k = 0; k < n; ++k) {
    const Pose2 change = Between(pose[k], refined[k]);
    st.mean_correction_m += std::hypot(change.x_m, change.y_m) / static_cast<double>(n);
    st.mean_correction_rad += std::abs(change.yaw_rad) / static_cast<double>(n);
  }
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const std::size_t k = owner[i];
    result.trajectory[i].T_map_base = key[k] == i ? refined[k] : refined[k] * Between(pose[k], trajectory[i].T_map_base);
  }
  st.applied = true;
  return result;
}

}  // namespace adit::slam
