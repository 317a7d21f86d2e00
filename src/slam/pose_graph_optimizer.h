// Levenberg-Marquardt on a 2-D pose graph (slam/pose_graph.h), on 3x3 blocks, with the
// normal equations solved by slam/sparse_cholesky.h: AMD ordering and symbolic analysis
// once, a numeric refactorisation per iteration. docs/pose_graph.md gives the details.
//
// Steps (numbers cited in the code):
//   1. Gauge: vertex 0 (the first in the graph) is held fixed; the others are unknowns.
//   2. Linearise every edge: e, J_a, J_b (analytic); H = sum J^T Omega J, g = sum J^T Omega e.
//   3. Damp: solve (H + lambda D) h = -g, D = diag(H) clamped to [1e-6, 1e32] (Marquardt's
//      scaling, as Ceres: the information of x, y and yaw differs by orders of magnitude).
//   4. Gain ratio rho = actual / predicted decrease of chi2, predicted = -g^T h + lambda h^T D h.
//   5. rho > 0: accept, lambda *= max(lambda_decrease_min, 1 - (2 rho - 1)^3); else reject,
//      lambda *= nu, nu *= 2 (Nielsen 1999; Madsen, Nielsen, Tingleff, "Methods for non-linear
//      least squares problems", 2004, sec. 3.2, whose bound is 1/3; ours is 1/10, see the
//      field). Plain Gauss-Newton (lambda = 0) overshoots on graphs with a poor initial guess.
//   6. Stop when a candidate changes chi2 by less than chi2_relative_decrease_min of chi2,
//      accepted or not (Ceres's function tolerance: a rejected step whose change is at the
//      round-off level says the same as a tiny accepted one), on a small step, lambda_max or
//      iterations_max.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/error.h"
#include "slam/pose_graph.h"

namespace adit::slam {

struct OptimizerParams {
  std::int64_t iterations_max = 100;         // linear solves, accepted or not
  double chi2_relative_decrease_min = 1e-12; // converged when an accepted step lowers chi2 by less
  double step_relative_min = 1e-12;          // converged when |h| <= this * (|x| + this)
  double lambda_initial = 1e-4;              // Ceres's default (initial trust radius 1e4)
  double lambda_max = 1e16;                  // give up: no step lowers chi2
  // Smallest factor an accepted step multiplies lambda by. Nielsen (and Ceres) use 1/3; on
  // pose graphs the damping, not the model, limits the early steps (the smallest
  // eigenvalues of H are ~1/n^2 of its diagonal on a chain of n poses, so lambda diag(H)
  // holds back the long-wavelength corrections until lambda is below that), and 1/10 halves
  // the iterations on SE-Sync's graphs (docs/notes-solver-speed.md, session 4).
  double lambda_decrease_min = 0.1;

  template <class V>
  void VisitFields(V& v) {
    v.Field("iterations_max", iterations_max, "", "bound on LM iterations (one linear solve each)");
    v.Field("chi2_relative_decrease_min", chi2_relative_decrease_min, "",
            "stop when an accepted step lowers chi2 by less than this fraction");
    v.Field("step_relative_min", step_relative_min, "", "stop when |step| <= this * (|state| + this)");
    v.Field("lambda_initial", lambda_initial, "", "initial LM damping (times diag(H))");
    v.Field("lambda_max", lambda_max, "", "stop when the damping grows beyond this");
    v.Field("lambda_decrease_min", lambda_decrease_min, "",
            "smallest factor an accepted step multiplies the damping by (Nielsen: 1/3)");
  }
  bool IsValid(std::string* why) const;
};

enum class Termination { kChi2Converged, kStepConverged, kIterationsMax, kLambdaMax };
const char* TerminationName(Termination termination);

struct IterationSummary {
  double chi2 = 0.0;    // after the iteration (the old value when rejected)
  double lambda = 0.0;  // the damping used
  bool accepted = false;
};

struct OptimizeResult {
  PoseGraph graph;  // the input with optimised poses (has_initial_poses = true)
  double chi2_initial = 0.0;
  double chi2_final = 0.0;
  std::int64_t iterations = 0;
  std::int64_t steps_accepted = 0;
  Termination termination = Termination::kIterationsMax;
  std::vector<IterationSummary> history;
  std::string linear_solver;  // SparseCholesky::Mode()
};

// Errors: fewer than two vertices, a vertex not connected to vertex 0, invalid params, a
// linear system CHOLMOD cannot factorise even with damping.
Outcome<OptimizeResult> OptimizePoseGraph(const PoseGraph& graph, const OptimizerParams& params);

// For tests (sparse vs dense oracle): the undamped Gauss-Newton normal equations H h = -g at
// the graph's poses, vertex 0 fixed, assembled on the sparse block pattern, and h solved by
// CHOLMOD.
struct NormalEquations {
  Eigen::MatrixXd hessian_dense;  // H, 3 (n - 1) square
  Eigen::VectorXd gradient;       // g = J^T Omega e
  Eigen::VectorXd step_sparse;    // h from CHOLMOD
};
Outcome<NormalEquations> SolveNormalEquations(const PoseGraph& graph);

// nullopt when every vertex is connected to vertex 0 through edges; else names one that is not.
Status CheckConnected(const PoseGraph& graph);

}  // namespace adit::slam
