#include <gtest/gtest.h>

#include <cmath>

#include "tests/speed/speed_test_util.h"

namespace apfplan {
namespace {

using testing::all_finite;
using testing::car;
using testing::expect_monotone;
using testing::pedestrian;
using testing::SpeedCase;

std::unique_ptr<QpSolver> ipopt() {
  return make_qp_solver(QpBackend::kIpopt, default_params().solver);
}

SpeedQp speed_qp() {
  const Params p = default_params();
  return SpeedQp(p.speed_qp, p.st);
}

// Solves the case's QP and checks it against its own spec and the DP's decisions.
void check_qp(const SpeedCase& c, const char* name) {
  SCOPED_TRACE(name);
  const SpeedQp qp = speed_qp();
  const PiecewiseJerkSpec spec = qp.make_spec(c.dp, c.graph, c.start, c.limits);
  ASSERT_EQ(spec.n, 81);
  for (int i = 0; i < spec.n; ++i) {
    EXPECT_LE(spec.x_lower[i], spec.x_upper[i]) << i;
    EXPECT_LE(spec.dx_lower[i], spec.dx_upper[i]) << i;
    EXPECT_LE(spec.ddx_lower[i], spec.ddx_upper[i]) << i;
  }
  auto solver = ipopt();
  const SpeedQpResult result = qp.solve(*solver, c.dp, c.graph, c.start, c.limits, nullptr);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  const PiecewiseJerkSolution sol = unpack_piecewise_jerk(spec, result.warm_start.x);
  EXPECT_LE(piecewise_jerk_violation(spec, sol), 1e-6);
  const SpeedProfile& p = result.profile;
  ASSERT_EQ(p.size(), 81);
  EXPECT_TRUE(all_finite(p));
  expect_monotone(p);
  EXPECT_NEAR(p.s.front(), c.start.s, 1e-9);
  for (int i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_NEAR(p.t[k], 0.1 * i, 1e-12);
    // solve() makes s non-decreasing: at a stop the cubic between two QP points may step back
    // by dt^2 |a| / 6 while v stays >= 0 at the points.
    EXPECT_NEAR(p.s[k], sol.x[k], 1e-4);
    EXPECT_GE(sol.dx[k], -1e-6);
    if (i == 0) continue;
    EXPECT_LE(sol.dx[k], c.limits.limit_at(c.dp.profile.eval(p.t[k])) + 1e-6);
    EXPECT_GE(sol.ddx[k], c.limits.a_min - 1e-6);
    EXPECT_LE(sol.ddx[k], c.limits.a_max + 1e-6);
    EXPECT_LE(std::abs(sol.ddx[k] - sol.ddx[k - 1]) / 0.1, c.limits.jerk_max + 1e-5);
    EXPECT_LE(sol.x[k], c.graph.s_end + 1e-6);
  }
  // The DP's side of every region, at every QP time.
  for (std::size_t b = 0; b < c.graph.boundaries.size(); ++b) {
    const StBoundary& boundary = c.graph.boundaries[b];
    for (std::size_t k = 1; k < boundary.t.size(); ++k) {
      if (!boundary.occupied[k]) continue;
      if (c.dp.decisions[b] == StDecision::kYield) {
        EXPECT_LE(sol.x[k], boundary.s_lo[k] + 1e-6) << boundary.id << " t = " << boundary.t[k];
      } else {
        EXPECT_GE(sol.x[k], boundary.s_hi[k] - 1e-6) << boundary.id << " t = " << boundary.t[k];
      }
    }
  }
}

TEST(SpeedQp, KeepsItsBoundsAndTheDpSidesOnSeveralCases) {
  SpeedCase free_road;
  check_qp(free_road.run(), "free road");

  SpeedCase from_rest;
  from_rest.start = {0.0, 0.0, 0.0};
  check_qp(from_rest.run(), "from rest");

  SpeedCase stopped;
  stopped.obstacles = {car("stopped", 40.0, 0.0, 0.0)};
  check_qp(stopped.run(), "stopped car");

  SpeedCase ped;
  ped.obstacles = {pedestrian("ped", 50.0, -6.0, 1.2)};
  check_qp(ped.run(), "pedestrian");

  SpeedCase slow;
  slow.obstacles = {car("slow", 25.0, 0.0, 5.0)};
  check_qp(slow.run(), "slow lead car");

  SpeedCase behind;
  behind.obstacles = {car("fast_behind", -25.0, 0.0, 15.0)};
  behind.path = testing::straight_path(0.0, 150.0);
  check_qp(behind.run(), "fast car from behind");

  SpeedCase mixed;
  mixed.obstacles = {car("slow", 45.0, 0.0, 4.0), pedestrian("ped", 30.0, -4.0, 1.2),
                     car("other_lane", 60.0, 3.5, -10.0)};
  mixed.mode = SamplingMode::kAdaptive;
  check_qp(mixed.run(), "mixed, adaptive");

  SpeedCase curve;
  curve.limits = make_speed_limits(default_params().speed_qp, 9.72, {0.0, 30.0, 60.0, 100.0},
                                   {0.0, 0.0, 0.05, 0.05});
  check_qp(curve.run(), "curve ahead");
}

TEST(SpeedQp, FollowsTheDpReferenceOnAFreeRoad) {
  SpeedCase c;
  c.start = {0.0, 9.72, 0.0};
  c.run();
  auto solver = ipopt();
  const SpeedQpResult r = speed_qp().solve(*solver, c.dp, c.graph, c.start, c.limits, nullptr);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  // The DP cruises at a constant speed (the grid's nearest to V_ref); the QP starts at V_ref
  // and settles onto the DP's line.
  const SpeedProfile& dp = c.dp.profile;
  const double v_dp = (dp.s.back() - dp.s.front()) / dp.t.back();
  for (int i = 0; i < r.profile.size(); ++i) {
    const double t = 0.1 * i;
    EXPECT_NEAR(r.profile.s[static_cast<std::size_t>(i)], v_dp * t, 0.3) << t;
  }
  EXPECT_NEAR(r.profile.v.back(), v_dp, 0.05);
}

TEST(SpeedQp, RelaxesInconsistentBoundsInsteadOfFailing) {
  // Above the road limit, beyond a_min, and a stopped car so close that the DP has no answer
  // (the caller would use stop_profile; the QP still gives a braking profile).
  SpeedCase c;
  c.obstacles = {car("too_close", 15.0, 0.0, 0.0)};
  c.start = {0.0, 18.0, -5.0};
  c.run();
  EXPECT_FALSE(c.dp.ok);
  const SpeedQp qp = speed_qp();
  const PiecewiseJerkSpec spec = qp.make_spec(c.dp, c.graph, c.start, c.limits);
  auto solver = ipopt();
  const SpeedQpResult r = qp.solve(*solver, c.dp, c.graph, c.start, c.limits, nullptr);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  const PiecewiseJerkSolution sol = unpack_piecewise_jerk(spec, r.warm_start.x);
  EXPECT_LE(piecewise_jerk_violation(spec, sol), 1e-6);
  expect_monotone(r.profile);
  EXPECT_NEAR(r.profile.v.back(), 0.0, 1e-3);
}

TEST(SpeedQp, ACurveTooNearToSlowForIsReportedAsExceedingItsSpeedLimit) {
  // kappa = 0.05 1/m: the lateral-acceleration limit is sqrt(2.5 / 0.05) = 7.07 m/s. From
  // 18 m/s no braking within a_min = -4 m/s^2 gets below sqrt(18^2 - 2 * 4 * 20) = 12.8 m/s in
  // the 20 m before the curve (the jerk ramp only adds to it), so the profile exceeds the limit
  // by at least 5.7 m/s; the same curve 120 m ahead is slowed for in time.
  const double v_curve = std::sqrt(default_params().speed_qp.lat_acc_max / 0.05);
  auto solver = ipopt();
  for (const double curve_s : {20.0, 120.0}) {
    SCOPED_TRACE(curve_s);
    SpeedCase c;
    c.path = testing::straight_path(0.0, 200.0);
    c.start = {0.0, 18.0, 0.0};
    SpeedQpParams road = default_params().speed_qp;
    road.v_max = 20.0;  // the start is below the road limit
    c.limits = make_speed_limits(road, 18.0, {0.0, curve_s - 0.01, curve_s, 200.0},
                                 {0.0, 0.0, 0.05, 0.05});
    c.run();
    const SpeedQpResult r = speed_qp().solve(*solver, c.dp, c.graph, c.start, c.limits, nullptr);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    double excess = 0.0;  // recomputed here at the profile's own stations
    for (std::size_t i = 1; i < r.profile.s.size(); ++i) {
      excess = std::max(excess, r.profile.v[i] - c.limits.limit_at(r.profile.s[i]));
    }
    EXPECT_NEAR(r.speed_limit_excess, excess, 1e-6);
    if (curve_s < 50.0) {
      EXPECT_GE(r.speed_limit_excess, std::sqrt(18.0 * 18.0 - 2.0 * 4.0 * 20.0) - v_curve);
    } else {
      EXPECT_LE(r.speed_limit_excess, kSpeedLimitTolerance);
    }
  }
}

TEST(SpeedQp, DegenerateInputsGiveNoNaN) {
  LateralPath point;
  point.s = {10.0};
  point.l = {0.0};
  point.dl = {0.0};
  point.ddl = {0.0};
  auto solver = ipopt();
  for (const double v0 : {0.0, 9.72}) {
    SpeedCase c;
    c.path = point;
    c.start = {10.0, v0, 0.0};
    c.run();
    const SpeedQpResult r = speed_qp().solve(*solver, c.dp, c.graph, c.start, c.limits, nullptr);
    EXPECT_EQ(r.status, QpStatus::kOptimal) << v0;
    EXPECT_TRUE(all_finite(r.profile));
    expect_monotone(r.profile, 1e-6);
  }
}

// ---- stop_profile

// Checks the limits on samples 1.. (the start is as given) and returns the stopping distance.
double check_stop(const SpeedProfile& p, double a_min, double jerk_max, double dt) {
  expect_monotone(p);
  EXPECT_TRUE(all_finite(p));
  for (std::size_t i = 1; i < p.t.size(); ++i) {
    EXPECT_GE(p.a[i], a_min - 1e-9) << p.t[i];
    EXPECT_LE(std::abs(p.a[i] - p.a[i - 1]) / dt, jerk_max + 1e-9) << p.t[i];
  }
  EXPECT_DOUBLE_EQ(p.v.back(), 0.0);
  EXPECT_DOUBLE_EQ(p.a.back(), 0.0);
  return p.s.back() - p.s.front();
}

TEST(StopProfile, TrapezoidStopsWithinTheLimitsAtTheClosedFormDistance) {
  const double v0 = 9.72, a_min = -4.0, jerk = 4.0, dt = 0.1;
  const SpeedProfile p = stop_profile({5.0, v0, 0.0}, a_min, jerk, 8.0, dt);
  ASSERT_EQ(p.size(), 81);
  EXPECT_DOUBLE_EQ(p.s.front(), 5.0);
  // Symmetric ramps of |a_min| / jerk delay a constant-deceleration stop by half their length.
  const double distance = v0 * v0 / (2.0 * 4.0) + v0 * 4.0 / (2.0 * jerk);
  EXPECT_NEAR(check_stop(p, a_min, jerk, dt), distance, 1e-9);
  // The braking phase holds a_min.
  EXPECT_NEAR(*std::min_element(p.a.begin(), p.a.end()), a_min, 1e-9);
  // It stops at v0 / |a_min| + |a_min| / jerk = 3.43 s.
  EXPECT_GT(p.eval(3.3, 1), 0.0);
  EXPECT_DOUBLE_EQ(p.eval(3.5, 1), 0.0);
}

TEST(StopProfile, SlowStartBrakesInATriangle) {
  // Too slow to reach a_min: two ramps of sqrt(v0 / jerk), distance v0 sqrt(v0 / jerk).
  const double v0 = 1.0, jerk = 4.0;
  const SpeedProfile p = stop_profile({0.0, v0, 0.0}, -4.0, jerk, 3.0, 0.05);
  EXPECT_NEAR(check_stop(p, -4.0, jerk, 0.05), v0 * std::sqrt(v0 / jerk), 1e-9);
  EXPECT_GT(*std::min_element(p.a.begin(), p.a.end()), -4.0 + 1.0);
}

TEST(StopProfile, StartsAcceleratingOrBeyondTheLimits) {
  // Accelerating at the start: a ramps down through 0 first.
  const SpeedProfile accelerating = stop_profile({0.0, 9.72, 1.5}, -4.0, 4.0, 8.0, 0.1);
  check_stop(accelerating, -4.0, 4.0, 0.1);
  // Braking beyond a_min at the start: a ramps up to a_min at jerk_max.
  const SpeedProfile beyond = stop_profile({0.0, 9.72, -6.0}, -4.0, 4.0, 8.0, 0.1);
  check_stop(beyond, -6.0, 4.0, 0.1);
  EXPECT_NEAR(beyond.a[1], -6.0 + 4.0 * 0.1, 1e-9);
  // Braking so hard that even ramping back at jerk_max passes v = 0: a steeper last ramp,
  // but never a negative speed.
  const SpeedProfile hard = stop_profile({0.0, 0.5, -4.0}, -4.0, 4.0, 2.0, 0.1);
  expect_monotone(hard);
  EXPECT_DOUBLE_EQ(hard.v.back(), 0.0);
  // Standing and degenerate starts.
  const SpeedProfile standing = stop_profile({3.0, 0.0, 0.0}, -4.0, 4.0, 2.0, 0.1);
  for (double s : standing.s) EXPECT_DOUBLE_EQ(s, 3.0);
  EXPECT_TRUE(all_finite(stop_profile({0.0, -1.0, NAN}, -4.0, 4.0, 2.0, 0.1)));
  EXPECT_EQ(stop_profile({0.0, 5.0, 0.0}, -4.0, 4.0, 0.0, 0.1).size(), 1);
}

}  // namespace
}  // namespace apfplan
