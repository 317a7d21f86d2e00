#include "slam/data_association_tree.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/LU>  // 3x3 inverse

#include "base/check.h"
#include "base/pose2.h"

namespace adit::slam {
namespace {

bool Finite(const GraphPose& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad); }

// Why an edge cannot be a constraint of a graph with `vertices` vertices; empty when it can.
std::string EdgeProblem(const GraphEdge& edge, std::int64_t vertices) {
  if (edge.from < 0 || edge.from >= vertices || edge.to < 0 || edge.to >= vertices) {
    return "names a vertex outside the base graph (" + std::to_string(edge.from) + " -> " +
           std::to_string(edge.to) + ", " + std::to_string(vertices) + " vertices)";
  }
  if (edge.from == edge.to) return "is a self-loop (carries no relative information)";
  if (!Finite(edge.T_a_b) || !edge.information.allFinite()) return "has a non-finite number";
  if (!edge.information.isApprox(edge.information.transpose(), 1e-9)) return "has a non-symmetric information";
  if (Eigen::LLT<Matrix3>(edge.information).info() != Eigen::Success) {
    return "has an information matrix that is not positive definite";
  }
  return "";
}

}  // namespace

double GateChi2LowerBound(const PoseGraph& graph, const GraphEdge& edge) {
  const auto n = static_cast<std::int64_t>(graph.vertices.size());
  ADIT_CHECK(edge.from >= 0 && edge.from < n && edge.to >= 0 && edge.to < n);
  std::vector<std::vector<std::int64_t>> incident(static_cast<std::size_t>(n));  // edge indices, in order
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    incident[graph.edges[i].from].push_back(static_cast<std::int64_t>(i));
    incident[graph.edges[i].to].push_back(static_cast<std::int64_t>(i));
  }
  const auto pose = [&graph](std::int64_t v) -> const GraphPose& { return graph.vertices[v].T_world_vertex; };
  // Dijkstra from edge.from on trace(P); ties by vertex index (the queue's pair order).
  std::vector<Matrix3> covariance(static_cast<std::size_t>(n), Matrix3::Zero());
  std::vector<double> cost(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<bool> settled(static_cast<std::size_t>(n), false);
  using Entry = std::pair<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  cost[edge.from] = 0.0;
  queue.emplace(0.0, edge.from);
  while (!queue.empty()) {
    const std::int64_t u = queue.top().second;
    queue.pop();
    if (settled[u]) continue;
    settled[u] = true;
    if (u == edge.to) break;
    for (const std::int64_t i : incident[u]) {
      const GraphEdge& e = graph.edges[i];
      const std::int64_t w = e.from == u ? e.to : e.from;
      if (settled[w] || w == u) continue;
      // Linearised: 0 = J_from d_from + J_to d_to + noise, noise ~ N(0, Omega^-1); solve
      // for w's deviation given u's.
      EdgeJacobians jacobians;
      EdgeResidual(pose(e.from), pose(e.to), e, &jacobians);
      const Matrix3& J_u = e.from == u ? jacobians.J_residual_pose_a : jacobians.J_residual_pose_b;
      const Matrix3& J_w = e.from == u ? jacobians.J_residual_pose_b : jacobians.J_residual_pose_a;
      const Matrix3 J_w_inverse = J_w.inverse();
      const Matrix3 inner = J_u * covariance[u] * J_u.transpose() + e.information.inverse();
      const Matrix3 P_w = J_w_inverse * inner * J_w_inverse.transpose();
      const double trace = P_w.trace();
      if (!(trace < cost[w])) continue;
      cost[w] = trace;
      covariance[w] = 0.5 * (P_w + P_w.transpose());
      queue.emplace(trace, w);
    }
  }
  if (!settled[edge.to]) return 0.0;
  EdgeJacobians jacobians;
  const Vector3 residual = EdgeResidual(pose(edge.from), pose(edge.to), edge, &jacobians);
  const Matrix3& J_b = jacobians.J_residual_pose_b;
  const Matrix3 innovation = J_b * covariance[edge.to] * J_b.transpose() + edge.information.inverse();
  const Eigen::LDLT<Matrix3> ldlt(innovation);
  if (ldlt.info() != Eigen::Success) return 0.0;
  const double bound = residual.dot(ldlt.solve(residual));
  return std::isfinite(bound) && bound > 0.0 ? bound : 0.0;
}

OptimizerParams DataAssociationParams::WarmOptimizerParams() {
  OptimizerParams params;
  params.iterations_max = 10;
  // Converged when a step gains under 1e-4 of chi2: ~0.6 on Manhattan's 6e3, well below the
  // 11.3 of the null test; each solve starts at the parent's optimum, so 2-4 steps suffice.
  params.chi2_relative_decrease_min = 1e-4;
  params.step_relative_min = 1e-9;
  return params;
}

bool DataAssociationParams::IsValid(std::string* why) const {
  const auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(null_log_prob <= 0.0) || !std::isfinite(null_log_prob)) return fail("null_log_prob must be finite and <= 0");
  if (backtrack_window < 0) return fail("backtrack_window must be >= 0");
  if (expansions_per_decision_max < 0) return fail("expansions_per_decision_max must be >= 0");
  if (expansions_max < 0) return fail("expansions_max must be >= 0");
  if (lm_iterations_max < 0) return fail("lm_iterations_max must be >= 0");
  if (!(lazy_solve_chi2 >= 0.0) || !std::isfinite(lazy_solve_chi2)) return fail("lazy_solve_chi2 must be finite and >= 0");
  if (!(gate_scale >= 0.0 && gate_scale <= 1.0)) return fail("gate_scale must be in [0, 1]");
  if (!(revision_chi2 >= 0.0) || !std::isfinite(revision_chi2)) return fail("revision_chi2 must be finite and >= 0");
  if (revision_cluster_vertices < 0) return fail("revision_cluster_vertices must be >= 0");
  if (!(information_scale_max >= 1.0) || !std::isfinite(information_scale_max)) return fail("information_scale_max must be finite and >= 1");
  if (calibration_redundancy_min < 0) return fail("calibration_redundancy_min must be >= 0");
  if (!(calibration_ratio_min >= 1.0) || !std::isfinite(calibration_ratio_min)) return fail("calibration_ratio_min must be finite and >= 1");
  if (!(readmit_margin >= 0.0) || !std::isfinite(readmit_margin)) return fail("readmit_margin must be finite and >= 0");
  if (!(revision_fraction >= 0.0) || !std::isfinite(revision_fraction)) return fail("revision_fraction must be finite and >= 0");
  if (revision_solves_per_decision < 0) return fail("revision_solves_per_decision must be >= 0");
  if (revision_iterations < 1) return fail("revision_iterations must be >= 1");
  if (!(wide_information_divisor >= 1.0) || !std::isfinite(wide_information_divisor)) {
    return fail("wide_information_divisor must be finite and >= 1");
  }
  if (!(wide_weight > 0.0 && wide_weight < 1.0)) return fail("wide_weight must be in (0, 1)");
  std::string optimizer_why;
  if (!optimizer.IsValid(&optimizer_why)) {
    if (why != nullptr) *why = "optimizer: " + optimizer_why;
    return false;
  }
  return true;
}

AssociationDecision LoopDecision(const GraphEdge& edge, const DataAssociationParams& params) {
  AssociationDecision decision;
  const double c = params.wide_information_divisor, w = params.wide_weight;
  if (!(c > 1.0)) {
    decision.alternatives.push_back(AssociationAlternative{{edge}, 0.0});
    return decision;
  }
  decision.alternatives.push_back(AssociationAlternative{{edge}, std::log(1.0 - w)});
  GraphEdge wide = edge;
  wide.information /= c;
  decision.alternatives.push_back(AssociationAlternative{{wide}, std::log(w) - 1.5 * std::log(c)});
  return decision;
}

DataAssociationTree::DataAssociationTree(PoseGraph base, const DataAssociationParams& params)
    : base_(std::move(base)), params_(params) {}

namespace {

// Per vertex v > 0, its one base edge to an earlier vertex, when the base is such a tree
// (an odometry chain); else empty (no growing-map mode).
std::vector<std::int64_t> OdometryTreeParents(const PoseGraph& base) {
  const auto n = static_cast<std::int64_t>(base.vertices.size());
  if (static_cast<std::int64_t>(base.edges.size()) != n - 1) return {};
  std::vector<std::int64_t> parent(static_cast<std::size_t>(n), -1);
  for (const GraphEdge& edge : base.edges) {
    const std::int64_t later = std::max(edge.from, edge.to);
    const std::int64_t earlier = std::min(edge.from, edge.to);
    if (earlier == later || parent[later] >= 0) return {};
    parent[later] = earlier;
  }
  for (std::int64_t v = 1; v < n; ++v) {
    if (parent[v] < 0) return {};
  }
  return parent;
}

}  // namespace

Outcome<DataAssociationTree> DataAssociationTree::Create(const PoseGraph& base, const DataAssociationParams& params) {
  std::string why;
  if (!params.IsValid(&why)) return Error{"data association params: " + why};
  Outcome<OptimizeResult> root = OptimizePoseGraph(base, OptimizerParams{});
  if (!root.ok()) return Error{"data association base graph: " + root.error().message};
  DataAssociationTree tree(root.value().graph, params);
  tree.tree_parent_ = OdometryTreeParents(base);
  Node node;
  node.active = tree.tree_parent_.empty() ? static_cast<std::int64_t>(base.vertices.size()) : 1;
  node.chi2 = tree.tree_parent_.empty() ? root.value().chi2_final : 0.0;
  node.log_likelihood = -0.5 * node.chi2;
  for (std::int64_t v = 0; v < node.active; ++v) node.poses.push_back(root.value().graph.vertices[v].T_world_vertex);
  tree.nodes_.push_back(std::move(node));
  tree.stats_.nodes = 1;
  tree.stats_.solves = 1;
  tree.stats_.lm_iterations = root.value().iterations;
  return tree;
}

bool DataAssociationTree::BudgetLeft() const {
  return stats_.expansions < params_.expansions_max && stats_.lm_iterations < params_.lm_iterations_max;
}

// Vertices needed by decision k: up to the highest one it names (the whole graph without
// the growing-map mode).
std::int64_t DataAssociationTree::Required(std::int64_t decision) const {
  if (tree_parent_.empty()) return static_cast<std::int64_t>(base_.vertices.size());
  std::int64_t required = 2;
  for (const AssociationAlternative& alternative : decisions_[decision].alternatives) {
    for (const GraphEdge& edge : alternative.edges) required = std::max(required, std::max(edge.from, edge.to) + 1);
  }
  return required;
}

// Places vertices poses->size() .. active-1 after their odometry parents, with the base
// optimum's relative poses: their base edges then have zero residual.
void DataAssociationTree::Extend(std::vector<GraphPose>* poses, std::int64_t active) const {
  for (auto v = static_cast<std::int64_t>(poses->size()); v < active; ++v) {
    const std::int64_t u = tree_parent_[v];
    const Pose2 T_u_v = Between(FromGraph(base_.vertices[u].T_world_vertex), FromGraph(base_.vertices[v].T_world_vertex));
    const Pose2 T_world_v = FromGraph((*poses)[u]) * T_u_v;
    poses->push_back(GraphPose{T_world_v.x_m, T_world_v.y_m, T_world_v.yaw_rad});
  }
}

// Vertices 0..active-1 at `poses`, their base edges, and the edges chosen on the path from
// the root to `chain`.
PoseGraph DataAssociationTree::GraphOf(std::int64_t chain, std::int64_t active,
                                       const std::vector<GraphPose>& poses) const {
  std::vector<std::pair<std::int64_t, std::int64_t>> choices;  // (decision, choice), leaf first
  for (std::int64_t n = chain; nodes_[n].parent >= 0; n = nodes_[n].parent) {
    if (nodes_[n].choice != kNullChoice) choices.emplace_back(nodes_[n].depth - 1, nodes_[n].choice);
  }
  ADIT_CHECK(static_cast<std::int64_t>(poses.size()) == active);
  PoseGraph graph;
  graph.has_initial_poses = true;
  for (std::int64_t v = 0; v < active; ++v) graph.vertices.push_back(GraphVertex{base_.vertices[v].id, poses[v]});
  for (const GraphEdge& edge : base_.edges) {
    if (edge.from < active && edge.to < active) graph.edges.push_back(edge);
  }
  for (auto it = choices.rbegin(); it != choices.rend(); ++it) {  // decision order: root to leaf
    const AssociationAlternative& alternative = decisions_[it->first].alternatives[it->second];
    graph.edges.insert(graph.edges.end(), alternative.edges.begin(), alternative.edges.end());
  }
  return graph;
}

// Warm LM from `poses` on the graph of the path to `chain` plus `extra` (may be null);
// returns the chi2 at the result (infinity when CHOLMOD cannot factorise the system even
// damped: an impossible child, not a crash) and leaves the poses in `poses`.
double DataAssociationTree::Solve(std::int64_t chain, const AssociationAlternative* extra,
                                  std::vector<GraphPose>* poses) {
  return Solve(chain, extra, poses, params_.optimizer);
}

double DataAssociationTree::Solve(std::int64_t chain, const AssociationAlternative* extra,
                                  std::vector<GraphPose>* poses, const OptimizerParams& optimizer) {
  PoseGraph graph = GraphOf(chain, static_cast<std::int64_t>(poses->size()), *poses);
  if (extra != nullptr) graph.edges.insert(graph.edges.end(), extra->edges.begin(), extra->edges.end());
  Outcome<OptimizeResult> solved = OptimizePoseGraph(graph, optimizer);
  ++stats_.solves;
  if (!solved.ok()) return std::numeric_limits<double>::infinity();
  stats_.lm_iterations += solved.value().iterations;
  for (std::size_t v = 0; v < poses->size(); ++v) (*poses)[v] = solved.value().graph.vertices[v].T_world_vertex;
  return solved.value().chi2_final;
}

// The children of `parent` (null first, then the alternatives in order), evaluated lazily.
// An alternative's chi2 at the parent's poses, chi2_e, bounds its optimum from above
// (the optimum is no worse than the start), so its L lies in
// [L_parent - chi2_e / 2 + log_prob, L_parent + log_prob]. When one child's lower bound
// beats every other child's upper bound the choice is certain without a solve: that child
// keeps the parent's poses and its exact chi2 there (a lower bound on its L), as long as
// the chi2 left unsolved on the path stays within lazy_solve_chi2; the other alternatives
// carry their upper bound and are solved only if the search comes back to them. Otherwise
// every alternative is solved (warm LM from the parent's optimum).
std::vector<std::int64_t> DataAssociationTree::EvaluateChildren(std::int64_t parent) {
  const std::int64_t decision = nodes_[parent].depth;
  const std::vector<AssociationAlternative>& alternatives = decisions_[decision].alternatives;
  const std::int64_t active = std::max(nodes_[parent].active, Required(decision));
  std::vector<GraphPose> start = nodes_[parent].poses;
  Extend(&start, active);  // zero chi2 on the new odometry edges: the parent's chi2 holds
  PoseGraph at_start;      // only the vertices, for EdgeChi2
  for (std::int64_t v = 0; v < active; ++v) at_start.vertices.push_back(GraphVertex{v, start[v]});
  const double parent_l = nodes_[parent].log_likelihood;
  const double null_l = params_.null_log_prob / scale_;  // log-probabilities in the scaled model's units

  std::vector<double> chi2_e(alternatives.size(), 0.0);
  std::vector<double> lower, upper;  // per child: null, then alternatives
  lower.push_back(parent_l + null_l);
  upper.push_back(lower.back());
  for (std::size_t a = 0; a < alternatives.size(); ++a) {
    for (const GraphEdge& edge : alternatives[a].edges) chi2_e[a] += EdgeChi2(at_start, edge);
    lower.push_back(parent_l - 0.5 * chi2_e[a] + alternatives[a].match_log_prob / scale_);
    upper.push_back(parent_l + alternatives[a].match_log_prob / scale_);
  }
  const auto find_certain = [&lower, &upper]() {
    for (std::size_t c = 0; c < lower.size(); ++c) {
      bool beats_all = true;
      for (std::size_t o = 0; o < upper.size(); ++o) beats_all = beats_all && (o == c || lower[c] > upper[o]);
      if (beats_all) return static_cast<std::int64_t>(c);
    }
    return std::int64_t{-1};
  };
  std::int64_t certain = find_certain();
  // The gate: tighten the alternatives' upper bounds by the linearised chi2 rise, on the
  // parent's graph (only when the cheap bounds left the choice open).
  std::vector<double> gate_chi2(alternatives.size(), 0.0);
  if (certain < 0 && params_.gate_scale > 0.0) {
    const PoseGraph graph = GraphOf(parent, active, start);
    for (std::size_t a = 0; a < alternatives.size(); ++a) {
      for (const GraphEdge& edge : alternatives[a].edges) {  // a set's rise is at least each edge's
        gate_chi2[a] = std::max(gate_chi2[a], params_.gate_scale * GateChi2LowerBound(graph, edge));
      }
      gate_chi2[a] = std::min(gate_chi2[a], chi2_e[a]);  // the rise never exceeds the start's chi2
      upper[a + 1] = parent_l - 0.5 * gate_chi2[a] + alternatives[a].match_log_prob / scale_;
    }
    certain = find_certain();
    if (certain == 0) stats_.gated += static_cast<std::int64_t>(alternatives.size());
  }
  if (certain > 0 && nodes_[parent].unsolved_chi2 + chi2_e[certain - 1] > params_.lazy_solve_chi2) certain = -1;

  std::vector<std::int64_t> children;
  for (std::int64_t c = 0; c < static_cast<std::int64_t>(lower.size()); ++c) {
    Node child;
    child.parent = parent;
    child.depth = decision + 1;
    child.choice = c == 0 ? kNullChoice : c - 1;
    child.active = active;
    child.poses = start;
    child.log_prob_sum = nodes_[parent].log_prob_sum + (c == 0 ? params_.null_log_prob : alternatives[c - 1].match_log_prob);
    if (c == 0) {
      child.chi2 = nodes_[parent].chi2;
      child.unsolved_chi2 = nodes_[parent].unsolved_chi2;
    } else if (certain == c) {
      child.chi2 = nodes_[parent].chi2 + chi2_e[c - 1];
      child.unsolved_chi2 = nodes_[parent].unsolved_chi2 + chi2_e[c - 1];
      ++stats_.solves_skipped;
    } else if (certain >= 0) {
      child.chi2 = nodes_[parent].chi2 + gate_chi2[c - 1];  // the upper bound; solved if it is ever expanded
      child.needs_solve = true;
      ++stats_.solves_skipped;
    } else {
      child.chi2 = Solve(parent, &alternatives[c - 1], &child.poses);
    }
    child.log_likelihood = Likelihood(child);
    nodes_.push_back(std::move(child));
    ++stats_.nodes;
    children.push_back(static_cast<std::int64_t>(nodes_.size()) - 1);
  }
  return children;
}

// A child left with its upper bound: solve it now, from its parent's poses.
void DataAssociationTree::SolveDeferred(std::int64_t node) {
  Node& n = nodes_[node];
  n.chi2 = Solve(node, nullptr, &n.poses);
  n.unsolved_chi2 = 0.0;
  n.needs_solve = false;
  n.log_likelihood = Likelihood(n);
}

void DataAssociationTree::Retire(std::int64_t node) {
  nodes_[node].alive = false;
  std::vector<GraphPose>().swap(nodes_[node].poses);
}

// Expands `node` one decision at a time, following the best child, down to the current
// depth; its other children join the frontier. With a current leaf to beat (node is not the
// current leaf), stops -- returning -1 and leaving the branch in the frontier -- as soon as
// the branch falls to or below it (step 2) or the budget is spent.
std::int64_t DataAssociationTree::ExpandGreedy(std::int64_t node) {
  const bool is_current = node == current_;
  const auto target = static_cast<std::int64_t>(decisions_.size());
  while (nodes_[node].depth < target) {
    if (!BudgetLeft() && !is_current) {
      frontier_.push_back(node);
      return -1;
    }
    if (nodes_[node].needs_solve) {
      SolveDeferred(node);
      if (!is_current && nodes_[node].log_likelihood <= nodes_[current_].log_likelihood) {
        frontier_.push_back(node);
        return -1;
      }
    }
    ++stats_.expansions;
    const std::vector<std::int64_t> children = EvaluateChildren(node);
    std::int64_t best = children.front();  // the null, created first: wins exact ties
    for (const std::int64_t child : children) {
      if (nodes_[child].log_likelihood > nodes_[best].log_likelihood) best = child;  // ties: lower index
    }
    for (const std::int64_t child : children) {
      if (child != best) frontier_.push_back(child);
    }
    Retire(node);
    node = best;
    if (!is_current && nodes_[node].log_likelihood <= nodes_[current_].log_likelihood) {
      frontier_.push_back(node);
      return -1;
    }
  }
  if (nodes_[node].needs_solve) {  // a leaf carrying its upper bound: never switch to a bound
    SolveDeferred(node);
    if (!is_current && nodes_[node].log_likelihood <= nodes_[current_].log_likelihood) {
      frontier_.push_back(node);
      return -1;
    }
  }
  return node;
}

// The alive frontier node with the highest log-likelihood (ties: lowest index), after
// dropping those that would revise a decision outside the window; -1 when none is left.
std::int64_t DataAssociationTree::BestFrontier() {
  const auto depth = static_cast<std::int64_t>(decisions_.size());
  std::vector<std::int64_t> kept;
  kept.reserve(frontier_.size());
  for (const std::int64_t node : frontier_) {
    if (depth - nodes_[node].depth >= params_.backtrack_window) {
      Retire(node);
      ++stats_.dropped;
    } else {
      kept.push_back(node);
    }
  }
  frontier_ = std::move(kept);
  std::int64_t best = -1;
  for (const std::int64_t node : frontier_) {
    if (best < 0 || nodes_[node].log_likelihood > nodes_[best].log_likelihood ||
        (nodes_[node].log_likelihood == nodes_[best].log_likelihood && node < best)) {
      best = node;
    }
  }
  return best;
}

// Step 2 within the budget of step 3.
void DataAssociationTree::Backtrack() {
  for (std::int64_t expansions = 0; expansions < params_.expansions_per_decision_max; ++expansions) {
    const std::int64_t candidate = BestFrontier();
    if (candidate < 0 || nodes_[candidate].log_likelihood <= nodes_[current_].log_likelihood) return;
    if (!BudgetLeft()) {
      stats_.budget_exhausted = true;
      return;
    }
    frontier_.erase(std::find(frontier_.begin(), frontier_.end(), candidate));
    ++stats_.backtrack_expansions;
    const std::int64_t leaf = ExpandGreedy(candidate);
    if (leaf >= 0) {
      frontier_.push_back(current_);
      current_ = leaf;
      ++stats_.switches;
    }
  }
}

// L in the units of chi2 (the calibrated model's L divided by scale_).
double DataAssociationTree::Likelihood(const Node& node) const { return -0.5 * node.chi2 + node.log_prob_sum / scale_; }

// The a posteriori variance factor of the current leaf, chi2 / redundancy (its constraints'
// dimension minus its free poses'), once the redundancy reaches calibration_redundancy_min:
// when redundancy / chi2 is at least calibration_ratio_min, scale_ = that ratio, at most
// information_scale_max; else 1. The frontier's L follow.
void DataAssociationTree::Calibrate() {
  if (params_.information_scale_max <= 1.0 || params_.calibration_redundancy_min <= 0) return;
  const Node& leaf = nodes_[current_];
  std::int64_t constraints = 0;
  for (const GraphEdge& edge : base_.edges) constraints += edge.from < leaf.active && edge.to < leaf.active ? 1 : 0;
  for (std::int64_t n = current_; nodes_[n].parent >= 0; n = nodes_[n].parent) {
    if (nodes_[n].choice != kNullChoice) {
      constraints += static_cast<std::int64_t>(decisions_[nodes_[n].depth - 1].alternatives[nodes_[n].choice].edges.size());
    }
  }
  const std::int64_t redundancy = 3 * (constraints - (leaf.active - 1));
  if (redundancy < params_.calibration_redundancy_min) return;
  const double ratio = leaf.chi2 > 0.0 ? static_cast<double>(redundancy) / leaf.chi2 : std::numeric_limits<double>::infinity();
  const double scale = ratio >= params_.calibration_ratio_min ? std::min(ratio, params_.information_scale_max) : 1.0;
  if (scale == scale_) return;
  scale_ = scale;
  stats_.information_scale = scale_;
  nodes_[current_].log_likelihood = Likelihood(nodes_[current_]);
  for (const std::int64_t node : frontier_) nodes_[node].log_likelihood = Likelihood(nodes_[node]);
}

// The chain of a new leaf: the current leaf's path down to the first decision where
// `choices` differ from its own, then new nodes (never in the frontier) to the current depth.
// Returns the new leaf (not alive, no poses); nodes_ grows, so callers may shrink it back.
std::int64_t DataAssociationTree::Branch(const std::vector<std::int64_t>& choices) {
  const std::vector<std::int64_t> own = Choices();
  const auto depth = static_cast<std::int64_t>(own.size());
  std::int64_t first = 0;
  while (first < depth && choices[first] == own[first]) ++first;
  std::vector<std::int64_t> path(static_cast<std::size_t>(depth + 1), -1);  // node at each depth
  for (std::int64_t n = current_; n >= 0; n = nodes_[n].parent) path[nodes_[n].depth] = n;
  std::int64_t previous = path[first];
  for (std::int64_t k = first; k < depth; ++k) {
    Node node;
    node.parent = previous;
    node.depth = k + 1;
    node.choice = choices[k];
    node.active = nodes_[path[k + 1]].active;
    node.alive = false;
    nodes_.push_back(std::move(node));
    previous = static_cast<std::int64_t>(nodes_.size()) - 1;
  }
  return previous;
}

// Solves the new leaf `node` (from Branch) from `poses` with the revision's iterations and
// makes it the current leaf when its L is higher; else removes it (nodes_ back to
// nodes_before). Returns whether it switched.
bool DataAssociationTree::TrySwitch(std::int64_t node, std::vector<GraphPose> poses, double log_prob_sum,
                                    std::size_t nodes_before) {
  OptimizerParams optimizer = params_.optimizer;
  optimizer.iterations_max = params_.revision_iterations;
  const double chi2 = Solve(node, nullptr, &poses, optimizer);
  Node& leaf = nodes_[node];
  leaf.alive = true;
  leaf.poses = std::move(poses);
  leaf.chi2 = chi2;
  leaf.log_prob_sum = log_prob_sum;
  leaf.log_likelihood = Likelihood(leaf);
  if (!(leaf.log_likelihood > nodes_[current_].log_likelihood)) {
    nodes_.resize(nodes_before);  // nothing refers to the rejected chain
    return false;
  }
  ++stats_.nodes;
  frontier_.push_back(current_);
  current_ = node;
  return true;
}

// Step 4 within its budget (params.revision_*).
void DataAssociationTree::Revise() {
  if (params_.revision_chi2 <= 0.0 || params_.revision_solves_per_decision <= 0) return;
  const std::vector<std::int64_t> choices = Choices();
  const auto depth = static_cast<std::int64_t>(choices.size());
  const std::int64_t committed = depth - std::max<std::int64_t>(params_.backtrack_window, 1);  // decisions below it
  if (committed <= 0) return;
  const std::int64_t active = nodes_[current_].active;
  struct Match {
    std::int64_t decision;
    std::int64_t alternative;
    std::int64_t earlier;  // ends of its first edge
    std::int64_t later;
    double chi2;           // its edges' chi2 at the poses
  };
  // The committed decisions' matches at `poses`: the accepted ones (their choice), or the
  // rejected ones (their alternative with the lowest chi2 there).
  const auto matches_at = [&](const std::vector<std::int64_t>& chosen, const std::vector<GraphPose>& poses,
                              bool accepted) {
    PoseGraph at;  // only the vertices, for EdgeChi2
    for (std::int64_t v = 0; v < active; ++v) at.vertices.push_back(GraphVertex{v, poses[v]});
    std::vector<Match> matches;
    for (std::int64_t d = 0; d < committed; ++d) {
      if ((chosen[d] != kNullChoice) != accepted) continue;
      const std::vector<AssociationAlternative>& alternatives = decisions_[d].alternatives;
      Match best{d, -1, 0, 0, std::numeric_limits<double>::infinity()};
      for (std::size_t a = 0; a < alternatives.size(); ++a) {
        if (accepted && static_cast<std::int64_t>(a) != chosen[d]) continue;
        double chi2 = 0.0;
        for (const GraphEdge& edge : alternatives[a].edges) chi2 += EdgeChi2(at, edge);
        if (best.alternative < 0 || chi2 < best.chi2) {
          const GraphEdge& edge = alternatives[a].edges.front();
          best = Match{d, static_cast<std::int64_t>(a), std::min(edge.from, edge.to), std::max(edge.from, edge.to), chi2};
        }
      }
      if (best.alternative >= 0) matches.push_back(best);
    }
    return matches;
  };
  // The matches linked to `seed`, transitively, by both ends within the cluster radius (index
  // into `matches`, ascending).
  const std::int64_t r = params_.revision_cluster_vertices;
  const auto cluster_of = [r](const std::vector<Match>& matches, const std::vector<std::int64_t>& by_earlier,
                              std::int64_t seed) {
    std::vector<std::int64_t> cluster{seed};
    std::vector<bool> in(matches.size(), false);
    in[seed] = true;
    for (std::size_t next = 0; next < cluster.size(); ++next) {
      const Match& m = matches[cluster[next]];
      auto it = std::lower_bound(by_earlier.begin(), by_earlier.end(), m.earlier - r,
                                 [&matches](std::int64_t a, std::int64_t value) { return matches[a].earlier < value; });
      for (; it != by_earlier.end() && matches[*it].earlier <= m.earlier + r; ++it) {
        if (!in[*it] && std::llabs(matches[*it].later - m.later) <= r) {
          in[*it] = true;
          cluster.push_back(*it);
        }
      }
    }
    std::sort(cluster.begin(), cluster.end());
    return cluster;
  };
  const auto sorted_by_earlier = [](const std::vector<Match>& matches) {
    std::vector<std::int64_t> order(matches.size());
    for (std::size_t m = 0; m < matches.size(); ++m) order[m] = static_cast<std::int64_t>(m);
    std::sort(order.begin(), order.end(), [&matches](std::int64_t a, std::int64_t b) {
      return matches[a].earlier != matches[b].earlier ? matches[a].earlier < matches[b].earlier : a < b;
    });
    return order;
  };
  struct Candidate {
    double ratio;
    std::vector<std::int64_t> cluster;  // indices into the matches
    double score;
  };
  // Accepted clusters worth removing at `poses`: seeded by a match above revision_chi2,
  // scored by their chi2 against the drop their removal needs; the best ratio first.
  const auto removable = [&](const std::vector<Match>& matches, bool use_memo) {
    const std::vector<std::int64_t> by_earlier = sorted_by_earlier(matches);
    std::vector<Candidate> candidates;
    std::vector<bool> seen(matches.size(), false);
    for (std::size_t m = 0; m < matches.size(); ++m) {
      if (seen[m] || !(matches[m].chi2 > params_.revision_chi2 / scale_)) continue;
      std::vector<std::int64_t> cluster = cluster_of(matches, by_earlier, static_cast<std::int64_t>(m));
      double score = 0.0, needed = 0.0;
      for (const std::int64_t c : cluster) {
        seen[c] = true;
        score += matches[c].chi2;
        needed += 2.0 * (decisions_[matches[c].decision].alternatives[matches[c].alternative].match_log_prob -
                         params_.null_log_prob) / scale_;
      }
      if (!(score >= params_.revision_fraction * needed)) continue;
      if (use_memo) {
        const auto tried = revision_tried_.find(matches[cluster.front()].decision);
        if (tried != revision_tried_.end() && score < tried->second + params_.revision_chi2 / scale_) continue;
      }
      candidates.push_back(Candidate{needed > 0.0 ? score / needed : std::numeric_limits<double>::infinity(),
                                     std::move(cluster), score});
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.ratio > b.ratio; });
    return candidates;
  };
  const auto log_prob_of = [this](const std::vector<std::int64_t>& chosen) {
    double sum = 0.0;
    for (std::size_t d = 0; d < chosen.size(); ++d) {
      sum += chosen[d] == kNullChoice ? params_.null_log_prob : decisions_[d].alternatives[chosen[d]].match_log_prob;
    }
    return sum;
  };
  std::int64_t solved = 0;
  bool refined = false;
  const auto refine_leaf = [&]() {  // the leaf with the same iterations: a candidate must not win by its longer solve
    if (refined) return;
    refined = true;
    OptimizerParams optimizer = params_.optimizer;
    optimizer.iterations_max = params_.revision_iterations;
    Node& leaf = nodes_[current_];
    std::vector<GraphPose> poses = leaf.poses;
    const double chi2 = Solve(current_, nullptr, &poses, optimizer);
    if (chi2 < leaf.chi2) {
      leaf.poses = std::move(poses);
      leaf.chi2 = chi2;
      leaf.unsolved_chi2 = 0.0;
      leaf.log_likelihood = Likelihood(leaf);
    }
  };
  // (a) Accepted clusters the later decisions have made expensive: set them to the null.
  const std::vector<Match> accepted = matches_at(choices, nodes_[current_].poses, true);
  for (const Candidate& candidate : removable(accepted, true)) {
    if (solved >= params_.revision_solves_per_decision) return;
    if (!BudgetLeft()) {
      stats_.budget_exhausted = true;
      return;
    }
    refine_leaf();
    revision_tried_[accepted[candidate.cluster.front()].decision] = candidate.score;
    std::vector<std::int64_t> revised = choices;
    for (const std::int64_t c : candidate.cluster) revised[accepted[c].decision] = kNullChoice;
    const std::size_t nodes_before = nodes_.size();
    const std::int64_t node = Branch(revised);
    ++solved;
    ++stats_.revisions_tried;
    if (TrySwitch(node, nodes_[current_].poses, log_prob_of(revised), nodes_before)) {
      ++stats_.revisions;
      stats_.decisions_revised += static_cast<std::int64_t>(candidate.cluster.size());
      return;  // one revision per decision: the leaf's chi2 have changed
    }
  }
  // (b) Rejected clusters (at least two linked matches) that an accepted cluster may have
  // pushed out: accept them (a solve), then set to the null the accepted cluster that this
  // makes expensive, if any (a second solve); the leaf when its L is higher. A cluster is
  // tried at sizes 2, 4, 8, ...
  const std::vector<Match> rejected = matches_at(choices, nodes_[current_].poses, false);
  const std::vector<std::int64_t> rejected_by_earlier = sorted_by_earlier(rejected);
  std::vector<bool> seen(rejected.size(), false);
  for (std::size_t m = 0; m < rejected.size(); ++m) {
    if (solved >= params_.revision_solves_per_decision) return;
    if (seen[m]) continue;
    const std::vector<std::int64_t> cluster = cluster_of(rejected, rejected_by_earlier, static_cast<std::int64_t>(m));
    for (const std::int64_t c : cluster) seen[c] = true;
    if (cluster.size() < 2) continue;
    const std::int64_t key = rejected[cluster.front()].decision;
    const auto tried = swap_tried_.find(key);
    // Tried again only once it has doubled (a run of matches grows by one per decision).
    if (tried != swap_tried_.end() && 2 * tried->second > static_cast<std::int64_t>(cluster.size())) continue;
    if (!BudgetLeft()) {
      stats_.budget_exhausted = true;
      return;
    }
    swap_tried_[key] = static_cast<std::int64_t>(cluster.size());
    refine_leaf();
    ++solved;
    ++stats_.revisions_tried;
    std::vector<std::int64_t> with = choices;
    for (const std::int64_t c : cluster) with[rejected[c].decision] = rejected[c].alternative;
    // Accepted: solved to see which accepted cluster it contradicts.
    std::size_t nodes_before = nodes_.size();
    std::int64_t node = Branch(with);
    std::vector<GraphPose> poses = nodes_[current_].poses;
    OptimizerParams optimizer = params_.optimizer;
    optimizer.iterations_max = params_.revision_iterations;
    Solve(node, nullptr, &poses, optimizer);
    nodes_.resize(nodes_before);
    std::vector<std::int64_t> swapped = with;
    const std::vector<Match> accepted_there = matches_at(with, poses, true);
    std::vector<Candidate> removals = removable(accepted_there, false);
    std::int64_t removed = 0;
    for (const Candidate& removal : removals) {
      bool disjoint = true;  // never the cluster just accepted
      for (const std::int64_t c : removal.cluster) disjoint = disjoint && choices[accepted_there[c].decision] != kNullChoice;
      if (!disjoint) continue;
      for (const std::int64_t c : removal.cluster) swapped[accepted_there[c].decision] = kNullChoice;
      removed = static_cast<std::int64_t>(removal.cluster.size());
      break;
    }
    nodes_before = nodes_.size();
    node = Branch(swapped);
    if (TrySwitch(node, std::move(poses), log_prob_of(swapped), nodes_before)) {
      ++stats_.revisions;
      stats_.decisions_revised += removed;
      stats_.decisions_readmitted += static_cast<std::int64_t>(cluster.size());
      return;
    }
  }
}

// Step 5: re-admission of rejected decisions.
void DataAssociationTree::Readmit() {
  if (!params_.readmit) return;
  const std::vector<std::int64_t> choices = Choices();
  const auto depth = static_cast<std::int64_t>(choices.size());
  const Node& leaf = nodes_[current_];
  PoseGraph at_leaf;  // only the vertices, for EdgeChi2
  for (std::int64_t v = 0; v < leaf.active; ++v) at_leaf.vertices.push_back(GraphVertex{v, leaf.poses[v]});
  const double null_l = params_.null_log_prob / scale_;
  std::vector<std::int64_t> readmitted(static_cast<std::size_t>(depth), kNullChoice);
  std::int64_t count = 0;
  double chi2_added = 0.0, log_prob_change = 0.0;
  for (std::int64_t d = 0; d < depth; ++d) {
    if (choices[d] != kNullChoice) continue;
    const std::vector<AssociationAlternative>& alternatives = decisions_[d].alternatives;
    double best_gain = 0.0, best_chi2 = 0.0;
    for (std::size_t a = 0; a < alternatives.size(); ++a) {
      double chi2 = 0.0;
      for (const GraphEdge& edge : alternatives[a].edges) chi2 += EdgeChi2(at_leaf, edge);
      const double gain = -0.5 * chi2 + alternatives[a].match_log_prob / scale_ - null_l;
      if (gain > params_.readmit_margin && gain > best_gain) {
        best_gain = gain;
        best_chi2 = chi2;
        readmitted[d] = static_cast<std::int64_t>(a);
      }
    }
    if (readmitted[d] == kNullChoice) continue;
    ++count;
    chi2_added += best_chi2;
    log_prob_change += alternatives[readmitted[d]].match_log_prob - params_.null_log_prob;
  }
  if (count == 0 || !BudgetLeft()) return;
  std::vector<std::int64_t> chosen = choices;
  for (std::int64_t d = 0; d < depth; ++d) {
    if (readmitted[d] != kNullChoice) chosen[d] = readmitted[d];
  }
  const std::size_t nodes_before = nodes_.size();
  const std::int64_t previous = Branch(chosen);
  // At the leaf's poses the candidate's chi2 is exactly the leaf's plus the readmitted
  // edges' (so its L is higher by the sum of the gains); the warm re-solve only lowers it.
  std::vector<GraphPose> poses = nodes_[current_].poses;
  double chi2 = Solve(previous, nullptr, &poses);
  const double at_start = nodes_[current_].chi2 + chi2_added;
  if (!(chi2 <= at_start)) {
    poses = nodes_[current_].poses;
    chi2 = at_start;
  }
  Node& node = nodes_[previous];
  node.alive = true;
  node.poses = std::move(poses);
  node.chi2 = chi2;
  node.log_prob_sum = nodes_[current_].log_prob_sum + log_prob_change;
  node.log_likelihood = Likelihood(node);
  if (!(node.log_likelihood > nodes_[current_].log_likelihood)) {
    nodes_.resize(nodes_before);
    return;
  }
  ++stats_.nodes;
  ++stats_.readmissions;
  stats_.decisions_readmitted += count;
  frontier_.push_back(current_);
  current_ = previous;
}

Status DataAssociationTree::AddDecision(const AssociationDecision& decision) {
  const auto index = static_cast<std::int64_t>(decisions_.size());
  const auto vertices = static_cast<std::int64_t>(base_.vertices.size());
  for (std::size_t a = 0; a < decision.alternatives.size(); ++a) {
    const AssociationAlternative& alternative = decision.alternatives[a];
    const std::string where = "decision " + std::to_string(index) + " alternative " + std::to_string(a);
    if (!(alternative.match_log_prob <= 0.0) || !std::isfinite(alternative.match_log_prob)) {
      return Error{where + ": match_log_prob must be finite and <= 0"};
    }
    for (std::size_t e = 0; e < alternative.edges.size(); ++e) {
      const std::string problem = EdgeProblem(alternative.edges[e], vertices);
      if (!problem.empty()) return Error{where + " edge " + std::to_string(e) + " " + problem};
    }
  }
  decisions_.push_back(decision);
  ++stats_.decisions;
  if (!BudgetLeft()) {  // step 3: spent -- no constraint, no solve
    stats_.budget_exhausted = true;
    Node null_child = nodes_[current_];
    null_child.parent = current_;
    null_child.depth += 1;
    null_child.choice = kNullChoice;
    null_child.log_prob_sum += params_.null_log_prob;
    null_child.log_likelihood = Likelihood(null_child);
    nodes_.push_back(std::move(null_child));
    ++stats_.nodes;
    Retire(current_);
    current_ = static_cast<std::int64_t>(nodes_.size()) - 1;
    return std::nullopt;
  }
  Calibrate();                        // the information scale, from the current leaf
  current_ = ExpandGreedy(current_);  // step 1
  Backtrack();                        // step 2
  Revise();                           // step 4
  Readmit();                          // step 5
  return std::nullopt;
}

std::vector<std::int64_t> DataAssociationTree::Choices() const {
  std::vector<std::int64_t> choices(static_cast<std::size_t>(nodes_[current_].depth), kNullChoice);
  for (std::int64_t n = current_; nodes_[n].parent >= 0; n = nodes_[n].parent) {
    choices[static_cast<std::size_t>(nodes_[n].depth - 1)] = nodes_[n].choice;
  }
  return choices;
}

PoseGraph DataAssociationTree::Graph() const {
  std::vector<GraphPose> poses = nodes_[current_].poses;
  const auto all = static_cast<std::int64_t>(base_.vertices.size());
  if (!tree_parent_.empty()) Extend(&poses, all);
  return GraphOf(current_, all, poses);
}
double DataAssociationTree::LogLikelihood() const { return scale_ * nodes_[current_].log_likelihood; }
double DataAssociationTree::Chi2() const { return nodes_[current_].chi2; }

}  // namespace adit::slam
