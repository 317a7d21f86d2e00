#include "slam/sparse_cholesky.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include <cholmod.h>

#include "base/check.h"

namespace adit::slam {

// Owns the CHOLMOD workspace and the matrix, factor and solve buffers allocated in it; frees
// them in the reverse order of allocation.
//
// Why the matrix is stored already permuted: for a simplicial factor of an upper-stored
// matrix with a non-natural ordering, cholmod_factorize transposes the whole matrix twice on
// every call (A(p,p) as a lower triangle, then back to upper) before cholmod_rowfac -- with
// its allocations, a large part of each iteration's time on 10^4-vertex graphs. So Analyze
// takes AMD's ordering (postordered) once, stores P A P^T's upper triangle with a map from
// the caller's value order, and analyses that matrix again with the natural ordering: the
// factorisation then reads the matrix as it is. rowfac sees the very matrix (same entries,
// same order) the two transposes would have built, and the solve applies the same
// permutation by copies, so every number is the same as CHOLMOD's own permuted path.
struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_sparse* matrix = nullptr;  // upper triangle of P A P^T, columns sorted
  cholmod_factor* factor = nullptr;  // of P A P^T, natural ordering
  cholmod_dense* rhs = nullptr;      // solve buffers, reused across calls
  cholmod_dense* solution = nullptr;
  cholmod_dense* work_y = nullptr;
  cholmod_dense* work_e = nullptr;
  std::vector<SuiteSparse_long> permutation;  // permuted index k -> caller's index
  std::vector<std::int64_t> value_target;     // caller's value k -> its place in matrix->x
  bool factorized = false;

  Impl() {
    cholmod_l_start(&common);
    common.supernodal = CHOLMOD_SIMPLICIAL;  // no BLAS, hence no BLAS threads
    common.final_ll = true;                  // LL^T: a non-positive pivot is reported
    common.print = 0;  // library code never prints; errors come back as values
    common.error_handler = nullptr;
  }
  ~Impl() { FreeAll(); cholmod_l_finish(&common); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void FreeAll() {
    if (work_e != nullptr) cholmod_l_free_dense(&work_e, &common);
    if (work_y != nullptr) cholmod_l_free_dense(&work_y, &common);
    if (solution != nullptr) cholmod_l_free_dense(&solution, &common);
    if (rhs != nullptr) cholmod_l_free_dense(&rhs, &common);
    if (factor != nullptr) cholmod_l_free_factor(&factor, &common);
    if (matrix != nullptr) cholmod_l_free_sparse(&matrix, &common);
    factorized = false;
  }

  // One pinned ordering (the pattern alone decides it): AMD, postordered; or natural.
  void UseOrdering(int ordering) {
    common.nmethods = 1;
    common.method[0].ordering = ordering;
    common.postorder = ordering != CHOLMOD_NATURAL;  // natural must stay the identity
  }
};

namespace {

// A packed, sorted, upper-stored (stype 1) real matrix with the given structure, values 0.
cholmod_sparse* AllocateUpper(std::size_t n, const std::vector<SuiteSparse_long>& column_starts,
                              const std::vector<SuiteSparse_long>& row_indices, cholmod_common* common) {
  cholmod_sparse* matrix = cholmod_l_allocate_sparse(n, n, row_indices.size(), /*sorted=*/1, /*packed=*/1,
                                                     /*stype=*/1, CHOLMOD_REAL, common);
  if (matrix == nullptr) return nullptr;
  std::memcpy(matrix->p, column_starts.data(), column_starts.size() * sizeof(SuiteSparse_long));
  std::memcpy(matrix->i, row_indices.data(), row_indices.size() * sizeof(SuiteSparse_long));
  std::memset(matrix->x, 0, row_indices.size() * sizeof(double));
  return matrix;
}

}  // namespace

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

const char* SparseCholesky::Mode() { return "cholmod simplicial, AMD ordering"; }

Status SparseCholesky::Analyze(const SparsePattern& pattern, int block_size) {
  ADIT_CHECK(pattern.dimension > 0);
  ADIT_CHECK(static_cast<std::int64_t>(pattern.column_starts.size()) == pattern.dimension + 1);
  ADIT_CHECK(static_cast<std::int64_t>(pattern.row_indices.size()) == pattern.column_starts.back());
  ADIT_CHECK(block_size >= 1 && pattern.dimension % block_size == 0);
  Impl& impl = *impl_;
  impl.FreeAll();
  const std::size_t n = static_cast<std::size_t>(pattern.dimension);
  const std::size_t nnz = pattern.row_indices.size();

  // The ordering: AMD, postordered, of the block graph; scalar k of block b is b * B + k.
  {
    const std::size_t B = static_cast<std::size_t>(block_size);
    const std::size_t block_count = n / B;
    std::vector<SuiteSparse_long> starts(block_count + 1, 0);
    std::vector<SuiteSparse_long> rows;
    rows.reserve(nnz / (B * B) + block_count);
    for (std::size_t j = 0; j < block_count; ++j) {
      // The last scalar column of block column j holds a row of every block in it.
      const std::size_t column = j * B + B - 1;
      for (std::int64_t k = pattern.column_starts[column]; k < pattern.column_starts[column + 1]; ++k) {
        const std::int64_t row = pattern.row_indices[static_cast<std::size_t>(k)];
        if (row % block_size == 0) rows.push_back(row / block_size);
      }
      starts[j + 1] = static_cast<SuiteSparse_long>(rows.size());
    }
    cholmod_sparse* blocks = AllocateUpper(block_count, starts, rows, &impl.common);
    if (blocks == nullptr) return Error{"cholmod: cannot allocate the matrix"};
    impl.UseOrdering(CHOLMOD_AMD);
    cholmod_factor* ordering = cholmod_l_analyze(blocks, &impl.common);
    const int status = impl.common.status;
    cholmod_l_free_sparse(&blocks, &impl.common);
    if (ordering == nullptr || status != CHOLMOD_OK) {
      if (ordering != nullptr) cholmod_l_free_factor(&ordering, &impl.common);
      return Error{"cholmod: ordering failed (status " + std::to_string(status) + ")"};
    }
    const auto* block_perm = static_cast<const SuiteSparse_long*>(ordering->Perm);
    impl.permutation.resize(n);
    for (std::size_t b = 0; b < block_count; ++b) {
      for (std::size_t k = 0; k < B; ++k) impl.permutation[b * B + k] = block_perm[b] * block_size + static_cast<SuiteSparse_long>(k);
    }
    cholmod_l_free_factor(&ordering, &impl.common);
  }
  std::vector<std::int64_t> inverse(n);
  for (std::size_t k = 0; k < n; ++k) inverse[static_cast<std::size_t>(impl.permutation[k])] = static_cast<std::int64_t>(k);

  // Entry (r, c) of the caller's upper triangle lands at (min, max) of (inverse[r], inverse[c]).
  // Built in place in CHOLMOD's matrix with one nnz-sized temporary (fresh memory is what
  // this costs on 10^4-vertex graphs, not arithmetic): count each new column, place every
  // entry in its column, then sort each (short) column by row, carrying the entry's index.
  impl.matrix = cholmod_l_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1, CHOLMOD_REAL,
                                          &impl.common);
  if (impl.matrix == nullptr) return Error{"cholmod: cannot allocate the matrix"};
  auto* starts = static_cast<SuiteSparse_long*>(impl.matrix->p);
  auto* rows = static_cast<SuiteSparse_long*>(impl.matrix->i);
  std::fill(starts, starts + n + 1, 0);
  for (std::size_t c = 0; c < n; ++c) {
    for (std::int64_t k = pattern.column_starts[c]; k < pattern.column_starts[c + 1]; ++k) {
      const std::int64_t r = pattern.row_indices[static_cast<std::size_t>(k)];
      ++starts[std::max(inverse[static_cast<std::size_t>(r)], inverse[c]) + 1];
    }
  }
  for (std::size_t j = 0; j < n; ++j) starts[j + 1] += starts[j];
  std::vector<std::int64_t> source(nnz);  // the caller's entry at each place
  {
    std::vector<SuiteSparse_long> fill(starts, starts + n);
    for (std::size_t c = 0; c < n; ++c) {
      for (std::int64_t k = pattern.column_starts[c]; k < pattern.column_starts[c + 1]; ++k) {
        const std::int64_t a = inverse[static_cast<std::size_t>(pattern.row_indices[static_cast<std::size_t>(k)])];
        const std::int64_t b = inverse[c];
        const std::size_t place = static_cast<std::size_t>(fill[static_cast<std::size_t>(std::max(a, b))]++);
        rows[place] = std::min(a, b);
        source[place] = k;
      }
    }
  }
  // Sort each column by row (rows are distinct: the permutation maps entries one to one).
  std::vector<std::pair<SuiteSparse_long, std::int64_t>> long_column;
  for (std::size_t j = 0; j < n; ++j) {
    const SuiteSparse_long begin = starts[j];
    const SuiteSparse_long end = starts[j + 1];
    if (end - begin > 32) {  // a hub vertex: O(d log d), not insertion sort's O(d^2)
      long_column.clear();
      for (SuiteSparse_long p = begin; p < end; ++p) long_column.emplace_back(rows[p], source[static_cast<std::size_t>(p)]);
      std::sort(long_column.begin(), long_column.end());
      for (SuiteSparse_long p = begin; p < end; ++p) {
        rows[p] = long_column[static_cast<std::size_t>(p - begin)].first;
        source[static_cast<std::size_t>(p)] = long_column[static_cast<std::size_t>(p - begin)].second;
      }
      continue;
    }
    for (SuiteSparse_long p = begin + 1; p < end; ++p) {
      const SuiteSparse_long row = rows[p];
      const std::int64_t k = source[static_cast<std::size_t>(p)];
      SuiteSparse_long q = p;
      for (; q > begin && rows[q - 1] > row; --q) {
        rows[q] = rows[q - 1];
        source[static_cast<std::size_t>(q)] = source[static_cast<std::size_t>(q - 1)];
      }
      rows[q] = row;
      source[static_cast<std::size_t>(q)] = k;
    }
  }
  std::memset(impl.matrix->x, 0, nnz * sizeof(double));
  impl.value_target.resize(nnz);
  for (std::size_t place = 0; place < nnz; ++place) {
    impl.value_target[static_cast<std::size_t>(source[place])] = static_cast<std::int64_t>(place);
  }

  impl.UseOrdering(CHOLMOD_NATURAL);
  impl.factor = cholmod_l_analyze(impl.matrix, &impl.common);
  if (impl.factor == nullptr || impl.common.status != CHOLMOD_OK) {
    return Error{"cholmod: symbolic analysis failed (status " + std::to_string(impl.common.status) + ")"};
  }
  ADIT_CHECK(impl.factor->ordering == CHOLMOD_NATURAL);
  impl.rhs = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &impl.common);
  if (impl.rhs == nullptr) return Error{"cholmod: cannot allocate the right-hand side"};
  return std::nullopt;
}

Status SparseCholesky::Factorize(const std::vector<double>& values) {
  Impl& impl = *impl_;
  ADIT_CHECK(impl.factor != nullptr);
  ADIT_CHECK(values.size() == impl.value_target.size());
  auto* x = static_cast<double*>(impl.matrix->x);
  for (std::size_t k = 0; k < values.size(); ++k) x[impl.value_target[k]] = values[k];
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
  const std::size_t n = impl.factor->n;
  ADIT_CHECK(static_cast<std::size_t>(rhs.size()) == n);
  auto* b = static_cast<double*>(impl.rhs->x);
  for (std::size_t k = 0; k < n; ++k) b[k] = rhs[impl.permutation[k]];
  if (!cholmod_l_solve2(CHOLMOD_A, impl.factor, impl.rhs, nullptr, &impl.solution, nullptr, &impl.work_y,
                        &impl.work_e, &impl.common) ||
      impl.common.status != CHOLMOD_OK) {
    return Error{"cholmod: solve failed (status " + std::to_string(impl.common.status) + ")"};
  }
  solution->resize(rhs.size());
  const auto* y = static_cast<const double*>(impl.solution->x);
  for (std::size_t k = 0; k < n; ++k) (*solution)[impl.permutation[k]] = y[k];
  return std::nullopt;
}

}  // namespace adit::slam
