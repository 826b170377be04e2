#include "oobleck/linalg/block_sparse.hpp"

#include <algorithm>
#include <stdexcept>

namespace oobleck {

BlockSparseMatrix::BlockSparseMatrix(std::size_t n, const std::vector<std::pair<int, int>>& pairs) : n_(n) {
  std::vector<std::vector<int>> rows_of(n);
  for (std::size_t b = 0; b < n; ++b) rows_of[b].push_back(static_cast<int>(b));
  for (auto [i, j] : pairs) {
    if (i == j || i < 0 || j < 0 || static_cast<std::size_t>(i) >= n || static_cast<std::size_t>(j) >= n)
      throw std::invalid_argument("BlockSparseMatrix: bad pair");
    rows_of[j].push_back(i);
    rows_of[i].push_back(j);
  }
  colptr_.assign(6 * n + 1, 0);
  column_blocks_.resize(n);
  diagonal_.assign(n, -1);
  Index64 offset = 0;
  for (std::size_t bj = 0; bj < n; ++bj) {
    auto& r = rows_of[bj];
    std::sort(r.begin(), r.end());
    if (std::adjacent_find(r.begin(), r.end()) != r.end())
      throw std::invalid_argument("BlockSparseMatrix: duplicate pair");
    const Index64 nb = static_cast<Index64>(r.size());
    for (int c = 0; c < 6; ++c) colptr_[6 * bj + c] = offset + c * 6 * nb;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const int handle = static_cast<int>(blocks_.size());
      blocks_.push_back({offset + 6 * static_cast<Index64>(k), 6 * nb});
      column_blocks_[bj].push_back({r[k], handle});
      if (r[k] == static_cast<int>(bj)) diagonal_[bj] = handle;
    }
    offset += 36 * nb;
  }
  colptr_[6 * n] = offset;
  rowind_.resize(offset);
  for (std::size_t bj = 0; bj < n; ++bj)
    for (auto [bi, handle] : column_blocks_[bj])
      for (int c = 0; c < 6; ++c)
        for (int a = 0; a < 6; ++a) rowind_[blocks_[handle].base + c * blocks_[handle].stride + a] = 6 * bi + a;
  values_.assign(offset, 0.0);
}

int BlockSparseMatrix::block_handle(int bi, int bj) const {
  const auto& col = column_blocks_[bj];
  auto it = std::lower_bound(col.begin(), col.end(), std::pair<int, int>{bi, -1});
  return (it != col.end() && it->first == bi) ? it->second : -1;
}

const std::vector<Index64>& BlockSparseMatrix::transpose_index() const {
  if (!transpose_.empty() || values_.empty()) return transpose_;
  transpose_.resize(values_.size());
  for (std::size_t bj = 0; bj < n_; ++bj)
    for (auto [bi, handle] : column_blocks_[bj]) {
      const BlockSlot a = blocks_[handle], b = blocks_[block_handle(static_cast<int>(bj), bi)];
      for (int c = 0; c < 6; ++c)
        for (int r = 0; r < 6; ++r) transpose_[a.base + c * a.stride + r] = b.base + r * b.stride + c;
    }
  return transpose_;
}

void BlockSparseMatrix::set_zero() { std::fill(values_.begin(), values_.end(), 0.0); }

void BlockSparseMatrix::add_block(int handle, const Block& b) {
  const auto [base, stride] = blocks_[handle];
  for (int c = 0; c < 6; ++c)
    for (int a = 0; a < 6; ++a) values_[base + c * stride + a] += b(a, c);
}

void BlockSparseMatrix::add_block_transposed(int handle, const Block& b) {
  const auto [base, stride] = blocks_[handle];
  for (int c = 0; c < 6; ++c)
    for (int a = 0; a < 6; ++a) values_[base + c * stride + a] += b(c, a);
}

void BlockSparseMatrix::add_diagonal(int bi, int local, double value) {
  const auto [base, stride] = blocks_[diagonal_[bi]];
  values_[base + local * stride + local] += value;
}

void BlockSparseMatrix::multiply(const double* x, double* y) const {
  const Index64 n = rows();
  std::fill(y, y + n, 0.0);
  for (Index64 c = 0; c < n; ++c) {
    const double xc = x[c];
    for (Index64 k = colptr_[c]; k < colptr_[c + 1]; ++k) y[rowind_[k]] += values_[k] * xc;
  }
}

void BlockSparseMatrix::multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  y.resize(rows());
  multiply(x.data(), y.data());
}

}  // namespace oobleck
