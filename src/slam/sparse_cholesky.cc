#include "slam/sparse_cholesky.h"

#include <cstring>

#include <cholmod.h>

#include "base/check.h"

namespace adit::slam {

// Owns the CHOLMOD workspace and the matrix and factor allocated in it; frees them in the
// reverse order of allocation.
struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_sparse* matrix = nullptr;
  cholmod_factor* factor = nullptr;
  bool factorized = false;

  Impl() {
    cholmod_l_start(&common);
    common.supernodal = CHOLMOD_SIMPLICIAL;  // no BLAS, hence no BLAS threads
    common.final_ll = true;                  // LL^T: a non-positive pivot is reported
    common.nmethods = 1;                     // one pinned ordering ...
    common.method[0].ordering = CHOLMOD_AMD; // ... AMD
    common.postorder = true;
    common.print = 0;  // library code never prints; errors come back as values
    common.error_handler = nullptr;
  }
  ~Impl() {
    if (factor != nullptr) cholmod_l_free_factor(&factor, &common);
    if (matrix != nullptr) cholmod_l_free_sparse(&matrix, &common);
    cholmod_l_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

const char* SparseCholesky::Mode() { return "cholmod simplicial, AMD ordering"; }

Status SparseCholesky::Analyze(const SparsePattern& pattern) {
  ADIT_CHECK(pattern.dimension > 0);
  ADIT_CHECK(static_cast<std::int64_t>(pattern.column_starts.size()) == pattern.dimension + 1);
  ADIT_CHECK(static_cast<std::int64_t>(pattern.row_indices.size()) == pattern.column_starts.back());
  Impl& impl = *impl_;
  if (impl.factor != nullptr) cholmod_l_free_factor(&impl.factor, &impl.common);
  if (impl.matrix != nullptr) cholmod_l_free_sparse(&impl.matrix, &impl.common);
  impl.factorized = false;
  const std::size_t n = static_cast<std::size_t>(pattern.dimension);
  const std::size_t nnz = pattern.row_indices.size();
  // stype 1: only the upper triangle is stored; sorted, packed, real values.
  impl.matrix = cholmod_l_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL,
                                          &impl.common);
  if (impl.matrix == nullptr) return Error{"cholmod: cannot allocate the matrix"};
  auto* column_starts = static_cast<SuiteSparse_long*>(impl.matrix->p);
  auto* row_indices = static_cast<SuiteSparse_long*>(impl.matrix->i);
  for (std::size_t k = 0; k <= n; ++k) column_starts[k] = pattern.column_starts[k];
  for (std::size_t k = 0; k < nnz; ++k) row_indices[k] = pattern.row_indices[k];
  std::memset(impl.matrix->x, 0, nnz * sizeof(double));
  impl.factor = cholmod_l_analyze(impl.matrix, &impl.common);
  if (impl.factor == nullptr || impl.common.status != CHOLMOD_OK) {
    return Error{"cholmod: symbolic analysis failed (status " + std::to_string(impl.common.status) + ")"};
  }
  return std::nullopt;
}

Status SparseCholesky::Factorize(const std::vector<double>& values) {
  Impl& impl = *impl_;
  ADIT_CHECK(impl.factor != nullptr);
  ADIT_CHECK(values.size() == impl.matrix->nzmax);
  std::memcpy(impl.matrix->x, values.data(), values.size() * sizeof(double));
  impl.factorized = false;
  const int ok = cholmod_l_factorize(impl.matrix, impl.factor, &impl.common);
  if (impl.common.status == CHOLMOD_NOT_POSDEF || impl.factor->minor < impl.factor->n) {
    return Error{"cholmod: matrix is not positive definite (pivot " + std::to_string(impl.factor->minor) + " of " +
                 std::to_string(impl.factor->n) + ")"};
  }
  if (!ok || impl.common.status != CHOLMOD_OK) {
    return Error{"cholmod: numeric factorisation failed (status " + std::to_string(impl.common.status) + ")"};
  }
  impl.factorized = true;
  return std::nullopt;
}

Status SparseCholesky::Solve(const Eigen::VectorXd& rhs, Eigen::VectorXd* solution) {
  Impl& impl = *impl_;
  ADIT_CHECK(impl.factorized);
  ADIT_CHECK(static_cast<std::size_t>(rhs.size()) == impl.factor->n);
  cholmod_dense* b = cholmod_l_allocate_dense(rhs.size(), 1, rhs.size(), CHOLMOD_REAL, &impl.common);
  if (b == nullptr) return Error{"cholmod: cannot allocate the right-hand side"};
  std::memcpy(b->x, rhs.data(), rhs.size() * sizeof(double));
  cholmod_dense* x = cholmod_l_solve(CHOLMOD_A, impl.factor, b, &impl.common);
  cholmod_l_free_dense(&b, &impl.common);
  if (x == nullptr || impl.common.status != CHOLMOD_OK) {
    if (x != nullptr) cholmod_l_free_dense(&x, &impl.common);
    return Error{"cholmod: solve failed (status " + std::to_string(impl.common.status) + ")"};
  }
  solution->resize(rhs.size());
  std::memcpy(solution->data(), x->x, rhs.size() * sizeof(double));
  cholmod_l_free_dense(&x, &impl.common);
  return std::nullopt;
}

}  // namespace adit::slam
