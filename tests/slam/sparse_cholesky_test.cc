// Tests of the CHOLMOD wrapper (slam/sparse_cholesky.h) and the block pattern
// (slam/block_sparse_matrix.h): solves against Eigen's dense LDLT on small block matrices,
// refactorisation with new values on the analysed pattern, and a non-positive-definite matrix
// reported as an error.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include "slam/block_sparse_matrix.h"
#include "slam/sparse_cholesky.h"

namespace adit::slam {
namespace {

using Block3 = BlockSparseMatrix<3>::Block;

// A fixed, diagonally dominant block matrix on a ring-with-chord pattern (no randomness).
BlockSparseMatrix<3> MakeMatrix(double scale) {
  const std::vector<std::pair<std::int64_t, std::int64_t>> pairs = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 0}, {3, 1}};
  BlockSparseMatrix<3> matrix(5, pairs);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    Block3 block;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) block(r, c) = scale * (0.1 * (r + 1) - 0.07 * c + 0.05 * static_cast<double>(k));
    }
    const std::int64_t i = std::min(pairs[k].first, pairs[k].second);
    const std::int64_t j = std::max(pairs[k].first, pairs[k].second);
    matrix.AddOffDiagonal(matrix.OffDiagonalSlot(i, j), block);
  }
  for (std::int64_t j = 0; j < 5; ++j) {
    Block3 diagonal;
    diagonal << 5.0 + j, 0.3, -0.2, 0.3, 6.0, 0.1, -0.2, 0.1, 7.0 - 0.5 * j;
    matrix.AddDiagonal(j, diagonal);
  }
  return matrix;
}

Eigen::VectorXd MakeRhs(std::int64_t n) {
  Eigen::VectorXd rhs(n);
  for (std::int64_t k = 0; k < n; ++k) rhs[k] = std::sin(1.0 + 0.9 * static_cast<double>(k));
  return rhs;
}

TEST_CASE("the stored pattern keeps the upper triangle with the diagonal last in each column") {
  const BlockSparseMatrix<3> matrix = MakeMatrix(1.0);
  const SparsePattern& pattern = matrix.pattern();
  REQUIRE(pattern.dimension == 15);
  for (std::int64_t c = 0; c < pattern.dimension; ++c) {
    CHECK(pattern.row_indices[matrix.DiagonalIndex(c)] == c);
    for (std::int64_t k = pattern.column_starts[c] + 1; k < pattern.column_starts[c + 1]; ++k) {
      CHECK(pattern.row_indices[k - 1] < pattern.row_indices[k]);
    }
  }
}

TEST_CASE("CHOLMOD solves agree with a dense LDLT, before and after refactorisation") {
  SparseCholesky cholesky;
  BlockSparseMatrix<3> matrix = MakeMatrix(1.0);
  REQUIRE_FALSE(cholesky.Analyze(matrix.pattern()));
  for (const double scale : {1.0, -2.0, 0.5}) {
    INFO("scale " << scale);
    matrix = MakeMatrix(scale);  // same pattern, new values: no new analysis
    REQUIRE_FALSE(cholesky.Factorize(matrix.values()));
    const Eigen::VectorXd rhs = MakeRhs(15);
    Eigen::VectorXd sparse_solution;
    REQUIRE_FALSE(cholesky.Solve(rhs, &sparse_solution));
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(matrix.ToDense());
    REQUIRE(ldlt.info() == Eigen::Success);
    const Eigen::VectorXd dense_solution = ldlt.solve(rhs);
    CHECK((sparse_solution - dense_solution).norm() < 1e-12 * dense_solution.norm());
  }
  CHECK(std::string(SparseCholesky::Mode()) == "cholmod simplicial, AMD ordering");
}

TEST_CASE("a matrix that is not positive definite is an error, not a crash") {
  SparseCholesky cholesky;
  BlockSparseMatrix<3> matrix = MakeMatrix(1.0);
  REQUIRE_FALSE(cholesky.Analyze(matrix.pattern()));
  matrix.values()[matrix.DiagonalIndex(7)] = -50.0;
  const Status status = cholesky.Factorize(matrix.values());
  REQUIRE(status);
  CHECK(status->message.rfind("cholmod: matrix is not positive definite", 0) == 0);
}

}  // namespace
}  // namespace adit::slam
