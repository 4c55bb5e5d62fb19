#include "core/solver/sparse_ldlt.h"

#include <cmath>

namespace apfplan {

void SparseLdlt::analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  n_ = n;
  const auto un = static_cast<size_t>(n);
  parent_.assign(un, -1);
  lnz_.assign(un, 0);
  flag_.assign(un, 0);
  pattern_.assign(un, 0);
  lp_.assign(un + 1, 0);
  d_.assign(un, 0.0);
  y_.assign(un, 0.0);
  // Row k of L has a nonzero in column i for every i on the tree path from an entry (i, k) of
  // the upper triangle up to k; counting those walks gives the column counts.
  for (int k = 0; k < n; ++k) {
    flag_[static_cast<size_t>(k)] = k;
    for (int p = col_ptr[static_cast<size_t>(k)]; p < col_ptr[static_cast<size_t>(k) + 1]; ++p) {
      int i = row_idx[static_cast<size_t>(p)];
      if (i >= k) continue;
      for (; flag_[static_cast<size_t>(i)] != k; i = parent_[static_cast<size_t>(i)]) {
        if (parent_[static_cast<size_t>(i)] == -1) parent_[static_cast<size_t>(i)] = k;
        ++lnz_[static_cast<size_t>(i)];
        flag_[static_cast<size_t>(i)] = k;
      }
    }
  }
  for (size_t k = 0; k < un; ++k) lp_[k + 1] = lp_[k] + lnz_[k];
  li_.assign(static_cast<size_t>(lp_[un]), 0);
  lx_.assign(static_cast<size_t>(lp_[un]), 0.0);
}

bool SparseLdlt::factorize(const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
                           const std::vector<double>& values, const std::vector<double>& pivot_sign,
                           double pivot_floor, double pivot_replacement, int& replaced) {
  replaced = 0;
  const int n = n_;
  int* const flag = flag_.data();
  int* const pattern = pattern_.data();
  int* const lnz = lnz_.data();
  int* const li = li_.data();
  const int* const lp = lp_.data();
  const int* const parent = parent_.data();
  double* const lx = lx_.data();
  double* const d = d_.data();
  double* const y = y_.data();
  for (int k = 0; k < n; ++k) {
    // Scatter column k of the upper triangle into y and find the pattern of row k of L
    // (the reach of its entries in the elimination tree), in topological order.
    y[k] = 0.0;
    int top = n;
    flag[k] = k;
    lnz[k] = 0;
    for (int p = col_ptr[static_cast<size_t>(k)]; p < col_ptr[static_cast<size_t>(k) + 1]; ++p) {
      int i = row_idx[static_cast<size_t>(p)];
      y[i] += values[static_cast<size_t>(p)];
      int len = 0;
      for (; flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    // Sparse triangular solve for row k of L, then the pivot d_k.
    double dk = y[k];
    y[k] = 0.0;
    for (; top < n; ++top) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int p_end = lp[i] + lnz[i];
      int p = lp[i];
      for (; p < p_end; ++p) y[li[p]] -= lx[p] * yi;
      const double l_ki = yi / d[i];
      dk -= l_ki * yi;
      li[p] = k;
      lx[p] = l_ki;
      ++lnz[i];
    }
    if (!std::isfinite(dk)) return false;
    const double sign = pivot_sign[static_cast<size_t>(k)];
    if (sign * dk < pivot_floor) {
      dk = sign * pivot_replacement;
      ++replaced;
    }
    d[k] = dk;
  }
  return true;
}

void SparseLdlt::solve(double* x) const {
  const int n = n_;
  const int* const lp = lp_.data();
  const int* const li = li_.data();
  const double* const lx = lx_.data();
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    for (int p = lp[j]; p < lp[j + 1]; ++p) x[li[p]] -= lx[p] * xj;
  }
  for (int j = 0; j < n; ++j) x[j] /= d_[static_cast<size_t>(j)];
  for (int j = n - 1; j >= 0; --j) {
    double xj = x[j];
    for (int p = lp[j]; p < lp[j + 1]; ++p) xj -= lx[p] * x[li[p]];
    x[j] = xj;
  }
}

}  // namespace apfplan
