// A 6n × 6n sparse matrix with dense 6 × 6 blocks in compressed-column form (64-bit
// indices), its pattern fixed per pair list so refills touch values only. Not a solver.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace oobleck {

using Index64 = std::int64_t;

class BlockSparseMatrix {
 public:
  static constexpr int block = 6;
  using Block = Eigen::Matrix<double, 6, 6>;

  BlockSparseMatrix() = default;
  // Diagonal blocks for every one of n block rows, plus (i, j) and (j, i) for each pair.
  BlockSparseMatrix(std::size_t n, const std::vector<std::pair<int, int>>& pairs);

  Index64 rows() const { return static_cast<Index64>(6 * n_); }
  std::size_t block_rows() const { return n_; }
  Index64 nonzeros() const { return static_cast<Index64>(values_.size()); }
  // Handle of a stored block; −1 when (bi, bj) is structurally zero.
  int block_handle(int bi, int bj) const;
  int diagonal_handle(int bi) const { return diagonal_[bi]; }

  void set_zero();
  void add_block(int handle, const Block& b);
  void add_block_transposed(int handle, const Block& b);
  void add_diagonal(int bi, int local, double value);  // entry (6bi + local, 6bi + local)

  // y = A x
  void multiply(const double* x, double* y) const;
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;

  // Index of the mirrored entry (row ↔ column) of every stored value (the pattern is
  // symmetric), for forming symmetric parts.
  const std::vector<Index64>& transpose_index() const;

  // Raw CSC arrays (full pattern, both triangles), for the solver backends.
  const std::vector<Index64>& column_pointers() const { return colptr_; }
  const std::vector<Index64>& row_indices() const { return rowind_; }
  std::vector<double>& values() { return values_; }
  const std::vector<double>& values() const { return values_; }

 private:
  struct BlockSlot {
    Index64 base;    // value index of entry (0, 0)
    Index64 stride;  // distance between consecutive columns of the block
  };
  std::size_t n_ = 0;
  std::vector<Index64> colptr_, rowind_;
  std::vector<double> values_;
  std::vector<BlockSlot> blocks_;
  std::vector<int> diagonal_;
  std::vector<std::vector<std::pair<int, int>>> column_blocks_;  // per block column: (block row, handle)
  mutable std::vector<Index64> transpose_;
};

}  // namespace oobleck
