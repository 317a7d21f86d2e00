// Evaluation (run by hand; figures in docs/data-association.md): which loop closures are
// accepted, by Dynamic Covariance Scaling (slam/robust_optimizer.h) and by the lazy
// data-association tree (slam/data_association_tree.h), on
//   manhattan: Olson's M3500 (../shared/data/posegraph/vertigo/manhattan/) with N seeded
//     false loops, the Vertigo protocol (x, y ~ N(0, 0.3 m), yaw ~ N(0, 10 deg), random or in
//     locally grouped runs of 10; the same generator as tests/bench/robust_eval.cc);
//   rrr: the RRR graphs (../shared/data/posegraph/rrr_outliers/) with real bag-of-words loop
//     closures; B25b's are labelled true or false against the GPS ground truth (matched to
//     the vertices through B25b_timestamps.txt); Bovisa and NewCollege have no usable
//     vertex-to-truth mapping, so only the counts are printed.
// For a g2o graph each loop edge is one decision with one alternative (the edge, matching
// log-probability 0) plus the null, in the order of its later vertex (when it would arrive).
// Usage: data_association_eval [--lazy|--dcs] [--random|--grouped] manhattan [SEED [COUNT...]]
//        data_association_eval [--lazy|--dcs] rrr [FILE...]   (FILE relative to rrr_outliers/)
// (--lazy / --dcs: one method only; --random / --grouped: one placement only; the tree's
// --warm-iterations=N (LM iterations per re-solve), --gate-scale=X, --window=N,
// --null-log-prob=X, --revision-chi2=X (0: no step 4), --no-readmit (no step 5),
// --information-scale-max=X (1: no calibration); --dcs-information-scale=X multiplies every
// edge's information for DCS; --dcs-information-scale-max=X is DCS's calibration cap (1: none); --diagnose (Manhattan): the accepted false loops' chi2 and the
// map without them; --true-only (B25b): only the true-labelled loops, and least squares on
// them; --labels (B25b): the GPS truth's own noise against the odometry and the labelled
// loops binned by their GPS error, with what each method accepted; --label-m=X,
// --label-deg=X: the true label's thresholds, 2 m and 20 deg by default;
// --loop-information-scale=X (rrr): every loop's information times X; --wide-loops=C,W:
// the tree's wide match model (DataAssociationParams::wide_information_divisor C and
// wide_weight W, slam::LoopDecision); --vce=N: DCS with OptimizeRobust's step 7
// (RobustParams::vce_iterations = N: the variance components of odometry and loops on its
// accepted set, DCS again with them); --vce-rounds=R its rounds (1 unless given);
// --vce-stop its stop rule at the accepted loops' variance factor 1 (session 10's),
// --vce-stop=X at X, --vce-stop=gate at VceStopVarianceFactor (none unless given).)
// Wall times are printed for information (steady clock; this is a tool, not the core).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/pose2.h"
#include "slam/data_association_tree.h"
#include "slam/pose_graph_io.h"
#include "slam/robust_optimizer.h"
#include "vertigo_outliers.h"

namespace {

using namespace adit;
using namespace adit::slam;

constexpr double kPi = 3.14159265358979323846;
const std::string kData = std::string(ADIT_SOURCE_DIR) + "/../shared/data/posegraph/";

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---- Errors ----

// RMS position error after the least-squares 2-D rigid alignment of `estimate` onto `truth`
// (pairs with has_truth[i] only): the absolute trajectory error.
double AlignedRms(const std::vector<GraphPose>& estimate, const std::vector<GraphPose>& truth,
                  const std::vector<bool>& has_truth) {
  double n = 0, ex = 0, ey = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (!has_truth[i]) continue;
    n += 1;
    ex += estimate[i].x_m;
    ey += estimate[i].y_m;
    tx += truth[i].x_m;
    ty += truth[i].y_m;
  }
  if (n == 0) return NAN;
  ex /= n, ey /= n, tx /= n, ty /= n;
  double sxx = 0, sxy = 0;  // sum of cross terms for the rotation angle
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (!has_truth[i]) continue;
    const double ax = estimate[i].x_m - ex, ay = estimate[i].y_m - ey;
    const double bx = truth[i].x_m - tx, by = truth[i].y_m - ty;
    sxx += ax * bx + ay * by;
    sxy += ax * by - ay * bx;
  }
  const double angle = std::atan2(sxy, sxx);
  const double c = std::cos(angle), s = std::sin(angle);
  double sum = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (!has_truth[i]) continue;
    const double ax = estimate[i].x_m - ex, ay = estimate[i].y_m - ey;
    const double dx = c * ax - s * ay - (truth[i].x_m - tx);
    const double dy = s * ax + c * ay - (truth[i].y_m - ty);
    sum += dx * dx + dy * dy;
  }
  return std::sqrt(sum / n);
}

std::vector<GraphPose> Poses(const PoseGraph& graph) {
  std::vector<GraphPose> poses;
  for (const GraphVertex& v : graph.vertices) poses.push_back(v.T_world_vertex);
  return poses;
}

// ---- The two methods ----

struct Verdict {
  std::vector<bool> accepted;  // per edge of the graph (odometry edges true)
  std::vector<GraphPose> poses;
  double seconds = 0.0;
  std::string note;
};

Verdict RunDcs(const PoseGraph& input, const OptimizerParams& optimizer, double information_scale,
               const RobustParams& params) {
  const auto start = std::chrono::steady_clock::now();
  Verdict verdict;
  PoseGraph graph = input;  // --dcs-information-scale: every edge's information times it
  for (GraphEdge& edge : graph.edges) edge.information *= information_scale;
  auto robust = OptimizeRobust(graph, optimizer, params);
  verdict.seconds = Seconds(start);
  if (!robust.ok()) {
    verdict.note = "failed: " + robust.error().message;
    return verdict;
  }
  verdict.accepted = robust.value().loop_accepted;
  verdict.poses = Poses(robust.value().optimized.graph);
  char calibration[96];
  std::snprintf(calibration, sizeof calibration, ", ratio %.1f, scale %.1f", robust.value().variance_factor_ratio,
                robust.value().information_scale);
  verdict.note = std::to_string(robust.value().reweightings) + " reweightings, " +
                 std::to_string(robust.value().passes) + " pass" + (robust.value().passes > 1 ? "es" : "") + calibration;
  if (params.vce_iterations > 0) {  // --vce: step 7's estimates and rounds, before the last run's note
    const RobustResult& r = robust.value();
    std::string log;
    char line[256];
    const auto rounds = static_cast<std::int64_t>(r.round_loop_weight.size());
    for (std::int64_t round = 0; round <= rounds; ++round) {
      for (const VarianceComponentIteration& v : r.vce) {
        if (v.round != round) continue;
        std::snprintf(line, sizeof line, "vce %d: loops %lld, chi2 %.1f, r %.1f, s2 %.3f; odometry chi2 %.1f, r %.1f, s2 %.3f; ",
                      static_cast<int>(v.iteration), static_cast<long long>(v.loops), v.chi2_loops, v.redundancy_loops,
                      v.s2_loops, v.chi2_odometry, v.redundancy_odometry, v.s2_odometry);
        log += line;
      }
      if (round < rounds) {
        std::snprintf(line, sizeof line, "round %d: loops x %.3f; ", static_cast<int>(round), r.round_loop_weight[round]);
        log += line;
      } else if (r.vce_stopped) {
        std::snprintf(line, sizeof line, "stop (loops' s2 >= %g); ", r.vce_stop_threshold);
        log += line;
      }
    }
    verdict.note = log + verdict.note;
  }
  return verdict;
}

// Odometry edges form the base; each loop edge is a decision, ordered by its later vertex
// (then its earlier one, then file order). A last full LM run on the accepted graph gives
// the poses.
Verdict RunLazy(const PoseGraph& graph, const DataAssociationParams& params) {
  const auto start = std::chrono::steady_clock::now();
  Verdict verdict;
  PoseGraph base = graph;
  base.edges.clear();
  std::vector<std::size_t> loops;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (IsLoopEdge(graph.edges[i])) {
      loops.push_back(i);
    } else {
      base.edges.push_back(graph.edges[i]);
    }
  }
  const auto later = [&](std::size_t i) { return std::max(graph.edges[i].from, graph.edges[i].to); };
  const auto earlier = [&](std::size_t i) { return std::min(graph.edges[i].from, graph.edges[i].to); };
  std::stable_sort(loops.begin(), loops.end(), [&](std::size_t a, std::size_t b) {
    if (later(a) != later(b)) return later(a) < later(b);
    return earlier(a) < earlier(b);
  });
  auto tree = DataAssociationTree::Create(base, params);
  if (!tree.ok()) {
    verdict.note = "failed: " + tree.error().message;
    return verdict;
  }
  for (const std::size_t i : loops) {
    // --wide-loops=C,W: the library's wide match model (params.wide_*, LoopDecision).
    if (Status status = tree.value().AddDecision(LoopDecision(graph.edges[i], params))) {
      verdict.note = "failed: " + status->message;
      return verdict;
    }
  }
  const std::vector<std::int64_t> choices = tree.value().Choices();
  verdict.accepted.assign(graph.edges.size(), true);
  for (std::size_t k = 0; k < loops.size(); ++k) verdict.accepted[loops[k]] = choices[k] != kNullChoice;
  auto polished = OptimizePoseGraph(tree.value().Graph(), OptimizerParams{});
  verdict.poses = polished.ok() ? Poses(polished.value().graph) : Poses(tree.value().Graph());
  verdict.seconds = Seconds(start);
  const DataAssociationStats& s = tree.value().stats();
  char note[320];
  std::snprintf(note, sizeof note,
                "%lld solves, %lld gated, %lld LM its, %lld backtracks, %lld switches, %lld/%lld revisions (%lld matches), %lld readmissions (%lld), scale %.1f%s",
                static_cast<long long>(s.solves), static_cast<long long>(s.gated), static_cast<long long>(s.lm_iterations),
                static_cast<long long>(s.backtrack_expansions), static_cast<long long>(s.switches),
                static_cast<long long>(s.revisions), static_cast<long long>(s.revisions_tried),
                static_cast<long long>(s.decisions_revised), static_cast<long long>(s.readmissions),
                static_cast<long long>(s.decisions_readmitted), s.information_scale, s.budget_exhausted ? ", budget exhausted" : "");
  verdict.note = note;
  return verdict;
}

// Precision and recall of accepted loops; is_true per edge (-1 unknown, 0 false, 1 true).
void Row(const std::string& graph_name, const char* method, const PoseGraph& graph, const std::vector<int>& is_true,
         const Verdict& verdict, double error_m) {
  if (verdict.accepted.empty()) {
    std::printf("| %s | %s | %s |\n", graph_name.c_str(), method, verdict.note.c_str());
    return;
  }
  long long loops = 0, accepted = 0, true_loops = 0, true_accepted = 0, false_accepted = 0;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (!IsLoopEdge(graph.edges[i])) continue;
    ++loops;
    accepted += verdict.accepted[i] ? 1 : 0;
    if (is_true[i] == 1) {
      ++true_loops;
      true_accepted += verdict.accepted[i] ? 1 : 0;
    } else if (is_true[i] == 0 && verdict.accepted[i]) {
      ++false_accepted;
    }
  }
  const bool labelled = true_loops > 0;
  char precision[32] = "-", recall[32] = "-", error[32] = "-";
  if (labelled) {
    std::snprintf(precision, sizeof precision, "%.2f %%",
                  true_accepted + false_accepted > 0 ? 100.0 * true_accepted / (true_accepted + false_accepted) : 100.0);
    std::snprintf(recall, sizeof recall, "%.2f %%", 100.0 * true_accepted / true_loops);
  }
  if (std::isfinite(error_m)) std::snprintf(error, sizeof error, "%.3f", error_m);
  std::printf("| %s | %s | %lld | %lld | %s | %s | %s | %.1f | %s |\n", graph_name.c_str(), method, loops, accepted,
              precision, recall, error, verdict.seconds, verdict.note.c_str());
  std::fflush(stdout);
}

void Header() {
  std::printf("| graph | method | loop edges | accepted | precision | recall | position error (m) | time (s) | notes |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
}

struct Options {
  DataAssociationParams tree;  // --warm-iterations=N, --gate-scale=X, --window=N override
  bool lazy = true;
  bool dcs = true;
  bool random = true;
  bool grouped = true;
  double dcs_information_scale = 1.0;  // --dcs-information-scale=X
  RobustParams robust;                 // --dcs-information-scale-max=X (1: no calibration)
  double loop_information_scale = 1.0;  // --loop-information-scale=X (rrr): every loop edge's information times X
  bool labels = false;     // --labels (rrr, B25b): the truth's noise and the labelled loops' GPS errors
  bool true_only = false;  // --true-only (rrr, B25b): keep only the loops labelled true (the labels' cap on recall)
  bool diagnose = false;  // --diagnose: the accepted false loops' chi2 and the map without them
};

// --diagnose (Manhattan): each accepted false loop's chi2 at the verdict's poses, the largest
// accepted true loops' chi2, and the chi2 / error of the accepted graph with the false loops
// removed (a full LM run from the verdict's poses).
void Diagnose(const PoseGraph& graph, const std::vector<int>& is_true, const Verdict& verdict,
              const std::vector<GraphPose>& truth, const std::vector<bool>& has_truth) {
  if (verdict.accepted.empty()) return;
  PoseGraph with = graph, without = graph;
  with.edges.clear();
  without.edges.clear();
  for (std::size_t v = 0; v < graph.vertices.size(); ++v) {
    with.vertices[v].T_world_vertex = verdict.poses[v];
    without.vertices[v].T_world_vertex = verdict.poses[v];
  }
  std::vector<std::pair<double, std::size_t>> true_chi2;
  double false_sum = 0.0;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    if (!verdict.accepted[i] && is_true[i] == 1) {
      std::fprintf(stderr, "diagnose: true loop %zu (%lld -> %lld) rejected\n", i, static_cast<long long>(graph.edges[i].from),
                   static_cast<long long>(graph.edges[i].to));
    }
    if (!verdict.accepted[i]) continue;
    with.edges.push_back(graph.edges[i]);
    const double chi2 = EdgeChi2(with, graph.edges[i]);
    if (IsLoopEdge(graph.edges[i]) && is_true[i] == 0) {
      false_sum += chi2;
      std::fprintf(stderr, "diagnose: false loop %zu (%lld -> %lld) accepted, chi2 %.3f\n", i,
                   static_cast<long long>(graph.edges[i].from), static_cast<long long>(graph.edges[i].to), chi2);
      continue;
    }
    without.edges.push_back(graph.edges[i]);
    if (IsLoopEdge(graph.edges[i])) true_chi2.emplace_back(chi2, i);
  }
  std::sort(true_chi2.rbegin(), true_chi2.rend());
  for (std::size_t k = 0; k < std::min<std::size_t>(15, true_chi2.size()); ++k) {
    const GraphEdge& e = graph.edges[true_chi2[k].second];
    std::fprintf(stderr, "diagnose: true loop %zu (%lld -> %lld) chi2 %.3f\n", true_chi2[k].second,
                 static_cast<long long>(e.from), static_cast<long long>(e.to), true_chi2[k].first);
  }
  double total = 0.0;
  for (const GraphEdge& e : with.edges) total += EdgeChi2(with, e);
  auto relaxed = OptimizePoseGraph(without, OptimizerParams{});
  if (!relaxed.ok()) return;
  std::fprintf(stderr, "diagnose: chi2 %.3f with the accepted set (false loops' share %.3f); without the false loops %.3f (%lld its), error %.3f m\n",
               total, false_sum, relaxed.value().chi2_final, static_cast<long long>(relaxed.value().iterations),
               AlignedRms(Poses(relaxed.value().graph), truth, has_truth));
}

// DCS with warm, shorter LM runs: each reweighting starts from the previous optimum.
OptimizerParams DcsOptimizer() {
  OptimizerParams optimizer;
  optimizer.iterations_max = 30;
  optimizer.chi2_relative_decrease_min = 1e-6;
  return optimizer;
}

int Manhattan(const Options& options, std::uint64_t seed, const std::vector<int>& counts) {
  const std::string dir = kData + "vertigo/manhattan/";
  auto graph = ReadPoseGraph(dir + "manhattanOlson3500.g2o");
  if (!graph.ok()) {
    std::fprintf(stderr, "%s\n", graph.error().message.c_str());
    return 2;
  }
  const std::vector<GraphPose> truth = bench::ReadVertigoTruth(dir + "manhattanOlson3500_nodes_groundTruth.dat");
  const std::vector<bool> has_truth(truth.size(), true);
  Header();
  for (const int count : counts) {
    for (const bool grouped : {false, true}) {
      if (count == 0 && grouped) continue;
      if (count > 0 && !(grouped ? options.grouped : options.random)) continue;
      const PoseGraph spoilt = bench::AddVertigoOutliers(graph.value(), count, grouped, seed);
      std::vector<int> is_true(spoilt.edges.size(), 0);
      for (std::size_t i = 0; i < graph.value().edges.size(); ++i) is_true[i] = 1;
      const std::string name =
          "manhattan " + std::to_string(count) + (count == 0 ? "" : grouped ? " grouped" : " random");
      if (options.lazy) {
        const Verdict lazy = RunLazy(spoilt, options.tree);
        Row(name, "lazy tree", spoilt, is_true, lazy, lazy.poses.empty() ? NAN : AlignedRms(lazy.poses, truth, has_truth));
        if (options.diagnose) Diagnose(spoilt, is_true, lazy, truth, has_truth);
      }
      if (options.dcs) {
        const Verdict dcs = RunDcs(spoilt, DcsOptimizer(), options.dcs_information_scale, options.robust);
        Row(name, "DCS", spoilt, is_true, dcs, dcs.poses.empty() ? NAN : AlignedRms(dcs.poses, truth, has_truth));
      }
    }
  }
  return 0;
}

// ---- RRR ----

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// NewCollege has 9 self-loop edges (EDGE_SE2 1 1 ...), which the reader rejects with the
// whole file; the evaluation drops those lines and says how many.
std::string DropSelfLoops(const std::string& text, int* dropped) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string tag;
    long long a = -1, b = -2;
    fields >> tag >> a >> b;
    if (tag == "EDGE_SE2" && a == b) {
      ++*dropped;
      continue;
    }
    out += line + "\n";
  }
  return out;
}

// B25b: vertex v's time from B25b_timestamps.txt, the nearest GPS row of the extended CSV
// within 0.5 s.
bool B25bTruth(std::size_t vertices, std::vector<GraphPose>* truth, std::vector<bool>* has_truth) {
  std::ifstream times(kData + "rrr_outliers/B25b/B25b_timestamps.txt");
  std::vector<double> t_vertex;
  double t;
  while (times >> t) t_vertex.push_back(t);
  std::ifstream csv(kData + "rrr_outliers/B25b/Bicocca_2009-02-25b-GT-extended.csv");
  std::vector<double> t_truth;
  std::vector<GraphPose> rows;
  std::string line;
  while (std::getline(csv, line)) {
    GraphPose p;
    double time;
    if (std::sscanf(line.c_str(), "%lf, %lf, %lf, %lf", &time, &p.x_m, &p.y_m, &p.yaw_rad) == 4) {
      t_truth.push_back(time);
      rows.push_back(p);
    }
  }
  if (t_vertex.size() != vertices || rows.empty()) return false;
  truth->assign(vertices, GraphPose{});
  has_truth->assign(vertices, false);
  for (std::size_t v = 0; v < vertices; ++v) {
    const auto it = std::lower_bound(t_truth.begin(), t_truth.end(), t_vertex[v]);
    std::size_t best = static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - t_truth.begin(), t_truth.size() - 1));
    if (best > 0 && std::fabs(t_truth[best - 1] - t_vertex[v]) < std::fabs(t_truth[best] - t_vertex[v])) --best;
    if (std::fabs(t_truth[best] - t_vertex[v]) <= 0.5) {
      (*truth)[v] = rows[best];
      (*has_truth)[v] = true;
    }
  }
  return true;
}

// A loop edge is true when the GPS relative pose of its two vertices is within 2 m and
// 20 deg of its measurement (GPS noise is metres; aliased places are tens of metres off).
double g_label_m = 2.0, g_label_deg = 20.0;  // --label-m=X, --label-deg=X

// The GPS relative pose's error against the measurement: position (m), |yaw| (rad), and its
// chi2 under the edge's own information.
struct GpsError {
  double position_m = 0.0, yaw_rad = 0.0, chi2 = 0.0;
};
GpsError ErrorAgainstGps(const GraphEdge& e, const std::vector<GraphPose>& truth) {
  const Pose2 a{truth[e.from].x_m, truth[e.from].y_m, truth[e.from].yaw_rad};
  const Pose2 b{truth[e.to].x_m, truth[e.to].y_m, truth[e.to].yaw_rad};
  const Pose2 relative = Between(a, b);
  const Vector3 d{relative.x_m - e.T_a_b.x_m, relative.y_m - e.T_a_b.y_m, WrapAngle(relative.yaw_rad - e.T_a_b.yaw_rad)};
  return GpsError{std::hypot(d.x(), d.y()), std::fabs(d.z()), d.dot(e.information * d)};
}

std::vector<int> LabelLoops(const PoseGraph& graph, const std::vector<GraphPose>& truth,
                            const std::vector<bool>& has_truth) {
  std::vector<int> is_true(graph.edges.size(), -1);
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const GraphEdge& e = graph.edges[i];
    if (!IsLoopEdge(e) || !has_truth[e.from] || !has_truth[e.to]) continue;
    const Pose2 a{truth[e.from].x_m, truth[e.from].y_m, truth[e.from].yaw_rad};
    const Pose2 b{truth[e.to].x_m, truth[e.to].y_m, truth[e.to].yaw_rad};
    const Pose2 relative = Between(a, b);
    const double dx = relative.x_m - e.T_a_b.x_m, dy = relative.y_m - e.T_a_b.y_m;
    const double dyaw = WrapAngle(relative.yaw_rad - e.T_a_b.yaw_rad);
    is_true[i] = std::hypot(dx, dy) <= g_label_m && std::fabs(dyaw) <= g_label_deg * kPi / 180.0 ? 1 : 0;
  }
  return is_true;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

// --labels (B25b): how good is the truth, and how far off are the labelled-true loops?
// (1) the odometry edges against the GPS (the truth's own noise at 5 Hz) and 25-step
// odometry compositions against it; (2) the loops labelled true binned by their GPS
// position error, with their chi2 against the GPS under their own information and how many
// each method accepted.
void LabelReport(const PoseGraph& graph, const std::vector<int>& is_true, const std::vector<GraphPose>& truth,
                 const std::vector<bool>& has_truth, const std::vector<std::pair<std::string, const Verdict*>>& verdicts) {
  std::vector<double> odometry_m, odometry_chi2, span_m;
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const GraphEdge& e = graph.edges[i];
    if (IsLoopEdge(e) || !has_truth[e.from] || !has_truth[e.to]) continue;
    const GpsError g = ErrorAgainstGps(e, truth);
    odometry_m.push_back(g.position_m);
    odometry_chi2.push_back(g.chi2);
  }
  // 25 consecutive odometry edges composed (5 s at 5 Hz) against the GPS.
  for (std::size_t v = 0; v + 25 < graph.vertices.size(); v += 25) {
    Pose2 composed{0, 0, 0};
    bool ok = has_truth[v] && has_truth[v + 25];
    for (std::size_t i = 0; i < graph.edges.size() && ok; ++i) {
      const GraphEdge& e = graph.edges[i];
      if (IsLoopEdge(e) || e.from < static_cast<std::int64_t>(v) || e.to > static_cast<std::int64_t>(v + 25) || e.to != e.from + 1) continue;
      composed = composed * Pose2{e.T_a_b.x_m, e.T_a_b.y_m, e.T_a_b.yaw_rad};
    }
    if (!ok) continue;
    const Pose2 a{truth[v].x_m, truth[v].y_m, truth[v].yaw_rad};
    const Pose2 b{truth[v + 25].x_m, truth[v + 25].y_m, truth[v + 25].yaw_rad};
    const Pose2 relative = Between(a, b);
    span_m.push_back(std::hypot(relative.x_m - composed.x_m, relative.y_m - composed.y_m));
  }
  std::fprintf(stderr, "labels: odometry vs GPS per edge: position error median %.3f m, 90 %% %.3f m; chi2 median %.1f, 90 %% %.1f (%zu edges); 25-step spans: median %.3f m, 90 %% %.3f m (%zu)\n",
               Quantile(odometry_m, 0.5), Quantile(odometry_m, 0.9), Quantile(odometry_chi2, 0.5), Quantile(odometry_chi2, 0.9),
               odometry_m.size(), Quantile(span_m, 0.5), Quantile(span_m, 0.9), span_m.size());
  const double edges_m[] = {0.0, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 1e9};
  std::fprintf(stderr, "labels: GPS error (m) | loops true | false | GPS chi2 median | yaw median (deg)");
  for (const auto& v : verdicts) std::fprintf(stderr, " | %s accepted", v.first.c_str());
  std::fprintf(stderr, "\n");
  for (int b = 0; b + 1 < 8; ++b) {
    long long t = 0, f = 0;
    std::vector<long long> accepted(verdicts.size(), 0);
    std::vector<double> chi2, yaw;
    for (std::size_t i = 0; i < graph.edges.size(); ++i) {
      const GraphEdge& e = graph.edges[i];
      if (!IsLoopEdge(e) || is_true[i] < 0) continue;
      const GpsError g = ErrorAgainstGps(e, truth);
      if (!(g.position_m >= edges_m[b] && g.position_m < edges_m[b + 1])) continue;
      (is_true[i] == 1 ? t : f) += 1;
      chi2.push_back(g.chi2);
      yaw.push_back(g.yaw_rad * 180.0 / kPi);
      for (std::size_t k = 0; k < verdicts.size(); ++k) {
        if (!verdicts[k].second->accepted.empty() && verdicts[k].second->accepted[i]) ++accepted[k];
      }
    }
    std::fprintf(stderr, "labels: [%.1f, %.1f) | %lld | %lld | %.1f | %.2f", edges_m[b], std::min(edges_m[b + 1], 99.0), t, f,
                 Quantile(chi2, 0.5), Quantile(yaw, 0.5));
    for (const long long a : accepted) std::fprintf(stderr, " | %lld", a);
    std::fprintf(stderr, "\n");
  }
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {  // the accepted false-labelled loops, one by one
    const GraphEdge& e = graph.edges[i];
    if (!IsLoopEdge(e) || is_true[i] != 0) continue;
    for (const auto& v : verdicts) {
      if (v.second->accepted.empty() || !v.second->accepted[i]) continue;
      const GpsError g = ErrorAgainstGps(e, truth);
      std::fprintf(stderr, "labels: %s accepts false-labelled %lld -> %lld: GPS error %.2f m, %.1f deg, chi2 %.0f\n",
                   v.first.c_str(), static_cast<long long>(e.from), static_cast<long long>(e.to), g.position_m,
                   g.yaw_rad * 180.0 / kPi, g.chi2);
    }
  }
}

int Rrr(const Options& options, std::vector<std::string> files) {
  if (files.empty()) files = {
      "B25b/B25b_0.000.g2o", "B25b/B25b_0.250.g2o", "B25b/B25b_0.500.g2o", "B25b/B25b_0.750.g2o",
      "B25b/B25b_1.000.g2o", "Bovisa/Bovisa04_odometry_bow_tr.g2o", "NewCollege/NewCollege_odometry_bow_tr.g2o"};
  Header();
  for (const std::string& file : files) {
    int dropped = 0;
    const std::string text = DropSelfLoops(ReadText(kData + "rrr_outliers/" + file), &dropped);
    auto graph = ParsePoseGraph(text, file);
    if (!graph.ok()) {
      std::printf("| %s | - | %s |\n", file.c_str(), graph.error().message.c_str());
      continue;
    }
    std::vector<GraphPose> truth;
    std::vector<bool> has_truth(graph.value().vertices.size(), false);
    const bool b25b = file.rfind("B25b", 0) == 0 && B25bTruth(graph.value().vertices.size(), &truth, &has_truth);
    std::vector<int> is_true = b25b ? LabelLoops(graph.value(), truth, has_truth)
                                    : std::vector<int>(graph.value().edges.size(), -1);
    if (options.loop_information_scale != 1.0) {  // --loop-information-scale: the loops' information only
      for (GraphEdge& e : graph.value().edges) {
        if (IsLoopEdge(e)) e.information *= options.loop_information_scale;
      }
    }
    if (b25b && options.true_only) {  // the oracle's input: odometry and the true-labelled loops
      PoseGraph kept = graph.value();
      kept.edges.clear();
      std::vector<int> kept_true;
      for (std::size_t i = 0; i < is_true.size(); ++i) {
        if (IsLoopEdge(graph.value().edges[i]) && is_true[i] != 1) continue;
        kept.edges.push_back(graph.value().edges[i]);
        kept_true.push_back(is_true[i]);
      }
      graph.value() = std::move(kept);
      is_true = std::move(kept_true);
      // Are the true-labelled loops consistent with each other under the file's information?
      // Least squares on all of them; count the loops beyond the acceptance test.
      auto joint = OptimizePoseGraph(graph.value(), OptimizerParams{});
      if (joint.ok()) {
        long long beyond = 0, loops = 0;
        for (const GraphEdge& e : joint.value().graph.edges) {
          if (!IsLoopEdge(e)) continue;
          ++loops;
          beyond += EdgeChi2(joint.value().graph, e) > 11.345 ? 1 : 0;
        }
        std::fprintf(stderr, "%s: least squares on the %lld true-labelled loops: chi2 %.1f, %lld loops with chi2 > 11.345\n",
                     file.c_str(), loops, joint.value().chi2_final, beyond);
      }
    }
    if (b25b) {
      long long t = 0, f = 0, u = 0;
      for (std::size_t i = 0; i < is_true.size(); ++i) {
        if (!IsLoopEdge(graph.value().edges[i])) continue;
        (is_true[i] == 1 ? t : is_true[i] == 0 ? f : u) += 1;
      }
      std::fprintf(stderr, "%s: %lld true, %lld false, %lld unlabelled loop edges\n", file.c_str(), t, f, u);
    }
    if (dropped > 0) std::fprintf(stderr, "%s: %d self-loop edges dropped\n", file.c_str(), dropped);
    const std::string name = file.substr(file.find('/') + 1);
    Verdict lazy, dcs;
    if (options.lazy) {
      lazy = RunLazy(graph.value(), options.tree);
      Row(name, "lazy tree", graph.value(), is_true, lazy,
          b25b && !lazy.poses.empty() ? AlignedRms(lazy.poses, truth, has_truth) : NAN);
    }
    if (options.dcs) {
      dcs = RunDcs(graph.value(), DcsOptimizer(), options.dcs_information_scale, options.robust);
      Row(name, "DCS", graph.value(), is_true, dcs,
          b25b && !dcs.poses.empty() ? AlignedRms(dcs.poses, truth, has_truth) : NAN);
    }
    if (b25b && options.labels) {
      std::vector<std::pair<std::string, const Verdict*>> verdicts;
      if (options.lazy) verdicts.emplace_back("lazy", &lazy);
      if (options.dcs) verdicts.emplace_back("DCS", &dcs);
      LabelReport(graph.value(), is_true, truth, has_truth, verdicts);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  // The eval's --vce defaults (session 10): one round, no stop rule, unless asked.
  options.robust.vce_rounds_max = 1;
  options.robust.vce_stop = false;
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--lazy") {
      options.dcs = false;
    } else if (arg == "--dcs") {
      options.lazy = false;
    } else if (arg == "--random") {
      options.grouped = false;
    } else if (arg == "--grouped") {
      options.random = false;
    } else if (arg == "--true-only") {
      options.true_only = true;
    } else if (arg == "--diagnose") {
      options.diagnose = true;
    } else if (arg.rfind("--warm-iterations=", 0) == 0) {
      options.tree.optimizer.iterations_max = std::atoll(arg.c_str() + 18);
    } else if (arg.rfind("--gate-scale=", 0) == 0) {
      options.tree.gate_scale = std::atof(arg.c_str() + 13);
    } else if (arg.rfind("--information-scale-max=", 0) == 0) {
      options.tree.information_scale_max = std::atof(arg.c_str() + 24);
    } else if (arg.rfind("--loop-information-scale=", 0) == 0) {
      options.loop_information_scale = std::atof(arg.c_str() + 25);
    } else if (arg.rfind("--wide-loops=", 0) == 0) {
      // The wide match model (DataAssociationParams::wide_*): C,W.
      std::sscanf(arg.c_str() + 13, "%lf,%lf", &options.tree.wide_information_divisor, &options.tree.wide_weight);
    } else if (arg == "--vce-stop") {  // session 10's rule: the accepted loops' s2 reaching 1
      options.robust.vce_stop = true;
      options.robust.vce_stop_variance_factor = 1.0;
    } else if (arg == "--vce-stop=gate") {  // the library's default: the gate's value
      options.robust.vce_stop = true;
      options.robust.vce_stop_variance_factor = 0.0;
    } else if (arg.rfind("--vce-stop=", 0) == 0) {
      options.robust.vce_stop = true;
      options.robust.vce_stop_variance_factor = std::atof(arg.c_str() + 11);
    } else if (arg.rfind("--vce-rounds=", 0) == 0) {
      options.robust.vce_rounds_max = std::atoll(arg.c_str() + 13);
    } else if (arg.rfind("--vce=", 0) == 0) {
      options.robust.vce_iterations = std::atoll(arg.c_str() + 6);
    } else if (arg == "--labels") {
      options.labels = true;
    } else if (arg.rfind("--label-m=", 0) == 0) {
      g_label_m = std::atof(arg.c_str() + 10);
    } else if (arg.rfind("--label-deg=", 0) == 0) {
      g_label_deg = std::atof(arg.c_str() + 12);
    } else if (arg.rfind("--dcs-information-scale-max=", 0) == 0) {
      options.robust.information_scale_max = std::atof(arg.c_str() + 28);
    } else if (arg.rfind("--dcs-information-scale=", 0) == 0) {
      options.dcs_information_scale = std::atof(arg.c_str() + 24);
    } else if (arg == "--no-readmit") {
      options.tree.readmit = false;
    } else if (arg.rfind("--null-log-prob=", 0) == 0) {
      options.tree.null_log_prob = std::atof(arg.c_str() + 16);
    } else if (arg.rfind("--revision-chi2=", 0) == 0) {
      options.tree.revision_chi2 = std::atof(arg.c_str() + 16);
    } else if (arg.rfind("--window=", 0) == 0) {
      options.tree.backtrack_window = std::atoll(arg.c_str() + 9);
    } else {
      args.push_back(arg);
    }
  }
  const std::string mode = args.empty() ? "" : args[0];
  std::string why;
  if (!options.tree.IsValid(&why)) {
    std::fprintf(stderr, "data association params: %s\n", why.c_str());
    return 2;
  }
  if (!options.robust.IsValid(&why)) {
    std::fprintf(stderr, "robust params: %s\n", why.c_str());
    return 2;
  }
  if (mode == "manhattan") {
    const std::uint64_t seed = args.size() > 1 ? std::strtoull(args[1].c_str(), nullptr, 10) : 1;
    std::vector<int> counts;
    for (std::size_t i = 2; i < args.size(); ++i) counts.push_back(std::atoi(args[i].c_str()));
    if (counts.empty()) counts = {0, 10, 100, 1000};
    return Manhattan(options, seed, counts);
  }
  if (mode == "rrr") return Rrr(options, std::vector<std::string>(args.begin() + 1, args.end()));
  std::fprintf(stderr,
               "usage: data_association_eval [OPTIONS] manhattan [SEED [COUNT...]] | [OPTIONS] rrr [FILE...]\n"
               "options: --lazy | --dcs, --random | --grouped, --diagnose, --true-only, --warm-iterations=N, --gate-scale=X, --window=N,\n         --null-log-prob=X, --revision-chi2=X (0: no revision of committed decisions),\n         --information-scale-max=X (1: no calibration), --no-readmit,\n         --dcs-information-scale=X, --dcs-information-scale-max=X (1: DCS without calibration),\n         --loop-information-scale=X (rrr: loop edges' information times X), --wide-loops=C,W, --vce=N, --vce-rounds=R, --vce-stop[=X|=gate], --labels, --label-m=X, --label-deg=X (B25b's true label: GPS within X m and X deg; 2, 20)\n");
  return 2;
}
