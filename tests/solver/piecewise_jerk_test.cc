// The piecewise-jerk builder against the cost and constraints written out term by term
// (piecewise_jerk.h), on random vectors: 1/2 x'Px + q'x equals the cost up to its dropped
// constant, and the QP's rows hold exactly where piecewise_jerk_violation says the spec holds.
#include "core/solver/piecewise_jerk.h"

#include <gtest/gtest.h>

#include <random>

#include "core/solver/qp_solver.h"
#include "tests/solver/qp_test_util.h"

namespace apfplan {
namespace {

using testing::kInf;

double spec_cost(const PiecewiseJerkSpec& spec, const PiecewiseJerkSolution& s) {
  double cost = 0.0;
  for (size_t i = 0; i < s.x.size(); ++i) {
    cost += spec.w_x_ref[i] * (s.x[i] - spec.x_ref[i]) * (s.x[i] - spec.x_ref[i]);
    cost += spec.w_dx * s.dx[i] * s.dx[i] + spec.w_ddx * s.ddx[i] * s.ddx[i];
    cost += spec.w_dx_ref * (s.dx[i] - spec.dx_ref) * (s.dx[i] - spec.dx_ref);
    if (i + 1 < s.x.size()) {
      const double jerk = (s.ddx[i + 1] - s.ddx[i]) / spec.delta;
      cost += spec.w_dddx * jerk * jerk;
    }
  }
  return cost;
}

TEST(PiecewiseJerk, QuadraticFormIsTheCostUpToAConstant) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const PiecewiseJerkSpec spec = testing::random_spec(rng, {5, 40}, false);
    PiecewiseJerkSpec weighted = spec;
    weighted.dx_ref = 0.3;
    weighted.w_dx_ref = 0.7;
    const QpProblem qp = build_piecewise_jerk_qp(weighted);
    ASSERT_EQ(qp.num_variables(), 3 * spec.n);
    const PiecewiseJerkSolution zero =
        unpack_piecewise_jerk(spec, Eigen::VectorXd::Zero(qp.num_variables()));
    const double constant = spec_cost(weighted, zero);
    std::normal_distribution<double> normal;
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd x(qp.num_variables());
      for (auto& e : x) e = normal(rng);
      const double expected = spec_cost(weighted, unpack_piecewise_jerk(spec, x));
      EXPECT_NEAR(qp.objective(x) + constant, expected, 1e-9 * (1.0 + std::abs(expected)));
    }
    // P is stored with both triangles and symmetric.
    const Eigen::SparseMatrix<double> asym = qp.P - Eigen::SparseMatrix<double>(qp.P.transpose());
    EXPECT_EQ(asym.norm(), 0.0);
  }
}

TEST(PiecewiseJerk, RowsHoldExactlyWhenTheSpecHolds) {
  std::mt19937_64 rng(11);
  const PiecewiseJerkSpec spec = testing::random_spec(rng, {6, 30}, false);
  const QpProblem qp = build_piecewise_jerk_qp(spec);
  EXPECT_EQ(qp.A_eq.rows(), 3 + 2 * (spec.n - 1));
  EXPECT_EQ(qp.A_in.rows(), spec.n - 1);
  // Integrate a constant-jerk trajectory from the start state: it meets every equality row.
  Eigen::VectorXd x(qp.num_variables());
  double pos = spec.init[0], vel = spec.init[1], acc = spec.init[2];
  for (int i = 0; i < spec.n; ++i) {
    x[3 * i] = pos;
    x[3 * i + 1] = vel;
    x[3 * i + 2] = acc;
    const double jerk = 0.1 * std::sin(i);
    const double d = spec.delta;
    pos += d * vel + d * d / 2 * acc + d * d * d / 6 * jerk;
    vel += d * acc + d * d / 2 * jerk;
    acc += d * jerk;
  }
  EXPECT_LT(testing::inf_norm(qp.A_eq * x - qp.b_eq), 1e-12);
  // The jerk rows are the differences of x''.
  const Eigen::VectorXd jerk_rows = qp.A_in * x;
  for (int i = 0; i + 1 < spec.n; ++i) {
    EXPECT_NEAR(jerk_rows[i], x[3 * (i + 1) + 2] - x[3 * i + 2], 1e-15);
    EXPECT_EQ(qp.in_upper[i], spec.dddx_max * spec.delta);
  }
  // The bounds of point 0 are dropped; the others copied.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(qp.x_lower[k], -kInf);
    EXPECT_EQ(qp.x_upper[k], kInf);
  }
  EXPECT_EQ(qp.x_lower[3], spec.x_lower[1]);
  EXPECT_EQ(qp.x_upper[4], spec.dx_upper[1]);
  EXPECT_EQ(qp.x_lower[3 * spec.n - 1], spec.ddx_lower[static_cast<size_t>(spec.n - 1)]);
  EXPECT_EQ(testing::unbounded_spec(3, 0.1).n, 3);

  // The violation function measures the same rows: zero on a point the QP accepts.
  PiecewiseJerkSpec loose = testing::unbounded_spec(spec.n, spec.delta);
  loose.init = spec.init;
  EXPECT_LT(piecewise_jerk_violation(loose, unpack_piecewise_jerk(loose, x)), 1e-12);
  Eigen::VectorXd bent = x;
  bent[3 * 2] += 0.25;  // position continuity broken at both neighbouring intervals
  EXPECT_NEAR(piecewise_jerk_violation(loose, unpack_piecewise_jerk(loose, bent)), 0.25, 1e-12);
}

TEST(PiecewiseJerk, BadSpecIsRejectedWithAnEmptyProblem) {
  PiecewiseJerkSpec spec = testing::unbounded_spec(10, 0.1);
  EXPECT_TRUE(check_piecewise_jerk_spec(spec).ok());
  spec.x_ref.pop_back();
  EXPECT_FALSE(check_piecewise_jerk_spec(spec).ok());
  EXPECT_EQ(build_piecewise_jerk_qp(spec).num_variables(), 0);
  spec = testing::unbounded_spec(10, 0.0);
  EXPECT_FALSE(check_piecewise_jerk_spec(spec).ok());
  spec = testing::unbounded_spec(1, 0.1);
  EXPECT_FALSE(check_piecewise_jerk_spec(spec).ok());
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

// piecewise_jerk_reachable is a relaxation of the QP's feasible set: on random specs, a spec
// the reference solver (Ipopt) solves is never called unreachable, and some specs are
// unreachable (each of those the solver cannot solve either).
TEST(PiecewiseJerk, UnreachableSpecsAreExactlyAmongTheInfeasibleOnes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SolverParams sp;
  sp.backend = QpBackend::kIpopt;
  sp.max_iterations = 3000;
  sp.tolerance = 1e-8;
  const auto solver = make_qp_solver(QpBackend::kIpopt, sp);
  int unreachable = 0, solved = 0;
  for (int trial = 0; trial < 120; ++trial) {
    PiecewiseJerkSpec spec;
    spec.n = 25;
    spec.delta = 1.0;
    spec.init = {0.5 * u(rng), 0.2 * u(rng), 0.02 * u(rng)};
    spec.dddx_max = 0.002 + 0.01 * (u(rng) + 1.0);
    spec.x_lower.assign(spec.n, -2.0);
    spec.x_upper.assign(spec.n, 2.0);
    // A gate at a random station and height: narrow and far off in some trials.
    const int gate = 3 + static_cast<int>((u(rng) + 1.0) * 8.0);
    const double centre = 2.5 * u(rng);
    spec.x_lower[static_cast<std::size_t>(gate)] = centre - 0.3;
    spec.x_upper[static_cast<std::size_t>(gate)] = centre + 0.3;
    // In every other trial a band the path must then stay in, from a later station on (what
    // the backward sweep is for).
    if (trial % 2 == 1) {
      const int band = gate + 1 + static_cast<int>((u(rng) + 1.0) * 3.0);
      const double middle = 1.5 * u(rng);
      for (int i = band; i < spec.n; ++i) {
        spec.x_lower[static_cast<std::size_t>(i)] = middle - 0.2;
        spec.x_upper[static_cast<std::size_t>(i)] = middle + 0.2;
      }
    }
    spec.dx_lower.assign(spec.n, -0.5);
    spec.dx_upper.assign(spec.n, 0.5);
    spec.ddx_lower.assign(spec.n, -0.1);
    spec.ddx_upper.assign(spec.n, 0.1);
    spec.x_ref.assign(spec.n, 0.0);
    spec.w_x_ref.assign(spec.n, 1.0);
    spec.w_dx = spec.w_ddx = spec.w_dddx = 1.0;
    const bool reachable = piecewise_jerk_reachable(spec);
    const QpSolution sol = solver->solve(build_piecewise_jerk_qp(spec), nullptr);
    if (sol.status == QpStatus::kOptimal) {
      ++solved;
      EXPECT_TRUE(reachable) << "trial " << trial << ": solved, but called unreachable";
    }
    if (!reachable) {
      ++unreachable;
      EXPECT_NE(sol.status, QpStatus::kOptimal) << "trial " << trial;
    }
  }
  EXPECT_GT(unreachable, 10);
  EXPECT_GT(solved, 10);
}

// A gate the start reaches only while moving away from where the corridor goes next: x in
// [-0.1, 0.1] at point 5, then [-0.7, -0.5] from point 6 on, from l' = -0.17. Each interval
// alone can be met from the start (a forward sweep lets it through), but getting 0.4 further
// in one step needs l' the gate rules out; the backward sweep finds it, and Ipopt agrees.
TEST(PiecewiseJerk, TheBackwardSweepFindsAGateFollowedByAStepTheStartCannotMake) {
  PiecewiseJerkSpec spec;
  spec.n = 12;
  spec.delta = 1.0;
  spec.init = {0.0, -0.17, 0.0};
  spec.dddx_max = 0.05;
  spec.x_lower.assign(12, -2.0);
  spec.x_upper.assign(12, 2.0);
  spec.x_lower[5] = -0.1;
  spec.x_upper[5] = 0.1;
  for (std::size_t i = 6; i < 12; ++i) {
    spec.x_lower[i] = -0.7;
    spec.x_upper[i] = -0.5;
  }
  spec.dx_lower.assign(12, -0.5);
  spec.dx_upper.assign(12, 0.5);
  spec.ddx_lower.assign(12, -0.1);
  spec.ddx_upper.assign(12, 0.1);
  spec.x_ref.assign(12, 0.0);
  spec.w_x_ref.assign(12, 1.0);
  EXPECT_FALSE(piecewise_jerk_reachable(spec));
  SolverParams sp;
  sp.backend = QpBackend::kIpopt;
  sp.max_iterations = 3000;
  sp.tolerance = 1e-8;
  EXPECT_NE(make_qp_solver(QpBackend::kIpopt, sp)->solve(build_piecewise_jerk_qp(spec), nullptr).status,
            QpStatus::kOptimal);
  // Without the band after the gate, the gate alone is one the start can pass.
  for (std::size_t i = 6; i < 12; ++i) {
    spec.x_lower[i] = -2.0;
    spec.x_upper[i] = 2.0;
  }
  EXPECT_TRUE(piecewise_jerk_reachable(spec));
  EXPECT_EQ(make_qp_solver(QpBackend::kIpopt, sp)->solve(build_piecewise_jerk_qp(spec), nullptr).status,
            QpStatus::kOptimal);
}

}  // namespace
}  // namespace apfplan
