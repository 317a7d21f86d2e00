// 2-D scan matching: the pose of a laser scan relative to a reference (the previous scan, or
// recent scans stacked in the newest one's frame), with the information of that pose for a
// pose-graph edge, degeneracy detection, and failures as values.
//
// Sources: the Groundhog mine-mapping papers (Thrun et al., "A system for volumetric robotic
// mapping of abandoned mines", ICRA 2003, sec. II-A: scan-to-recent-scans alignment by
// iterating closest points and minimising the quadratic distance, i.e. ICP, P. Besl and
// N. McKay, PAMI 1992); point-to-line residuals as in A. Censi, "An ICP variant using a
// point-to-line metric", ICRA 2008; coarse correlative initialisation after E. Olson, ICRA
// 2009 (slam/correlative_search.h); degeneracy by eigen-analysis of the normal equations and
// no update along weak directions after J. Zhang, M. Kaess, S. Singh, "On degeneracy of
// optimization-based state estimation problems", ICRA 2016. Details: docs/scan_matching.md.
//
//   1. Clean: keep finite points; fewer than points_min in scan or reference is a failure.
//   2. Reference model: a k-d tree, and for each reference point the normal of the line
//      through its neighbours, if they lie on one (else it is matched point-to-point).
//   3. Start: the guess, or the best pose of a correlative search around it.
//   4. ICP: closest point within a gate that shrinks with the fit; one Gauss-Newton step
//      on the squared point-to-line (or point-to-point) distances, in the scan frame
//      (T <- T * Exp(delta)); no step along a degenerate direction (5); stop when the step
//      is below convergence_m, or after iterations_max.
//   5. Degeneracy: rotation scaled by a characteristic length L (the scan's RMS radius), so
//      all three directions are in metres; an eigenvalue of the scaled normal matrix per
//      residual row below degeneracy_eigen_min marks its eigenvector degenerate.
//   6. A poor fit (few inliers) from the guess retries from a correlative search; the better
//      fit wins.
//   7. Information: the normal matrix over sigma^2 (sigma = max(RMS residual, range_sigma_m)),
//      with degenerate directions given degenerate_sigma_m instead, so odometry dominates.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/pose2.h"
#include "slam/correlative_search.h"
#include "slam/point_cloud2.h"

namespace adit {

struct ScanMatchParams {
  std::int64_t iterations_max = 30;      // ICP iterations; from a good guess 5-10 suffice
  std::int64_t points_min = 20;          // fewer real points cannot fix 3 DOF robustly
  double correspondence_m_max = 0.5;     // first gate: guess error odometry leaves in one step
  double correspondence_m_min = 0.05;    // gate floor: laser noise plus point spacing
  double gate_rms_factor = 3.0;          // gate follows 3 x RMS residual once the fit is good
  std::int64_t normal_neighbors = 5;     // points fitting each reference line
  double normal_radius_m = 2.0;          // far beams on one wall are sparse, still one line
  double line_ratio_max = 0.05;          // scatter ratio (minor/major) still called a line
  // Range noise taken out of the scatter (count * line_noise_m^2 per axis) before the line
  // test (0: off). A wall's neighbours spanning a few centimetres (near the laser, or the
  // stacked key scans' dense points) scatter across it by the noise alone and fail the ratio
  // test; matched point-to-point they pull the scan towards the reference's own samples, i.e.
  // towards the older key scan's pose, and the steps come out short. Off by default: 0.005 in
  // Slam2d's front end took bruceton's laser-only-drift scale from 1.7 % short to 0.05 %, but
  // fr079 went 0.070 -> 0.079-0.096 m (docs/notes-sim-slam.md, session 9).
  double line_noise_m = 0.0;
  double convergence_m = 1e-5;           // scaled step norm that counts as converged
  double inlier_distance_m = 0.1;        // a scan point this close to the reference fits
  double inlier_fraction_min = 0.3;      // fewer fitting points: the match is a failure
  double range_sigma_m = 0.02;           // floor of the residual sigma (SICK LMS ~1-2 cm)
  double rotation_length_m = 0.0;        // L of step 5; 0 = the scan's RMS radius
  double degeneracy_eigen_min = 0.02;    // per-row scaled eigenvalue below: degenerate
  double degenerate_sigma_m = 10.0;      // sigma put on a degenerate direction (scaled)
  bool correlative_always = false;       // search before ICP on every match (no odometry)
  bool correlative_on_poor_fit = true;   // search when ICP from the guess fits poorly
  double poor_fit_inlier_fraction = 0.5; // a clear miss: the Intel log's p10 is 0.67
  // Weight of one residual row against a pose prior (MatchScansWithPrior): the rows of one
  // wall are correlated, so each counts as a residual of this sigma, not the laser's 1-2 cm.
  double prior_row_sigma_m = 0.05;
  // The prior is applied only if the scan's own answer is within this chi2 of it. Off by
  // default: a gate at 11.34 (3 dof, 99 %) threw away fr-clinic's gain (2.95 m against
  // 0.47 m), since in a corridor the scan's answer is exactly the one that is wrong.
  double prior_chi2_max = 1e9;
  // A run still moving at iterations_max is accepted if its last 3 steps were all below this
  // (scaled metres) with the gate settled to within it: on a dense reference the closest
  // points wander among neighbours and the pose dithers by 0.1 mm forever (fr079, 360
  // beams: 478 of 4934 scans failed so, and 32 loop-closure matches on mit-csail). 0: off.
  double dither_step_m = 1e-3;
  CorrelativeSearchParams correlative;

  template <class V>
  void VisitFields(V& v);
  bool IsValid(std::string* why) const;
};

struct ScanMatchResult {
  Pose2 T_ref_scan;                  // the scan's pose in the reference frame
  bool converged = false;            // ICP stopped on a small step, within iterations_max
  int iterations = 0;                // ICP iterations of the winning run
  // Information of T_ref_scan for perturbations T_ref_scan * Exp(dx_m, dy_m, dyaw_rad) in
  // the scan frame (the g2o EDGE_SE2 convention); symmetric positive semi-definite.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  bool degenerate = false;           // at least one direction is unconstrained
  int degenerate_count = 0;          // how many of the three
  // The weakest direction, a unit vector in scaled scan-frame coordinates
  // (dx_m, dy_m, rotation_length_m * dyaw_rad); meaningful when degenerate.
  Eigen::Vector3d degenerate_direction = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues_per_row = Eigen::Vector3d::Zero();  // ascending, scaled
  double rotation_length_m = 0.0;    // the L used
  double rms_m = 0.0;                // RMS residual of the final correspondences
  double inlier_fraction = 0.0;      // scan points within inlier_distance_m at the end
  int correspondences = 0;           // scan points matched in the last iteration
  bool used_correlative_search = false;
  bool used_prior = false;           // the prior agreed with the scan and was applied
  // The scan's own answer, before the prior (steps 4-6 only; equals T_ref_scan without a
  // prior), and whether it was usable: a caller can compare it with its guess to learn how
  // good the guess is (Slam2d calibrates its odometry noise this way).
  Pose2 T_ref_scan_alone;
  bool alone_ok = false;
  std::string failure;               // empty on success; else why the result is unusable

  bool ok() const { return failure.empty(); }
};

// Step 2 on one scan alone: its finite points with the line normal of each (zero: no line)
// and its isolation flag (too few neighbours), fitted from the scan's OWN neighbours. On one
// scan neighbours are spaced by the beam angle, so a wall's k nearest span its true shape;
// on a stack of recent scans taken a few centimetres apart they are the other scans' samples
// of the same beams, a blob the range noise alone makes fail the line test, and the
// point-to-point rows that result pull a scan back onto the older scans' samples (the front
// end's steps come out short: docs/notes-sim-slam.md, sessions 9-10). Only the normal_* and
// line_* fields of `params` are used.
struct ScanLines {
  PointCloud2 cloud;                     // the finite points
  std::vector<Eigen::Vector2d> normals;  // unit normal per point, or zero where no line fits
  std::vector<unsigned char> isolated;   // 1: fewer than three neighbours within the radius
};
// span_m_min > 0: a point's neighbourhood grows past normal_neighbors (up to 16) while its
// farthest point is nearer than span_m_min / 2, so a dense scan's normal is not fitted over a
// few centimetres of wall, where the range noise tilts it. 0: normal_neighbors, as ever.
ScanLines FitScanLines(const PointCloud2& scan, const ScanMatchParams& params, double span_m_min = 0.0);

// One scan's lines placed in the reference frame: T_ref_part maps its points and normals.
struct PlacedScanLines {
  const ScanLines* lines = nullptr;
  Pose2 T_ref_part;
};

// The reference side of step 1-2, prepared once: its finite points, their k-d tree and line
// normals. Matching many scans against one reference (Slam2d between key scans: most scans
// are not key scans) then builds them once, not per scan; the results are the same bytes as
// MatchScans on the cloud. Only the normal_* and line_ratio_max fields of `params` are used;
// a match must use the same values (checked).
struct ScanReferenceModel;
class ScanReference {
 public:
  ScanReference(const PointCloud2& reference, const ScanMatchParams& params);
  // The stack of several scans, each keeping the normals and isolation flags fitted on its
  // own points (FitScanLines, with the same normal_* / line_* params), transformed into the
  // reference frame; closest points are searched over the whole stack.
  ScanReference(const std::vector<PlacedScanLines>& parts, const ScanMatchParams& params);
  ~ScanReference();
  ScanReference(ScanReference&&) noexcept;
  ScanReference& operator=(ScanReference&&) noexcept;

  const ScanReferenceModel& model() const { return *model_; }

 private:
  std::unique_ptr<ScanReferenceModel> model_;
};

// Aligns `scan` to `reference` from T_ref_scan_guess (use the identity with no odometry and
// set correlative_always). On failure (ok() false) T_ref_scan is the guess and the
// information is zero: the caller falls back on odometry and flags it. `params` must be
// valid (checked).
ScanMatchResult MatchScans(const PointCloud2& reference, const PointCloud2& scan,
                           const Pose2& T_ref_scan_guess, const ScanMatchParams& params);

// As MatchScans, with a Gaussian prior on the pose: `prior_information` is the information of
// T_ref_scan_guess (odometry's increment) for perturbations T_ref_scan_guess * Exp(dx_m, dy_m,
// dyaw_rad) in the scan frame. ICP minimises sum r^2 / prior_row_sigma_m^2 + d^T P d with
// d = Log(guess^-1 T), so where the scan constrains nothing (a corridor's axis) the pose
// follows the guess, and where both constrain it the two are weighed. The degeneracy flags and
// the returned information are the scan's own (the prior is the caller's to add). A zero
// matrix is MatchScans.
ScanMatchResult MatchScansWithPrior(const PointCloud2& reference, const PointCloud2& scan,
                                    const Pose2& T_ref_scan_guess, const Eigen::Matrix3d& prior_information,
                                    const ScanMatchParams& params);

// As MatchScansWithPrior, against a prepared reference.
ScanMatchResult MatchScansWithPrior(const ScanReference& reference, const PointCloud2& scan,
                                    const Pose2& T_ref_scan_guess, const Eigen::Matrix3d& prior_information,
                                    const ScanMatchParams& params);

template <class V>
void ScanMatchParams::VisitFields(V& v) {
  v.Field("iterations_max", iterations_max, "", "ICP iterations at most");
  v.Field("points_min", points_min, "", "fewest real points in scan and reference");
  v.Field("correspondence_m_max", correspondence_m_max, "m", "first closest-point gate");
  v.Field("correspondence_m_min", correspondence_m_min, "m", "smallest closest-point gate");
  v.Field("gate_rms_factor", gate_rms_factor, "", "gate as a multiple of the RMS residual");
  v.Field("normal_neighbors", normal_neighbors, "", "reference points fitting each line");
  v.Field("normal_radius_m", normal_radius_m, "m", "radius of the line-fitting neighbourhood");
  v.Field("line_ratio_max", line_ratio_max, "", "minor/major scatter still called a line");
  v.Field("line_noise_m", line_noise_m, "m", "range noise removed from the scatter before the line test; 0 = off");
  v.Field("convergence_m", convergence_m, "m", "scaled ICP step that counts as converged");
  v.Field("inlier_distance_m", inlier_distance_m, "m", "distance at which a scan point fits");
  v.Field("inlier_fraction_min", inlier_fraction_min, "", "fewest fitting points, as a fraction");
  v.Field("range_sigma_m", range_sigma_m, "m", "floor of the residual sigma");
  v.Field("rotation_length_m", rotation_length_m, "m", "length scaling rotation; 0 = RMS radius");
  v.Field("degeneracy_eigen_min", degeneracy_eigen_min, "", "per-row eigenvalue below: degenerate");
  v.Field("degenerate_sigma_m", degenerate_sigma_m, "m", "sigma given to a degenerate direction");
  v.Field("correlative_always", correlative_always, "", "correlative search before every ICP");
  v.Field("correlative_on_poor_fit", correlative_on_poor_fit, "", "search when the fit is poor");
  v.Field("poor_fit_inlier_fraction", poor_fit_inlier_fraction, "", "inlier fraction of a poor fit");
  v.Field("prior_row_sigma_m", prior_row_sigma_m, "m", "sigma of one residual row against a pose prior");
  v.Field("prior_chi2_max", prior_chi2_max, "", "largest chi2 of the scan's answer against the prior that still uses it");
  v.Field("dither_step_m", dither_step_m, "m", "largest step of a run settled at iterations_max; 0 = off");
  v.Group("correlative", correlative, "coarse correlative search (slam/correlative_search.h)");
}

}  // namespace adit
