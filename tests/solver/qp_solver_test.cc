// Each QP back end against closed forms and properties: the direct KKT solution when only
// equalities bind, feasibility of every optimal answer, a detected infeasibility, mirror
// symmetry, multiplier signs, and the options of a reused solver not leaking between solves.
#include "core/solver/qp_solver.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

#include "core/solver/piecewise_jerk.h"
#include "tests/solver/qp_test_util.h"

namespace apfplan {
namespace {

using testing::inf_norm;
using testing::kInf;

SolverParams test_params() {
  SolverParams p;
  p.max_iterations = 500;
  p.tolerance = 1e-9;
  return p;
}

class QpBackendTest : public ::testing::TestWithParam<QpBackend> {
 protected:
  std::unique_ptr<QpSolver> solver_ = make_qp_solver(GetParam(), test_params());
};

// A random strictly convex QP with equality rows and bounds far from the solution.
QpProblem random_equality_qp(std::mt19937_64& rng, int n, int m) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd L(n, n);
  for (auto& e : L.reshaped()) e = normal(rng);
  const Eigen::MatrixXd P = L * L.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd A(m, n);
  for (auto& e : A.reshaped()) e = normal(rng);
  QpProblem qp;
  qp.P = P.sparseView();
  qp.q = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  qp.A_eq = A.sparseView();
  qp.b_eq = Eigen::VectorXd::NullaryExpr(m, [&] { return normal(rng); });
  // One A_in row with infinite sides and one far away: neither may change the solution.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, n);
  C(0, 0) = 1.0;
  C(1, 1) = 1.0;
  C(1, 2) = -1.0;
  qp.A_in = C.sparseView();
  qp.in_lower = Eigen::Vector2d(-kInf, -1e3);
  qp.in_upper = Eigen::Vector2d(kInf, 1e3);
  qp.x_lower = Eigen::VectorXd::Constant(n, -1e3);
  qp.x_upper = Eigen::VectorXd::Constant(n, kInf);
  qp.x_upper[3] = 500.0;
  return qp;
}

TEST_P(QpBackendTest, EqualityQpEqualsItsKktSolution) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const QpProblem qp = random_equality_qp(rng, 12, 4);
    const auto kkt = testing::solve_kkt_dense(qp.P, qp.q, qp.A_eq, qp.b_eq);
    ASSERT_LT(inf_norm(kkt.x), 100.0);  // bounds inactive
    const QpSolution sol = solver_->solve(qp, nullptr);
    ASSERT_EQ(sol.status, QpStatus::kOptimal) << to_string(sol.status);
    EXPECT_LT(inf_norm(sol.x - kkt.x), 1e-6);
    EXPECT_LT(inf_norm(sol.y_eq - kkt.y), 1e-6);
    EXPECT_LT(inf_norm(sol.y_in), 1e-6);
    EXPECT_LT(inf_norm(sol.z_box), 1e-6);
    EXPECT_NEAR(sol.objective, qp.objective(kkt.x), 1e-8 * (1 + std::abs(sol.objective)));
  }
}

TEST_P(QpBackendTest, WideBoundsPiecewiseJerkEqualsItsKktSolution) {
  PiecewiseJerkSpec spec = testing::unbounded_spec(60, 0.5);
  spec.init = {0.4, -0.1, 0.02};
  for (int i = 0; i < spec.n; ++i) {
    const auto k = static_cast<size_t>(i);
    spec.x_ref[k] = 0.8 * std::sin(0.1 * i);
    spec.w_x_ref[k] = 1.0 + 0.01 * i;
    spec.x_lower[k] = -50.0;
    spec.x_upper[k] = 50.0;
    spec.dx_lower[k] = -20.0;
    spec.dx_upper[k] = 20.0;
    spec.ddx_lower[k] = -20.0;
    spec.ddx_upper[k] = 20.0;
  }
  spec.dddx_max = 50.0;
  spec.w_dx = 2.0;
  spec.w_ddx = 5.0;
  spec.w_dddx = 30.0;
  const QpProblem qp = build_piecewise_jerk_qp(spec);
  const auto kkt = testing::solve_kkt_dense(qp.P, qp.q, qp.A_eq, qp.b_eq);
  const QpSolution sol = solver_->solve(qp, nullptr);
  ASSERT_EQ(sol.status, QpStatus::kOptimal) << to_string(sol.status);
  EXPECT_LT(inf_norm(sol.x - kkt.x), 1e-6);
  EXPECT_LT(piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, sol.x)), 1e-6);
}

TEST_P(QpBackendTest, OptimalSolutionsSatisfyActiveBounds) {
  std::mt19937_64 rng(19);
  int optimal = 0, with_active_bound = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const PiecewiseJerkSpec spec = testing::random_spec(rng, {20, 120}, false);
    const QpProblem qp = build_piecewise_jerk_qp(spec);
    const QpSolution sol = solver_->solve(qp, nullptr);
    ASSERT_EQ(sol.status, QpStatus::kOptimal) << "trial " << trial << ": " << to_string(sol.status);
    ++optimal;
    EXPECT_LE(piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, sol.x)), 1e-6)
        << "trial " << trial;
    EXPECT_TRUE(sol.x.allFinite());
    // Bounds bind: the equality-only optimum violates the spec.
    const auto kkt = testing::solve_kkt_dense(qp.P, qp.q, qp.A_eq, qp.b_eq);
    if (piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, kkt.x)) > 1e-3) {
      ++with_active_bound;
      EXPECT_LE(qp.objective(kkt.x), sol.objective + 1e-9 * (1 + std::abs(sol.objective)));
    }
  }
  EXPECT_GE(with_active_bound, optimal / 2);
}

TEST_P(QpBackendTest, UnreachableBoundsAreInfeasible) {
  // From rest at x = 0, x''' <= 1 and delta = 0.1 give x_1 <= 1/6 delta^3; demand x_1 >= 1.
  PiecewiseJerkSpec spec = testing::unbounded_spec(30, 0.1);
  spec.dddx_max = 1.0;
  for (auto& v : spec.ddx_lower) v = -2.0;
  for (auto& v : spec.ddx_upper) v = 2.0;
  spec.x_lower[1] = 1.0;
  spec.x_upper[1] = 2.0;
  const QpSolution sol = solver_->solve(build_piecewise_jerk_qp(spec), nullptr);
  EXPECT_EQ(sol.status, QpStatus::kInfeasible) << to_string(sol.status);
  EXPECT_TRUE(sol.x.allFinite());

  // Crossed bounds are reported without iterating.
  PiecewiseJerkSpec crossed = testing::unbounded_spec(10, 0.1);
  crossed.x_lower[4] = 1.0;
  crossed.x_upper[4] = 0.5;
  EXPECT_EQ(solver_->solve(build_piecewise_jerk_qp(crossed), nullptr).status,
            QpStatus::kInfeasible);
}

TEST_P(QpBackendTest, InconsistentSizesAreInvalidInput) {
  QpProblem qp = build_piecewise_jerk_qp(testing::unbounded_spec(10, 0.1));
  qp.x_lower.resize(3);
  EXPECT_EQ(solver_->solve(qp, nullptr).status, QpStatus::kInvalidInput);
  EXPECT_EQ(solver_->solve(QpProblem{}, nullptr).status, QpStatus::kInvalidInput);
  QpProblem nan_q = build_piecewise_jerk_qp(testing::unbounded_spec(10, 0.1));
  nan_q.q[2] = std::nan("");
  EXPECT_EQ(solver_->solve(nan_q, nullptr).status, QpStatus::kInvalidInput);
}

TEST_P(QpBackendTest, MirroredSpecGivesMirroredSolution) {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 5; ++trial) {
    const PiecewiseJerkSpec spec = testing::random_spec(rng, {20, 100}, false);
    const QpSolution a = solver_->solve(build_piecewise_jerk_qp(spec), nullptr);
    const QpSolution b = solver_->solve(build_piecewise_jerk_qp(testing::mirrored(spec)), nullptr);
    ASSERT_EQ(a.status, QpStatus::kOptimal);
    ASSERT_EQ(b.status, QpStatus::kOptimal);
    EXPECT_LT(inf_norm(a.x + b.x), 1e-6) << "trial " << trial;
    EXPECT_NEAR(a.objective, b.objective, 1e-7 * (1 + std::abs(a.objective)));
  }
}

TEST_P(QpBackendTest, ActiveUpperBoundHasPositiveMultiplier) {
  // min (x0 - 2)^2 + (x1 + 2)^2 s.t. x0 <= 1, x1 >= -1, x0 + x1 <= 10 (inactive).
  QpProblem qp;
  qp.P = Eigen::MatrixXd(2.0 * Eigen::MatrixXd::Identity(2, 2)).sparseView();
  qp.q = Eigen::Vector2d(-4.0, 4.0);
  qp.A_eq.resize(0, 2);
  qp.b_eq.resize(0);
  qp.A_in = Eigen::MatrixXd(Eigen::RowVector2d(1.0, 1.0)).sparseView();
  qp.in_lower = Eigen::VectorXd::Constant(1, -kInf);
  qp.in_upper = Eigen::VectorXd::Constant(1, 10.0);
  qp.x_lower = Eigen::Vector2d(-kInf, -1.0);
  qp.x_upper = Eigen::Vector2d(1.0, kInf);
  const QpSolution sol = solver_->solve(qp, nullptr);
  ASSERT_EQ(sol.status, QpStatus::kOptimal);
  EXPECT_NEAR(sol.x[0], 1.0, 1e-7);
  EXPECT_NEAR(sol.x[1], -1.0, 1e-7);
  // Stationarity P x + q + A_in' y_in + z_box = 0: z = (2, -2), y_in = 0.
  EXPECT_NEAR(sol.z_box[0], 2.0, 1e-6);
  EXPECT_NEAR(sol.z_box[1], -2.0, 1e-6);
  EXPECT_NEAR(sol.y_in[0], 0.0, 1e-6);
}

TEST_P(QpBackendTest, WarmStartGivesTheSameSolutionAndLeavesNoState) {
  std::mt19937_64 rng(29);
  const PiecewiseJerkSpec spec = testing::random_spec(rng, {80, 80}, false);
  const QpProblem qp = build_piecewise_jerk_qp(spec);
  const QpSolution cold = solver_->solve(qp, nullptr);
  ASSERT_EQ(cold.status, QpStatus::kOptimal);
  // The next cycle: the reference moved a little; warm from the previous solution.
  PiecewiseJerkSpec next = spec;
  for (auto& r : next.x_ref) r += 0.05;
  const QpProblem qp_next = build_piecewise_jerk_qp(next);
  const QpWarmStart warm{cold.x, cold.y_eq, cold.y_in, cold.z_box};
  const QpSolution warm_sol = solver_->solve(qp_next, &warm);
  const QpSolution cold_sol = solver_->solve(qp_next, nullptr);
  ASSERT_EQ(warm_sol.status, QpStatus::kOptimal);
  ASSERT_EQ(cold_sol.status, QpStatus::kOptimal);
  EXPECT_LT(inf_norm(warm_sol.x - cold_sol.x), 1e-6);
  // A fresh solver gives the same as the reused one (no option or state leaks).
  const QpSolution fresh = make_qp_solver(GetParam(), test_params())->solve(qp_next, nullptr);
  ASSERT_EQ(fresh.status, QpStatus::kOptimal);
  EXPECT_LT(inf_norm(fresh.x - cold_sol.x), 1e-9);
  EXPECT_EQ(fresh.iterations, cold_sol.iterations);
  // A warm start of the wrong shape is ignored, not trusted.
  const QpWarmStart wrong{Eigen::VectorXd::Zero(5), {}, {}, {}};
  EXPECT_EQ(solver_->solve(qp_next, &wrong).status, QpStatus::kOptimal);
}

TEST_P(QpBackendTest, SolversOnSeveralThreadsGiveTheSerialResults) {
  // Sweeps run planners on many threads; each thread owns its solver (Ipopt serialises MUMPS).
  std::mt19937_64 rng(31);
  std::vector<QpProblem> problems;
  for (int k = 0; k < 6; ++k)
    problems.push_back(build_piecewise_jerk_qp(testing::random_spec(rng, {30, 60}, false)));
  std::vector<Eigen::VectorXd> serial;
  for (const QpProblem& qp : problems) serial.push_back(solver_->solve(qp, nullptr).x);
  std::vector<std::vector<Eigen::VectorXd>> parallel(3);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < parallel.size(); ++t) {
    threads.emplace_back([&, t] {
      auto own = make_qp_solver(GetParam(), test_params());
      for (const QpProblem& qp : problems) parallel[t].push_back(own->solve(qp, nullptr).x);
    });
  }
  for (auto& thread : threads) thread.join();
  for (const auto& results : parallel) {
    ASSERT_EQ(results.size(), serial.size());
    for (size_t k = 0; k < serial.size(); ++k) EXPECT_LT(inf_norm(results[k] - serial[k]), 1e-12);
  }
}

std::string backend_name(const ::testing::TestParamInfo<QpBackend>& info) {
  return info.param == QpBackend::kIpopt ? "Ipopt" : "Ipm";
}

INSTANTIATE_TEST_SUITE_P(Backends, QpBackendTest,
                         ::testing::Values(QpBackend::kIpopt, QpBackend::kIpm), backend_name);

}  // namespace
}  // namespace apfplan
