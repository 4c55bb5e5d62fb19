// SparseLdlt against a dense LU solve on random sparse quasi-definite matrices (positive
// definite block, negative definite block, random coupling), with and without fill.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <numeric>
#include <random>

#include "core/solver/sparse_ldlt.h"

namespace apfplan {
namespace {

struct UpperCsc {
  std::vector<int> col_ptr, row_idx;
  std::vector<double> val;
};

UpperCsc to_upper_csc(const Eigen::MatrixXd& k) {
  UpperCsc m;
  m.col_ptr.push_back(0);
  for (int c = 0; c < k.cols(); ++c) {
    for (int r = c; r >= 0; --r) {  // deliberately unsorted rows
      if (k(r, c) != 0.0 || r == c) {
        m.row_idx.push_back(r);
        m.val.push_back(k(r, c));
      }
    }
    m.col_ptr.push_back(static_cast<int>(m.row_idx.size()));
  }
  return m;
}

TEST(SparseLdlt, SolvesQuasiDefiniteSystems) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution sparse(0.1);
  for (int trial = 0; trial < 20; ++trial) {
    const int np = 5 + trial, nd = 2 + trial / 2, n = np + nd;
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(np, np);
    for (int i = 0; i < np; ++i) {
      for (int j = 0; j < np; ++j) {
        if (sparse(rng)) h(i, j) = u(rng);
      }
    }
    k.topLeftCorner(np, np) = h * h.transpose() + Eigen::MatrixXd::Identity(np, np);
    for (int i = 0; i < nd; ++i) {
      for (int j = 0; j < np; ++j) {
        if (sparse(rng) || j == i) k(np + i, j) = k(j, np + i) = u(rng);
      }
      k(np + i, np + i) = -0.01;
    }
    // A symmetric permutation must not matter (quasi-definite matrices factorise in any order).
    std::vector<int> perm(static_cast<size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    Eigen::MatrixXd kp(n, n);
    std::vector<double> sign(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) kp(i, j) = k(perm[static_cast<size_t>(i)], perm[static_cast<size_t>(j)]);
      sign[static_cast<size_t>(i)] = perm[static_cast<size_t>(i)] < np ? 1.0 : -1.0;
    }
    const UpperCsc m = to_upper_csc(kp);
    SparseLdlt ldlt;
    ldlt.analyze(n, m.col_ptr, m.row_idx);
    int replaced = -1;
    ASSERT_TRUE(ldlt.factorize(m.col_ptr, m.row_idx, m.val, sign, 1e-14, 1e-8, replaced));
    EXPECT_EQ(replaced, 0);
    Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
    Eigen::VectorXd x = b;
    ldlt.solve(x.data());
    const Eigen::VectorXd expected = kp.partialPivLu().solve(b);
    EXPECT_LT((x - expected).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + expected.norm()))
        << "trial " << trial;
  }
}

TEST(SparseLdlt, ReplacesPivotsOfTheWrongSign) {
  // [1 2; 2 1] expected positive definite: the second pivot 1 - 4 = -3 gets replaced.
  const std::vector<int> col_ptr{0, 1, 3}, row_idx{0, 0, 1};
  const std::vector<double> val{1.0, 2.0, 1.0}, sign{1.0, 1.0};
  SparseLdlt ldlt;
  ldlt.analyze(2, col_ptr, row_idx);
  int replaced = 0;
  ASSERT_TRUE(ldlt.factorize(col_ptr, row_idx, val, sign, 1e-14, 1e-8, replaced));
  EXPECT_EQ(replaced, 1);
}

}  // namespace
}  // namespace apfplan
