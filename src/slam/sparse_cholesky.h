// Sparse symmetric positive-definite solves through CHOLMOD (SuiteSparse), the only user of
// cholmod.h in adit (STYLE.md rule 4; after Ceres's internal/ceres/suitesparse.h).
//
// Use: Analyze(pattern) once -- the fill-reducing ordering (AMD) and the symbolic
// factorisation -- then, per iteration, Factorize(values) with new numbers on the same
// pattern, and Solve(rhs).
//
// Determinism (docs/determinism.md): CHOLMOD runs in its simplicial (not supernodal) mode,
// which never calls BLAS, so there are no BLAS threads and no summation order that depends on timing;
// the factor is LL^T (a simplicial LDL^T would factor an indefinite matrix without a word);
// the ordering is AMD only (no METIS, no "try several and keep the best" heuristic), so the
// pattern alone decides it. Outputs record this as Mode().
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "base/error.h"

namespace adit::slam {

// The upper triangle (row <= column) of a symmetric matrix in compressed-column form, rows
// sorted within each column.
struct SparsePattern {
  std::int64_t dimension = 0;
  std::vector<std::int64_t> column_starts;  // dimension + 1 entries
  std::vector<std::int64_t> row_indices;    // column_starts.back() entries
};

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis: ordering and the structure of the factor. Once per pattern.
  // block_size > 1: the pattern is made of dense block_size x block_size blocks (the
  // diagonal blocks' upper triangles full, as slam/block_sparse_matrix.h stores them), and
  // AMD orders the block graph -- block_size^2 times fewer entries, the same fill (AMD
  // would find the blocks as supervariables) -- keeping each block's scalars together, as
  // Ceres's block ordering does.
  Status Analyze(const SparsePattern& pattern, int block_size = 1);
  // Numeric factorisation of the matrix with these values, in the pattern's order.
  // An error (not a crash) when the matrix is not positive definite.
  Status Factorize(const std::vector<double>& values);
  // Solves A x = rhs with the last factorisation.
  Status Solve(const Eigen::VectorXd& rhs, Eigen::VectorXd* solution);

  // "cholmod simplicial, AMD ordering": what the outputs record.
  static const char* Mode();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit::slam
