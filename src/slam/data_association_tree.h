// Lazy data association for loop closures: a search of the data-association tree that
// follows the locally best choice and revises past choices when the map's likelihood says
// so. After Thrun et al., "A system for volumetric robotic mapping of abandoned mines"
// (Groundhog, ICRA 2003), sec. 4, and Haehnel, Burgard, Wegbreit, Thrun, "Towards lazy data
// association in SLAM" (ISRR 2003). docs/data-association.md has the model and the figures.
//
// Model. Decisions arrive in order (one per new local map that overlaps an earlier one, or
// one per loop edge of a g2o file). Decision k has alternatives a, b, ... -- each a set of
// loop edges (usually one: a relative pose with its information) and a matching
// log-probability <= 0 -- plus "no constraint", whose log-probability is
// params.null_log_prob <= 0. A tree node at depth k fixes a choice for decisions 1..k; its
// log-likelihood is
//     L(node) = -1/2 chi2(base graph + chosen edges, optimised) + sum of chosen log-probs,
// i.e. the sum of the log Gaussian potentials at the optimum (normalisers dropped: they are
// the same for every node that accepts the same edges) plus the matching terms.
//
// Bound. Adding edges can only raise the optimal chi2, every log-probability is <= 0 and
// so is the null's: L never rises from a node to its children, so a node's L bounds every
// leaf below it. It holds exactly when each optimisation reaches the global optimum; with
// the per-solve iteration cap and LM's local minima it is approximate (a child's chi2 may
// be over-estimated; then the null wins where an edge should, never the reverse).
//
// Search, per decision (AddDecision):
//   1. Expand the current leaf: evaluate every child (warm-started LM from the leaf's poses;
//      the null child needs no solve; an alternative whose bounds already decide the choice
//      is not solved either, EvaluateChildren) and follow the best; the others join the
//      frontier. The bounds: an alternative's chi2 at the parent's poses bounds its optimum
//      from above; a linearised gate (GateChi2LowerBound: the edge's innovation against the
//      covariance of one path of the parent's graph between its vertices) bounds the rise
//      from below, so a false loop far from the map is rejected without a solve.
//   2. Backtrack: while the best frontier node (by L, then creation index) has a higher L
//      than the current leaf, expand it greedily down to the current depth (its non-best
//      children join the frontier), stopping as soon as the branch's L falls below the
//      current leaf's (the bound: nothing below can beat it). A branch that reaches the
//      current depth with a higher L becomes the current leaf (a switch: past decisions
//      are revised); the old leaf stays in the frontier.
//   3. Budget: at most expansions_per_decision_max frontier expansions per decision;
//      frontier nodes that would revise a decision older than backtrack_window decisions are
//      dropped (those decisions are committed, as in multiple-hypothesis tracking's N-scan
//      pruning); expansions_max and lm_iterations_max bound the whole search. Once either
//      is spent, no more backtracking, and every later decision takes the null without a
//      solve (no constraint is ever accepted unchecked); the result says so.
//   4. Revision of committed decisions (params.revision_*): a committed match that the
//      later decisions have made expensive (its chi2 at the current leaf) is set to the null
//      with its local cluster of matches, the rest of the leaf's choices kept; or a rejected
//      cluster is accepted and the accepted cluster it contradicts dropped (a swap). The
//      candidate is re-solved and becomes the leaf when its L is higher (a switch the window
//      of step 2 can no longer make: a locally consistent false group accepted before the
//      loops that contradict it).
//   5. Re-admission (params.readmit): rejected decisions whose match now certainly raises L
//      at the leaf's poses are accepted (one re-solve).
// Calibration (params.information_scale_max ...): when the leaf's chi2 per degree of
// freedom says the information is clearly pessimistic, every chi2 in L weighs more.
// Growing map: when the base graph is an odometry tree (each vertex v > 0 has exactly one
// base edge, to an earlier vertex), a node optimises only the vertices up to the highest one
// its decisions name; later vertices follow the odometry at zero chi2 (so L is unchanged)
// and are placed from the node's poses when needed. Early decisions are then cheap solves,
// as in an online system. Otherwise every node optimises the whole graph.
// Deterministic: no clock, no randomness; ties broken by L then creation index (the null
// child is created first, so on an exact tie no constraint wins).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/error.h"
#include "slam/pose_graph.h"
#include "slam/pose_graph_optimizer.h"

namespace adit::slam {

struct AssociationAlternative {
  std::vector<GraphEdge> edges;  // the constraints this alternative adds (vertex indices)
  double match_log_prob = 0.0;   // log-probability of the match itself, <= 0
};

struct AssociationDecision {
  std::vector<AssociationAlternative> alternatives;  // the null ("no constraint") is implicit
};

// Index of a decision's choice: an alternative's index, or kNullChoice.
constexpr std::int64_t kNullChoice = -1;

struct DataAssociationParams {
  // Log-probability of "no constraint". -1/2 chi2(0.99, 3 dof) = -5.6725: a lone edge with
  // match_log_prob 0 is accepted when it raises the optimal chi2 by less than 11.345, the
  // same test as the DCS acceptance (slam/robust_optimizer.h).
  double null_log_prob = -5.6725;
  // Backtracking budget (step 3). Every rejected false match lowers the leaf by the null's
  // penalty and so triggers backtracking over the recent decisions (the bound cannot know
  // that the other branches pay the same penalty); these two keep that cost to a few solves
  // per decision (docs/data-association.md).
  std::int64_t backtrack_window = 4;            // decisions back that may still be revised
  std::int64_t expansions_per_decision_max = 2; // frontier expansions per decision
  std::int64_t expansions_max = 1000000;        // node expansions in the whole search
  std::int64_t lm_iterations_max = 100000000;   // LM iterations in the whole search
  // Step 1's shortcut: chi2 of accepted edges a path may carry unoptimised (its L is then
  // under-estimated by at most half this); 0 solves every alternative.
  double lazy_solve_chi2 = 6.0;
  // Step 1's gate: an alternative's optimal chi2 rise is taken to be at least gate_scale
  // times its linearised lower bound (GateChi2LowerBound); below 1 it is a safety factor for
  // the linearisation (the bound is exact only for a linear model); 0 disables the gate.
  // With 0.5 a lone edge with log-probability 0 is rejected unsolved when its bound exceeds
  // 2 x 11.345.
  double gate_scale = 0.5;
  // Step 4: revision of committed decisions (older than backtrack_window), which step 2 can
  // no longer revise. A committed match whose edges' chi2 at the current leaf exceeds
  // revision_chi2 seeds a cluster: the committed matches linked to it, transitively, by
  // both ends within revision_cluster_vertices (a locally grouped run of matches, as in
  // Latif et al.'s RRR clusters). When the cluster's chi2 at the leaf is at least
  // revision_fraction of the chi2 drop its removal must bring for L to rise
  // (2 (match_log_prob - null_log_prob) per match; removing it at fixed poses drops chi2 by
  // exactly its chi2, re-solving drops it further), the candidate -- the leaf with the
  // cluster set to the null, every other choice kept -- is re-solved (revision_iterations
  // of warm LM from the leaf's poses) and becomes the leaf when its L is higher. At most
  // revision_solves_per_decision candidates per decision, the best ratio first; a cluster is
  // tried again only once its chi2 has grown by another revision_chi2 (all chi2 thresholds
  // here are divided by the calibration's scale). (b) When that finds nothing, a committed
  // rejected cluster of >= 2 matches (what a false group pushed out: its own chi2 then stays
  // low) is accepted and solved; the accepted cluster that makes expensive there, chosen as
  // in (a), is set to the null; the swap is solved and becomes the leaf when its L is
  // higher (tried at cluster sizes 2, 4, 8, ...). The leaf itself is re-solved with the same
  // iterations first, so a candidate never wins by its longer solve alone. 0 for
  // revision_chi2 or the solves disables both.
  double revision_chi2 = 5.6725;
  std::int64_t revision_cluster_vertices = 2;
  double revision_fraction = 0.5;
  std::int64_t revision_solves_per_decision = 1;
  std::int64_t revision_iterations = 30;
  // Step 5: re-admission. A rejected decision (the null on the current leaf's path) whose
  // best alternative would now raise L at the leaf's poses by more than readmit_margin --
  // -chi2_e / 2 + match_log_prob > null_log_prob + margin, chi2_e its edges' chi2 there, so
  // the rise is certain: exact at those poses, and a re-solve only lowers chi2 -- takes that
  // alternative; all such decisions together, one warm re-solve. The matches that a false
  // group (step 4) or an early map made look wrong come back.
  bool readmit = true;
  double readmit_margin = 0.0;
  // Calibration (Calibrate): the information matrices may be pessimistic (Manhattan's
  // clean optimum has chi2 146 for a redundancy of 6297, 0.023 per degree of freedom, so a
  // false group can bend the map by metres for less than its nulls' penalty). Once the
  // current leaf's redundancy (3 x (constraints - free poses), i.e. 3 per loop edge on an
  // odometry tree) reaches calibration_redundancy_min and redundancy / chi2 (the inverse
  // of its a posteriori variance factor) is at least calibration_ratio_min, every chi2 in
  // L weighs that ratio, at most information_scale_max, times more. The information is only
  // ever made more confident, and only when the data say clearly that it is pessimistic:
  // the accepted set is the consistent subset, so a ratio of ~2 is its selection alone
  // (B25b). 1 for the cap (or a minimum of 0) disables it.
  double information_scale_max = 4.0;
  std::int64_t calibration_redundancy_min = 300;
  double calibration_ratio_min = 10.0;
  // The wide match model of a loop edge (LoopDecision, below; off while
  // wide_information_divisor is 1): a loop measurement is modelled as a two-component scale
  // mixture, the edge as given with probability 1 - W and the edge with its information / C
  // with probability W (C = wide_information_divisor, W = wide_weight). Each component is
  // one alternative of the decision, its match log-probability the component's weight and
  // Gaussian normaliser relative to the edge's: log(1 - W), and log W - 3/2 log C (the
  // normaliser det(Omega / C)^(1/2) that L otherwise drops; 3 dof). Against the null the
  // wide alternative alone is accepted when its chi2 rise (the edge's chi2 / C) is below
  // 2 (log W - 3/2 log C - null_log_prob), i.e. the edge's chi2 < C (11.345 - 3 ln C + 2 ln W)
  // for the default null: 21.7 for C = 7, W = 0.3 (C ~ 7.2 maximises it for that W) against
  // 11.345 for the edge alone, so a true loop whose covariance is too optimistic (~1.4x in
  // sigma) is kept, pulling the map with a seventh of its information, while a false loop
  // tens of sigma off still pays more than the null. docs/data-association.md; measured there (B25b, Manhattan). Not a default: 2-10x the
  // solves.
  double wide_information_divisor = 1.0;  // C >= 1; 1: one alternative (the edge, log-prob 0)
  double wide_weight = 0.3;               // W in (0, 1), used when C > 1
  OptimizerParams optimizer = WarmOptimizerParams();  // per child: a short warm re-solve

  // A warm re-solve: few iterations, a small initial damping (the start is near the optimum).
  static OptimizerParams WarmOptimizerParams();

  template <class V>
  void VisitFields(V& v) {
    v.Field("null_log_prob", null_log_prob, "", "log-probability of no constraint (<= 0)");
    v.Field("backtrack_window", backtrack_window, "", "decisions back that backtracking may revise");
    v.Field("expansions_per_decision_max", expansions_per_decision_max, "", "frontier expansions per decision");
    v.Field("expansions_max", expansions_max, "", "node expansions in the whole search");
    v.Field("lm_iterations_max", lm_iterations_max, "", "LM iterations in the whole search");
    v.Field("lazy_solve_chi2", lazy_solve_chi2, "", "chi2 a path may accept without re-solving");
    v.Field("gate_scale", gate_scale, "", "weight of the linearised chi2 lower bound (0: no gate)");
    v.Field("readmit", readmit, "", "step 5: re-admit rejected decisions that now certainly raise L");
    v.Field("readmit_margin", readmit_margin, "", "L rise a re-admission must bring at the leaf's poses");
    v.Field("information_scale_max", information_scale_max, "", "largest information scale the calibration may apply (1: none)");
    v.Field("calibration_redundancy_min", calibration_redundancy_min, "", "redundancy of the leaf before the calibration starts");
    v.Field("calibration_ratio_min", calibration_ratio_min, "", "redundancy / chi2 of the leaf from which it calibrates");
    v.Field("revision_chi2", revision_chi2, "", "chi2 at the leaf of a committed match that seeds a cluster (0: none)");
    v.Field("revision_cluster_vertices", revision_cluster_vertices, "", "vertices apart the ends of linked matches may be");
    v.Field("revision_fraction", revision_fraction, "", "share of the needed chi2 drop a cluster's chi2 must reach");
    v.Field("revision_solves_per_decision", revision_solves_per_decision, "", "revision candidates solved per decision");
    v.Field("revision_iterations", revision_iterations, "", "LM iterations of a revision candidate's re-solve");
    v.Field("wide_information_divisor", wide_information_divisor, "", "wide match model: the wide component's information divisor C (1: off)");
    v.Field("wide_weight", wide_weight, "", "wide match model: the wide component's prior weight W");
    v.Group("optimizer", optimizer, "warm re-solve of each child node");
  }
  bool IsValid(std::string* why) const;
};

struct DataAssociationStats {
  std::int64_t decisions = 0;
  std::int64_t nodes = 0;             // nodes created (evaluated)
  std::int64_t expansions = 0;        // nodes whose children were evaluated
  std::int64_t backtrack_expansions = 0;  // of which frontier nodes (step 2)
  std::int64_t solves = 0;            // LM runs
  std::int64_t solves_skipped = 0;    // children decided by their bounds alone (step 1)
  std::int64_t gated = 0;             // of which rejected by the gate's lower bound
  std::int64_t lm_iterations = 0;
  std::int64_t switches = 0;          // times the current leaf changed branch (step 2)
  std::int64_t dropped = 0;           // frontier nodes dropped out of the window
  std::int64_t readmissions = 0;      // step 5's switches
  std::int64_t decisions_readmitted = 0;  // rejected decisions they accepted
  double information_scale = 1.0;     // the calibration's last scale
  std::int64_t revisions_tried = 0;   // step 4's candidates solved
  std::int64_t revisions = 0;         // of which became the leaf
  std::int64_t decisions_revised = 0; // committed matches set to the null by them
  bool budget_exhausted = false;
};

// The gate of step 1: a lower bound on the rise of the optimal chi2 when `edge` joins
// `graph` (whose poses are at its optimum), for the model linearised there. Along one path
// of the graph's edges from edge.from to edge.to (Dijkstra on the trace of the propagated
// covariance), the covariance P of edge.to relative to edge.from is propagated edge by edge;
// a path is a subset of the graph's constraints, so P bounds the graph's relative
// covariance from above and e^T (J P J^T + Omega^-1)^-1 e (e, J: the edge's residual and
// Jacobian) bounds the linear model's chi2 rise from below. The nonlinear rise can be a
// little lower (3 % for a 3 m error on a 17-pose loop, the test), hence gate_scale. 0 when
// no path joins them.
double GateChi2LowerBound(const PoseGraph& graph, const GraphEdge& edge);

// The decision of one loop edge under params' match model: without the wide model (divisor
// 1) one alternative, the edge with match log-probability 0; with it two, alternative 0 the
// edge (log(1 - W)) and alternative 1 the edge with its information / C (log W - 3/2 log C).
// Either alternative accepts the loop (a choice != kNullChoice). params must be valid.
AssociationDecision LoopDecision(const GraphEdge& edge, const DataAssociationParams& params);

class DataAssociationTree {
 public:
  // `base`: every vertex (with initial poses) and the trusted edges (odometry, consecutive
  // local maps). It is optimised once as the root. Errors: invalid params, a graph the
  // optimiser rejects (fewer than two vertices, disconnected).
  static Outcome<DataAssociationTree> Create(const PoseGraph& base, const DataAssociationParams& params);

  // Steps 1-3 for one more decision. Errors: an edge naming a vertex outside the base graph,
  // a self-loop, a positive match_log_prob or non-finite numbers (named by decision index).
  Status AddDecision(const AssociationDecision& decision);

  // The current leaf's choice per decision (kNullChoice or an alternative's index).
  std::vector<std::int64_t> Choices() const;
  // The base graph plus the current leaf's edges, at the leaf's (warm, capped) optimum.
  PoseGraph Graph() const;
  double LogLikelihood() const;  // of the calibrated model (stats().information_scale)
  double Chi2() const;
  const DataAssociationStats& stats() const { return stats_; }

 private:
  struct Node {
    std::int64_t parent = -1;
    std::int64_t depth = 0;               // decisions fixed
    std::int64_t active = 0;              // vertices 0..active-1 are optimised
    std::int64_t choice = kNullChoice;    // for decision depth - 1
    double log_likelihood = 0.0;
    double chi2 = 0.0;
    double log_prob_sum = 0.0;            // matching and null terms so far
    double unsolved_chi2 = 0.0;           // chi2 of edges accepted since the last solve
    bool needs_solve = false;             // L is an upper bound (step 1's certain choice)
    std::vector<GraphPose> poses;         // the optimum; freed when the node dies
    bool alive = true;                    // in the frontier or the current leaf
  };

  DataAssociationTree(PoseGraph base, const DataAssociationParams& params);
  bool BudgetLeft() const;
  PoseGraph GraphOf(std::int64_t chain, std::int64_t active, const std::vector<GraphPose>& poses) const;
  std::int64_t Required(std::int64_t decision) const;
  void Extend(std::vector<GraphPose>* poses, std::int64_t active) const;
  double Solve(std::int64_t chain, const AssociationAlternative* extra, std::vector<GraphPose>* poses);
  double Solve(std::int64_t chain, const AssociationAlternative* extra, std::vector<GraphPose>* poses,
               const OptimizerParams& optimizer);
  std::vector<std::int64_t> EvaluateChildren(std::int64_t parent);
  void SolveDeferred(std::int64_t node);
  std::int64_t ExpandGreedy(std::int64_t node);
  void Backtrack();
  void Revise();
  void Calibrate();
  void Readmit();
  std::int64_t Branch(const std::vector<std::int64_t>& choices);
  bool TrySwitch(std::int64_t node, std::vector<GraphPose> poses, double log_prob_sum, std::size_t nodes_before);
  double Likelihood(const Node& node) const;
  void Retire(std::int64_t node);
  std::int64_t BestFrontier();

  PoseGraph base_;                      // at the root optimum
  std::vector<std::int64_t> tree_parent_;  // per vertex: its earlier odometry neighbour; empty: no prefix
  DataAssociationParams params_;
  std::vector<AssociationDecision> decisions_;
  std::vector<Node> nodes_;
  std::vector<std::int64_t> frontier_;  // node indices, alive, not expanded
  std::int64_t current_ = 0;
  DataAssociationStats stats_;
  double scale_ = 1.0;                  // the calibration's information scale
  std::map<std::int64_t, double> revision_tried_;  // step 4 (a): cluster's first decision -> its chi2 when tried
  std::map<std::int64_t, std::int64_t> swap_tried_;  // step 4 (b): rejected cluster's first decision -> its size when tried
};

}  // namespace adit::slam
