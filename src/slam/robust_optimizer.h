// Pose graph optimisation that survives false loop closures: Dynamic Covariance Scaling
// (Agarwal, Tipaldi, Spinello, Stachniss, Burgard, "Robust map optimization using dynamic
// covariance scaling", ICRA 2013) as iteratively reweighted least squares around the
// Levenberg-Marquardt solver (slam/pose_graph_optimizer.h).
//
// Steps (numbers cited in the code):
//   1. Odometry edges (|to - from| == 1) are trusted; every other edge is a loop closure.
//   2. Optimise with every loop edge at its full information.
//   3. For each loop edge, at the current poses, chi2_e = e^T Omega e and the DCS scale
//      s = min(1, 2 phi / (phi + chi2_e)); the edge's information becomes s^2 Omega
//      (DCS eq. (7): the closed-form minimiser of the switchable-constraints cost).
//   4. Re-optimise from the current poses; repeat 3-4 until no scale changes by more than
//      scale_tolerance, at most reweightings_max times.
//   5. A loop closure is accepted when, at the final poses, its unscaled chi2_e is at most
//      accept_chi2 (default: the 99 % quantile of chi2 with 3 degrees of freedom).
//   6. Calibration of the information scale (as the lazy tree's, slam/data_association_tree.h):
//      at the end of 2-5, the odometry and the accepted loops that stay consistent at the
//      cap (information_scale_max x chi2_e <= accept_chi2; a false group the pass accepted
//      would otherwise raise chi2 and hide the miscalibration that let it in) give the a
//      posteriori variance factor chi2 / redundancy (redundancy = 3 x (those edges -
//      (vertices - 1))). When the redundancy is at least calibration_redundancy_min and
//      redundancy / chi2 at least calibration_ratio_min, the information is clearly
//      pessimistic: every edge's
//      information is multiplied by k = min(redundancy / chi2, information_scale_max) and
//      steps 2-5 run again on that graph from the input's initial poses (the first pass's
//      poses may carry the bend a false group made cheaply under the pessimistic
//      information). The second pass decides; the scale is estimated once, from the first.
//      Manhattan's clean optimum has chi2 146 for a redundancy of 6297 (covariances ~45x too
//      large): uncalibrated, 1000 grouped false loops bend it by tens of metres.
// Everything is deterministic: edges in file order, no randomness.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"
#include "slam/pose_graph.h"
#include "slam/pose_graph_optimizer.h"

namespace adit::slam {

struct RobustParams {
  double phi = 1.0;                  // DCS's free parameter; 1 is the paper's recommendation
  std::int64_t reweightings_max = 10;  // bound on re-optimisations (step 4)
  double scale_tolerance = 1e-3;     // weights this stable end the reweighting
  double accept_chi2 = 11.345;       // chi2(0.99, 3 dof): a loop edge consistent with the map
  // Step 6 (the lazy tree's defaults): the information is only ever made more confident,
  // and only when the data say clearly that it is pessimistic; the accepted set is the
  // consistent subset, so a ratio of ~2 is its selection alone. 1 for the cap disables it.
  double information_scale_max = 4.0;
  std::int64_t calibration_redundancy_min = 300;
  double calibration_ratio_min = 10.0;

  template <class V>
  void VisitFields(V& v) {
    v.Field("phi", phi, "", "DCS parameter: loop edges with chi2 above phi are down-weighted");
    v.Field("reweightings_max", reweightings_max, "", "re-optimisations with updated weights at most");
    v.Field("scale_tolerance", scale_tolerance, "", "stop reweighting when no scale moves more than this");
    v.Field("accept_chi2", accept_chi2, "", "a loop edge whose final chi2 is at most this is accepted");
    v.Field("information_scale_max", information_scale_max, "", "largest information scale the calibration may apply (1: none)");
    v.Field("calibration_redundancy_min", calibration_redundancy_min, "", "redundancy of the accepted set before the calibration applies");
    v.Field("calibration_ratio_min", calibration_ratio_min, "", "redundancy / chi2 of the accepted set from which it calibrates");
  }
  bool IsValid(std::string* why) const;
};

struct RobustResult {
  OptimizeResult optimized;         // the last LM run (its graph carries the final poses and
                                    // the information times scale and s^2)
  std::vector<double> loop_scale;   // per edge: the final DCS scale s (1 for odometry edges)
  std::vector<bool> loop_accepted;  // per edge: true for odometry edges and accepted loops
  std::int64_t reweightings = 0;
  std::int64_t loops = 0;
  std::int64_t loops_accepted = 0;
  double information_scale = 1.0;   // step 6's k (1: not calibrated)
  double variance_factor_ratio = 0.0;  // step 6's redundancy / chi2 of the first pass (0: redundancy too low)
  std::int64_t passes = 1;          // 2 when step 6 re-ran steps 2-5
};

bool IsLoopEdge(const GraphEdge& edge);

// Steps 1-6. Errors as OptimizePoseGraph's.
Outcome<RobustResult> OptimizeRobust(const PoseGraph& graph, const OptimizerParams& optimizer,
                                     const RobustParams& params);

}  // namespace adit::slam
