#include "slam/vertical_plane_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "base/check.h"

namespace adit::slam {
namespace {

struct Segment {
  Eigen::Vector2d a;       // start
  Eigen::Vector2d d;       // unit direction
  Eigen::Vector2d n;       // unit normal (d rotated +90 degrees)
  double length_m;
  Eigen::Vector2d lo, hi;  // bounding box, for a cheap rejection
};

// Step 1 for reference return i: the line through its window, or false at a corner.
bool WindowLine(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& origin, std::size_t i,
                const PlaneMatchParams& params, Segment* segment) {
  std::size_t lo = i, hi = i;
  auto joined = [&](std::size_t a, std::size_t b) { return (p[b] - p[a]).norm() <= params.segment_m_max; };
  // The immediate neighbours always (a sparse far floor is a chord), then out to window_m.
  if (i > 0 && joined(i - 1, i)) lo = i - 1;
  if (i + 1 < p.size() && joined(i, i + 1)) hi = i + 1;
  while (lo > 0 && joined(lo - 1, lo) && (p[lo - 1] - p[i]).norm() <= params.window_m) --lo;
  while (hi + 1 < p.size() && joined(hi, hi + 1) && (p[hi + 1] - p[i]).norm() <= params.window_m) ++hi;
  if (hi - lo < 2) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t j = lo; j <= hi; ++j) mean += p[j];
  mean /= static_cast<double>(hi - lo + 1);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (std::size_t j = lo; j <= hi; ++j) scatter += (p[j] - mean) * (p[j] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  eigen.computeDirect(scatter);
  const Eigen::Vector2d d = eigen.eigenvectors().col(1).normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  double t_min = 0.0, t_max = 0.0;
  for (std::size_t j = lo; j <= hi; ++j) {
    const double t = (p[j] - mean).dot(d);
    t_min = std::min(t_min, t), t_max = std::max(t_max, t);
    // Step 3's sigma across the line: a bend or a corner leaves a return farther off.
    const double sigma_m = std::max(params.range_sigma_m * std::abs((p[j] - origin).normalized().dot(n)),
                                    params.straight_sigma_m_min);
    if (std::abs((p[j] - mean).dot(n)) > params.straight_sigmas * sigma_m) return false;
  }
  segment->a = mean + t_min * d;
  segment->d = d;
  segment->n = Eigen::Vector2d(-d.y(), d.x());
  segment->length_m = t_max - t_min;
  const Eigen::Vector2d b = mean + t_max * d;
  segment->lo = segment->a.cwiseMin(b);
  segment->hi = segment->a.cwiseMax(b);
  return segment->length_m > 1e-9;
}

std::vector<Segment> Polyline(const PlaneScan& reference, const PlaneMatchParams& params) {
  std::vector<Segment> segments;
  Segment segment{};
  for (std::size_t i = 0; i < reference.points.points_m.size(); ++i) {
    if (WindowLine(reference.points.points_m, reference.origin_m, i, params, &segment)) segments.push_back(segment);
  }
  return segments;
}

struct System {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  double sum_r2_m2 = 0.0;  // unweighted
  int matches = 0;
  int inliers = 0;
};

// Steps 2-3 at T.
System Build(const std::vector<Segment>& segments, const PlaneScan& scan, const Pose2& T, double gate_m,
             const PlaneMatchParams& params) {
  System sys;
  const double c = std::cos(T.yaw_rad), s = std::sin(T.yaw_rad);
  const Eigen::Matrix2d R = (Eigen::Matrix2d() << c, -s, s, c).finished();
  const Eigen::Vector2d t(T.x_m, T.y_m);
  const double query_m = std::max(gate_m, params.inlier_distance_m);
  for (const Eigen::Vector2d& p : scan.points.points_m) {
    const Eigen::Vector2d q = R * p + t;
    double best2 = query_m * query_m;
    const Segment* best = nullptr;
    for (const Segment& seg : segments) {
      if (q.x() < seg.lo.x() - query_m || q.x() > seg.hi.x() + query_m || q.y() < seg.lo.y() - query_m ||
          q.y() > seg.hi.y() + query_m) {
        continue;
      }
      const double along = std::clamp((q - seg.a).dot(seg.d), 0.0, seg.length_m);
      const double d2 = (q - seg.a - along * seg.d).squaredNorm();
      if (d2 < best2) best2 = d2, best = &seg;
    }
    if (best == nullptr) continue;
    if (best2 <= params.inlier_distance_m * params.inlier_distance_m) ++sys.inliers;
    const double along = (q - best->a).dot(best->d);
    if (best2 > gate_m * gate_m || along < -0.1 * best->length_m || along > 1.1 * best->length_m) continue;
    const Eigen::Vector2d n_scan = R.transpose() * best->n;
    const Eigen::Vector2d beam = (p - scan.origin_m).normalized();
    const double sigma_m = std::max(params.range_sigma_m * std::abs(beam.dot(n_scan)), params.surface_sigma_m);
    const double w = 1.0 / (sigma_m * sigma_m);
    const Eigen::Vector2d perp(-p.y(), p.x());
    const Eigen::Vector3d J(n_scan.x(), n_scan.y(), n_scan.dot(perp));
    const double r = best->n.dot(q - best->a);
    sys.H += w * J * J.transpose();
    sys.g += w * J * r;
    sys.weight_sum += w;
    sys.sum_r2_m2 += r * r;
    ++sys.matches;
  }
  return sys;
}

}  // namespace

bool PlaneMatchParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (iterations_max < 1 || iterations_max > 1000) return fail("iterations_max must be in [1, 1000]");
  if (points_min < 3) return fail("points_min must be >= 3 (three unknowns)");
  if (!(segment_m_max > 0.0)) return fail("segment_m_max must be > 0");
  if (!(window_m > 0.0)) return fail("window_m must be > 0");
  if (!(straight_sigmas > 0.0)) return fail("straight_sigmas must be > 0");
  if (!(straight_sigma_m_min > 0.0)) return fail("straight_sigma_m_min must be > 0");
  if (!(gate_m_min > 0.0 && gate_m_max >= gate_m_min)) return fail("0 < gate_m_min <= gate_m_max");
  if (!(gate_rms_factor > 0.0)) return fail("gate_rms_factor must be > 0");
  if (!(range_sigma_m > 0.0) || !(surface_sigma_m > 0.0)) return fail("range_sigma_m and surface_sigma_m must be > 0");
  if (!(degeneracy_eigen_min >= 0.0)) return fail("degeneracy_eigen_min must be >= 0");
  if (!(guess_u_sigma_m > 0.0)) return fail("guess_u_sigma_m must be > 0");
  if (!(convergence_m > 0.0)) return fail("convergence_m must be > 0");
  if (!(inlier_distance_m > 0.0)) return fail("inlier_distance_m must be > 0");
  if (!(inlier_fraction_min >= 0.0 && inlier_fraction_min <= 1.0)) return fail("inlier_fraction_min must be in [0, 1]");
  return true;
}

PlaneMatchResult MatchPlaneScans(const PlaneScan& reference, const PlaneScan& scan, const Pose2& guess,
                                 const PlaneMatchParams& params) {
  return MatchPlaneScansJoint(std::vector<PlaneScan>{reference}, scan, guess, params);
}

PlaneMatchResult MatchPlaneScansJoint(const std::vector<PlaneScan>& references, const PlaneScan& scan,
                                      const Pose2& guess, const PlaneMatchParams& params) {
  ADIT_CHECK(params.IsValid(nullptr));
  ADIT_CHECK(!references.empty());
  PlaneMatchResult result;
  result.T_ref_scan = guess;
  const int n = scan.points.size();
  const PlaneScan& reference = references.front();
  if (n < params.points_min || reference.points.size() < params.points_min) {
    result.failure = "too few points: scan " + std::to_string(n) + ", reference " +
                     std::to_string(reference.points.size()) + ", points_min " + std::to_string(params.points_min);
    return result;
  }
  if (!std::isfinite(guess.x_m) || !std::isfinite(guess.y_m) || !std::isfinite(guess.yaw_rad)) {
    result.failure = "the guess is not finite";
    return result;
  }
  // One polyline per reference (beam order holds within a scan only); a scan point takes a
  // correspondence in each, so every reference pulls on the pose by what it shares.
  std::vector<std::vector<Segment>> polylines;
  for (const PlaneScan& r : references) {
    if (r.points.size() >= params.points_min) polylines.push_back(Polyline(r, params));
  }
  double sum_m2 = 0.0;
  for (const Eigen::Vector2d& p : scan.points.points_m) sum_m2 += p.squaredNorm();
  const double L_m = std::max(0.1, std::sqrt(sum_m2 / n));
  const Eigen::Vector3d inv_scale(1.0, 1.0, 1.0 / L_m);

  const double prior_weight = 1.0 / (params.guess_u_sigma_m * params.guess_u_sigma_m);
  Pose2 T = guess;
  double gate_m = params.gate_m_max;
  System sys;
  for (int it = 0; it < params.iterations_max; ++it) {  // step 4
    result.iterations = it + 1;
    sys = Build(polylines.front(), scan, T, gate_m, params);
    for (std::size_t k = 1; k < polylines.size(); ++k) {
      const System more = Build(polylines[k], scan, T, gate_m, params);
      sys.H += more.H;
      sys.g += more.g;
      sys.weight_sum += more.weight_sum;
      sys.sum_r2_m2 += more.sum_r2_m2;
      sys.matches += more.matches;  // inliers: the first reference's only (a fraction of the scan)
    }
    if (sys.matches < params.points_min) {
      result.failure = "only " + std::to_string(sys.matches) + " of " + std::to_string(n) +
                       " scan points lie within " + std::to_string(gate_m) + " m of the reference polyline";
      return result;
    }
    const Eigen::Matrix3d H_mean = inv_scale.asDiagonal() * sys.H * inv_scale.asDiagonal() / sys.weight_sum;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(H_mean);
    ADIT_CHECK(eigen.info() == Eigen::Success);
    result.eigenvalues = eigen.eigenvalues().cwiseMax(0.0);
    result.degenerate_count = 0;
    for (int k = 0; k < 3; ++k) result.degenerate_count += result.eigenvalues(k) < params.degeneracy_eigen_min ? 1 : 0;
    // The prior on u: residual T.x - guess.x, d/d(delta) = (cos theta, -sin theta, 0).
    const Eigen::Vector3d J_prior(std::cos(T.yaw_rad), -std::sin(T.yaw_rad), 0.0);
    const Eigen::Matrix3d H = sys.H + prior_weight * J_prior * J_prior.transpose();
    const Eigen::Vector3d g = sys.g + prior_weight * J_prior * (T.x_m - guess.x_m);
    if (result.degenerate_count >= 2) {  // the prior can hold one direction, not two
      result.failure = "degenerate in " + std::to_string(result.degenerate_count) +
                       " directions: floor, roof and faces leave height or pitch unconstrained";
      return result;
    }
    const Eigen::Matrix3d H_scaled = inv_scale.asDiagonal() * H * inv_scale.asDiagonal() / sys.weight_sum;
    const Eigen::Vector3d step = -H_scaled.ldlt().solve(inv_scale.cwiseProduct(g) / sys.weight_sum);
    T = T * Pose2{step(0), step(1), step(2) / L_m};
    const double rms_m = std::sqrt(sys.sum_r2_m2 / sys.matches);
    const double next_gate_m = std::clamp(params.gate_rms_factor * rms_m, params.gate_m_min, gate_m);
    const bool settled = next_gate_m == gate_m;
    gate_m = next_gate_m;
    if (step.norm() < params.convergence_m && settled) {
      result.converged = true;
      break;
    }
  }
  result.degenerate = result.degenerate_count > 0;
  result.correspondences = sys.matches;
  result.rms_m = std::sqrt(sys.sum_r2_m2 / sys.matches);
  result.inlier_fraction = static_cast<double>(sys.inliers) / n;
  if (result.inlier_fraction < params.inlier_fraction_min) {
    result.failure = "only " + std::to_string(result.inlier_fraction) + " of the scan fits the reference";
    return result;
  }
  result.T_ref_scan = T;
  return result;
}

}  // namespace adit::slam
