#include "slam/scan_refinement.h"

#include <algorithm>
#include <bitset>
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

// Step 3b's co-visibility test. A key scan's range profile: the nearest point's range per
// bearing bin from the base origin (0: nothing seen); bins of the "diamond angle" (a monotonic
// stand-in for atan2 in [0, 4), ~0.7-1.4 degrees a bin at 360 bins), cheaper than atan2.
constexpr int kProfileBins = 360;
constexpr int kCovisibilitySamples = 64;  // one bit each in a std::uint64_t

int ProfileBin(double x, double y) {
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  if (ax + ay == 0.0) return -1;
  const double a = y >= 0.0 ? (x >= 0.0 ? y / (ax + ay) : 1.0 + ax / (ax + ay)) : (x < 0.0 ? 2.0 + ay / (ax + ay) : 3.0 + ax / (ax + ay));
  return std::clamp(static_cast<int>(a * (kProfileBins / 4.0)), 0, kProfileBins - 1);
}

std::vector<float> RangeProfile(const PointCloud2& cloud) {
  std::vector<float> profile(kProfileBins, 0.0f);
  for (const Eigen::Vector2d& p : cloud.points_m) {
    if (!p.allFinite()) continue;
    const int b = ProfileBin(p.x(), p.y());
    if (b < 0) continue;
    float& seen = profile[static_cast<std::size_t>(b)];
    const float r = static_cast<float>(p.norm());
    if (seen == 0.0f || r < seen) seen = r;
  }
  return profile;
}

// Which of `samples` (points of scan i in the world frame) key scan m at `pose_m` saw too: the
// point's bin (or a neighbour) holds a range within tolerance_m of the point's range (the
// same surface, not one in front of it or behind it).
std::uint64_t CovisibleMask(const std::vector<Eigen::Vector2d>& samples, const Pose2& pose_m, const std::vector<float>& profile,
                            double tolerance_m) {
  const double c = std::cos(pose_m.yaw_rad);
  const double s = std::sin(pose_m.yaw_rad);
  std::uint64_t mask = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double dx = samples[k].x() - pose_m.x_m;
    const double dy = samples[k].y() - pose_m.y_m;
    const double x = c * dx + s * dy;
    const double y = -s * dx + c * dy;
    const int b = ProfileBin(x, y);
    if (b < 0) continue;
    const double r = std::sqrt(x * x + y * y);
    for (int db = -1; db <= 1; ++db) {
      const float seen = profile[static_cast<std::size_t>((b + db + kProfileBins) % kProfileBins)];
      if (seen > 0.0f && std::abs(static_cast<double>(seen) - r) <= tolerance_m) {
        mask |= std::uint64_t{1} << k;
        break;
      }
    }
  }
  return mask;
}

int Count(std::uint64_t mask) { return static_cast<int>(std::bitset<64>(mask).count()); }

// One cross-pass match to try: the earlier pass's key scan j the edge starts at, and the key
// scans of j's pass making the reference (j among them).
struct CrossCandidate {
  std::size_t j = 0;
  std::vector<std::size_t> reference;
};

// Calls visit(k) for every key scan k binned (by CellOf at cell_m) in the 3 x 3 cells around
// `pose`: every key scan within cell_m of it, and some farther ones the caller filters.
template <class Visit>
void ForEachNearbyKeyScan(const std::map<Cell, std::vector<std::size_t>>& cells, const Pose2& pose, double cell_m,
                          Visit&& visit) {
  const Cell c = CellOf(pose, cell_m);
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      auto it = cells.find({c.first + dx, c.second + dy});
      if (it == cells.end()) continue;
      for (std::size_t k : it->second) visit(k);
    }
  }
}

// Step 3: one candidate per pass: j is on the pass of a chosen candidate when their path
// positions are less than pass_path_m_min apart.
bool OnChosenPass(const std::vector<CrossCandidate>& chosen, const std::vector<double>& path_m, std::size_t j,
                  double pass_gap_m) {
  for (const CrossCandidate& t : chosen) {
    if (std::abs(path_m[t.j] - path_m[j]) < pass_gap_m) return true;
  }
  return false;
}

// Step 3a (covisibility_mode 0, or 2 first): key scans j within pair_distance_m_max, ranked by
// distance plus weighted heading difference, one per pass; the reference j-n..j+n.
std::vector<CrossCandidate> NearbyCandidates(std::size_t i, const std::vector<Pose2>& pose, const std::vector<double>& path_m,
                                             const ScanRefinementParams& params,
                                             const std::map<Cell, std::vector<std::size_t>>& cells, double cell_m) {
  const std::size_t n = pose.size();
  const double pass_gap = params.pass_path_m_min;
  std::vector<std::pair<double, std::size_t>> ranked;
  ForEachNearbyKeyScan(cells, pose[i], cell_m, [&](std::size_t j) {
    if (j >= i || path_m[i] - path_m[j] < pass_gap) return;
    const double d = std::hypot(pose[i].x_m - pose[j].x_m, pose[i].y_m - pose[j].y_m);
    if (d > params.pair_distance_m_max) return;
    const double dyaw = std::abs(WrapAngle(pose[i].yaw_rad - pose[j].yaw_rad));
    if (dyaw > params.pair_yaw_rad_max) return;
    ranked.push_back({d + params.pair_yaw_weight_m_per_rad * dyaw, j});
  });
  std::sort(ranked.begin(), ranked.end());
  std::vector<CrossCandidate> out;
  for (const auto& [d, j] : ranked) {
    if (static_cast<std::int64_t>(out.size()) >= params.candidates_per_scan_max) break;
    if (OnChosenPass(out, path_m, j, pass_gap)) continue;
    CrossCandidate cand;
    cand.j = j;
    const std::size_t lo = j >= static_cast<std::size_t>(params.reference_neighbors) ? j - params.reference_neighbors : 0;
    const std::size_t hi = std::min(n - 1, j + static_cast<std::size_t>(params.reference_neighbors));
    for (std::size_t m = lo; m <= hi; ++m) cand.reference.push_back(m);
    out.push_back(std::move(cand));
  }
  return out;
}

// Step 3b (covisibility_mode 1, or 2 where 3a gave no edge): the earlier passes' key scans within
// covisibility_radius_m that saw the surfaces scan i sees (CovisibleMask over 64 of i's points,
// at any heading: a pass the other way saw them from metres ahead, looking back), best first,
// one pivot j per pass; its reference grows greedily by the scan of j's pass that covers most
// of i's samples not yet covered, up to reference_scans_max scans.
template <class Prepare>
std::vector<CrossCandidate> CovisibleCandidates(std::size_t i, const std::vector<Pose2>& pose, const std::vector<double>& path_m,
                                                const ScanRefinementParams& params,
                                                const std::map<Cell, std::vector<std::size_t>>& cells, double cell_m,
                                                Prepare& prepare, const std::vector<PointCloud2>& clouds,
                                                std::vector<std::vector<float>>& profiles) {
  const double pass_gap = params.pass_path_m_min;
  std::vector<CrossCandidate> out;
  const PointCloud2& cloud = clouds[i];
  std::vector<Eigen::Vector2d> samples;
  std::vector<Eigen::Vector2d> finite;
  for (const Eigen::Vector2d& p : cloud.points_m) {
    if (p.allFinite()) finite.push_back(p);
  }
  if (finite.empty()) return out;
  const std::size_t count = std::min<std::size_t>(kCovisibilitySamples, finite.size());
  const double ci = std::cos(pose[i].yaw_rad);
  const double si = std::sin(pose[i].yaw_rad);
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector2d& p = finite[k * finite.size() / count];
    samples.emplace_back(pose[i].x_m + ci * p.x() - si * p.y(), pose[i].y_m + si * p.x() + ci * p.y());
  }
  const int need = static_cast<int>(std::ceil(params.covisible_fraction_min * static_cast<double>(count)));
  struct Seen {
    int count;
    std::size_t m;
    std::uint64_t mask;
  };
  std::vector<Seen> seen;
  ForEachNearbyKeyScan(cells, pose[i], cell_m, [&](std::size_t m) {
    if (m >= i || m % static_cast<std::size_t>(params.covisibility_stride) != 0 || path_m[i] - path_m[m] < pass_gap) return;
    if (std::hypot(pose[i].x_m - pose[m].x_m, pose[i].y_m - pose[m].y_m) > params.covisibility_radius_m) return;
    if (profiles[m].empty()) {
      prepare(m);
      profiles[m] = RangeProfile(clouds[m]);
    }
    const std::uint64_t mask = CovisibleMask(samples, pose[m], profiles[m], params.covisibility_tolerance_m);
    const int covisible = Count(mask);
    if (covisible > 0) seen.push_back({covisible, m, mask});
  });
  // Most covisible first, then the earlier scan (deterministic).
  std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.count != b.count ? a.count > b.count : a.m < b.m; });
  for (const Seen& pivot : seen) {
    if (static_cast<std::int64_t>(out.size()) >= params.candidates_per_scan_max || pivot.count < need) break;
    if (OnChosenPass(out, path_m, pivot.m, pass_gap)) continue;
    CrossCandidate cand;
    cand.j = pivot.m;
    cand.reference.push_back(pivot.m);
    std::uint64_t covered = pivot.mask;
    std::vector<unsigned char> used(seen.size(), 0);
    while (static_cast<std::int64_t>(cand.reference.size()) < params.reference_scans_max) {
      int best_gain = 0;
      std::size_t best = seen.size();
      for (std::size_t s = 0; s < seen.size(); ++s) {
        if (used[s] || seen[s].m == pivot.m || std::abs(path_m[seen[s].m] - path_m[pivot.m]) > params.reference_path_m_max) continue;
        const int gain = Count(seen[s].mask & ~covered);
        if (gain > best_gain) {  // ties: the first in `seen`'s order
          best_gain = gain;
          best = s;
        }
      }
      if (best == seen.size() || best_gain < params.reference_gain_min) break;
      used[best] = 1;
      covered |= seen[best].mask;
      cand.reference.push_back(seen[best].m);
    }
    std::sort(cand.reference.begin(), cand.reference.end());
    out.push_back(std::move(cand));
  }
  return out;
}

// Step 3 at the estimate `pose`: appends the cross-pass edges to graph->edges.
template <class Prepare>
void AddCrossEdges(const std::vector<Pose2>& pose, const std::vector<double>& path_m, const ScanRefinementParams& params,
                   Prepare& prepare, const std::vector<PointCloud2>& clouds, const std::vector<ScanLines>& lines,
                   const std::vector<TimeUs>& key_time_us, std::int64_t base, PoseGraph* graph, CrossStats* cs,
                   std::vector<CrossEdgeRecord>* records) {
  const std::size_t n = pose.size();
  const bool covisible = params.covisibility_mode != 0;
  // Key scans binned in cells of each search radius (ordered maps: deterministic).
  std::map<Cell, std::vector<std::size_t>> cells;
  std::map<Cell, std::vector<std::size_t>> covisible_cells;
  for (std::size_t k = 0; k < n; ++k) cells[CellOf(pose[k], params.pair_distance_m_max)].push_back(k);
  if (covisible) {
    for (std::size_t k = 0; k < n; ++k) covisible_cells[CellOf(pose[k], params.covisibility_radius_m)].push_back(k);
  }
  std::vector<std::vector<float>> profiles(covisible ? n : 0);
  for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(params.match_every)) {
    std::int64_t linked = 0;
    // Step 3a's candidates (mode 0 and 2), then 3b's (mode 1; mode 2 when 3a gave no edge).
    for (int stage = 0; stage < 2; ++stage) {
      if (stage == 0 && params.covisibility_mode == 1) continue;
      if (stage == 1 && (params.covisibility_mode == 0 || linked > 0)) break;
      if (stage == 1) prepare(i);
      const std::vector<CrossCandidate> candidates =
          stage == 0 ? NearbyCandidates(i, pose, path_m, params, cells, params.pair_distance_m_max)
                     : CovisibleCandidates(i, pose, path_m, params, covisible_cells, params.covisibility_radius_m, prepare, clouds,
                                           profiles);
      for (const CrossCandidate& cand : candidates) {
        if (linked >= params.edges_per_scan_max) break;
        const std::size_t j = cand.j;
        ++cs->candidates;
        prepare(i);
        std::vector<PlacedScanLines> parts;
        for (std::size_t m : cand.reference) {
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
        // Step 3c: a match against a scan looking the other way is weak along the heading.
        if (params.opposite_along_scale != 1.0 &&
            std::abs(WrapAngle(pose[i].yaw_rad - pose[j].yaw_rad)) > params.opposite_yaw_rad_min) {
          const double r = std::sqrt(params.opposite_along_scale);
          information.row(0) *= r;
          information.col(0) *= r;
        }
        graph->edges.push_back({base + static_cast<std::int64_t>(j), base + static_cast<std::int64_t>(i), ToGraph(match.T_ref_scan), information});
        records->push_back({key_time_us[j], key_time_us[i], std::hypot(correction.x_m, correction.y_m),
                            std::abs(correction.yaw_rad), match.inlier_fraction, match.degenerate});
        ++linked;
      }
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
  if (covisibility_mode < 0 || covisibility_mode > 2) return fail("scan_refinement.covisibility_mode must be 0, 1 or 2");
  if (!(covisibility_radius_m > 0.0 && covisibility_radius_m <= 50.0)) return fail("scan_refinement.covisibility_radius_m must be in (0, 50]");
  if (!(covisibility_tolerance_m > 0.0)) return fail("scan_refinement.covisibility_tolerance_m must be > 0");
  if (!(covisible_fraction_min >= 0.0 && covisible_fraction_min <= 1.0)) return fail("scan_refinement.covisible_fraction_min must be in [0, 1]");
  if (reference_scans_max < 1 || reference_scans_max > 50) return fail("scan_refinement.reference_scans_max must be in 1..50");
  if (!(opposite_along_scale > 0.0 && opposite_along_scale <= 1.0) || !(opposite_yaw_rad_min >= 0.0)) {
    return fail("scan_refinement.opposite_along_scale must be in (0, 1], opposite_yaw_rad_min >= 0");
  }
  if (covisibility_stride < 1) return fail("scan_refinement.covisibility_stride must be >= 1");
  if (!(reference_path_m_max >= 0.0)) return fail("scan_refinement.reference_path_m_max must be >= 0");
  if (reference_gain_min < 1 || reference_gain_min > kCovisibilitySamples) return fail("scan_refinement.reference_gain_min must be in 1..64");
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
