// The two back ends against each other on 1,000 random piecewise-jerk problems (seeded; 100
// under the sanitizers, tests/common/workload.h):
// sizes n = 20..400 (log-uniform, so that the Ipopt half of the run stays near a minute in a
// Release build), random spacing, start state, references, weights, corridors feasible by
// construction with active stretches, and about one in ten made infeasible on purpose.
// Same status; when optimal the same objective (1e-6 relative) and solution (1e-5, inf-norm);
// never NaN; the deliberately infeasible ones kInfeasible from both.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/solver/ipm_qp_solver.h"
#include "core/solver/ipopt_qp_solver.h"
#include "core/solver/piecewise_jerk.h"
#include "tests/common/workload.h"
#include "tests/solver/qp_test_util.h"

namespace apfplan {
namespace {

TEST(SolverCrossCheck, IpmAgreesWithIpoptOnAThousandRandomProblems) {
  SolverParams params;
  params.max_iterations = 500;
  params.tolerance = 1e-9;
  IpmQpSolver ipm(params);
  IpoptQpSolver ipopt(params);
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int optimal = 0, infeasible = 0;
  const int trials = testing::workload(1000, 100);
  for (int trial = 0; trial < trials; ++trial) {
    const bool make_infeasible = u01(rng) < 0.1;
    const int n = static_cast<int>(std::exp(std::log(20.0) + u01(rng) * std::log(400.0 / 20.0)));
    const PiecewiseJerkSpec spec = testing::random_spec(rng, {n, n}, make_infeasible);
    const QpProblem qp = build_piecewise_jerk_qp(spec);
    const QpSolution a = ipm.solve(qp, nullptr);
    const QpSolution b = ipopt.solve(qp, nullptr);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", n = " << n << ", ipm "
                                      << to_string(a.status) << ", ipopt " << to_string(b.status));
    ASSERT_TRUE(a.x.allFinite());
    ASSERT_TRUE(b.x.allFinite());
    ASSERT_TRUE(std::isfinite(a.objective));
    EXPECT_EQ(a.status, b.status);
    if (make_infeasible) {
      EXPECT_EQ(a.status, QpStatus::kInfeasible);
      EXPECT_EQ(b.status, QpStatus::kInfeasible);
      infeasible += a.status == QpStatus::kInfeasible;
    } else {
      EXPECT_EQ(a.status, QpStatus::kOptimal);
    }
    if (a.status == QpStatus::kOptimal && b.status == QpStatus::kOptimal) {
      ++optimal;
      EXPECT_LE(std::abs(a.objective - b.objective), 1e-6 * (1.0 + std::abs(b.objective)));
      EXPECT_LE(testing::inf_norm(a.x - b.x), 1e-5);
      EXPECT_LE(piecewise_jerk_violation(spec, unpack_piecewise_jerk(spec, a.x)), 1e-6);
    }
  }
  EXPECT_GT(optimal, trials * 85 / 100);
  EXPECT_GT(infeasible, trials * 7 / 100);
}

}  // namespace
}  // namespace apfplan
