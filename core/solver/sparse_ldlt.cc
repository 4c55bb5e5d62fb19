#include "core/solver/sparse_ldlt.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

void SparseLdlt::analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  n_ = n;
  const auto un = static_cast<size_t>(n);
  std::vector<int> parent(un, -1), flag(un, 0), lnz(un, 0);
  // Row k of L has a nonzero in column i for every i on the tree path from an entry (i, k) of
  // the upper triangle up to k (Davis, ldl_symbolic); the walk also builds the tree.
  row_ptr_.assign(un + 1, 0);
  row_col_.clear();
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    const auto row_begin = row_col_.size();
    for (int p = col_ptr[k]; p < col_ptr[k + 1]; ++p) {
      int i = row_idx[p];
      if (i >= k) continue;
      for (; flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++lnz[i];
        flag[i] = k;
        row_col_.push_back(i);
      }
    }
    // Ascending columns are a valid elimination order within the row (L is lower triangular).
    std::sort(row_col_.begin() + static_cast<long>(row_begin), row_col_.end());
    row_ptr_[k + 1] = static_cast<int>(row_col_.size());
  }
  lp_.assign(un + 1, 0);
  for (size_t k = 0; k < un; ++k) lp_[k + 1] = lp_[k] + lnz[k];
  li_.assign(static_cast<size_t>(lp_[un]), 0);
  lx_.assign(static_cast<size_t>(lp_[un]), 0.0);
  row_pos_.assign(row_col_.size(), 0);
  std::vector<int> fill(lp_.begin(), lp_.end() - 1);
  for (int k = 0; k < n; ++k) {
    for (int t = row_ptr_[k]; t < row_ptr_[k + 1]; ++t) {
      const auto i = static_cast<size_t>(row_col_[t]);
      row_pos_[t] = fill[i];
      li_[static_cast<size_t>(fill[i]++)] = k;
    }
  }
  d_.assign(un, 0.0);
  d_inv_.assign(un, 0.0);
  y_.assign(un, 0.0);
}

bool SparseLdlt::factorize(const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
                           const std::vector<double>& values, const std::vector<double>& pivot_sign,
                           double pivot_floor, double pivot_replacement, int& replaced) {
  replaced = 0;
  const int n = n_;
  const int* const lp = lp_.data();
  const int* const li = li_.data();
  const int* const row_ptr = row_ptr_.data();
  const int* const row_col = row_col_.data();
  const int* const row_pos = row_pos_.data();
  double* const lx = lx_.data();
  double* const d = d_.data();
  double* const y = y_.data();
  for (int k = 0; k < n; ++k) {
    // Scatter column k of the upper triangle, then the sparse triangular solve for row k of L
    // over its precomputed pattern; entries of column i above row k are final by then.
    for (int p = col_ptr[k]; p < col_ptr[k + 1]; ++p) {
      y[row_idx[p]] += values[p];
    }
    double dk = y[k];
    y[k] = 0.0;
    for (int t = row_ptr[k]; t < row_ptr[k + 1]; ++t) {
      const int i = row_col[t];
      const double yi = y[i];
      y[i] = 0.0;
      const int p_end = row_pos[t];
      for (int p = lp[i]; p < p_end; ++p) y[li[p]] -= lx[p] * yi;
      const double l_ki = yi / d[i];
      dk -= l_ki * yi;
      lx[p_end] = l_ki;
    }
    if (!std::isfinite(dk)) {
      std::fill(y_.begin(), y_.end(), 0.0);  // leave the workspace clean for the next call
      return false;
    }
    const double sign = pivot_sign[k];
    if (sign * dk < pivot_floor) {
      dk = sign * pivot_replacement;
      ++replaced;
    }
    d[k] = dk;
    d_inv_[k] = 1.0 / dk;
  }
  return true;
}

void SparseLdlt::solve(double* x) const {
  const int n = n_;
  const int* const lp = lp_.data();
  const int* const li = li_.data();
  const double* const lx = lx_.data();
  const int* const row_ptr = row_ptr_.data();
  const int* const row_col = row_col_.data();
  const int* const row_pos = row_pos_.data();
  const double* const d_inv = d_inv_.data();
  // L y = b by rows (each x_k a sum over final entries: a shorter dependency chain than the
  // column-wise scatter), then D, then L' by columns.
  for (int k = 0; k < n; ++k) {
    double sum = 0.0;
    for (int t = row_ptr[k]; t < row_ptr[k + 1]; ++t) sum += lx[row_pos[t]] * x[row_col[t]];
    x[k] -= sum;
  }
  for (int j = 0; j < n; ++j) x[j] *= d_inv[j];
  for (int j = n - 1; j >= 0; --j) {
    double sum = 0.0;
    for (int p = lp[j]; p < lp[j + 1]; ++p) sum += lx[p] * x[li[p]];
    x[j] -= sum;
  }
}

}  // namespace apfplan
