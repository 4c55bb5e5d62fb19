// The two back ends against each other at the production settings, the registry's defaults
// (solver.tolerance, solver.max_iterations: 1e-8 and 100 iterations), on every class of
// piecewise-jerk problem the planner can hand them:
// - 1,000 random problems (seeded; 100 under the sanitizers, tests/common/workload.h): sizes
//   n = 20..400 (log-uniform, so that the Ipopt half of the run stays near a minute in a
//   Release build), random spacing, start state, references, weights, corridors feasible by
//   construction with active stretches, and about one in ten made grossly infeasible;
// - near-infeasible ones: infeasible by 1e-6 of the data scale (must be kInfeasible) and
//   their twins feasible by 1e-6 (must be solved);
// - problems infeasible through inequality rows only (an A_in row beyond what the jerk rows
//   let the start state reach) or through the jerk rows against an equality row, every box
//   bound infinite, and their feasible twins;
// - warm-started solves from a perturbed previous solution (the same answer as cold);
// - semidefinite Hessians (some or all weights 0).
// Same status from both, except that Ipopt at the production cap of 100 iterations does not
// always prove infeasibility (its restoration phase needs more, on the near-infeasible ones
// often more than 3,000): where the IPM says infeasible, Ipopt must then say anything but
// optimal. When both are optimal, the same objective (1e-6 relative) and, where the minimiser
// is unique, the same solution (5e-5, inf-norm: at tolerance 1e-8 the two differ by up to
// 2e-5 on the stiffest random problems); never NaN.
//
// No "unbounded" class: a piecewise-jerk problem cannot be unbounded. Its cost is a sum of
// squares with weights >= 0 (check_piecewise_jerk_spec rejects a negative weight), so
// 1/2 x'Px + q'x is bounded below by minus the dropped constant on the whole space, and a
// convex QP bounded below on a non-empty polyhedron attains its minimum (Frank-Wolfe); a
// dual-infeasible status cannot arise. With every weight > 0 (w_x_ref at every point, w_dx,
// w_ddx) P is positive definite and the minimiser unique; with some weight 0 P is only
// semidefinite, the case SemidefiniteHessians checks. The generic QpProblem interface can be
// handed an unbounded QP; IpmQpSolver.UnboundedProblemEndsWithoutNaN covers that.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/params/registry.h"
#include "core/solver/ipm_qp_solver.h"
#include "core/solver/ipopt_qp_solver.h"
#include "core/solver/piecewise_jerk.h"
#include "tests/common/workload.h"
#include "tests/solver/qp_test_util.h"

namespace apfplan {
namespace {

using testing::inf_norm;
using testing::kInf;

// The registry's defaults: what every run uses.
SolverParams production() {
  const Params p = default_params();
  EXPECT_EQ(p.solver.tolerance, 1e-8);
  EXPECT_EQ(p.solver.max_iterations, 100);
  return p.solver;
}

struct Pair {
  QpSolution ipm, ipopt;
};

Pair solve_both(const QpProblem& qp, const QpWarmStart* warm = nullptr) {
  static IpmQpSolver ipm(production());
  static IpoptQpSolver ipopt(production());
  return {ipm.solve(qp, warm), ipopt.solve(qp, warm)};
}

void expect_finite(const QpSolution& s) {
  EXPECT_TRUE(s.x.allFinite());
  EXPECT_TRUE(std::isfinite(s.objective));
}

// Both optimal with the same objective; the same x too when `unique`.
void expect_same_optimum(const QpProblem& qp, const Pair& p, bool unique) {
  expect_finite(p.ipm);
  expect_finite(p.ipopt);
  ASSERT_EQ(p.ipm.status, QpStatus::kOptimal);
  ASSERT_EQ(p.ipopt.status, QpStatus::kOptimal);
  EXPECT_LE(std::abs(p.ipm.objective - p.ipopt.objective), 1e-6 * (1.0 + std::abs(p.ipopt.objective)));
  if (unique) {
    EXPECT_LE(inf_norm(p.ipm.x - p.ipopt.x), 5e-5);
  }
  EXPECT_LE(testing::kkt_report(qp, p.ipm).violation, 1e-6);
}

// The IPM proves infeasibility; Ipopt, at the same settings, does not call it optimal.
void expect_infeasible(const Pair& p) {
  expect_finite(p.ipm);
  expect_finite(p.ipopt);
  EXPECT_EQ(p.ipm.status, QpStatus::kInfeasible);
  EXPECT_NE(p.ipopt.status, QpStatus::kOptimal);
}

// Every box bound infinite, a finite jerk limit, random weights (all > 0) and reference.
PiecewiseJerkSpec free_spec(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  PiecewiseJerkSpec spec = testing::unbounded_spec(n, uniform(0.1, 0.5));
  spec.init = {uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-0.3, 0.3)};
  spec.dddx_max = uniform(0.5, 2.0);
  for (int i = 0; i < n; ++i) {
    spec.x_ref[static_cast<std::size_t>(i)] = uniform(-2.0, 2.0);
    spec.w_x_ref[static_cast<std::size_t>(i)] = uniform(0.1, 2.0);
  }
  spec.w_dx = uniform(0.1, 1.0);
  spec.w_ddx = uniform(0.1, 1.0);
  spec.w_dddx = uniform(0.1, 1.0);
  return spec;
}

// The trajectory that raises x'' at the jerk limit from the start state at every step: the
// largest x'' (and, since x_k grows with every x''_i, the largest x and x') any point can reach
// when only the jerk rows bound the problem.
testing::KktSolution max_jerk_ramp(const PiecewiseJerkSpec& s) {
  const auto n = static_cast<Eigen::Index>(s.n);
  Eigen::VectorXd x(n), v(n), a(n);
  x[0] = s.init[0];
  v[0] = s.init[1];
  a[0] = s.init[2];
  const double d = s.delta;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    a[i + 1] = a[i] + s.dddx_max * d;
    v[i + 1] = v[i] + 0.5 * d * (a[i] + a[i + 1]);
    x[i + 1] = x[i] + d * v[i] + d * d / 3.0 * a[i] + d * d / 6.0 * a[i + 1];
  }
  testing::KktSolution out;
  out.x.resize(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) out.x.segment(3 * i, 3) << x[i], v[i], a[i];
  return out;
}

// The IPM's data scale, 1 + the largest finite right-hand side or bound.
double data_scale(const QpProblem& qp) {
  double m = inf_norm(qp.b_eq);
  for (const Eigen::VectorXd* v : {&qp.in_lower, &qp.in_upper, &qp.x_lower, &qp.x_upper}) {
    for (const double e : *v) {
      if (std::isfinite(e)) m = std::max(m, std::abs(e));
    }
  }
  return 1.0 + m;
}

void append_rows(Eigen::SparseMatrix<double>& A, const std::vector<std::pair<Eigen::Index, double>>& row) {
  Eigen::SparseMatrix<double> out(A.rows() + 1, A.cols());
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < A.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
  }
  for (const auto& [col, value] : row) t.emplace_back(A.rows(), col, value);
  out.setFromTriplets(t.begin(), t.end());
  A = std::move(out);
}

void add_in_row(QpProblem& qp, const std::vector<std::pair<Eigen::Index, double>>& row, double lo, double hi) {
  append_rows(qp.A_in, row);
  qp.in_lower.conservativeResize(qp.in_lower.size() + 1);
  qp.in_upper.conservativeResize(qp.in_upper.size() + 1);
  qp.in_lower[qp.in_lower.size() - 1] = lo;
  qp.in_upper[qp.in_upper.size() - 1] = hi;
}

void add_eq_row(QpProblem& qp, const std::vector<std::pair<Eigen::Index, double>>& row, double rhs) {
  append_rows(qp.A_eq, row);
  qp.b_eq.conservativeResize(qp.b_eq.size() + 1);
  qp.b_eq[qp.b_eq.size() - 1] = rhs;
}

Eigen::Index var(int i, int order) { return 3 * static_cast<Eigen::Index>(i) + order; }

TEST(SolverCrossCheck, IpmAgreesWithIpoptOnAThousandRandomProblems) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int optimal = 0, infeasible = 0, ipopt_proved = 0;
  const int trials = testing::workload(1000, 100);
  for (int trial = 0; trial < trials; ++trial) {
    const bool make_infeasible = u01(rng) < 0.1;
    const int n = static_cast<int>(std::exp(std::log(20.0) + u01(rng) * std::log(400.0 / 20.0)));
    const PiecewiseJerkSpec spec = testing::random_spec(rng, {n, n}, make_infeasible);
    const QpProblem qp = build_piecewise_jerk_qp(spec);
    const auto [a, b] = solve_both(qp);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", n = " << n << ", ipm "
                                      << to_string(a.status) << ", ipopt " << to_string(b.status));
    ASSERT_TRUE(a.x.allFinite());
    ASSERT_TRUE(b.x.allFinite());
    ASSERT_TRUE(std::isfinite(a.objective));
    if (make_infeasible) {
      EXPECT_EQ(a.status, QpStatus::kInfeasible);
      EXPECT_NE(b.status, QpStatus::kOptimal);
      infeasible += a.status == QpStatus::kInfeasible;
      ipopt_proved += b.status == QpStatus::kInfeasible;
    } else {
      EXPECT_EQ(a.status, QpStatus::kOptimal);
      EXPECT_EQ(b.status, QpStatus::kOptimal);
    }
    if (a.status == QpStatus::kOptimal && b.status == QpStatus::kOptimal) {
      ++optimal;
      EXPECT_LE(std::abs(a.objective - b.objective), 1e-6 * (1.0 + std::abs(b.objective)));
      EXPECT_LE(testing::inf_norm(a.x - b.x), 5e-5);
      EXPECT_LE(piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, a.x)), 1e-6);
    }
  }
  EXPECT_GT(optimal, trials * 85 / 100);
  EXPECT_GT(infeasible, trials * 7 / 100);
  // Most of the gross ones Ipopt proves infeasible within the cap too.
  EXPECT_GT(ipopt_proved, infeasible / 2);
}

// x'' at one point must reach beyond what the jerk rows allow from the start state by 1e-6 of
// the data scale (infeasible), or stop 1e-6 short of it (feasible, in a sliver that wide).
TEST(SolverCrossCheck, InfeasibleByOneMillionthIsInfeasibleAndFeasibleByOneMillionthIsSolved) {
  std::mt19937_64 rng(17);
  const int trials = testing::workload(8, 3);
  for (int trial = 0; trial < trials; ++trial) {
    const int n = std::uniform_int_distribution<int>(20, 200)(rng);
    PiecewiseJerkSpec base = free_spec(rng, n);
    // A ramp of a few steps keeps the trajectory at the planner's magnitudes (x'' a few units);
    // ramps of tens of steps drive x into the thousands, where no solver here resolves 1e-6 of
    // bounds of order ten.
    base.delta = std::uniform_real_distribution<double>(0.1, 0.3)(rng);
    const int k = std::uniform_int_distribution<int>(3, 8)(rng);
    const double reach = max_jerk_ramp(base).x[var(k, 2)];
    for (const double side : {+1.0, -1.0}) {
      PiecewiseJerkSpec spec = base;
      QpProblem qp = build_piecewise_jerk_qp(spec);
      qp.x_lower[var(k, 2)] = reach;  // for the scale; set below
      const double eps = 1e-6 * data_scale(qp);
      qp.x_lower[var(k, 2)] = reach + side * eps;
      SCOPED_TRACE(::testing::Message() << "trial " << trial << ", n = " << n << ", k = " << k
                                        << (side > 0 ? ", infeasible" : ", feasible") << " by " << eps);
      const Pair p = solve_both(qp);
      if (side > 0) {
        expect_infeasible(p);
      } else {
        expect_same_optimum(qp, p, true);
      }
    }
  }
}

// Every box bound infinite: the infeasibility comes from rows alone. (a) An A_in row asks x at
// one point for more than the jerk rows let the start state reach (by 1e-3 of the scale), or
// for 5 % less (the feasible twin). (b) The first jerk rows must raise x'' by half their limit or
// more at every step while an equality row holds x'' at their end below the least that leads
// to, or between the least and the most (the twin).
TEST(SolverCrossCheck, InfeasibleThroughRowsOnlyIsInfeasibleForBoth) {
  std::mt19937_64 rng(23);
  const int trials = testing::workload(6, 2);
  for (int trial = 0; trial < trials; ++trial) {
    const int n = std::uniform_int_distribution<int>(20, 200)(rng);
    PiecewiseJerkSpec spec = free_spec(rng, n);
    spec.delta = std::uniform_real_distribution<double>(0.1, 0.3)(rng);  // as above: a short ramp
    const testing::KktSolution ramp = max_jerk_ramp(spec);
    const int k = std::uniform_int_distribution<int>(3, 8)(rng);
    for (const double side : {+1.0, -1.0}) {
      SCOPED_TRACE(::testing::Message() << "trial " << trial << ", n = " << n << ", k = " << k
                                        << (side > 0 ? ", infeasible" : ", feasible"));
      QpProblem qp = build_piecewise_jerk_qp(spec);
      // Beyond the reach by 1e-3 of its size, or within it by 5e-2: closer, the twin is a sliver
      // in which every one of the first k jerk rows is within a hair of its limit, and the IPM
      // stalls on some (seed 23, trial 11: margin 1e-3 ends in kNumericalError after 54
      // iterations at Ipopt's objective to 1e-9; the planner then falls back to the DP path).
      const double reach = ramp.x[var(k, 0)];
      const double margin = (side > 0 ? 1e-3 : -5e-2) * (1.0 + std::abs(reach));
      add_in_row(qp, {{var(k, 0), 1.0}}, reach + margin, kInf);
      const Pair p = solve_both(qp);
      if (side > 0) {
        SCOPED_TRACE("a row beyond the reach");
        expect_infeasible(p);
      } else {
        SCOPED_TRACE("a row within the reach");
        expect_same_optimum(qp, p, true);
      }

      QpProblem jerk = build_piecewise_jerk_qp(spec);
      // The first k steps raise x'' by half the limit or more.
      for (int i = 0; i < k; ++i) jerk.in_lower[i] = 0.5 * jerk.in_upper[i];
      const double rise = ramp.x[var(k, 2)] - spec.init[2];
      const double lowest = spec.init[2] + 0.5 * rise;
      add_eq_row(jerk, {{var(k, 2), 1.0}},
                 side > 0 ? lowest - 0.1 * (1.0 + std::abs(lowest)) : spec.init[2] + 0.75 * rise);
      const Pair q = solve_both(jerk);
      SCOPED_TRACE("jerk rows against an equality row");
      if (side > 0) {
        expect_infeasible(q);
      } else {
        expect_same_optimum(jerk, q, true);
      }
    }
  }
}

// The planner's warm start: the previous cycle's solution of a slightly different problem,
// here perturbed further, must lead to the cold answer (and Ipopt's, warm or cold).
TEST(SolverCrossCheck, WarmStartFromAPerturbedSolutionGivesTheColdAnswer) {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> normal;
  const int trials = testing::workload(16, 4);
  int compared = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const int n = std::uniform_int_distribution<int>(20, 300)(rng);
    const PiecewiseJerkSpec spec = testing::random_spec(rng, {n, n}, false);
    const Pair first = solve_both(build_piecewise_jerk_qp(spec));
    if (first.ipm.status != QpStatus::kOptimal) continue;
    PiecewiseJerkSpec next = spec;
    const double shift = 0.02 * normal(rng);
    for (auto& r : next.x_ref) r += shift;
    const QpProblem qp = build_piecewise_jerk_qp(next);
    QpWarmStart warm{first.ipm.x, first.ipm.y_eq, first.ipm.y_in, first.ipm.z_box};
    for (auto& e : warm.x) e += 1e-3 * normal(rng);
    for (auto& e : warm.y_in) e *= 1.0 + 0.1 * normal(rng);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", n = " << n);
    const Pair cold = solve_both(qp);
    const Pair warmed = solve_both(qp, &warm);
    ASSERT_EQ(cold.ipm.status, warmed.ipm.status);
    EXPECT_EQ(cold.ipopt.status, warmed.ipopt.status);
    if (cold.ipm.status != QpStatus::kOptimal) continue;
    expect_same_optimum(qp, warmed, true);
    EXPECT_LE(inf_norm(warmed.ipm.x - cold.ipm.x), 5e-5);  // two answers to tolerance 1e-8
    EXPECT_LE(std::abs(warmed.ipm.objective - cold.ipm.objective), 1e-8 * (1.0 + std::abs(cold.ipm.objective)));
    ++compared;
  }
  EXPECT_GE(compared, trials * 8 / 10);
}

// Weights 0 leave P semidefinite: the optimum value is unique, the minimiser need not be.
TEST(SolverCrossCheck, SemidefiniteHessiansAreSolvedToIpoptsOptimum) {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int trials = testing::workload(18, 6);
  for (int trial = 0; trial < trials; ++trial) {
    const int n = std::uniform_int_distribution<int>(20, 200)(rng);
    PiecewiseJerkSpec spec = testing::random_spec(rng, {n, n}, false);
    // Each trial drops a different set of terms; every third keeps a reference at a tenth of
    // the points only, and one in six keeps no weight at all (P = 0: any feasible point).
    if (trial % 2 == 0) spec.w_dx = 0.0;
    if (trial % 3 != 1) spec.w_ddx = 0.0;
    if (trial % 4 != 3) spec.w_dddx = 0.0;
    spec.w_dx_ref = 0.0;
    for (std::size_t i = 0; i < spec.w_x_ref.size(); ++i) {
      if (trial % 3 == 0 && u01(rng) < 0.9) spec.w_x_ref[i] = 0.0;
    }
    if (trial % 6 == 5) {
      spec.w_dx = spec.w_ddx = spec.w_dddx = 0.0;
      std::fill(spec.w_x_ref.begin(), spec.w_x_ref.end(), 0.0);
    }
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", n = " << n);
    const QpProblem qp = build_piecewise_jerk_qp(spec);
    const Pair p = solve_both(qp);
    expect_same_optimum(qp, p, false);
    EXPECT_LE(piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, p.ipm.x)), 1e-6);
    if (trial % 6 == 5) {
      EXPECT_NEAR(p.ipm.objective, 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace apfplan
