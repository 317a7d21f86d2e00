// Aligns two vertical-plane scans (plane points (u, w) in beam order, slam/vertical_slam_filters.h):
// point-to-polyline ICP with residuals weighted by how well each return is known across the
// surface it lies on.
//
// Why not the 2-D matcher (slam/scan_matcher.h) as is: a vertical scan sees the floor and
// roof at grazing incidence, so its far returns are metres apart (0.7 m above the floor with
// 1 degree beams: 10 m spacing at 20 m). The 2-D matcher fits each reference normal to
// neighbours within 2 m, so it drops these returns as isolated or, with a larger radius, fits
// lines across the floor's bends; the tangential offset between a scan point and its nearest
// sparse reference point then turns small normal errors into a pitch bias that grows with the
// distance between the scans (0.66 mrad per metre ahead of a 5 % grade, tests), and a key
// chain adds it up. The far returns are the most valuable ones: at grazing incidence a range
// error of sigma moves a floor point by only sigma * sin(incidence) across the floor.
//
//   1. Reference lines: each reference return with its neighbours in beam order (the two
//      next to it, then out to window_m; never across a gap of segment_m_max) gives a line
//      by principal axes, kept as a segment over the window's extent if every window point
//      lies within straight_sigmas of its sigma across the line (step 3, but floored at
//      straight_sigma_m_min, not surface_sigma_m: with the 2 mm floor three sparse roof returns
//      across the foot of a 5 % grade, 4 mm off straight, passed as a tilted line, and while
//      weaving level returns slid along it read as pitch). Near the laser the window averages many noisy
//      returns (raw chords between returns 1 cm apart with 1 cm noise point anywhere and
//      would grip the forward direction); far away it is the chord through three sparse
//      returns; a window across a corner or a floor's bend is not straight and is dropped,
//      since at grazing incidence it spans metres and would pull points off the surface.
//   2. Correspondence: the nearest segment (point-to-segment distance) within the gate; the
//      residual is the signed distance to its line; points projecting beyond the segment's
//      ends by more than a tenth of its length are not matched (new floor, not yet seen).
//   3. Weight 1 / sigma^2 with sigma = max(range_sigma_m * |cos(beam, normal)|, surface_sigma_m):
//      a grazing return is known well across the floor, a square-on one only to the range noise.
//   4. Gauss-Newton on (du, dw, dtheta) in the scan frame (T <- T * Exp(delta)) with a prior
//      on u: the guess's forward distance (the horizontal estimate) with guess_u_sigma_m. A
//      face across the drift outweighs it; floor and roof alone leave u at the guess. The
//      2-D matcher's way -- no step along a degenerate direction (Zhang, Kaess, Singh, ICRA
//      2016) -- biases pitch here: the weak direction is mostly u but not only, and a face
//      too weak to count still pulls the other two. Degeneracy is still reported (the
//      eigenvalues of the weighted mean normal matrix without the prior, rotation scaled
//      by the RMS radius L, below degeneracy_eigen_min). The gate shrinks to
//      gate_rms_factor x the RMS of the unweighted residuals; stop on a step below
//      convergence_m or after iterations_max.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/pose2.h"
#include "slam/point_cloud2.h"

namespace adit::slam {

struct PlaneMatchParams {
  std::int64_t iterations_max = 30;    // from a good guess 3-6 suffice
  std::int64_t points_min = 20;        // fewer real returns cannot fix 3 DOF robustly
  double segment_m_max = 30.0;         // a longer chord spans a gap (a drift opening, beyond range)
  double window_m = 0.3;               // reference returns averaged into one line near the laser
  double straight_sigmas = 3.0;        // a window point farther off its line (in sigmas): bent
  double straight_sigma_m_min = 5e-4;  // smallest sigma in that test (2 mm, surface_sigma_m, let a 5 % bend through)
  double gate_m_max = 0.3;             // first correspondence gate: a key's worth of guess error
  double gate_m_min = 0.03;            // gate floor: a few range sigmas
  double gate_rms_factor = 3.0;
  double range_sigma_m = 0.01;         // SICK LMS range noise
  double surface_sigma_m = 0.002;      // floor roughness and chord error: caps a grazing return's weight
  double degeneracy_eigen_min = 0.02;  // weighted mean eigenvalue below: degenerate (as the 2-D matcher)
  double guess_u_sigma_m = 0.02;       // forward distance of the guess: odometry over a key, ~2 cm
  double convergence_m = 1e-7;         // scaled step that counts as converged
  double inlier_distance_m = 0.1;      // a scan point this close to the reference fits
  double inlier_fraction_min = 0.25;   // fewer fitting points: the match is a failure

  template <class V>
  void VisitFields(V& v) {
    v.Field("iterations_max", iterations_max, "", "ICP iterations at most");
    v.Field("points_min", points_min, "", "fewest real returns in scan and reference");
    v.Field("segment_m_max", segment_m_max, "m", "longest chord between reference returns");
    v.Field("window_m", window_m, "m", "reference returns averaged into one line");
    v.Field("straight_sigmas", straight_sigmas, "", "a window point this many sigmas off its line: bent");
    v.Field("straight_sigma_m_min", straight_sigma_m_min, "m", "smallest sigma of a window point in that test");
    v.Field("gate_m_max", gate_m_max, "m", "first correspondence gate");
    v.Field("gate_m_min", gate_m_min, "m", "smallest correspondence gate");
    v.Field("gate_rms_factor", gate_rms_factor, "", "gate as a multiple of the RMS residual");
    v.Field("range_sigma_m", range_sigma_m, "m", "laser range noise");
    v.Field("surface_sigma_m", surface_sigma_m, "m", "smallest sigma across a surface");
    v.Field("degeneracy_eigen_min", degeneracy_eigen_min, "", "mean eigenvalue below: degenerate");
    v.Field("guess_u_sigma_m", guess_u_sigma_m, "m", "sigma of the guess's forward distance (prior)");
    v.Field("convergence_m", convergence_m, "m", "scaled step that counts as converged");
    v.Field("inlier_distance_m", inlier_distance_m, "m", "distance at which a scan point fits");
    v.Field("inlier_fraction_min", inlier_fraction_min, "", "fewest fitting points, as a fraction");
  }
  bool IsValid(std::string* why) const;
};

// A vertical scan as the matcher sees it: plane points in beam order and the laser's
// position in the same frame (for the incidence of each beam).
struct PlaneScan {
  PointCloud2 points;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
};

struct PlaneMatchResult {
  Pose2 T_ref_scan;             // (u, w, angle from u towards w) of the scan in the reference
  bool converged = false;
  int iterations = 0;
  bool degenerate = false;      // a direction (usually u) is held by the prior only
  int degenerate_count = 0;
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // weighted mean, scaled, ascending
  int correspondences = 0;
  double rms_m = 0.0;           // unweighted RMS residual of the last correspondences
  double inlier_fraction = 0.0;
  std::string failure;          // empty on success; then T_ref_scan is the guess

  bool ok() const { return failure.empty(); }
};

// `params` must be valid (checked).
PlaneMatchResult MatchPlaneScans(const PlaneScan& reference, const PlaneScan& scan, const Pose2& T_ref_scan_guess,
                                 const PlaneMatchParams& params);

// The scan against several references at once, all in the frame of the first (its T_ref_scan):
// each scan point takes its nearest segment in every reference and all residuals enter one
// Gauss-Newton system. The inlier fraction is the first reference's. `references` must not be
// empty; a reference with fewer than points_min points is skipped.
PlaneMatchResult MatchPlaneScansJoint(const std::vector<PlaneScan>& references, const PlaneScan& scan,
                                      const Pose2& T_ref_scan_guess, const PlaneMatchParams& params);

}  // namespace adit::slam
