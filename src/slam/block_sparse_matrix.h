// A symmetric matrix made of B x B blocks on a fixed block pattern, stored as the scalar
// upper triangle in compressed-column form (slam/sparse_cholesky.h's SparsePattern), so the
// normal equations of a pose graph (B = 3) or of the chordal relaxation (B = 2) are filled
// in place each iteration and the symbolic factorisation is reused.
//
// Layout: in block column j the stored blocks are the off-diagonal blocks (i, j), i < j, in
// increasing i, then the diagonal block's upper triangle; so the last entry of every scalar
// column is its diagonal.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "base/check.h"
#include "slam/sparse_cholesky.h"

namespace adit::slam {

template <int B>
class BlockSparseMatrix {
 public:
  using Block = Eigen::Matrix<double, B, B>;

  // Where one stored block lives: its block column and its rank among the column's blocks.
  struct Slot {
    std::int64_t column_block = 0;
    std::int64_t rank = 0;
  };

  // `pairs`: the off-diagonal blocks (i, j) that may be non-zero, in any order, either
  // orientation, duplicates allowed; every diagonal block is stored.
  BlockSparseMatrix(std::int64_t block_count, const std::vector<std::pair<std::int64_t, std::int64_t>>& pairs)
      : block_count_(block_count) {
    ADIT_CHECK(block_count > 0);
    // The row blocks of each block column, in one array (counting sort by column, then each
    // column sorted and de-duplicated): no per-column containers, no map.
    std::vector<std::int64_t> column_fill(block_count + 1, 0);
    for (const auto& [a, b] : pairs) {
      ADIT_CHECK(a >= 0 && a < block_count && b >= 0 && b < block_count);
      if (a != b) ++column_fill[std::max(a, b) + 1];
    }
    for (std::int64_t j = 0; j < block_count; ++j) column_fill[j + 1] += column_fill[j];
    std::vector<std::int64_t> rows(static_cast<std::size_t>(column_fill[block_count]));
    {
      std::vector<std::int64_t> next(column_fill.begin(), column_fill.end() - 1);
      for (const auto& [a, b] : pairs) {
        if (a != b) rows[static_cast<std::size_t>(next[std::max(a, b)]++)] = std::min(a, b);
      }
    }
    block_row_starts_.assign(block_count + 1, 0);
    block_rows_.reserve(rows.size());
    for (std::int64_t j = 0; j < block_count; ++j) {
      const auto begin = rows.begin() + column_fill[j];
      const auto end = rows.begin() + column_fill[j + 1];
      std::sort(begin, end);
      block_rows_.insert(block_rows_.end(), begin, std::unique(begin, end));
      block_row_starts_[j + 1] = static_cast<std::int64_t>(block_rows_.size());
    }
    pattern_.dimension = block_count * B;
    pattern_.column_starts.assign(pattern_.dimension + 1, 0);
    const std::int64_t off_diagonal = static_cast<std::int64_t>(block_rows_.size());
    pattern_.row_indices.reserve(static_cast<std::size_t>(off_diagonal * B * B + block_count * B * (B + 1) / 2));
    for (std::int64_t j = 0; j < block_count; ++j) {
      for (int c = 0; c < B; ++c) {
        const std::int64_t column = j * B + c;
        for (std::int64_t k = block_row_starts_[j]; k < block_row_starts_[j + 1]; ++k) {
          for (int r = 0; r < B; ++r) pattern_.row_indices.push_back(block_rows_[k] * B + r);
        }
        for (int r = 0; r <= c; ++r) pattern_.row_indices.push_back(j * B + r);
        pattern_.column_starts[column + 1] = static_cast<std::int64_t>(pattern_.row_indices.size());
      }
    }
    values_.assign(pattern_.row_indices.size(), 0.0);
  }

  const SparsePattern& pattern() const { return pattern_; }
  const std::vector<double>& values() const { return values_; }
  std::vector<double>& values() { return values_; }
  std::int64_t block_count() const { return block_count_; }

  void SetZero() { std::fill(values_.begin(), values_.end(), 0.0); }

  // The slot of the off-diagonal block (row_block, column_block), row_block < column_block.
  Slot OffDiagonalSlot(std::int64_t row_block, std::int64_t column_block) const {
    ADIT_CHECK(row_block < column_block && column_block < block_count_);
    const auto begin = block_rows_.begin() + block_row_starts_[column_block];
    const auto end = block_rows_.begin() + block_row_starts_[column_block + 1];
    const auto it = std::lower_bound(begin, end, row_block);
    ADIT_CHECK(it != end && *it == row_block);  // a block of the pattern
    return Slot{column_block, static_cast<std::int64_t>(it - begin)};
  }

  // Adds `block` at (i, j) of the stored upper part: i < j through its slot.
  void AddOffDiagonal(const Slot& slot, const Block& block) {
    for (int c = 0; c < B; ++c) {
      const std::int64_t start = pattern_.column_starts[slot.column_block * B + c] + slot.rank * B;
      for (int r = 0; r < B; ++r) values_[start + r] += block(r, c);
    }
  }

  // Adds the upper triangle of the symmetric `block` at (j, j).
  void AddDiagonal(std::int64_t j, const Block& block) {
    for (int c = 0; c < B; ++c) {
      const std::int64_t start = pattern_.column_starts[j * B + c] + (block_row_starts_[j + 1] - block_row_starts_[j]) * B;
      for (int r = 0; r <= c; ++r) values_[start + r] += block(r, c);
    }
  }

  // Index in values() of scalar diagonal entry k: the last entry of its column.
  std::int64_t DiagonalIndex(std::int64_t k) const { return pattern_.column_starts[k + 1] - 1; }

  // The full symmetric matrix, for tests against dense solvers.
  Eigen::MatrixXd ToDense() const {
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(pattern_.dimension, pattern_.dimension);
    for (std::int64_t c = 0; c < pattern_.dimension; ++c) {
      for (std::int64_t k = pattern_.column_starts[c]; k < pattern_.column_starts[c + 1]; ++k) {
        dense(pattern_.row_indices[k], c) = values_[k];
        dense(c, pattern_.row_indices[k]) = values_[k];
      }
    }
    return dense;
  }

 private:
  std::int64_t block_count_ = 0;
  SparsePattern pattern_;
  std::vector<double> values_;
  std::vector<std::int64_t> block_row_starts_;  // block column j: block_rows_[starts[j], starts[j + 1])
  std::vector<std::int64_t> block_rows_;        // the off-diagonal row blocks, increasing
};

}  // namespace adit::slam
