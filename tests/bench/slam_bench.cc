// Pose graph benchmark: adit's Levenberg-Marquardt (slam/pose_graph_optimizer.h) against
// Ceres's on SE-Sync's manhattan, intel, CSAIL and city10000 from ../shared/data, in the same
// run, from the same initial guess (the file's poses; chordal init for the files without
// VERTEX lines, computed once, outside the timing). The goal: adit <= 0.5 x Ceres.
//
// Both minimise the same g2o chi2 (Ceres's cost is 1/2 chi2; we report 2 x cost) with the
// same residual (e = Vec(z^-1 T_a^-1 T_b), yaw wrapped), vertex 0 fixed, LM, a relative
// cost tolerance of 1e-12 and at most 100 iterations. Ceres: SPARSE_NORMAL_CHOLESKY over
// SuiteSparse, automatic derivatives, one thread; only ceres::Solve is timed (problem
// construction is not), which favours Ceres. adit's time is the whole OptimizePoseGraph.
// On a shared machine interleave the repetitions, so a change of load hits both solvers
// (one command; compare the CPU-time medians):
//   taskset -c 1 BUILD/tests/slam_bench --benchmark_min_time=1 --benchmark_repetitions=7
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "slam/chordal_init.h"
#include "slam/pose_graph_io.h"
#include "slam/pose_graph_optimizer.h"

namespace {

using namespace adit::slam;

const std::string kData = std::string(ADIT_SOURCE_DIR) + "/../shared/data/posegraph/sesync/";

// The graph with its initial guess, loaded once per name.
const PoseGraph* InitialGraph(const std::string& name, std::string* error) {
  static std::map<std::string, PoseGraph> cache;
  const auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  adit::Outcome<PoseGraph> graph = ReadPoseGraph(kData + name + ".g2o");
  if (!graph.ok()) {
    *error = graph.error().message;
    return nullptr;
  }
  if (!graph.value().has_initial_poses) {
    adit::Outcome<PoseGraph> initialised = ChordalInitialize(graph.value());
    if (!initialised.ok()) {
      *error = initialised.error().message;
      return nullptr;
    }
    graph = std::move(initialised.value());
  }
  return &cache.emplace(name, std::move(graph.value())).first->second;
}

// g2o's SE2 edge as a Ceres cost: r = L^T e with Omega = L L^T.
struct EdgeCost {
  EdgeCost(const GraphEdge& edge) : edge_(edge) {
    const Eigen::LLT<Matrix3> llt(edge.information);
    sqrt_information_ = llt.matrixL().transpose();
  }
  template <class T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::cos;
    using std::sin;
    const T ca = cos(a[2]);
    const T sa = sin(a[2]);
    const T dx = b[0] - a[0];
    const T dy = b[1] - a[1];
    const T ax = ca * dx + sa * dy - T(edge_.T_a_b.x_m);
    const T ay = -sa * dx + ca * dy - T(edge_.T_a_b.y_m);
    const double cz = std::cos(edge_.T_a_b.yaw_rad);
    const double sz = std::sin(edge_.T_a_b.yaw_rad);
    T e[3];
    e[0] = cz * ax + sz * ay;
    e[1] = -sz * ax + cz * ay;
    const T yaw = b[2] - a[2] - T(edge_.T_a_b.yaw_rad);
    const T two_pi = T(2.0 * 3.14159265358979323846);
    e[2] = yaw - two_pi * ceres::floor((yaw + T(3.14159265358979323846)) / two_pi);
    for (int i = 0; i < 3; ++i) {
      r[i] = T(0.0);
      for (int j = 0; j < 3; ++j) r[i] += T(sqrt_information_(i, j)) * e[j];
    }
    return true;
  }
  GraphEdge edge_;
  Matrix3 sqrt_information_;
};

void BM_Adit(benchmark::State& state, const std::string& name) {
  std::string error;
  const PoseGraph* graph = InitialGraph(name, &error);
  if (graph == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  OptimizeResult last;
  for (auto _ : state) {
    adit::Outcome<OptimizeResult> result = OptimizePoseGraph(*graph, OptimizerParams{});
    if (!result.ok()) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    last = std::move(result.value());
  }
  state.counters["chi2_initial"] = last.chi2_initial;
  state.counters["chi2_final"] = last.chi2_final;
  state.counters["iterations"] = static_cast<double>(last.iterations);
}

void BM_Ceres(benchmark::State& state, const std::string& name) {
  std::string error;
  const PoseGraph* graph = InitialGraph(name, &error);
  if (graph == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  ceres::Solver::Summary summary;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<double> poses;
    for (const GraphVertex& vertex : graph->vertices) {
      poses.insert(poses.end(), {vertex.T_world_vertex.x_m, vertex.T_world_vertex.y_m, vertex.T_world_vertex.yaw_rad});
    }
    ceres::Problem problem;
    for (const GraphEdge& edge : graph->edges) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeCost, 3, 3, 3>(new EdgeCost(edge)), nullptr,
                               &poses[3 * edge.from], &poses[3 * edge.to]);
    }
    problem.SetParameterBlockConstant(&poses[0]);
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    options.max_num_iterations = 100;
    options.function_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    options.num_threads = 1;
    state.ResumeTiming();
    ceres::Solve(options, &problem, &summary);
  }
  state.counters["chi2_initial"] = 2.0 * summary.initial_cost;
  state.counters["chi2_final"] = 2.0 * summary.final_cost;
  state.counters["iterations"] = static_cast<double>(summary.iterations.size() - 1);
}

const char* const kGraphs[] = {"manhattan", "intel", "CSAIL", "city10000"};

const bool kRegistered = [] {
  for (const char* name : kGraphs) {
    benchmark::RegisterBenchmark((std::string("Adit/") + name).c_str(), BM_Adit, std::string(name))
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("Ceres/") + name).c_str(), BM_Ceres, std::string(name))
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
