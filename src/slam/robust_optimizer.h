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
//   7. Variance components (params.vce_iterations > 0; off by default): the loops' weight
//      against the odometry's estimated from the data, for loop covariances that are too
//      optimistic (B25b's: a variance ~3-8x the file's against the GPS). After 2-6, on the
//      odometry and the accepted loops: at their least-squares optimum (a full solve with the
//      optimiser's defaults, from the input's initial poses) each group k's variance factor
//      s2_k = chi2_k / r_k, r_k = 3 m_k - tr(H^-1 H_k) its redundancy (H the Gauss-Newton
//      information, vertex 0 fixed; Foerstner; Koch, "Parameter estimation and hypothesis
//      testing in linear models", sec. 3.6); each group's information divided by it and the
//      estimate repeated, vce_iterations times. Only the ratio is used (the common level is
//      biased by the selection: the accepted set is the consistent subset): every loop's
//      information is multiplied by w_loops / w_odometry, the odometry keeps the file's, and
//      steps 2-6 run again on all loops from the input's initial poses. That is one round;
//      at most vce_rounds_max rounds, the weights multiplying up. The stop rule (vce_stop):
//      before round r > 0 reweights, if the accepted loops' variance factor at their current
//      weight (the first iteration's s2_loops) is at least the threshold, the rounds stop
//      and the last pass stands. The threshold (vce_stop_variance_factor; 0: the gate's own
//      value VceStopVarianceFactor(accept_chi2) = E[chi2_3 | chi2_3 <= accept_chi2] / 3,
//      0.9647 at 11.345) is what a set of true loops at the right weight shows after the
//      acceptance gate: an accepted set at or above it is not optimistic at its weight, so
//      a further weakening is not the loops' own fit asking for it but loops that do not fit
//      (the feedback that runs away on RRR's Bovisa: weaker loops, more of them accepted,
//      larger loop residuals, weaker loops). Session 10 chose the statistic, with the
//      threshold 1, after seeing Bovisa run away (docs/notes-data-association.md); the gate's
//      value replaces the round number, the statistic stays post hoc. The weights are the
//      loops' relative to the odometry's: with honest odometry the gated loops look better
//      than it and are strengthened even when too optimistic (robust_optimizer_test: a miss).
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
  // Step 7 (off with 0 iterations). 3 iterations and 6 rounds are session 10's evaluation
  // settings (data_association_eval --dcs --vce=3 --vce-rounds=6 --vce-stop, whose stop
  // threshold is 1).
  std::int64_t vce_iterations = 0;       // variance-component iterations per round (0: no step 7)
  std::int64_t vce_rounds_max = 6;       // rounds of reweighting and DCS again
  bool vce_stop = true;                  // the stop rule
  double vce_stop_variance_factor = 0.0; // its threshold on the accepted loops' s2 (0: the gate's value)

  template <class V>
  void VisitFields(V& v) {
    v.Field("phi", phi, "", "DCS parameter: loop edges with chi2 above phi are down-weighted");
    v.Field("reweightings_max", reweightings_max, "", "re-optimisations with updated weights at most");
    v.Field("scale_tolerance", scale_tolerance, "", "stop reweighting when no scale moves more than this");
    v.Field("accept_chi2", accept_chi2, "", "a loop edge whose final chi2 is at most this is accepted");
    v.Field("information_scale_max", information_scale_max, "", "largest information scale the calibration may apply (1: none)");
    v.Field("calibration_redundancy_min", calibration_redundancy_min, "", "redundancy of the accepted set before the calibration applies");
    v.Field("calibration_ratio_min", calibration_ratio_min, "", "redundancy / chi2 of the accepted set from which it calibrates");
    v.Field("vce_iterations", vce_iterations, "", "variance-component iterations per round (0: loops keep the file's weight)");
    v.Field("vce_rounds_max", vce_rounds_max, "", "variance-component rounds (reweight the loops, DCS again) at most");
    v.Field("vce_stop", vce_stop, "", "stop the variance-component rounds once the accepted loops' variance factor reaches the threshold");
    v.Field("vce_stop_variance_factor", vce_stop_variance_factor, "", "that threshold (0: the acceptance gate's value, 0.9647 at 11.345)");
  }
  bool IsValid(std::string* why) const;
};

// One iteration of step 7's estimate.
struct VarianceComponentIteration {
  std::int64_t round = 0, iteration = 0;
  std::int64_t loops = 0;              // accepted loops in the estimate
  double chi2_loops = 0.0, redundancy_loops = 0.0, s2_loops = 0.0;
  double chi2_odometry = 0.0, redundancy_odometry = 0.0, s2_odometry = 0.0;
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
  // Step 7 (the fields above are then the last DCS run's):
  std::int64_t vce_rounds = 0;      // rounds that reweighted the loops and ran DCS again
  bool vce_stopped = false;         // the stop rule ended the rounds
  double vce_stop_threshold = 0.0;  // its threshold (0 without the rule)
  double loop_weight = 1.0;         // the loops' information multiplier of the last run
  std::vector<double> round_loop_weight;  // per round: the loops' weight it applied
  std::vector<VarianceComponentIteration> vce;  // every estimate's iterations
};

// Step 7's threshold from the acceptance gate: E[chi2_3 | chi2_3 <= accept_chi2] / 3 =
// P(chi2_5 <= accept_chi2) / P(chi2_3 <= accept_chi2).
double VceStopVarianceFactor(double accept_chi2);

bool IsLoopEdge(const GraphEdge& edge);

// Steps 1-7. Errors as OptimizePoseGraph's.
Outcome<RobustResult> OptimizeRobust(const PoseGraph& graph, const OptimizerParams& optimizer,
                                     const RobustParams& params);

}  // namespace adit::slam
