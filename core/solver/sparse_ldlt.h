#pragma once

#include <vector>

namespace apfplan {

/// LDL' factorisation without pivoting of a sparse symmetric matrix given by its upper
/// triangle, for the quasi-definite KKT systems of IpmQpSolver. Up-looking algorithm on the
/// elimination tree (T. A. Davis, "Algorithm 849: a concise sparse Cholesky factorization
/// package", ACM TOMS 31(4), 2005). The symbolic phase (tree, column counts, the pattern of
/// every row of L and where each of its entries is stored) runs once per pattern; the numeric
/// phase then needs no tree walks, and factorize() and solve() allocate nothing. The matrix must
/// already be in its elimination order (the caller applies a fill-reducing permutation).
///
/// Pivots get the sign the caller expects (+1 primal, -1 dual block of a quasi-definite
/// matrix); a pivot of the wrong sign or smaller than `pivot_floor` in magnitude is replaced by
/// sign * `pivot_replacement` (dynamic regularisation), which iterative refinement corrects.
class SparseLdlt {
 public:
  /// col_ptr/row_idx: CSC of the upper triangle, rows sorted or not, every diagonal present.
  void analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx);

  /// values: one per entry of the pattern given to analyze(). Returns false when a pivot is
  /// not finite. `replaced` counts dynamically regularised pivots.
  bool factorize(const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
                 const std::vector<double>& values, const std::vector<double>& pivot_sign,
                 double pivot_floor, double pivot_replacement, int& replaced);

  /// x <- (L D L')^{-1} x, in place.
  void solve(double* x) const;

  int size() const { return n_; }
  long nonzeros_l() const { return static_cast<long>(li_.size()); }

 private:
  int n_ = 0;
  std::vector<int> lp_, li_;            // L by columns (strictly lower part)
  std::vector<int> row_ptr_, row_col_;  // L by rows: columns of row k, ascending
  std::vector<int> row_pos_;            // position in li_/lx_ of each entry of row_col_
  std::vector<double> lx_, d_, d_inv_, y_;
};

}  // namespace apfplan
