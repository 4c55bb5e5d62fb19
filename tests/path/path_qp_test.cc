// The path QP's feasibility pre-check (core/path/path_qp.h corridor_traversable) against the
// solver itself: a corridor it rejects is one the QP cannot solve.
#include "core/path/path_qp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/params/registry.h"
#include "core/solver/piecewise_jerk.h"

namespace apfplan {
namespace {

Corridor straight_corridor(int n, double ds, double lo, double hi) {
  Corridor c;
  for (int i = 0; i < n; ++i) {
    c.s.push_back(i * ds);
    c.l_min.push_back(lo);
    c.l_max.push_back(hi);
  }
  return c;
}

GuideReference zero_guide(const Corridor& c) {
  GuideReference g;
  g.ref.assign(c.s.size(), 0.0);
  g.weight.assign(c.s.size(), 1.0);
  return g;
}

TEST(PathQp, ACorridorThatJumpsFasterThanTheHeadingBoundIsNotTraversable) {
  const Params p = default_params();
  Corridor c = straight_corridor(100, 0.4, -1.0, 1.0);
  EXPECT_TRUE(corridor_traversable(c, 0.0, p.path_qp.dl_max));
  // From [-1, 1] to [3, 5] within 2 m: |l'| would have to be 1 > 0.5.
  for (int i = 50; i < 100; ++i) {
    c.l_min[static_cast<std::size_t>(i)] = 3.0;
    c.l_max[static_cast<std::size_t>(i)] = 5.0;
  }
  for (int i = 45; i < 50; ++i) {
    c.l_min[static_cast<std::size_t>(i)] = -1.0;
    c.l_max[static_cast<std::size_t>(i)] = 1.0;
  }
  EXPECT_FALSE(corridor_traversable(c, 0.0, p.path_qp.dl_max));
  // The same step spread over 10 m is traversable as far as l' goes.
  Corridor ramp = straight_corridor(100, 0.4, -1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const double shift = std::clamp((i - 25) * 0.4 * 0.4, 0.0, 4.0);
    ramp.l_min[static_cast<std::size_t>(i)] += shift;
    ramp.l_max[static_cast<std::size_t>(i)] += shift;
  }
  EXPECT_TRUE(corridor_traversable(ramp, 0.0, p.path_qp.dl_max));
}

TEST(PathQp, EveryCorridorThePreCheckRejectsIsOneTheSolverFindsInfeasible) {
  // Random corridors with a lateral step; the pre-check's verdict "not traversable" must agree
  // with the solver run on the same QP without the pre-check.
  Params p = default_params();
  p.solver.max_iterations = 300;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto solver = make_qp_solver(QpBackend::kIpm, p.solver);
  const PathQp qp(p.path_qp);
  int rejected = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Corridor c = straight_corridor(120, 0.4, -1.0, 1.0);
    const int at = 20 + static_cast<int>(u(rng) * 80);
    const double step = 1.0 + 4.0 * u(rng), ramp = 0.5 + 10.0 * u(rng);
    for (int i = at; i < 120; ++i) {
      const double shift = std::min(step, step * (i - at + 1) * 0.4 / ramp);
      c.l_min[static_cast<std::size_t>(i)] += shift;
      c.l_max[static_cast<std::size_t>(i)] += shift;
    }
    if (corridor_traversable(c, 0.0, p.path_qp.dl_max)) continue;
    ++rejected;
    const PiecewiseJerkSpec spec = qp.make_spec(c, zero_guide(c), PathStart{}, {});
    const QpSolution sol = solver->solve(build_piecewise_jerk_qp(spec), nullptr);
    EXPECT_NE(sol.status, QpStatus::kOptimal) << "trial " << trial << " step " << step << " over " << ramp;
    const PathQpResult r = qp.solve(*solver, c, zero_guide(c), PathStart{}, {}, nullptr);
    EXPECT_EQ(r.status, QpStatus::kInfeasible);
    EXPECT_EQ(r.iterations, 0);
  }
  EXPECT_GT(rejected, 5);
}

}  // namespace

TEST(PathQp, TheComfortBoundKeepsTheLateralCurvatureNearTheRoadsAndNeverForcesABend) {
  const Params p = default_params();
  const Corridor c = straight_corridor(4, 0.4, -1.0, 1.0);
  const std::vector<double> kappa_ref = {0.0, 0.004, 0.02, -0.02};
  const PiecewiseJerkSpec plain = PathQp(p.path_qp).make_spec(c, zero_guide(c), PathStart{}, kappa_ref);
  const PiecewiseJerkSpec comfort =
      PathQp(p.path_qp, 0.01).make_spec(c, zero_guide(c), PathStart{}, kappa_ref);
  for (std::size_t i = 0; i < kappa_ref.size(); ++i) {
    EXPECT_DOUBLE_EQ(plain.ddx_lower[i], -p.path_qp.kappa_max - kappa_ref[i]);
    EXPECT_DOUBLE_EQ(plain.ddx_upper[i], p.path_qp.kappa_max - kappa_ref[i]);
  }
  // |kappa_ref + l''| <= 0.01 where the road is straighter than that ...
  EXPECT_DOUBLE_EQ(comfort.ddx_lower[0], -0.01);
  EXPECT_DOUBLE_EQ(comfort.ddx_upper[0], 0.01);
  EXPECT_DOUBLE_EQ(comfort.ddx_lower[1], -0.014);
  EXPECT_DOUBLE_EQ(comfort.ddx_upper[1], 0.006);
  // ... and where it bends more, l'' may straighten the path, and l'' = 0 stays allowed.
  EXPECT_DOUBLE_EQ(comfort.ddx_lower[2], -0.03);
  EXPECT_DOUBLE_EQ(comfort.ddx_upper[2], 0.0);
  EXPECT_DOUBLE_EQ(comfort.ddx_lower[3], 0.0);
  EXPECT_DOUBLE_EQ(comfort.ddx_upper[3], 0.03);
}

// Reading 58: a start beside the corridor's first interval (0.15 m above [-1, 1], l' = 0) makes
// the QP infeasible; with the start funnel the bounds hold the start, ease back to the corridor
// over the rest-to-rest move's length, never below it and never above the start, and the QP
// solves, back inside the corridor from there on. Both for a start above and below it.
TEST(PathQp, AStartBesideTheCorridorWidensItBackToTheStart) {
  Params p = default_params();
  const auto solver = make_qp_solver(QpBackend::kIpm, p.solver);
  const Corridor c = straight_corridor(150, 0.4, -1.0, 1.0);
  const double length = 1.1 * lateral_move_distance(0.15, p.path_qp.kappa_max, p.path_qp.dddl_max);
  for (const double start_l : {1.15, -1.15}) {
    PathStart start;
    start.l = start_l;
    p.path_qp.start_funnel = false;
    EXPECT_EQ(PathQp(p.path_qp).solve(*solver, c, zero_guide(c), start, {}, nullptr).status,
              QpStatus::kInfeasible);
    p.path_qp.start_funnel = true;
    const PathQp qp(p.path_qp);
    const PiecewiseJerkSpec spec = qp.make_spec(c, zero_guide(c), start, {});
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      EXPECT_LE(spec.x_lower[i], c.l_min[i]);
      EXPECT_GE(spec.x_upper[i], c.l_max[i]);
      EXPECT_LE(spec.x_upper[i] - spec.x_lower[i], 2.15 + 1e-12);
      if (i > 0) {  // monotone back to the corridor
        EXPECT_LE(spec.x_upper[i], spec.x_upper[i - 1]);
        EXPECT_GE(spec.x_lower[i], spec.x_lower[i - 1]);
      }
      if (c.s[i] >= length) {
        EXPECT_EQ(spec.x_upper[i], c.l_max[i]);
        EXPECT_EQ(spec.x_lower[i], c.l_min[i]);
      }
    }
    EXPECT_DOUBLE_EQ(start_l > 0 ? spec.x_upper[0] : spec.x_lower[0], start_l);
    const PathQpResult r = qp.solve(*solver, c, zero_guide(c), start, {}, nullptr);
    ASSERT_EQ(r.status, QpStatus::kOptimal) << start_l;
    for (std::size_t i = 0; i < c.s.size(); ++i) {
      EXPECT_LE(r.path.l[i], spec.x_upper[i] + 1e-6);
      EXPECT_GE(r.path.l[i], spec.x_lower[i] - 1e-6);
    }
  }
  // A start inside the corridor leaves it as it is.
  PathStart inside;
  inside.l = 0.5;
  const PiecewiseJerkSpec same = PathQp(p.path_qp).make_spec(c, zero_guide(c), inside, {});
  EXPECT_EQ(same.x_upper, c.l_max);
  EXPECT_EQ(same.x_lower, c.l_min);
}

TEST(LateralPath, EvalNearIsEvalBitForBit) {
  // Stations in random order and in bisection runs, inside, on and beyond the knots.
  std::mt19937_64 rng(11);
  LateralPath path;
  double s = -3.0;
  for (int i = 0; i < 40; ++i) {
    path.s.push_back(s);
    path.l.push_back(std::uniform_real_distribution<double>(-2.0, 2.0)(rng));
    s += std::uniform_real_distribution<double>(0.2, 2.0)(rng);
  }
  std::uniform_real_distribution<double> station(path.s.front() - 1.0, path.s.back() + 1.0);
  std::size_t segment = 0;
  for (int i = 0; i < 2000; ++i) {
    const double x = i % 10 == 0 ? path.s[static_cast<std::size_t>(i / 10) % path.s.size()]
                                 : station(rng);
    EXPECT_EQ(path.eval_near(x, segment), path.eval(x)) << "station " << x;
    double lo = x, hi = x + 0.1;  // a bisection run from here
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      EXPECT_EQ(path.eval_near(mid, segment), path.eval(mid)) << "station " << mid;
      (k % 2 == 0 ? lo : hi) = mid;
    }
  }
  LateralPath empty;
  std::size_t none = 0;
  EXPECT_EQ(empty.eval_near(1.0, none), empty.eval(1.0));
}

}  // namespace apfplan
