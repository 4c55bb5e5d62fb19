// The interior-point back end on its own: every kind of bound (one-sided, two-sided, infinite,
// fixed, on variables and on A_in rows) against the KKT conditions and against Ipopt; the reuse
// of the symbolic analysis; no allocation in the iteration loop; infeasible and unbounded
// problems ending in a status, never in NaN.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "core/solver/ipm_qp_solver.h"
#include "core/solver/ipopt_qp_solver.h"
#include "core/solver/piecewise_jerk.h"
#include "tests/solver/qp_test_util.h"

// Counts global allocations while enabled (replaceable allocation functions, [new.delete]).
// GCC cannot see that the replaced new and delete below pair malloc with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace apfplan {
namespace {

using testing::inf_norm;
using testing::kInf;

SolverParams params(double tolerance = 1e-9) {
  SolverParams p;
  p.max_iterations = 200;
  p.tolerance = tolerance;
  return p;
}

// A random strictly convex QP of 10 variables, 2 equality rows, 4 A_in rows, with each variable
// and each row given a random kind of bound: none, lower, upper, both, or fixed. The bounds are
// placed around a random point that satisfies the equalities, so the problem stays feasible.
QpProblem random_bounded_qp(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> kind(0, 4);
  const int n = 10, m_eq = 2, m_in = 4;
  Eigen::MatrixXd L(n, n);
  for (auto& e : L.reshaped()) e = normal(rng);
  QpProblem qp;
  qp.P = Eigen::MatrixXd(0.3 * L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n)).sparseView();
  qp.q = 5.0 * Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  Eigen::MatrixXd A(m_eq, n), C(m_in, n);
  for (auto& e : A.reshaped()) e = normal(rng);
  for (auto& e : C.reshaped()) e = std::bernoulli_distribution(0.5)(rng) ? normal(rng) : 0.0;
  qp.A_eq = A.sparseView();
  qp.b_eq = A * x0;
  qp.A_in = C.sparseView();
  const auto bounds = [&](double at, double& lower, double& upper) {
    const double below = at - std::abs(normal(rng)) * 0.5, above = at + std::abs(normal(rng)) * 0.5;
    switch (kind(rng)) {
      case 0: lower = -kInf; upper = kInf; break;
      case 1: lower = below; upper = kInf; break;
      case 2: lower = -kInf; upper = above; break;
      case 3: lower = below; upper = above; break;
      default: lower = upper = at; break;
    }
  };
  qp.x_lower.resize(n);
  qp.x_upper.resize(n);
  for (int j = 0; j < n; ++j) bounds(x0[j], qp.x_lower[j], qp.x_upper[j]);
  const Eigen::VectorXd g0 = C * x0;
  qp.in_lower.resize(m_in);
  qp.in_upper.resize(m_in);
  for (int i = 0; i < m_in; ++i) bounds(g0[i], qp.in_lower[i], qp.in_upper[i]);
  return qp;
}

TEST(IpmQpSolver, EveryKindOfBoundMeetsTheKktConditionsAndIpopt) {
  std::mt19937_64 rng(41);
  IpmQpSolver ipm(params());
  IpoptQpSolver ipopt(params());
  int active = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const QpProblem qp = random_bounded_qp(rng);
    const QpSolution a = ipm.solve(qp, nullptr);
    ASSERT_EQ(a.status, QpStatus::kOptimal) << "trial " << trial;
    const testing::KktReport kkt = testing::kkt_report(qp, a);
    EXPECT_LT(kkt.violation, 1e-8) << "trial " << trial;
    EXPECT_LT(kkt.stationarity, 1e-8) << "trial " << trial;
    EXPECT_LT(kkt.wrong_sign, 1e-8) << "trial " << trial;
    EXPECT_LT(kkt.complementarity, 1e-7) << "trial " << trial;
    active += inf_norm(a.z_box) + inf_norm(a.y_in) > 1e-6;
    const QpSolution b = ipopt.solve(qp, nullptr);
    ASSERT_EQ(b.status, QpStatus::kOptimal) << "trial " << trial;
    EXPECT_LT(inf_norm(a.x - b.x), 1e-6) << "trial " << trial;
  }
  EXPECT_GT(active, 45);  // bounds bind in most problems
}

TEST(IpmQpSolver, SymbolicAnalysisIsReusedWhileThePatternIsUnchanged) {
  std::mt19937_64 rng(43);
  PiecewiseJerkSpec spec = testing::random_spec(rng, {150, 150}, false);
  IpmQpSolver solver(params());
  ASSERT_EQ(solver.solve(build_piecewise_jerk_qp(spec), nullptr).status, QpStatus::kOptimal);
  EXPECT_EQ(solver.stats().symbolic_analyses, 1);
  for (int cycle = 0; cycle < 3; ++cycle) {
    for (auto& r : spec.x_ref) r += 0.1;
    spec.x_upper[40] += 0.05;  // values change, the pattern does not
    const QpProblem qp = build_piecewise_jerk_qp(spec);
    const QpSolution reused = solver.solve(qp, nullptr);
    const QpSolution fresh = IpmQpSolver(params()).solve(qp, nullptr);
    ASSERT_EQ(reused.status, QpStatus::kOptimal);
    EXPECT_EQ(inf_norm(reused.x - fresh.x), 0.0);  // the same arithmetic, bit for bit
  }
  EXPECT_EQ(solver.stats().symbolic_analyses, 1);
  // A bound that becomes infinite changes the pattern: a new analysis, and still right.
  spec.x_upper[60] = kInf;
  const QpProblem changed = build_piecewise_jerk_qp(spec);
  const QpSolution sol = solver.solve(changed, nullptr);
  EXPECT_EQ(solver.stats().symbolic_analyses, 2);
  ASSERT_EQ(sol.status, QpStatus::kOptimal);
  EXPECT_LT(piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, sol.x)), 1e-6);
  EXPECT_LT(inf_norm(sol.x - IpoptQpSolver(params()).solve(changed, nullptr).x), 1e-5);
}

TEST(IpmQpSolver, PatternsMetBeforeAreNotAnalysedAgain) {
  // Problems alternating between patterns (a bound that turns finite and back, as the
  // planner's do) keep one analysis per pattern, up to the spare ones kept, and solve bit for
  // bit as a fresh solver does.
  std::mt19937_64 rng(47);
  const PiecewiseJerkSpec base = testing::random_spec(rng, {120, 120}, false);
  std::vector<PiecewiseJerkSpec> specs(4, base);
  specs[1].x_upper[30] = kInf;
  specs[2].x_lower[50] = -kInf;
  specs[3].x_upper[30] = kInf;
  specs[3].x_lower[50] = -kInf;
  IpmQpSolver solver(params());
  for (int round = 0; round < 3; ++round) {
    for (std::size_t k = 0; k < specs.size(); ++k) {
      for (auto& r : specs[k].x_ref) r += 0.01;  // values change every solve
      const QpProblem qp = build_piecewise_jerk_qp(specs[k]);
      const QpSolution reused = solver.solve(qp, nullptr);
      const QpSolution fresh = IpmQpSolver(params()).solve(qp, nullptr);
      ASSERT_EQ(reused.status, QpStatus::kOptimal) << "round " << round << " pattern " << k;
      EXPECT_EQ(reused.iterations, fresh.iterations);
      EXPECT_EQ(inf_norm(reused.x - fresh.x), 0.0) << "round " << round << " pattern " << k;
    }
  }
  EXPECT_EQ(solver.stats().symbolic_analyses, 4);
  // A fifth pattern is analysed; the one it set aside is still kept.
  PiecewiseJerkSpec fifth = base;
  fifth.dx_upper[70] = kInf;
  ASSERT_EQ(solver.solve(build_piecewise_jerk_qp(fifth), nullptr).status, QpStatus::kOptimal);
  EXPECT_EQ(solver.stats().symbolic_analyses, 5);
  const QpProblem back = build_piecewise_jerk_qp(specs[3]);
  const QpSolution again = solver.solve(back, nullptr);
  EXPECT_EQ(solver.stats().symbolic_analyses, 5);
  EXPECT_EQ(inf_norm(again.x - IpmQpSolver(params()).solve(back, nullptr).x), 0.0);
}

TEST(IpmQpSolver, IterationLoopDoesNotAllocate) {
  // Two problems of one pattern that need different numbers of iterations allocate the same:
  // the per-solve buffers (copies of the input, the solution), nothing per iteration.
  std::mt19937_64 rng(47);
  PiecewiseJerkSpec spec = testing::random_spec(rng, {120, 120}, false);
  IpmQpSolver solver(params());
  const QpProblem first = build_piecewise_jerk_qp(spec);
  ASSERT_EQ(solver.solve(first, nullptr).status, QpStatus::kOptimal);  // analysis, sizing
  for (auto& r : spec.x_ref) r = -3.0 * r + 1.0;
  const QpProblem second = build_piecewise_jerk_qp(spec);
  const auto count = [&](const QpProblem& qp, int& iterations) {
    g_allocations = 0;
    g_counting = true;
    const QpSolution sol = solver.solve(qp, nullptr);
    g_counting = false;
    EXPECT_EQ(sol.status, QpStatus::kOptimal);
    EXPECT_FALSE(solver.stats().phase_one_ran);
    iterations = sol.iterations;
    return g_allocations.load();
  };
  int it_first = 0, it_second = 0;
  const long a = count(first, it_first);
  const long b = count(second, it_second);
  EXPECT_NE(it_first, it_second);
  EXPECT_EQ(a, b);
  EXPECT_LT(a, 10);
}

TEST(IpmQpSolver, ContradictoryEqualitiesAreInfeasible) {
  QpProblem qp;
  qp.P = Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 3)).sparseView();
  qp.q = Eigen::Vector3d(1.0, -1.0, 0.5);
  Eigen::MatrixXd A(2, 3);
  A << 1, 1, 0, 1, 1, 0;
  qp.A_eq = A.sparseView();
  qp.b_eq = Eigen::Vector2d(1.0, 2.0);
  qp.A_in.resize(0, 3);
  qp.in_lower.resize(0);
  qp.in_upper.resize(0);
  qp.x_lower = Eigen::Vector3d::Constant(-kInf);
  qp.x_upper = Eigen::Vector3d::Constant(kInf);
  IpmQpSolver solver(params());
  const QpSolution sol = solver.solve(qp, nullptr);
  EXPECT_EQ(sol.status, QpStatus::kInfeasible);
  EXPECT_TRUE(sol.x.allFinite());
  // Free variables: no box bounds the proximal term's share, so the verdict is confirmed by a
  // re-centred solve.
  EXPECT_GE(solver.stats().phase_one_solves, 2);
}

TEST(IpmQpSolver, ContradictoryRowsAndBoundsAreInfeasible) {
  // x0 + x1 >= 3 with 0 <= x <= 1.
  QpProblem qp;
  qp.P = Eigen::MatrixXd(Eigen::MatrixXd::Identity(2, 2)).sparseView();
  qp.q = Eigen::Vector2d::Zero();
  qp.A_eq.resize(0, 2);
  qp.b_eq.resize(0);
  qp.A_in = Eigen::MatrixXd(Eigen::RowVector2d(1.0, 1.0)).sparseView();
  qp.in_lower = Eigen::VectorXd::Constant(1, 3.0);
  qp.in_upper = Eigen::VectorXd::Constant(1, kInf);
  qp.x_lower = Eigen::Vector2d::Zero();
  qp.x_upper = Eigen::Vector2d::Ones();
  IpmQpSolver solver(params());
  const QpSolution sol = solver.solve(qp, nullptr);
  EXPECT_EQ(sol.status, QpStatus::kInfeasible);
  EXPECT_TRUE(solver.stats().phase_one_ran);
  // Every variable boxed in [0, 1] and a violation of 1, far beyond the 1e-8 the proximal term
  // can add within the box: decided by one elastic LP, without a re-centring.
  EXPECT_EQ(solver.stats().phase_one_solves, 1);
  // The returned point is one of least l1 violation of the rows within the bounds (the
  // elastic LP keeps the variables' bounds hard): inside the box, the row short by 1.
  for (int j = 0; j < 2; ++j) {
    EXPECT_GE(sol.x[j], -1e-9);
    EXPECT_LE(sol.x[j], 1.0 + 1e-9);
  }
  EXPECT_NEAR(3.0 - sol.x[0] - sol.x[1], 1.0, 1e-5);
}

TEST(IpmQpSolver, UnboundedProblemEndsWithoutNaN) {
  // min -x0 - x1 with only x >= 0: no minimum.
  QpProblem qp;
  qp.P.resize(2, 2);
  qp.q = Eigen::Vector2d(-1.0, -1.0);
  qp.A_eq.resize(0, 2);
  qp.b_eq.resize(0);
  qp.A_in.resize(0, 2);
  qp.in_lower.resize(0);
  qp.in_upper.resize(0);
  qp.x_lower = Eigen::Vector2d::Zero();
  qp.x_upper = Eigen::Vector2d::Constant(kInf);
  const QpSolution sol = IpmQpSolver(params()).solve(qp, nullptr);
  EXPECT_NE(sol.status, QpStatus::kOptimal);
  EXPECT_NE(sol.status, QpStatus::kInfeasible);  // feasible, just unbounded
  EXPECT_TRUE(sol.x.allFinite());
  EXPECT_TRUE(std::isfinite(sol.objective));
}

TEST(IpmQpSolver, IterationCapIsRespected) {
  std::mt19937_64 rng(53);
  const QpProblem qp = build_piecewise_jerk_qp(testing::random_spec(rng, {100, 100}, false));
  SolverParams p = params();
  p.max_iterations = 3;
  const QpSolution sol = IpmQpSolver(p).solve(qp, nullptr);
  EXPECT_EQ(sol.status, QpStatus::kMaxIterations);
  EXPECT_LE(sol.iterations, 3);
  EXPECT_TRUE(sol.x.allFinite());
}

}  // namespace
}  // namespace apfplan
