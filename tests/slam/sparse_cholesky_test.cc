// Tests of the CHOLMOD wrapper (slam/sparse_cholesky.h) and the block pattern
// (slam/block_sparse_matrix.h): solves against Eigen's dense LDLT on small block matrices,
// refactorisation with new values on the analysed pattern, and a non-positive-definite matrix
// reported as an error.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <string>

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

// A larger block matrix whose AMD ordering is far from the identity: a ring of `blocks`
// blocks, each also tied to the block `blocks / 2` ahead, with values that change with
// `iteration` (as the LM loop refills H on its fixed pattern).
BlockSparseMatrix<3> MakeRingWithChords(std::int64_t blocks, int iteration) {
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (std::int64_t j = 0; j < blocks; ++j) {
    pairs.emplace_back(j, (j + 1) % blocks);
    if (j % 3 == 0) pairs.emplace_back((j + blocks / 2) % blocks, j);  // either orientation
  }
  BlockSparseMatrix<3> matrix(blocks, pairs);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    Block3 block;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        block(r, c) = 0.3 * std::sin(0.7 * static_cast<double>(k) + 1.3 * r - 0.4 * c + 0.9 * iteration);
      }
    }
    const std::int64_t i = std::min(pairs[k].first, pairs[k].second);
    const std::int64_t j = std::max(pairs[k].first, pairs[k].second);
    if (i != j) matrix.AddOffDiagonal(matrix.OffDiagonalSlot(i, j), block);
  }
  for (std::int64_t j = 0; j < blocks; ++j) {
    Block3 diagonal = Block3::Identity() * (4.0 + std::cos(0.5 * static_cast<double>(j) + iteration));
    diagonal(0, 1) = diagonal(1, 0) = 0.2;
    diagonal(1, 2) = diagonal(2, 1) = -0.1 * iteration;
    matrix.AddDiagonal(j, diagonal);
  }
  return matrix;
}

TEST_CASE("one analysis, many refactorisations and solves: each agrees with a dense LDLT") {
  // The wrapper stores the matrix permuted once (docs/pose_graph.md); a wrong value map or a
  // stale buffer shows as a wrong solution on some iteration, right-hand side or re-analysis.
  SparseCholesky cholesky;
  for (const std::int64_t blocks : {40, 17}) {  // a second Analyze on another pattern
    INFO("blocks " << blocks);
    REQUIRE_FALSE(cholesky.Analyze(MakeRingWithChords(blocks, 0).pattern()));
    for (int iteration = 0; iteration < 6; ++iteration) {
      INFO("iteration " << iteration);
      const BlockSparseMatrix<3> matrix = MakeRingWithChords(blocks, iteration);
      REQUIRE_FALSE(cholesky.Factorize(matrix.values()));
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(matrix.ToDense());
      REQUIRE(ldlt.info() == Eigen::Success);
      for (int shift = 0; shift < 3; ++shift) {
        const Eigen::VectorXd rhs = MakeRhs(3 * blocks + shift).tail(3 * blocks);
        Eigen::VectorXd sparse_solution;
        REQUIRE_FALSE(cholesky.Solve(rhs, &sparse_solution));
        const Eigen::VectorXd dense_solution = ldlt.solve(rhs);
        CHECK((sparse_solution - dense_solution).norm() < 1e-12 * dense_solution.norm());
      }
    }
  }
}

TEST_CASE("the block ordering (Analyze with block_size 3) solves as the scalar one") {
  // AMD on the block graph keeps each block's scalars together; the factor is of the same
  // matrix, so both agree with the dense LDLT (and with each other to round-off).
  for (const std::int64_t blocks : {40, 17}) {
    INFO("blocks " << blocks);
    const BlockSparseMatrix<3> matrix = MakeRingWithChords(blocks, 3);
    const Eigen::VectorXd rhs = MakeRhs(3 * blocks);
    Eigen::VectorXd solutions[2];
    for (const int block_size : {1, 3}) {
      SparseCholesky cholesky;
      REQUIRE_FALSE(cholesky.Analyze(matrix.pattern(), block_size));
      REQUIRE_FALSE(cholesky.Factorize(matrix.values()));
      REQUIRE_FALSE(cholesky.Solve(rhs, &solutions[block_size == 1 ? 0 : 1]));
    }
    const Eigen::VectorXd dense_solution = Eigen::LDLT<Eigen::MatrixXd>(matrix.ToDense()).solve(rhs);
    CHECK((solutions[1] - dense_solution).norm() < 1e-12 * dense_solution.norm());
    CHECK((solutions[0] - solutions[1]).norm() < 1e-12 * dense_solution.norm());
  }
}

TEST_CASE("a hub block (columns longer than the insertion-sort bound) is stored right") {
  // Block 0 is tied to every other block: after AMD its column (or row) holds ~3 x 29
  // entries, so Analyze sorts it the O(d log d) way; a wrong value map shows as a wrong solve.
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  const std::int64_t blocks = 30;
  for (std::int64_t j = 1; j < blocks; ++j) {
    pairs.emplace_back(0, j);
    pairs.emplace_back(j, (j % (blocks - 1)) + 1);
  }
  BlockSparseMatrix<3> matrix(blocks, pairs);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    Block3 block;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) block(r, c) = 0.05 * std::cos(0.3 * static_cast<double>(k) + r - 2.0 * c);
    }
    const std::int64_t i = std::min(pairs[k].first, pairs[k].second);
    const std::int64_t j = std::max(pairs[k].first, pairs[k].second);
    if (i != j) matrix.AddOffDiagonal(matrix.OffDiagonalSlot(i, j), block);
  }
  for (std::int64_t j = 0; j < blocks; ++j) matrix.AddDiagonal(j, Block3::Identity() * (j == 0 ? 30.0 : 3.0));
  const Eigen::VectorXd rhs = MakeRhs(3 * blocks);
  const Eigen::VectorXd dense_solution = Eigen::LDLT<Eigen::MatrixXd>(matrix.ToDense()).solve(rhs);
  for (const int block_size : {1, 3}) {
    INFO("block_size " << block_size);
    SparseCholesky cholesky;
    REQUIRE_FALSE(cholesky.Analyze(matrix.pattern(), block_size));
    REQUIRE_FALSE(cholesky.Factorize(matrix.values()));
    Eigen::VectorXd sparse_solution;
    REQUIRE_FALSE(cholesky.Solve(rhs, &sparse_solution));
    CHECK((sparse_solution - dense_solution).norm() < 1e-12 * dense_solution.norm());
  }
}

TEST_CASE("a failed factorisation leaves the wrapper usable for the next values") {
  // The optimizer treats a non-positive-definite damped system as a rejected step and
  // factors again with more damping on the same analysis.
  SparseCholesky cholesky;
  BlockSparseMatrix<3> matrix = MakeRingWithChords(20, 1);
  REQUIRE_FALSE(cholesky.Analyze(matrix.pattern()));
  matrix.values()[matrix.DiagonalIndex(31)] = -10.0;
  REQUIRE(cholesky.Factorize(matrix.values()));
  matrix = MakeRingWithChords(20, 1);
  REQUIRE_FALSE(cholesky.Factorize(matrix.values()));
  const Eigen::VectorXd rhs = MakeRhs(60);
  Eigen::VectorXd sparse_solution;
  REQUIRE_FALSE(cholesky.Solve(rhs, &sparse_solution));
  const Eigen::VectorXd dense_solution = Eigen::LDLT<Eigen::MatrixXd>(matrix.ToDense()).solve(rhs);
  CHECK((sparse_solution - dense_solution).norm() < 1e-12 * dense_solution.norm());
}

TEST_CASE("two wrappers on the same matrix give the same bits") {
  const BlockSparseMatrix<3> matrix = MakeRingWithChords(40, 2);
  const Eigen::VectorXd rhs = MakeRhs(120);
  Eigen::VectorXd solutions[2];
  for (Eigen::VectorXd& solution : solutions) {
    SparseCholesky cholesky;
    REQUIRE_FALSE(cholesky.Analyze(matrix.pattern()));
    REQUIRE_FALSE(cholesky.Factorize(matrix.values()));
    REQUIRE_FALSE(cholesky.Solve(rhs, &solution));
  }
  for (std::int64_t k = 0; k < rhs.size(); ++k) CHECK(solutions[0][k] == solutions[1][k]);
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
