// Tests of the lazy data-association tree (slam/data_association_tree.h) on small
// hand-built pose graphs with exact odometry, where the right answer is known by
// construction:
//   - backtracking: decision 1's locally best alternative is an aliased (wrong) match with a
//     better matching score; decision 2 is consistent only with the other alternative, so
//     the search must revise decision 1. The same input with backtracking disabled (no
//     expansions per decision, or a window of 1) keeps the wrong choice, so the test shows
//     the revision comes from the search;
//   - the null is chosen when every alternative is far from the map;
//   - an exhausted budget: later decisions take the null without a solve, flagged;
//   - determinism: the same decisions give the same choices and the same bits;
//   - bad input is an error naming the decision, never a crash;
//   - the gate (GateChi2LowerBound): never above the chi2 rise a full solve finds, close to
//     it on a chain (where the path is the whole graph), and it rejects a false loop far
//     from the map without a solve while the same search without the gate solves it;
//   - revision of committed decisions (step 4): a locally consistent false group accepted
//     before the right matches that contradict it, more than the window's decisions old when
//     they arrive, is set to the null once they make it expensive (4 a), or, when it made
//     them be rejected, swapped for them (4 b); without step 4 it stays. When keeping it is
//     the higher likelihood it stays, unless the information is calibrated (exact data:
//     the calibration's cap); a lone right match the group pushed out is re-admitted once
//     the group goes (step 5), and stays out without step 5.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "slam/data_association_tree.h"

namespace adit::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

GraphPose Relative(const GraphPose& a, const GraphPose& b) {
  const double c = std::cos(a.yaw_rad);
  const double s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m;
  const double dy = b.y_m - a.y_m;
  return GraphPose{c * dx + s * dy, -s * dx + c * dy, std::remainder(b.yaw_rad - a.yaw_rad, 2.0 * kPi)};
}

Matrix3 Information(double sigma_m, double sigma_rad) {
  Matrix3 information = Matrix3::Zero();
  information(0, 0) = information(1, 1) = 1.0 / (sigma_m * sigma_m);
  information(2, 2) = 1.0 / (sigma_rad * sigma_rad);
  return information;
}

// A robot drives a 4 m x 4 m square in 1 m steps and goes on: pose 16 is back at pose 0,
// pose 17 at pose 1, ... (count poses). Odometry is exact, so the base graph's chi2 is 0.
PoseGraph MakeSquareLoop(int count, std::vector<GraphPose>* truth) {
  PoseGraph graph;
  truth->clear();
  GraphPose pose;
  for (int k = 0; k < count; ++k) {
    truth->push_back(pose);
    graph.vertices.push_back(GraphVertex{k, pose});
    // One step forward; turn left at every corner (after steps 4, 8, 12, 16).
    pose.x_m += std::cos(pose.yaw_rad);
    pose.y_m += std::sin(pose.yaw_rad);
    if ((k + 1) % 4 == 0) pose.yaw_rad = std::remainder(pose.yaw_rad + kPi / 2.0, 2.0 * kPi);
  }
  for (int k = 0; k + 1 < count; ++k) {
    GraphEdge edge;
    edge.from = k;
    edge.to = k + 1;
    edge.T_a_b = Relative((*truth)[k], (*truth)[k + 1]);
    edge.information = Information(0.1, 0.05);
    graph.edges.push_back(edge);
  }
  return graph;
}

// A loop edge old -> new measuring the truth shifted by shift_m along the old pose's x axis
// (a corridor's perceptual aliasing).
AssociationAlternative Loop(const std::vector<GraphPose>& truth, int old_pose, int new_pose, double shift_m,
                            double match_log_prob) {
  AssociationAlternative alternative;
  GraphEdge edge;
  edge.from = old_pose;
  edge.to = new_pose;
  edge.T_a_b = Relative(truth[old_pose], truth[new_pose]);
  edge.T_a_b.x_m += shift_m;
  edge.information = Information(0.1, 0.05);
  alternative.edges.push_back(edge);
  alternative.match_log_prob = match_log_prob;
  return alternative;
}

// Decision 1: pose 16 against pose 0, two matches: a (aliased by 1 m, the better matching
// score) and b (right, a worse score). Decision 2: pose 17 against pose 1, one right match.
struct BacktrackCase {
  PoseGraph base;
  AssociationDecision first;
  AssociationDecision second;
};

BacktrackCase MakeBacktrackCase() {
  BacktrackCase c;
  std::vector<GraphPose> truth;
  c.base = MakeSquareLoop(18, &truth);
  c.first.alternatives = {Loop(truth, 0, 16, 1.0, 0.0), Loop(truth, 0, 16, 0.0, -3.0)};
  c.second.alternatives = {Loop(truth, 1, 17, 0.0, 0.0)};
  return c;
}

DataAssociationTree MakeTree(const PoseGraph& base, const DataAssociationParams& params) {
  Outcome<DataAssociationTree> tree = DataAssociationTree::Create(base, params);
  REQUIRE(tree.ok());
  return std::move(tree).value();
}

TEST_CASE("the first decision's locally best alternative is wrong and is revised by the second") {
  BacktrackCase c = MakeBacktrackCase();
  DataAssociationParams params;
  // The same search with every alternative solved, and on a base that is not an odometry
  // tree (a second 0 -> 1 edge: the whole graph is optimised at every node).
  const int variant = GENERATE(0, 1, 2);
  INFO("variant " << variant);
  if (variant == 1) params.lazy_solve_chi2 = 0.0;
  if (variant == 2) c.base.edges.push_back(c.base.edges.front());
  DataAssociationTree tree = MakeTree(c.base, params);
  REQUIRE_FALSE(tree.AddDecision(c.first));
  // The construction: alone, the aliased match a is the locally best choice.
  REQUIRE(tree.Choices() == std::vector<std::int64_t>{0});
  REQUIRE_FALSE(tree.AddDecision(c.second));
  // Decision 2 conflicts with a: the search switches to b and accepts decision 2's match.
  CHECK(tree.Choices() == std::vector<std::int64_t>{1, 0});
  CHECK(tree.stats().switches >= 1);
  CHECK(tree.stats().backtrack_expansions >= 1);
  CHECK(tree.Chi2() < 1e-6);  // b and decision 2 agree with exact odometry
  CHECK(tree.LogLikelihood() == Approx(-3.0).margin(1e-6));
  const PoseGraph graph = tree.Graph();
  CHECK(graph.edges.size() == c.base.edges.size() + 2);
  CHECK(graph.vertices.size() == c.base.vertices.size());
}

TEST_CASE("without backtracking the wrong first choice stays") {
  const BacktrackCase c = MakeBacktrackCase();
  SECTION("no frontier expansions") {
    DataAssociationParams params;
    params.expansions_per_decision_max = 0;
    DataAssociationTree tree = MakeTree(c.base, params);
    REQUIRE_FALSE(tree.AddDecision(c.first));
    REQUIRE_FALSE(tree.AddDecision(c.second));
    CHECK(tree.Choices()[0] == 0);
    CHECK(tree.stats().switches == 0);
  }
  SECTION("a window that commits decision 1 before decision 2 arrives") {
    DataAssociationParams params;
    params.backtrack_window = 1;
    DataAssociationTree tree = MakeTree(c.base, params);
    REQUIRE_FALSE(tree.AddDecision(c.first));
    REQUIRE_FALSE(tree.AddDecision(c.second));
    CHECK(tree.Choices()[0] == 0);
    CHECK(tree.stats().dropped >= 1);
  }
}

TEST_CASE("the null is chosen when every alternative is far from the map") {
  std::vector<GraphPose> truth;
  const PoseGraph base = MakeSquareLoop(18, &truth);
  DataAssociationTree tree = MakeTree(base, DataAssociationParams{});
  AssociationDecision bad;
  bad.alternatives = {Loop(truth, 0, 16, 3.0, 0.0), Loop(truth, 0, 16, -2.5, 0.0)};
  REQUIRE_FALSE(tree.AddDecision(bad));
  CHECK(tree.Choices() == std::vector<std::int64_t>{kNullChoice});
  CHECK(tree.Chi2() == Approx(0.0).margin(1e-9));
  CHECK(tree.LogLikelihood() == Approx(DataAssociationParams{}.null_log_prob));
  CHECK(tree.Graph().edges.size() == base.edges.size());
  // A good match at the next decision is still accepted.
  AssociationDecision good;
  good.alternatives = {Loop(truth, 1, 17, 0.0, 0.0)};
  REQUIRE_FALSE(tree.AddDecision(good));
  CHECK(tree.Choices() == std::vector<std::int64_t>{kNullChoice, 0});
}

TEST_CASE("an exhausted budget: later decisions take the null without a solve") {
  const BacktrackCase c = MakeBacktrackCase();
  DataAssociationParams params;
  params.expansions_max = 1;  // decision 1's own expansion spends it
  DataAssociationTree tree = MakeTree(c.base, params);
  REQUIRE_FALSE(tree.AddDecision(c.first));
  CHECK_FALSE(tree.stats().budget_exhausted);
  const std::int64_t solves = tree.stats().solves;
  REQUIRE_FALSE(tree.AddDecision(c.second));
  CHECK(tree.stats().budget_exhausted);
  CHECK(tree.stats().solves == solves);
  CHECK(tree.stats().expansions == 1);
  CHECK(tree.Choices() == std::vector<std::int64_t>{0, kNullChoice});

  SECTION("an LM iteration budget behaves the same") {
    DataAssociationParams by_iterations;
    by_iterations.lm_iterations_max = 1;  // the root solve spends it
    DataAssociationTree spent = MakeTree(c.base, by_iterations);
    REQUIRE_FALSE(spent.AddDecision(c.first));
    CHECK(spent.stats().budget_exhausted);
    CHECK(spent.Choices() == std::vector<std::int64_t>{kNullChoice});
  }
}

// Twelve decisions around a longer square walk: right matches, aliased ones, and decisions
// with both, from a fixed formula.
std::vector<AssociationDecision> MixedDecisions(const std::vector<GraphPose>& truth) {
  std::vector<AssociationDecision> decisions;
  for (int k = 0; k < 12; ++k) {
    AssociationDecision decision;
    const int new_pose = 16 + k;
    const int old_pose = k;
    if (k % 3 != 1) decision.alternatives.push_back(Loop(truth, old_pose, new_pose, 0.0, -0.5 * (k % 2)));
    if (k % 2 == 1) decision.alternatives.push_back(Loop(truth, old_pose, new_pose, 1.0 + 0.1 * k, 0.0));
    decisions.push_back(decision);
  }
  return decisions;
}

TEST_CASE("the same decisions give the same choices and the same bits") {
  std::vector<GraphPose> truth;
  const PoseGraph base = MakeSquareLoop(30, &truth);
  const std::vector<AssociationDecision> decisions = MixedDecisions(truth);
  const auto run = [&]() {
    DataAssociationTree tree = MakeTree(base, DataAssociationParams{});
    for (const AssociationDecision& decision : decisions) REQUIRE_FALSE(tree.AddDecision(decision));
    return tree;
  };
  const DataAssociationTree a = run();
  const DataAssociationTree b = run();
  CHECK(a.Choices() == b.Choices());
  const double la = a.LogLikelihood();
  const double lb = b.LogLikelihood();
  CHECK(std::memcmp(&la, &lb, sizeof la) == 0);
  const PoseGraph ga = a.Graph();
  const PoseGraph gb = b.Graph();
  REQUIRE(ga.vertices.size() == gb.vertices.size());
  for (std::size_t v = 0; v < ga.vertices.size(); ++v) {
    CHECK(std::memcmp(&ga.vertices[v].T_world_vertex, &gb.vertices[v].T_world_vertex, sizeof(GraphPose)) == 0);
  }
  CHECK(a.stats().nodes == b.stats().nodes);
  // And the right matches win: every decision with a right alternative takes it (index 0).
  const std::vector<std::int64_t> choices = a.Choices();
  for (int k = 0; k < 12; ++k) {
    INFO("decision " << k);
    CHECK(choices[k] == (k % 3 != 1 ? 0 : kNullChoice));
  }
}

TEST_CASE("bad decisions are errors that name the decision") {
  std::vector<GraphPose> truth;
  const PoseGraph base = MakeSquareLoop(18, &truth);
  DataAssociationTree tree = MakeTree(base, DataAssociationParams{});
  AssociationDecision outside;
  outside.alternatives = {Loop(truth, 0, 16, 0.0, 0.0)};
  outside.alternatives[0].edges[0].to = 99;
  Status status = tree.AddDecision(outside);
  REQUIRE(status);
  CHECK(status->message.find("decision 0 alternative 0 edge 0") != std::string::npos);
  CHECK(status->message.find("outside") != std::string::npos);

  AssociationDecision positive;
  positive.alternatives = {Loop(truth, 0, 16, 0.0, 0.5)};
  status = tree.AddDecision(positive);
  REQUIRE(status);
  CHECK(status->message.find("match_log_prob") != std::string::npos);

  AssociationDecision self_loop;
  self_loop.alternatives = {Loop(truth, 3, 3, 0.0, 0.0)};
  status = tree.AddDecision(self_loop);
  REQUIRE(status);
  CHECK(status->message.find("self-loop") != std::string::npos);

  AssociationDecision not_pd;
  not_pd.alternatives = {Loop(truth, 0, 16, 0.0, 0.0)};
  not_pd.alternatives[0].edges[0].information(2, 2) = -1.0;
  REQUIRE(tree.AddDecision(not_pd));
  CHECK(tree.stats().decisions == 0);  // rejected decisions do not enter the tree

  DataAssociationParams params;
  params.null_log_prob = 1.0;
  CHECK_FALSE(DataAssociationTree::Create(base, params).ok());
  DataAssociationParams gate;
  gate.gate_scale = 1.5;
  CHECK_FALSE(DataAssociationTree::Create(base, gate).ok());
}

// The optimal chi2 of base + edge minus the base's optimum (a full, converged solve).
double SolvedRise(const PoseGraph& base, const GraphEdge& edge) {
  OptimizerParams converged;
  converged.iterations_max = 200;
  Outcome<OptimizeResult> before = OptimizePoseGraph(base, converged);
  REQUIRE(before.ok());
  PoseGraph with = before.value().graph;
  with.edges.push_back(edge);
  Outcome<OptimizeResult> after = OptimizePoseGraph(with, converged);
  REQUIRE(after.ok());
  return after.value().chi2_final - before.value().chi2_final;
}

TEST_CASE("the gate's bound is below the solved chi2 rise, and tight on a chain") {
  std::vector<GraphPose> truth;
  PoseGraph base = MakeSquareLoop(18, &truth);
  const bool with_loop = GENERATE(false, true);  // a chain, or a chain with a true loop 0 -> 16
  INFO("with a loop " << with_loop);
  if (with_loop) base.edges.push_back(Loop(truth, 0, 16, 0.0, 0.0).edges[0]);
  Outcome<OptimizeResult> optimum = OptimizePoseGraph(base, OptimizerParams{});
  REQUIRE(optimum.ok());
  for (const double shift_m : {0.05, 0.3, 1.0, 3.0}) {
    for (const int old_pose : {1, 5}) {
      INFO("shift " << shift_m << " m, old pose " << old_pose);
      const GraphEdge edge = Loop(truth, old_pose, 17, shift_m, 0.0).edges[0];
      const double bound = GateChi2LowerBound(optimum.value().graph, edge);
      const double rise = SolvedRise(base, edge);
      CHECK(bound > 0.0);
      // Linearised: the nonlinear rise can lie a little below (3 % at 3 m here); the
      // default gate_scale of 0.5 leaves a factor 2.
      CHECK(bound <= 1.05 * rise + 1e-9);
      CHECK(DataAssociationParams{}.gate_scale * bound <= rise);
      // A chain's one path is the whole graph: the bound is the linear model's rise.
      if (!with_loop && shift_m <= 0.3) CHECK(bound >= 0.9 * rise);
    }
  }
  // No path: no bound.
  PoseGraph apart = optimum.value().graph;
  apart.edges.erase(apart.edges.begin() + 7);  // cuts the chain between 7 and 8
  if (with_loop) apart.edges.pop_back();
  CHECK(GateChi2LowerBound(apart, Loop(truth, 1, 17, 3.0, 0.0).edges[0]) == 0.0);
}

TEST_CASE("the gate rejects a loop far from the map without a solve") {
  std::vector<GraphPose> truth;
  const PoseGraph base = MakeSquareLoop(18, &truth);
  AssociationDecision far;
  far.alternatives = {Loop(truth, 0, 16, 8.0, 0.0)};
  AssociationDecision good;
  good.alternatives = {Loop(truth, 1, 17, 0.0, 0.0)};
  const auto run = [&](double gate_scale) {
    DataAssociationParams params;
    params.gate_scale = gate_scale;
    DataAssociationTree tree = MakeTree(base, params);
    REQUIRE_FALSE(tree.AddDecision(far));
    REQUIRE_FALSE(tree.AddDecision(good));
    return tree;
  };
  const DataAssociationTree gated = run(0.5);
  const DataAssociationTree ungated = run(0.0);
  const std::vector<std::int64_t> expected{kNullChoice, 0};
  CHECK(gated.Choices() == expected);
  CHECK(ungated.Choices() == expected);
  CHECK(gated.stats().gated == 1);
  CHECK(ungated.stats().gated == 0);
  CHECK(gated.stats().solves < ungated.stats().solves);
  CHECK(gated.stats().solves == 1);  // the root only: the good loop is certain by its chi2
}

// A false group that the window commits before the loops contradicting it arrive (the
// Manhattan + 1000 grouped failure, in small). Four laps of the square (64 poses, exact
// odometry). Decisions, in the order of their later vertex:
//   0-2:  poses 16, 17, 18 against 0, 1, 2, each aliased by shift_m (a locally grouped run
//         of false matches, cheap while lap 2 is odometry only);
//   3-6:  poses 19-22 against 9-12 shifted by 10 m (far off: the null, so the false group
//         is more than backtrack_window decisions old before any contradiction);
//   7-:   right matches, pose k + 16 against k, for poses 23..63: they contradict the group.
struct FalseGroupCase {
  PoseGraph base;
  std::vector<AssociationDecision> decisions;
  std::vector<int> is_true;  // per decision: 1 right match, 0 false, -1 far off (null)

  // A decision with one alternative (and "no constraint"), labelled.
  void Add(AssociationAlternative alternative, int label) {
    AssociationDecision decision;
    decision.alternatives.push_back(std::move(alternative));
    decisions.push_back(std::move(decision));
    is_true.push_back(label);
  }
};

FalseGroupCase MakeFalseGroupCase(double shift_m) {
  FalseGroupCase c;
  std::vector<GraphPose> truth;
  c.base = MakeSquareLoop(64, &truth);
  const auto add = [&c](AssociationAlternative alternative, int is_true) { c.Add(std::move(alternative), is_true); };
  for (int k = 0; k < 3; ++k) add(Loop(truth, k, 16 + k, shift_m, 0.0), 0);
  for (int k = 0; k < 4; ++k) add(Loop(truth, 9 + k, 19 + k, 10.0, 0.0), -1);
  for (int v = 23; v < 64; ++v) {
    for (int back = 16; back <= v; back += 16) add(Loop(truth, v - back, v, 0.0, 0.0), 1);
  }
  return c;
}

struct FalseGroupRun {
  std::vector<std::int64_t> after_group;  // the choices right after decision 2
  std::vector<std::int64_t> choices;      // at the end
  double log_likelihood = 0.0;
  double chi2 = 0.0;
  DataAssociationStats stats;
};

FalseGroupRun RunFalseGroup(const FalseGroupCase& c, const DataAssociationParams& params) {
  DataAssociationTree tree = MakeTree(c.base, params);
  FalseGroupRun run;
  for (std::size_t d = 0; d < c.decisions.size(); ++d) {
    REQUIRE_FALSE(tree.AddDecision(c.decisions[d]));
    if (d == 2) run.after_group = tree.Choices();
  }
  run.choices = tree.Choices();
  run.log_likelihood = tree.LogLikelihood();
  run.chi2 = tree.Chi2();
  run.stats = tree.stats();
  return run;
}

// Accepted decisions of each kind: false (is_true 0) and right (is_true 1).
std::pair<int, int> Accepted(const FalseGroupCase& c, const std::vector<std::int64_t>& choices) {
  int wrong = 0, right = 0;
  for (std::size_t d = 0; d < choices.size(); ++d) {
    if (choices[d] == kNullChoice) continue;
    (c.is_true[d] == 1 ? right : wrong) += 1;
  }
  return {wrong, right};
}

TEST_CASE("a committed false group is revised when the loops that contradict it arrive") {
  const double shift_m = GENERATE(0.5, 0.6);
  INFO("shift " << shift_m << " m");
  const FalseGroupCase c = MakeFalseGroupCase(shift_m);
  const int right_matches = static_cast<int>(std::count(c.is_true.begin(), c.is_true.end(), 1));
  DataAssociationParams off;
  off.revision_chi2 = 0.0;  // step 4 disabled: the search as before
  const FalseGroupRun before = RunFalseGroup(c, off);
  const FalseGroupRun after = RunFalseGroup(c, DataAssociationParams{});
  // The construction: the group is accepted when it arrives (cheap against lap 2's
  // odometry), and without step 4 it stays, committed by the window.
  const std::vector<std::int64_t> group_accepted{0, 0, 0};
  REQUIRE(before.after_group == group_accepted);
  REQUIRE(after.after_group == group_accepted);
  CHECK(Accepted(c, before.choices).first == 3);
  CHECK(before.stats.revisions == 0);
  CHECK(before.chi2 > 3.0 * 11.345 * 0.5);
  // With step 4 the group goes once the right matches make it expensive, and they all stay.
  CHECK(Accepted(c, after.choices) == std::make_pair(0, right_matches));
  CHECK(after.stats.revisions >= 1);
  CHECK(after.stats.decisions_revised >= 3);
  CHECK(after.chi2 < 1e-6);  // exact odometry and right matches only
  CHECK(after.log_likelihood > before.log_likelihood);
  // Budgeted: no more candidates solved than one per decision.
  CHECK(after.stats.revisions_tried <= after.stats.decisions);
  // No candidate solves, no revision.
  DataAssociationParams no_solves;
  no_solves.revision_solves_per_decision = 0;
  CHECK(RunFalseGroup(c, no_solves).choices == before.choices);
}

TEST_CASE("a false group that pushed the right matches out is swapped for them") {
  // 1 m and more: the right matches that contradict the group are rejected when they arrive
  // (so the group's own chi2 stays low and step 4 (a) has nothing to see); step 4 (b)
  // accepts a rejected cluster of them, finds the group expensive there and drops it.
  const double shift_m = GENERATE(1.0, 2.0);
  INFO("shift " << shift_m << " m");
  const FalseGroupCase c = MakeFalseGroupCase(shift_m);
  const int right_matches = static_cast<int>(std::count(c.is_true.begin(), c.is_true.end(), 1));
  DataAssociationParams off;
  off.revision_chi2 = 0.0;
  off.readmit = false;
  const FalseGroupRun before = RunFalseGroup(c, off);
  REQUIRE(before.after_group == std::vector<std::int64_t>{0, 0, 0});
  CHECK(Accepted(c, before.choices).first == 3);
  CHECK(Accepted(c, before.choices).second < right_matches);  // the construction: some were pushed out
  const FalseGroupRun after = RunFalseGroup(c, DataAssociationParams{});
  CHECK(Accepted(c, after.choices) == std::make_pair(0, right_matches));
  CHECK(after.stats.revisions >= 1);
  CHECK(after.stats.decisions_revised >= 3);
  CHECK(after.chi2 < 1e-6);
  CHECK(after.log_likelihood > before.log_likelihood);
}

TEST_CASE("a false group cheaper than its nulls stays, unless the information is calibrated") {
  // 0.3 m: the right matches raise chi2 by less than the three nulls' penalty (2 x 5.67
  // each), so with the file's information the leaf with the group has the higher L and
  // step 4 must not remove it.
  const FalseGroupCase c = MakeFalseGroupCase(0.3);
  DataAssociationParams uncalibrated;
  uncalibrated.information_scale_max = 1.0;
  const FalseGroupRun kept = RunFalseGroup(c, uncalibrated);
  CHECK(Accepted(c, kept.choices).first == 3);
  CHECK(kept.stats.revisions == 0);
  CHECK(kept.stats.information_scale == 1.0);
  CHECK(kept.chi2 < 3.0 * 11.345);
  // The odometry and the right matches are exact, so their a posteriori variance factor is
  // ~0: the calibration goes to its cap (4), every chi2 weighs 4 times more, and the group
  // is now worth removing.
  DataAssociationParams calibrated;
  calibrated.calibration_redundancy_min = 30;  // the case has 89 right matches: 267 at most
  const FalseGroupRun removed = RunFalseGroup(c, calibrated);
  CHECK(removed.stats.information_scale == calibrated.information_scale_max);
  CHECK(Accepted(c, removed.choices).first == 0);
  CHECK(Accepted(c, removed.choices).second == static_cast<int>(std::count(c.is_true.begin(), c.is_true.end(), 1)));
  // The default minimum redundancy (300) is not reached here: no calibration.
  CHECK(RunFalseGroup(c, DataAssociationParams{}).stats.information_scale == 1.0);
}

TEST_CASE("a right match the false group pushed out alone comes back once the group goes") {
  // A false pair (16, 17 against 0, 1, aliased by 0.8 / 1 m), four far-off decisions, the
  // right match 18 against 2 -- rejected: it contradicts the pair across one odometry step,
  // and it is a lone match, no cluster for step 4 (b) -- four more far-off decisions, then
  // the right matches of the other laps. Step 4 drops the pair; step 5 re-admits 18 -> 2.
  const double shift_m = GENERATE(0.8, 1.0);
  INFO("shift " << shift_m << " m");
  FalseGroupCase c;
  std::vector<GraphPose> truth;
  c.base = MakeSquareLoop(64, &truth);
  const auto add = [&c](AssociationAlternative alternative, int is_true) { c.Add(std::move(alternative), is_true); };
  add(Loop(truth, 0, 16, shift_m, 0.0), 0);
  add(Loop(truth, 1, 17, shift_m, 0.0), 0);
  for (int k = 0; k < 4; ++k) add(Loop(truth, 5 + k, 17, 10.0, 0.0), -1);
  add(Loop(truth, 2, 18, 0.0, 0.0), 1);  // decision 6
  for (int k = 0; k < 4; ++k) add(Loop(truth, 9 + k, 19 + k, 10.0, 0.0), -1);
  for (int v = 23; v < 64; ++v) {
    for (int back = 16; back <= v; back += 16) add(Loop(truth, v - back, v, 0.0, 0.0), 1);
  }
  const int right_matches = static_cast<int>(std::count(c.is_true.begin(), c.is_true.end(), 1));
  const auto run = [&c](bool readmit) {
    DataAssociationParams params;
    params.readmit = readmit;
    DataAssociationTree tree = MakeTree(c.base, params);
    std::vector<std::int64_t> early;
    for (std::size_t d = 0; d < c.decisions.size(); ++d) {
      REQUIRE_FALSE(tree.AddDecision(c.decisions[d]));
      if (d == 6) early = tree.Choices();
    }
    return std::make_pair(early, std::move(tree));
  };
  auto [early, with] = run(true);
  // The construction: the pair is in and 18 -> 2 is out after decision 6.
  REQUIRE(early == std::vector<std::int64_t>{0, 0, kNullChoice, kNullChoice, kNullChoice, kNullChoice, kNullChoice});
  CHECK(Accepted(c, with.Choices()) == std::make_pair(0, right_matches));
  CHECK(with.Choices()[6] == 0);
  CHECK(with.stats().readmissions >= 1);
  CHECK(with.Chi2() < 1e-6);
  auto [early_without, without] = run(false);
  CHECK(Accepted(c, without.Choices()).first == 0);       // step 4 still drops the pair
  CHECK(without.Choices()[6] == kNullChoice);             // but 18 -> 2 stays out
  CHECK(without.stats().readmissions == 0);
  CHECK(with.LogLikelihood() > without.LogLikelihood());
}

}  // namespace
}  // namespace adit::slam

namespace adit::slam {
namespace {

// The wide match model (DataAssociationParams::wide_*, LoopDecision). Exact odometry,
// stiff (1 cm, 0.002 rad per 1 m step), so a loop's chi2 rise is mostly its own error
// against its own information (0.1 m, 0.05 rad).
PoseGraph MakeStiffSquare(int count, std::vector<GraphPose>* truth) {
  PoseGraph base = MakeSquareLoop(count, truth);
  for (GraphEdge& edge : base.edges) edge.information = Information(0.01, 0.002);
  return base;
}

// One tree per decision: the base and a single loop 0 -> 16 off by shift_m.
std::int64_t ChoiceFor(const PoseGraph& base, const GraphEdge& loop, const DataAssociationParams& params) {
  DataAssociationTree tree = MakeTree(base, params);
  REQUIRE_FALSE(tree.AddDecision(LoopDecision(loop, params)));
  REQUIRE(tree.Choices().size() == 1);
  return tree.Choices()[0];
}

TEST_CASE("LoopDecision: one alternative without the wide model, the two components with it") {
  std::vector<GraphPose> truth;
  MakeSquareLoop(18, &truth);
  const GraphEdge loop = Loop(truth, 0, 16, 0.0, 0.0).edges[0];
  DataAssociationParams params;
  const AssociationDecision plain = LoopDecision(loop, params);
  REQUIRE(plain.alternatives.size() == 1);
  CHECK(plain.alternatives[0].match_log_prob == 0.0);
  CHECK(plain.alternatives[0].edges[0].information == loop.information);
  params.wide_information_divisor = 7.0;
  params.wide_weight = 0.3;
  const AssociationDecision wide = LoopDecision(loop, params);
  REQUIRE(wide.alternatives.size() == 2);
  CHECK(wide.alternatives[0].match_log_prob == Approx(std::log(0.7)));
  CHECK(wide.alternatives[0].edges[0].information == loop.information);
  CHECK(wide.alternatives[1].match_log_prob == Approx(std::log(0.3) - 1.5 * std::log(7.0)));
  CHECK(wide.alternatives[1].edges[0].information.isApprox(loop.information / 7.0));
  std::string why;
  params.wide_information_divisor = 0.5;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "wide_information_divisor must be finite and >= 1");
  params.wide_information_divisor = 7.0;
  params.wide_weight = 1.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why == "wide_weight must be in (0, 1)");
}

TEST_CASE("the wide match model keeps a true loop with a too optimistic covariance, not a false one") {
  std::vector<GraphPose> truth;
  const PoseGraph base = MakeStiffSquare(18, &truth);
  // A true loop 0.4 m off (4 sigma of its claimed 0.1 m: its covariance is too optimistic),
  // a close one (0.05 m) and a false one (2 m, an aliased place).
  const GraphEdge optimistic = Loop(truth, 0, 16, 0.4, 0.0).edges[0];
  const GraphEdge close = Loop(truth, 0, 16, 0.05, 0.0).edges[0];
  const GraphEdge aliased = Loop(truth, 0, 16, 2.0, 0.0).edges[0];
  // The optimistic loop's chi2 rise lies between the edge's acceptance (2 x 5.6725 = 11.345)
  // and the wide model's (7 x (11.345 - 3 ln 7 + 2 ln 0.3) = 21.7): the case the model is for.
  const double rise = SolvedRise(base, optimistic);
  CHECK(rise > 11.345);
  CHECK(rise < 21.7);
  CHECK(SolvedRise(base, aliased) > 10.0 * 21.7);
  DataAssociationParams narrow;
  DataAssociationParams wide;
  wide.wide_information_divisor = 7.0;
  wide.wide_weight = 0.3;
  CHECK(ChoiceFor(base, optimistic, narrow) == kNullChoice);  // rejected without the wide model
  CHECK(ChoiceFor(base, optimistic, wide) == 1);              // accepted, by its wide component
  CHECK(ChoiceFor(base, close, narrow) == 0);
  CHECK(ChoiceFor(base, close, wide) == 0);                   // a close loop keeps its own information
  CHECK(ChoiceFor(base, aliased, narrow) == kNullChoice);
  CHECK(ChoiceFor(base, aliased, wide) == kNullChoice);       // the false loop is still rejected
}

}  // namespace
}  // namespace adit::slam
