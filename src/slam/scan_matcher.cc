#include "slam/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "base/check.h"
#include "slam/point_kdtree.h"

namespace adit {
namespace {

}  // namespace

// Step 2: the reference with its closest-point index and line normals.
struct ScanReferenceModel {
  explicit ScanReferenceModel(PointCloud2 finite) : cloud(std::move(finite)), tree(cloud.points_m) {}
  PointCloud2 cloud;                     // the finite points (step 1)
  PointKdTree tree;
  std::vector<Eigen::Vector2d> normals;  // unit normal, or zero where no line fits
  std::vector<unsigned char> isolated;   // 1: too few neighbours to be matched at all
  // Per point, a lower bound on the squared distance to the nearest other reference point
  // (0 for a duplicate): a query closer to the point than half of that has it as its
  // nearest, with no search (triangle inequality; BuildSystem).
  std::vector<double> other2_m2;
  // Per point (ScanReference of one cloud only; empty otherwise), its normal_neighbors
  // nearest (stride kMaxK, near_count used) and reach_m: every point not in that list (nor
  // the point itself) is at least reach_m from it. NearestFromHint's second shortcut.
  std::vector<int> near_ids;
  std::vector<unsigned char> near_count;
  std::vector<double> reach_m;
  // The fields the normals were computed with.
  std::int64_t normal_neighbors = 0;
  double normal_radius_m = 0.0;
  double line_ratio_max = 0.0;
  double line_noise_m = 0.0;
};

namespace {

using ReferenceModel = ScanReferenceModel;

// The unit normal of the line through the neighbours of reference point `index`; zero if
// they do not lie on a line (a corner); NaN if there are fewer than three (isolated).
// span_m_min > 0 (FitScanLines): more neighbours, up to kMaxK, are taken while the farthest
// used is nearer than span_m_min / 2, so a dense scan's normal is not fitted over a few
// centimetres, where the range noise tilts it.
Eigen::Vector2d LineNormal(const ReferenceModel& model, int index, const ScanMatchParams& p, double* other2_m2,
                           double span_m_min = 0.0, int* near_ids = nullptr, unsigned char* near_count = nullptr,
                           double* reach_m = nullptr) {
  PointNeighbor neighbors[PointKdTree::kMaxK];
  const int k_min = static_cast<int>(std::min<std::int64_t>(p.normal_neighbors, PointKdTree::kMaxK));
  const int k = span_m_min > 0.0 ? PointKdTree::kMaxK : k_min;
  // Hints: the points next to it in the cloud's order, neighbouring beams of one scan.
  int hints[PointKdTree::kMaxK];
  const int first = std::max(0, index - k / 2);
  const int hint_count = std::min(k, model.cloud.size() - first);
  for (int h = 0; h < hint_count; ++h) hints[h] = first + h;
  int count = model.tree.KNearest(model.cloud.points_m[index], k, p.normal_radius_m * p.normal_radius_m,
                                  hints, hint_count, neighbors);
  if (near_ids != nullptr) {  // span_m_min == 0: the list is the k nearest by (distance, index)
    for (int i = 0; i < count; ++i) near_ids[i] = neighbors[i].index;
    *near_count = static_cast<unsigned char>(count);
    // Not full: every point within the radius is listed. Full: the rest are no nearer than the last.
    *reach_m = count < k ? p.normal_radius_m : std::sqrt(neighbors[count - 1].distance2_m2);
  }
  if (span_m_min > 0.0) {
    const double reach2_m2 = 0.25 * span_m_min * span_m_min;
    int used = std::min(count, k_min);
    while (used < count && neighbors[used - 1].distance2_m2 < reach2_m2) ++used;
    count = used;
  }
  // The nearest other point is the first other in the list; with none there, it lies
  // beyond the search radius (the list holds every point within it when not full).
  *other2_m2 = p.normal_radius_m * p.normal_radius_m;
  for (int i = 0; i < count; ++i) {
    if (neighbors[i].index != index) {
      *other2_m2 = std::min(*other2_m2, neighbors[i].distance2_m2);
      break;
    }
  }
  if (count < 3) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector2d mean_m = Eigen::Vector2d::Zero();
  for (int i = 0; i < count; ++i) mean_m += model.cloud.points_m[neighbors[i].index];
  mean_m /= count;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d d = model.cloud.points_m[neighbors[i].index] - mean_m;
    scatter += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  eigen.computeDirect(scatter);
  // The scatter's share due to range noise (count * sigma^2 per axis) is taken out first.
  const double noise_m2 = static_cast<double>(count) * p.line_noise_m * p.line_noise_m;
  const Eigen::Vector2d lambda = (eigen.eigenvalues().array() - noise_m2).max(0.0).matrix();  // ascending
  if (!(lambda(1) > 0.0) || lambda(0) > p.line_ratio_max * lambda(1)) {
    return Eigen::Vector2d::Zero();  // a corner or a blob: point-to-point is safer
  }
  return eigen.eigenvectors().col(0).normalized();
}

// The fields the normals are computed with, kept in the model (both constructors).
void RecordNormalParams(const ScanMatchParams& params, ReferenceModel* model) {
  model->normal_neighbors = params.normal_neighbors;
  model->normal_radius_m = params.normal_radius_m;
  model->line_ratio_max = params.line_ratio_max;
  model->line_noise_m = params.line_noise_m;
}

void ComputeNormals(const ScanMatchParams& params, ReferenceModel* model, double span_m_min = 0.0) {
  model->normals.resize(model->cloud.points_m.size());
  model->isolated.resize(model->cloud.points_m.size());
  model->other2_m2.resize(model->cloud.points_m.size());
  const bool lists = span_m_min == 0.0;
  if (lists) {
    model->near_ids.resize(model->cloud.points_m.size() * PointKdTree::kMaxK);
    model->near_count.resize(model->cloud.points_m.size());
    model->reach_m.resize(model->cloud.points_m.size());
  }
  for (int i = 0; i < model->cloud.size(); ++i) {
    const Eigen::Vector2d normal =
        lists ? LineNormal(*model, i, params, &model->other2_m2[i], span_m_min,
                           &model->near_ids[static_cast<std::size_t>(i) * PointKdTree::kMaxK], &model->near_count[i],
                           &model->reach_m[i])
              : LineNormal(*model, i, params, &model->other2_m2[i], span_m_min);
    // An isolated point is a sparse sample (a far wall at grazing incidence): the scan's
    // closest point to it is a different sample, so a point-to-point pull there is
    // spurious -- in a featureless corridor it would invent a constraint along the axis.
    model->isolated[i] = normal.allFinite() ? 0 : 1;
    model->normals[i] = normal.allFinite() ? normal : Eigen::Vector2d::Zero();
  }
}

// Step 4's normal equations at T, in scan-frame coordinates (dx_m, dy_m, dyaw_rad).
struct NormalSystem {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum of J^T J
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // sum of J^T r
  double sum_r2_m2 = 0.0;
  int rows = 0;
  int matches = 0;
  int inliers = 0;  // scan points within inlier_distance_m
  std::vector<int> matched;  // reference index per scan point, -1 if unmatched
};

// The closest reference point to q within sqrt(bound2_m2), as model.tree.Nearest gives it.
// `hint` (in/out) is the closest point of the previous iteration. If q is within half the
// distance from the hint to its nearest other point, the hint is strictly the closest --
// any other point is farther by the triangle inequality -- and no search is needed; the
// factor 1 + 1e-6 keeps round-off (1e-16 relative) from deciding. The hint survives a
// bound it is beyond, for the next iteration.
PointNeighbor NearestFromHint(const ReferenceModel& model, const Eigen::Vector2d& q, double bound2_m2, int* hint) {
  if (*hint >= 0) {
    const double d2_m2 = (model.cloud.points_m[*hint] - q).squaredNorm();
    if (4.0 * d2_m2 * (1.0 + 1e-6) < model.other2_m2[*hint]) {
      return d2_m2 <= bound2_m2 ? PointNeighbor{*hint, d2_m2} : PointNeighbor{};
    }
  }
  // Second shortcut: the best of the hint and its listed neighbours, by (distance, index)
  // within the bound, is the answer when it (or the bound) is nearer than reach - d(q, hint):
  // any unlisted point is at least that far from q. 1e-9 m dwarfs the round-off (~1e-14 m).
  if (*hint >= 0 && !model.near_count.empty()) {
    const Eigen::Vector2d& h_m = model.cloud.points_m[*hint];
    const double dh_m = std::sqrt((h_m - q).squaredNorm());
    const int* ids = &model.near_ids[static_cast<std::size_t>(*hint) * PointKdTree::kMaxK];
    PointNeighbor best{-1, bound2_m2};
    auto offer = [&](int index) {
      const double d2_m2 = (model.cloud.points_m[index] - q).squaredNorm();
      if (d2_m2 < best.distance2_m2 || (d2_m2 == best.distance2_m2 && (best.index < 0 || index < best.index))) {
        best = PointNeighbor{index, d2_m2};
      }
    };
    offer(*hint);
    for (int j = 0; j < model.near_count[*hint]; ++j) offer(ids[j]);
    if (std::sqrt(best.distance2_m2) + dh_m + 1e-9 < model.reach_m[*hint]) {
      if (best.index < 0) best = PointNeighbor{};
      *hint = best.index;
      return best;
    }
  }
  const PointNeighbor nn = model.tree.Nearest(q, bound2_m2, *hint);
  *hint = nn.index;
  return nn;
}

// `nearest` holds each scan point's closest reference point of the previous iteration (-1:
// none) as the search's hint, and returns this iteration's: the pose moves little between
// iterations, so the old closest point is usually still the closest or near it.
// Written into `*out`, whose `matched` buffer is reused across iterations (no allocation).
void BuildSystem(const ReferenceModel& model, const PointCloud2& scan, const Pose2& T,
                 double gate_m, const ScanMatchParams& params, std::vector<int>* nearest, NormalSystem* out) {
  NormalSystem& system = *out;
  system.H.setZero();
  system.g.setZero();
  system.sum_r2_m2 = 0.0;
  system.rows = 0;
  system.matches = 0;
  system.inliers = 0;
  const double c = std::cos(T.yaw_rad);
  const double s = std::sin(T.yaw_rad);
  const Eigen::Matrix2d R = (Eigen::Matrix2d() << c, -s, s, c).finished();
  const Eigen::Vector2d t(T.x_m, T.y_m);
  const double query_m = std::max(gate_m, params.inlier_distance_m);
  system.matched.assign(scan.points_m.size(), -1);
  for (std::size_t i = 0; i < scan.points_m.size(); ++i) {
    const Eigen::Vector2d& p = scan.points_m[i];
    const Eigen::Vector2d q = R * p + t;
    const PointNeighbor nn = NearestFromHint(model, q, query_m * query_m, &(*nearest)[i]);
    if (nn.index < 0) continue;
    if (nn.distance2_m2 <= params.inlier_distance_m * params.inlier_distance_m) ++system.inliers;
    if (nn.distance2_m2 > gate_m * gate_m || model.isolated[nn.index] != 0) continue;
    ++system.matches;
    system.matched[i] = nn.index;
    const Eigen::Vector2d e = q - model.cloud.points_m[nn.index];
    const Eigen::Vector2d perp(-p.y(), p.x());  // d(R p)/d(yaw), in the scan frame
    const Eigen::Vector2d& n = model.normals[nn.index];
    if (n.x() != 0.0 || n.y() != 0.0) {  // point-to-line (Censi 2008)
      const Eigen::Vector2d n_scan = R.transpose() * n;
      const Eigen::Vector3d J(n_scan.x(), n_scan.y(), n_scan.dot(perp));
      const double r = n.dot(e);
      system.H += J * J.transpose();
      system.g += J * r;
      system.sum_r2_m2 += r * r;
      system.rows += 1;
    } else {  // point-to-point (Besl and McKay 1992): J = R [I | perp]
      Eigen::Matrix<double, 2, 3> J_local;
      J_local << 1.0, 0.0, perp.x(), 0.0, 1.0, perp.y();
      system.H += J_local.transpose() * J_local;
      system.g += J_local.transpose() * (R.transpose() * e);
      system.sum_r2_m2 += e.squaredNorm();
      system.rows += 2;
    }
  }
}

// Step 5: eigen-analysis of the normal matrix with rotation in metres (x L).
struct Degeneracy {
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity();  // scaled eigenvectors, columns
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero(); // scaled eigenvalues, ascending
  Eigen::Vector3d per_row = Eigen::Vector3d::Zero();
  bool weak[3] = {true, true, true};
  int count = 3;
};

Degeneracy Analyse(const NormalSystem& system, double L_m, const ScanMatchParams& params) {
  Degeneracy d;
  if (system.rows == 0) return d;
  const Eigen::Vector3d inv_scale(1.0, 1.0, 1.0 / L_m);
  const Eigen::Matrix3d H_scaled = inv_scale.asDiagonal() * system.H * inv_scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(H_scaled);
  ADIT_CHECK(eigen.info() == Eigen::Success);
  d.V = eigen.eigenvectors();
  d.lambda = eigen.eigenvalues().cwiseMax(0.0);  // PSD by construction; clip round-off
  d.per_row = d.lambda / static_cast<double>(system.rows);
  d.count = 0;
  for (int k = 0; k < 3; ++k) {
    d.weak[k] = d.per_row(k) < params.degeneracy_eigen_min;
    d.count += d.weak[k] ? 1 : 0;
  }
  return d;
}

// Gauss-Newton in the scaled eigenbasis, leaving out weak directions (Zhang et al. 2016):
// the pose does not move where the scan does not constrain it. Returns the scaled step.
Eigen::Vector3d DegeneracyAwareStep(const NormalSystem& system, const Degeneracy& d, double L_m) {
  const Eigen::Vector3d g_scaled(system.g(0), system.g(1), system.g(2) / L_m);
  Eigen::Vector3d step_scaled = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (d.weak[k]) continue;
    step_scaled -= d.V.col(k) * (d.V.col(k).dot(g_scaled) / d.lambda(k));
  }
  return step_scaled;
}

struct IcpRun {
  Pose2 T_ref_scan;
  bool converged = false;
  int iterations = 0;
  NormalSystem system;  // of the last iteration
  Degeneracy degeneracy;
  std::string failure;
  std::vector<int> nearest;  // closest reference point per scan point (hints for a rerun)
};

// The prior's pull at T: d = Between(guess, T) as (dx_m, dy_m, dyaw_rad); the cost
// d^T P d, times prior_row_sigma_m^2 so it sums with the unweighted rows. Its Jacobian for a
// perturbation T * Exp(e) is taken as the identity (d is small: the guess is close).
struct Prior {
  Pose2 guess;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  bool active = false;
};

NormalSystem WithPrior(const NormalSystem& system, const Pose2& T, const Prior& prior,
                       const ScanMatchParams& params) {
  // All but the per-point `matched` list, which the step does not read: no copy of it.
  NormalSystem combined;
  combined.H = system.H;
  combined.g = system.g;
  combined.sum_r2_m2 = system.sum_r2_m2;
  combined.rows = system.rows;
  combined.matches = system.matches;
  combined.inliers = system.inliers;
  if (!prior.active) return combined;
  const Pose2 d = Between(prior.guess, T);
  const Eigen::Vector3d d_vec(d.x_m, d.y_m, d.yaw_rad);
  const double w = params.prior_row_sigma_m * params.prior_row_sigma_m;
  combined.H += w * prior.information;
  combined.g += w * (prior.information * d_vec);
  return combined;
}

// Consecutive steps below dither_step_m that make a run "settled" at iterations_max.
constexpr int kDitherRuns = 3;

// `hints`: closest points from a run that ended at `start` (or empty); they only speed up
// the searches, never change their answers.
IcpRun RunIcp(const ReferenceModel& model, const PointCloud2& scan, const Pose2& start,
              double L_m, const Prior& prior, const ScanMatchParams& params,
              const std::vector<int>& hints = {}) {
  IcpRun run;
  run.T_ref_scan = start;
  double gate_m = params.correspondence_m_max;
  std::vector<int> matched_1, matched_2;  // correspondences one and two iterations back
  int dither_run = 0;  // consecutive steps below dither_step_m with the gate (nearly) settled
  bool dither_ok = false;
  std::vector<int>& nearest = run.nearest;  // closest points, the next search's hints
  if (hints.size() == scan.points_m.size()) {
    nearest = hints;
  } else {
    nearest.assign(scan.points_m.size(), -1);
  }
  for (int it = 0; it < params.iterations_max; ++it) {
    run.iterations = it + 1;
    BuildSystem(model, scan, run.T_ref_scan, gate_m, params, &nearest, &run.system);
    if (run.system.matches < params.points_min) {
      run.failure = "only " + std::to_string(run.system.matches) + " of " +
                    std::to_string(scan.size()) + " scan points have a reference point within " +
                    std::to_string(gate_m) + " m";
      return run;
    }
    run.degeneracy = Analyse(run.system, L_m, params);  // the scan's own
    const NormalSystem combined = WithPrior(run.system, run.T_ref_scan, prior, params);
    const Degeneracy step_degeneracy = prior.active ? Analyse(combined, L_m, params) : run.degeneracy;
    if (step_degeneracy.count == 3) {
      run.failure = "degenerate in all three directions: the scan constrains nothing";
      return run;
    }
    const Eigen::Vector3d step_scaled = DegeneracyAwareStep(combined, step_degeneracy, L_m);
    run.T_ref_scan = run.T_ref_scan * Pose2{step_scaled(0), step_scaled(1), step_scaled(2) / L_m};
    const double rms_m = std::sqrt(run.system.sum_r2_m2 / run.system.rows);
    const double next_gate_m = std::clamp(params.gate_rms_factor * rms_m,
                                          params.correspondence_m_min, gate_m);
    const bool gate_settled = next_gate_m == gate_m;
    const double gate_m_before = gate_m;
    gate_m = next_gate_m;
    // A repeat of the correspondences of two iterations back is a limit cycle: closest
    // points flip between two neighbours and the steps alternate forever. The pose after
    // this step is the minimiser for these correspondences, so the run has converged.
    const bool cycle = gate_settled && run.system.matched == matched_2;
    if ((step_scaled.norm() < params.convergence_m && gate_settled) || cycle) {
      run.converged = true;
      return run;
    }
    const bool gate_near_settled = gate_m_before - next_gate_m < params.dither_step_m;
    dither_run = (gate_near_settled && step_scaled.norm() < params.dither_step_m) ? dither_run + 1 : 0;
    dither_ok = dither_run >= kDitherRuns;
    std::swap(matched_2, matched_1);    // matched_2 = the old matched_1, buffers kept
    matched_1 = run.system.matched;     // into matched_1's capacity
  }
  // Dithering: on a dense reference the closest points wander among neighbours and the
  // pose moves by fractions of a millimetre forever (fr079, 360 beams: 478 scans failed so).
  // A run whose last steps all stayed below dither_step_m has settled to that precision.
  if (dither_ok) {
    run.converged = true;
    return run;
  }
  run.failure = "ICP did not converge in " + std::to_string(params.iterations_max) + " iterations";
  return run;
}

double RotationLength(const PointCloud2& scan, const ScanMatchParams& params) {
  if (params.rotation_length_m > 0.0) return params.rotation_length_m;
  double sum_m2 = 0.0;
  for (const Eigen::Vector2d& p : scan.points_m) sum_m2 += p.squaredNorm();
  return std::max(0.1, std::sqrt(sum_m2 / scan.size()));  // floor: a scan hugging the laser
}

double InlierFraction(const IcpRun& run, const PointCloud2& scan) {
  return static_cast<double>(run.system.inliers) / static_cast<double>(scan.size());
}

// Step 6's choice: a usable run beats a failed one, then more inliers, then a lower RMS.
bool Better(const IcpRun& a, const IcpRun& b, const PointCloud2& scan) {
  if (a.failure.empty() != b.failure.empty()) return a.failure.empty();
  const double fa = InlierFraction(a, scan);
  const double fb = InlierFraction(b, scan);
  if (fa != fb) return fa > fb;
  return a.system.sum_r2_m2 * b.system.rows < b.system.sum_r2_m2 * a.system.rows;
}

}  // namespace

namespace {

// Step 7: information in (dx_m, dy_m, dyaw_rad). Scaled: sum of lambda_k / sigma^2 v v^T
// over constrained directions, 1 / degenerate_sigma^2 v v^T over weak ones; unscaled by
// S = diag(1, 1, L) (x_scaled = S x, so I = S I_scaled S).
Eigen::Matrix3d Information(const IcpRun& run, double L_m, const ScanMatchParams& params) {
  const double rms_m = std::sqrt(run.system.sum_r2_m2 / run.system.rows);
  const double sigma_m = std::max(rms_m, params.range_sigma_m);
  const double weak_information = 1.0 / (params.degenerate_sigma_m * params.degenerate_sigma_m);
  Eigen::Matrix3d I_scaled = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double value = run.degeneracy.weak[k]
                             ? std::min(weak_information, run.degeneracy.lambda(k) /
                                                              (sigma_m * sigma_m))
                             : run.degeneracy.lambda(k) / (sigma_m * sigma_m);
    I_scaled += value * run.degeneracy.V.col(k) * run.degeneracy.V.col(k).transpose();
  }
  const Eigen::Vector3d scale(1.0, 1.0, L_m);
  Eigen::Matrix3d information = scale.asDiagonal() * I_scaled * scale.asDiagonal();
  information = 0.5 * (information + information.transpose()).eval();
  return information;
}

// "Do not move along a degenerate direction" for the whole run, not only its last step:
// early iterations (wide gate, far correspondences) may judge a direction strong that the
// final fit leaves weak, and move along it -- in a corridor, towards the reference's own
// pose, since every scan of a featureless corridor looks the same. The estimate steps back
// to the guess along the final weak eigenvectors, so there it is the guess's (odometry's).
Pose2 HoldWeakDirections(const IcpRun& run, const Pose2& guess, double L_m) {
  if (run.degeneracy.count == 0) return run.T_ref_scan;
  // e = the way back to the guess, in the final scan frame (where V lives), scaled; step
  // back along its weak components only.
  const Pose2 e = Between(run.T_ref_scan, guess);
  const Eigen::Vector3d e_scaled(e.x_m, e.y_m, e.yaw_rad * L_m);
  Eigen::Vector3d back_scaled = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (run.degeneracy.weak[k]) back_scaled += run.degeneracy.V.col(k) * run.degeneracy.V.col(k).dot(e_scaled);
  }
  return run.T_ref_scan * Pose2{back_scaled(0), back_scaled(1), back_scaled(2) / L_m};
}

ScanMatchResult Failure(const Pose2& guess, std::string why) {
  ScanMatchResult result;
  result.T_ref_scan = guess;
  result.failure = std::move(why);
  return result;
}

ScanMatchResult ToResult(const IcpRun& run, const PointCloud2& scan, const Pose2& guess,
                         double L_m, const ScanMatchParams& params) {
  ScanMatchResult result;
  result.iterations = run.iterations;
  result.rotation_length_m = L_m;
  result.correspondences = run.system.matches;
  result.inlier_fraction = InlierFraction(run, scan);
  if (run.system.rows > 0) result.rms_m = std::sqrt(run.system.sum_r2_m2 / run.system.rows);
  result.eigenvalues_per_row = run.degeneracy.per_row;
  result.degenerate_count = run.degeneracy.count;
  result.degenerate = run.degeneracy.count > 0;
  result.degenerate_direction = run.degeneracy.V.col(0);  // the smallest eigenvalue's
  result.failure = run.failure;
  if (result.failure.empty() && result.inlier_fraction < params.inlier_fraction_min) {
    result.failure = "only " + std::to_string(result.inlier_fraction) +
                     " of the scan fits the reference within inlier_distance_m";
  }
  result.converged = run.converged && result.failure.empty();
  if (!result.failure.empty()) {
    result.T_ref_scan = guess;  // the caller falls back on odometry
    return result;
  }
  result.T_ref_scan = HoldWeakDirections(run, guess, L_m);
  result.information = Information(run, L_m, params);
  return result;
}

}  // namespace

bool ScanMatchParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (iterations_max < 1 || iterations_max > 1000) return fail("iterations_max must be in [1, 1000]");
  if (points_min < 3) return fail("points_min must be >= 3 (three unknowns)");
  if (!(correspondence_m_min > 0.0)) return fail("correspondence_m_min must be > 0");
  if (!(correspondence_m_max >= correspondence_m_min))
    return fail("correspondence_m_max must be >= correspondence_m_min");
  if (!(gate_rms_factor > 0.0)) return fail("gate_rms_factor must be > 0");
  if (normal_neighbors < 3 || normal_neighbors > PointKdTree::kMaxK)
    return fail("normal_neighbors must be in [3, 16]");
  if (!(normal_radius_m > 0.0)) return fail("normal_radius_m must be > 0");
  if (!(line_ratio_max >= 0.0 && line_ratio_max < 1.0)) return fail("line_ratio_max must be in [0, 1)");
  if (!(line_noise_m >= 0.0)) return fail("line_noise_m must be >= 0");
  if (!(convergence_m > 0.0)) return fail("convergence_m must be > 0");
  if (!(inlier_distance_m > 0.0)) return fail("inlier_distance_m must be > 0");
  if (!(inlier_fraction_min >= 0.0 && inlier_fraction_min <= 1.0))
    return fail("inlier_fraction_min must be in [0, 1]");
  if (!(range_sigma_m > 0.0)) return fail("range_sigma_m must be > 0");
  if (!(rotation_length_m >= 0.0)) return fail("rotation_length_m must be >= 0");
  if (!(degeneracy_eigen_min >= 0.0)) return fail("degeneracy_eigen_min must be >= 0");
  if (!(degenerate_sigma_m > 0.0)) return fail("degenerate_sigma_m must be > 0");
  if (!(poor_fit_inlier_fraction >= 0.0 && poor_fit_inlier_fraction <= 1.0))
    return fail("poor_fit_inlier_fraction must be in [0, 1]");
  if (!(prior_row_sigma_m > 0.0)) return fail("prior_row_sigma_m must be > 0");
  if (!(prior_chi2_max >= 0.0)) return fail("prior_chi2_max must be >= 0");
  if (!(dither_step_m >= 0.0)) return fail("dither_step_m must be >= 0");
  return correlative.IsValid(why);
}

ScanReference::ScanReference(const PointCloud2& reference, const ScanMatchParams& params)
    : model_(std::make_unique<ScanReferenceModel>(FinitePoints(reference))) {
  ADIT_CHECK(params.IsValid(nullptr));
  RecordNormalParams(params, model_.get());
  ComputeNormals(params, model_.get());
}

ScanLines FitScanLines(const PointCloud2& scan, const ScanMatchParams& params, double span_m_min) {
  ADIT_CHECK(params.IsValid(nullptr));
  ADIT_CHECK(span_m_min >= 0.0);
  ScanReferenceModel model(FinitePoints(scan));
  ComputeNormals(params, &model, span_m_min);
  ScanLines lines;
  lines.cloud = std::move(model.cloud);
  lines.normals = std::move(model.normals);
  lines.isolated = std::move(model.isolated);
  return lines;
}

namespace {

PointCloud2 StackParts(const std::vector<PlacedScanLines>& parts) {
  PointCloud2 stack;
  for (const PlacedScanLines& part : parts) {
    ADIT_CHECK(part.lines != nullptr);
    AppendTransformed(part.lines->cloud, part.T_ref_part, &stack);
  }
  return stack;
}

}  // namespace

ScanReference::ScanReference(const std::vector<PlacedScanLines>& parts, const ScanMatchParams& params)
    : model_(std::make_unique<ScanReferenceModel>(StackParts(parts))) {
  ADIT_CHECK(params.IsValid(nullptr));
  ScanReferenceModel& model = *model_;
  RecordNormalParams(params, &model);
  const std::size_t n = model.cloud.points_m.size();
  model.normals.reserve(n);
  model.isolated.reserve(n);
  for (const PlacedScanLines& part : parts) {
    ADIT_CHECK(part.lines->normals.size() == part.lines->cloud.points_m.size() &&
               part.lines->isolated.size() == part.lines->cloud.points_m.size());
    const double c = std::cos(part.T_ref_part.yaw_rad);
    const double s = std::sin(part.T_ref_part.yaw_rad);
    for (std::size_t i = 0; i < part.lines->normals.size(); ++i) {
      const Eigen::Vector2d& v = part.lines->normals[i];
      model.normals.emplace_back(c * v.x() - s * v.y(), s * v.x() + c * v.y());
      model.isolated.push_back(part.lines->isolated[i]);
    }
  }
  // The nearest other point of the stack (a lower bound capped at the normal radius, as
  // LineNormal gives it): NearestFromHint's shortcut must see the other scans' points too.
  // The search takes normal_neighbors (>= 3) rather than 2: the first other of the list is
  // the same, and the list with its reach feeds NearestFromHint's second shortcut.
  model.other2_m2.assign(n, params.normal_radius_m * params.normal_radius_m);
  const int k = static_cast<int>(params.normal_neighbors);
  model.near_ids.resize(n * PointKdTree::kMaxK);
  model.near_count.resize(n);
  model.reach_m.resize(n);
  PointNeighbor neighbors[PointKdTree::kMaxK];
  for (std::size_t i = 0; i < n; ++i) {
    const int hint = static_cast<int>(i);
    const int count = model.tree.KNearest(model.cloud.points_m[i], k, model.other2_m2[i], &hint, 1, neighbors);
    for (int j = 0; j < count; ++j) model.near_ids[i * PointKdTree::kMaxK + j] = neighbors[j].index;
    model.near_count[i] = static_cast<unsigned char>(count);
    model.reach_m[i] = count < k ? params.normal_radius_m : std::sqrt(neighbors[count - 1].distance2_m2);
    for (int j = 0; j < count; ++j) {
      if (neighbors[j].index != hint) {
        model.other2_m2[i] = std::min(model.other2_m2[i], neighbors[j].distance2_m2);
        break;
      }
    }
  }
}

ScanReference::~ScanReference() = default;
ScanReference::ScanReference(ScanReference&&) noexcept = default;
ScanReference& ScanReference::operator=(ScanReference&&) noexcept = default;

ScanMatchResult MatchScans(const PointCloud2& reference, const PointCloud2& scan,
                           const Pose2& T_ref_scan_guess, const ScanMatchParams& params) {
  return MatchScansWithPrior(reference, scan, T_ref_scan_guess, Eigen::Matrix3d::Zero(), params);
}

ScanMatchResult MatchScansWithPrior(const PointCloud2& reference, const PointCloud2& scan,
                                    const Pose2& T_ref_scan_guess, const Eigen::Matrix3d& prior_information,
                                    const ScanMatchParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
  return MatchScansWithPrior(ScanReference(reference, params), scan, T_ref_scan_guess, prior_information, params);
}

ScanMatchResult MatchScansWithPrior(const ScanReference& reference, const PointCloud2& scan,
                                    const Pose2& T_ref_scan_guess, const Eigen::Matrix3d& prior_information,
                                    const ScanMatchParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
  const ReferenceModel& model = reference.model();
  ADIT_CHECK(model.normal_neighbors == params.normal_neighbors && model.normal_radius_m == params.normal_radius_m &&
             model.line_ratio_max == params.line_ratio_max && model.line_noise_m == params.line_noise_m);
  const Pose2& guess = T_ref_scan_guess;
  if (!std::isfinite(guess.x_m) || !std::isfinite(guess.y_m) || !std::isfinite(guess.yaw_rad)) {
    return Failure(guess, "the guess is not finite");
  }
  const PointCloud2 scan_clean = FinitePoints(scan);  // step 1
  const PointCloud2& reference_clean = model.cloud;
  if (scan_clean.size() < params.points_min || reference_clean.size() < params.points_min) {
    return Failure(guess, "too few points: scan " + std::to_string(scan_clean.size()) +
                              ", reference " + std::to_string(reference_clean.size()) +
                              ", points_min " + std::to_string(params.points_min));
  }
  if (!prior_information.allFinite()) return Failure(guess, "the prior information is not finite");
  Prior prior;
  prior.guess = guess;
  prior.information = 0.5 * (prior_information + prior_information.transpose());
  prior.active = !prior.information.isZero(0.0);
  const double L_m = RotationLength(scan_clean, params);
  Pose2 start = guess;  // step 3
  bool searched = false;
  if (params.correlative_always) {
    const CorrelativeSearchResult search =
        CorrelativeSearch(reference_clean, scan_clean, guess, params.correlative);
    if (search.found) start = search.T_ref_scan;
    searched = true;
  }
  // Steps 4-5 on the scan alone; then, if the prior agrees with that answer (chi2 of their
  // difference in the prior's metric within prior_chi2_max), refined with the prior from
  // there. Odometry that disagrees (a slip, or the Intel log's poor heading) is ignored
  // rather than weighed: a Gaussian prior would drag the match off the walls.
  const Prior no_prior;
  IcpRun run = RunIcp(model, scan_clean, start, L_m, no_prior, params);
  if (!searched && params.correlative_on_poor_fit &&  // step 6
      (!run.failure.empty() || InlierFraction(run, scan_clean) < params.poor_fit_inlier_fraction)) {
    const CorrelativeSearchResult search =
        CorrelativeSearch(reference_clean, scan_clean, guess, params.correlative);
    if (search.found) {
      IcpRun retry = RunIcp(model, scan_clean, search.T_ref_scan, L_m, no_prior, params);
      if (Better(retry, run, scan_clean)) run = std::move(retry);
    }
    searched = true;
  }
  const ScanMatchResult alone = ToResult(run, scan_clean, guess, L_m, params);
  bool prior_used = false;
  if (prior.active && run.failure.empty()) {
    const Pose2 d = Between(guess, run.T_ref_scan);
    const Eigen::Vector3d d_vec(d.x_m, d.y_m, d.yaw_rad);
    if (d_vec.dot(prior.information * d_vec) <= params.prior_chi2_max) {
      IcpRun with_prior = RunIcp(model, scan_clean, run.T_ref_scan, L_m, prior, params, run.nearest);
      if (with_prior.failure.empty()) {
        run = std::move(with_prior);
        prior_used = true;
      }
    }
  }
  ScanMatchResult result = ToResult(run, scan_clean, guess, L_m, params);  // step 7
  result.used_correlative_search = searched;
  result.used_prior = prior_used;
  result.T_ref_scan_alone = alone.T_ref_scan;
  result.alone_ok = alone.ok();
  return result;
}

}  // namespace adit
