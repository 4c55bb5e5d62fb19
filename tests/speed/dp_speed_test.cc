#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/speed/speed_test_util.h"

namespace apfplan {
namespace {

using testing::all_finite;
using testing::car;
using testing::expect_monotone;
using testing::expect_on_decided_side;
using testing::pedestrian;
using testing::SpeedCase;

// The finite-difference accelerations of the profile after the start, as Eq. 22 measures them.
std::vector<double> accelerations(const SpeedProfile& p) {
  std::vector<double> a;
  for (std::size_t i = 1; i + 1 < p.s.size(); ++i) {
    const double dt = p.t[i + 1] - p.t[i];
    a.push_back((p.s[i + 1] - 2.0 * p.s[i] + p.s[i - 1]) / (dt * dt));
  }
  return a;
}

TEST(DpSpeed, EmptyGraphApproachesTheTargetSpeedWithinTheLimits) {
  for (const double v0 : {0.0, 5.0, 9.72, 14.0}) {
    SpeedCase c;
    c.start = {0.0, v0, 0.0};
    c.run();
    ASSERT_TRUE(c.dp.ok) << v0;
    EXPECT_FALSE(c.dp.extended_by_stop);
    const SpeedProfile& p = c.dp.profile;
    ASSERT_EQ(p.size(), 17);  // t = 0 and 16 columns of 0.5 s
    EXPECT_DOUBLE_EQ(p.t.front(), 0.0);
    EXPECT_DOUBLE_EQ(p.s.front(), 0.0);
    expect_monotone(p);
    for (double a : accelerations(p)) {
      EXPECT_GE(a, c.limits.a_min - 1e-6);
      EXPECT_LE(a, c.limits.a_max + 1e-6);
    }
    // The speed resolution of the grid is ds / dt = 0.5 m/s.
    const double v_end = (p.s.back() - p.s[p.s.size() - 2]) / 0.5;
    EXPECT_NEAR(v_end, c.limits.v_ref, 0.5) << "v0 = " << v0;
    EXPECT_TRUE(all_finite(p));
  }
}

TEST(DpSpeed, StopsBehindAStoppedCar) {
  SpeedCase c;
  c.obstacles = {car("stopped", 40.0, 0.0, 0.0)};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  ASSERT_EQ(c.graph.boundaries.size(), 1u);
  EXPECT_EQ(c.dp.decisions[0], StDecision::kYield);
  expect_monotone(c.dp.profile);
  // d_min >= 0.5 m everywhere: the region is constant in s and the profile monotone.
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.5);
  const double s_lo = 40.0 - 6.05;
  EXPECT_LE(c.dp.profile.s.back(), s_lo - 0.5 + 1e-9);
  EXPECT_GT(c.dp.profile.s.back(), s_lo - 3.0);  // it drives up to the car, not far short
  // From the end of the horizon a stop at a_min still keeps the 0.5 m.
  const double v_end = c.dp.profile.v.back();
  EXPECT_LE(c.dp.profile.s.back() + v_end * v_end / (2.0 * 4.0), s_lo - 0.5 + 1e-9);
  for (double a : accelerations(c.dp.profile)) EXPECT_GE(a, c.limits.a_min - 1e-6);
}

TEST(SpeedLimits, TheReferenceBelowARestIsTheSpeedOfAStopThere) {
  SpeedLimits limits;
  limits.v_ref = 10.0;
  EXPECT_EQ(limits.reference_at(-1e6), 10.0);  // no rest: V_ref everywhere
  limits.stop_s = 50.0;
  limits.stop_decel = 2.0;
  EXPECT_EQ(limits.reference_at(0.0), 10.0);          // sqrt(2 * 2 * 50) = 14.1 > 10
  EXPECT_DOUBLE_EQ(limits.reference_at(41.0), 6.0);   // sqrt(2 * 2 * 9)
  EXPECT_DOUBLE_EQ(limits.reference_at(49.75), 1.0);  // sqrt(2 * 2 * 0.25)
  EXPECT_EQ(limits.reference_at(50.0), 0.0);
  EXPECT_EQ(limits.reference_at(55.0), 0.0);
}

// Reading 56: with a car standing 22 m ahead of an ego at 3 m/s the profile that tracks a
// V_ref of 9.72 m/s and must stop anyway is cheapest when it crawls (it pays (v - V_ref)^2 at
// every step it stands, so it stands as late as it can: 1.5-2 m/s, 14.25 m at 8 s). With V_ref
// below the rest at the speed of a stop at 2 m/s^2 it drives up at up to 4.5 m/s and stands
// there from 5.5 s.
TEST(DpSpeed, BehindAStandingCarARestReferenceDrivesUpInsteadOfCrawling) {
  const double s_lo = 22.0 - 6.05;  // the region's lower edge (the ego's centre stations)
  auto first_time_near_rest = [](const SpeedProfile& p) {
    for (std::size_t i = 0; i < p.s.size(); ++i) {
      if (p.s[i] >= p.s.back() - 0.5) return p.t[i];
    }
    return HUGE_VAL;
  };
  SpeedCase crawl;
  crawl.obstacles = {car("stopped", 22.0, 0.0, 0.0)};
  crawl.start = {0.0, 3.0, 0.0};
  crawl.run();
  SpeedCase rest = crawl;
  rest.limits.stop_s = s_lo - 0.5;
  rest.limits.stop_decel = 2.0;
  rest.run();
  ASSERT_TRUE(crawl.dp.ok);
  ASSERT_TRUE(rest.dp.ok);
  for (const SpeedCase* c : {&crawl, &rest}) {
    expect_on_decided_side(c->dp.profile, c->graph, c->dp.decisions, 0.5);
    EXPECT_LE(c->dp.profile.s.back(), s_lo - 0.5 + 1e-9);
  }
  EXPECT_DOUBLE_EQ(rest.dp.profile.v.back(), 0.0);
  EXPECT_LT(first_time_near_rest(rest.dp.profile) + 2.0, first_time_near_rest(crawl.dp.profile))
      << first_time_near_rest(rest.dp.profile) << " " << first_time_near_rest(crawl.dp.profile);
}

TEST(DpSpeed, StopsAndStandsRightBehindAStoppedCar) {
  // 2 m/s with the region 2.95 m ahead: the ego stands where Eq. 25's cost has gone (d_min
  // >= 1.5 m, within a row of 0.25 m).
  SpeedCase c;
  c.obstacles = {car("stopped", 9.0, 0.0, 0.0)};
  c.start = {0.0, 2.0, 0.0};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  EXPECT_EQ(c.dp.decisions[0], StDecision::kYield);
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.5);
  const SpeedProfile& p = c.dp.profile;
  EXPECT_LE(p.s.back(), 2.95 - 1.5 + 1e-9);
  EXPECT_GE(p.s.back(), 2.95 - 1.5 - 0.25 - 1e-9);
  EXPECT_DOUBLE_EQ(p.v.back(), 0.0);
  EXPECT_DOUBLE_EQ(p.s.back(), p.s[p.s.size() - 2]);
}

TEST(DpSpeed, YieldsToAPedestrianCrossingWhenTheEgoWouldArrive) {
  // At constant speed the ego reaches the region [46.05, 53.95] at about 4.7 s, while the
  // pedestrian is on the path from 3.71 s to 6.29 s; passing before it is out of reach.
  SpeedCase c;
  c.obstacles = {pedestrian("ped", 50.0, -6.0, 1.2)};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  ASSERT_EQ(c.dp.decisions.size(), 1u);
  EXPECT_EQ(c.dp.decisions[0], StDecision::kYield);
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.0);
  EXPECT_LT(c.dp.profile.eval(6.2), 46.05);  // the last graph step of the band
  const double v_min = *std::min_element(c.dp.profile.v.begin(), c.dp.profile.v.end());
  EXPECT_LT(v_min, 9.72 - 1.0);             // it slows down
  EXPECT_GT(c.dp.profile.s.back(), 53.95);  // and passes afterwards
}

TEST(DpSpeed, APedestrianThatCrossedBeforeTheEgoArrivesHasNoEffect) {
  SpeedCase free_road;
  free_road.run();
  // On the path from t = 0 to 2.3 s, while the ego is still more than 20 m short of it.
  SpeedCase early;
  early.obstacles = {pedestrian("early", 50.0, -1.2, 1.2)};
  early.run();
  ASSERT_EQ(early.graph.boundaries.size(), 1u);
  ASSERT_TRUE(early.dp.ok);
  EXPECT_EQ(early.dp.profile.s, free_road.dp.profile.s);
  EXPECT_DOUBLE_EQ(early.dp.cost, free_road.dp.cost);
  // Long gone: no region at all.
  SpeedCase gone;
  gone.obstacles = {pedestrian("gone", 50.0, 7.2, 1.2)};
  gone.run();
  EXPECT_TRUE(gone.graph.boundaries.empty());
  EXPECT_EQ(gone.dp.profile.s, free_road.dp.profile.s);
}

TEST(DpSpeed, ACrossingPedestrianIsNeverPassedAheadOfWhenItsRegionIsYieldOnly) {
  // On the path (|l| <= 1.55 m) from 2.5 s to 5.08 s at s = 25 m, region [21.05, 28.95]:
  // accelerating at 2 m/s^2 the ego is past 28.95 m by 2.5 s, far cheaper than standing
  // until 5.08 s; yield-only, it stays behind the region (a comfortable stop from 0 m at
  // 9.72 m/s ends at about 16.7 m) and never speeds up to do so.
  const auto run = [](bool yield_only, double s0 = 0.0) {
    SpeedCase c;
    PredictedObstacle ped = pedestrian("ped", 25.0, -(1.55 + 1.2 * 2.5), 1.2);
    ped.crossing = true;
    c.obstacles = {ped};
    c.spec.yield_to_crossing = yield_only;
    c.start = {s0, 9.72, 0.0};
    c.path = testing::straight_path(s0, s0 + 100.0);
    c.run();
    return c;
  };
  const SpeedCase ahead = run(false);
  ASSERT_TRUE(ahead.dp.ok);
  ASSERT_EQ(ahead.graph.boundaries.size(), 1u);
  EXPECT_FALSE(ahead.graph.boundaries[0].yield_only);
  EXPECT_EQ(ahead.dp.decisions[0], StDecision::kOvertake);  // what the flag forbids
  const SpeedCase behind = run(true);
  ASSERT_TRUE(behind.dp.ok);
  ASSERT_EQ(behind.graph.boundaries.size(), 1u);
  const StBoundary& b = behind.graph.boundaries[0];
  EXPECT_TRUE(b.yield_only);
  EXPECT_EQ(behind.dp.decisions[0], StDecision::kYield);
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    if (b.occupied[k]) {
      EXPECT_LT(behind.dp.profile.eval(b.t[k]), b.s_lo[k]) << b.t[k];
    }
  }
  for (double v : behind.dp.profile.v) EXPECT_LE(v, 9.72 + 1e-6);
  // Too near for a comfortable stop before it (8 m further on: the stop at a_min after the
  // jerk ramp would end beyond 21.05 m), it is an ordinary region: passing ahead stays open.
  const SpeedCase near = run(true, 8.0);
  ASSERT_TRUE(near.dp.ok);
  EXPECT_EQ(near.dp.decisions[0], StDecision::kOvertake);
  // A start already at or past the region where it first appears has nothing to yield to.
  EXPECT_TRUE(run(true, 30.0).dp.ok);
}

TEST(DpSpeed, FollowsASlowLeadCarBelowItsRegion) {
  SpeedCase c;
  c.obstacles = {car("slow", 25.0, 0.0, 5.0)};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  EXPECT_EQ(c.dp.decisions[0], StDecision::kYield);
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.0);
  // It slows towards the lead car's 5 m/s and ends where braking at a_min keeps 0.5 m.
  const SpeedProfile& p = c.dp.profile;
  EXPECT_LT(p.v.back(), 9.72 - 2.0);
  const double closing = p.v.back() - 5.0;
  const double s_lo_end = 25.0 + 5.0 * 8.0 - 6.05;
  EXPECT_LE(p.s.back() + std::max(closing, 0.0) * closing / 8.0, s_lo_end - 0.5 + 1e-9);
}

TEST(DpSpeed, AFastCarFromBehindIsOutrun) {
  // Catching up at 15 m/s from 25 m behind: keeping 9.72 m/s would be hit at about 3.6 s;
  // accelerating at 2 m/s^2 keeps the ego ahead.
  SpeedCase c;
  c.obstacles = {car("fast_behind", -25.0, 0.0, 15.0)};
  c.path = testing::straight_path(0.0, 150.0);  // room to run
  c.start = {0.0, 9.72, 0.0};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  ASSERT_EQ(c.graph.boundaries.size(), 1u);
  EXPECT_EQ(c.dp.decisions[0], StDecision::kOvertake);
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.0);
}

TEST(DpSpeed, EdgesDoNotJumpThroughAShortRegion) {
  // A cyclist crossing fast is on the path for 0.54 s: shorter than a DP column.
  PredictedObstacle cyclist = pedestrian("cyclist", 40.0, -33.6, 8.0);  // on the path at 4.2 s
  cyclist.length = 1.8;
  SpeedCase c;
  c.obstacles = {cyclist};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  ASSERT_EQ(c.graph.boundaries.size(), 1u);
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.0);
}

TEST(DpSpeed, AdaptiveSamplingStillFindsAProfile) {
  SpeedCase c;
  c.obstacles = {car("slow", 30.0, 0.0, 5.0), pedestrian("ped", 60.0, -6.0, 1.2),
                 car("other_lane", 50.0, 3.5, 12.0)};
  c.mode = SamplingMode::kAdaptive;
  c.run();
  ASSERT_TRUE(c.dp.ok);
  EXPECT_LT(c.grid.kept_count(), c.grid.total_count());
  expect_on_decided_side(c.dp.profile, c.graph, c.dp.decisions, 0.0);
  expect_monotone(c.dp.profile);
}

TEST(DpSpeed, AStopOutOfReachEndsInAStopExtension) {
  // 9.72 m/s and the region 8.95 m ahead: the first columns are reachable, a stop is not.
  SpeedCase c;
  c.obstacles = {car("close", 15.0, 0.0, 0.0)};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  EXPECT_TRUE(c.dp.extended_by_stop);
  EXPECT_EQ(c.dp.profile.size(), 17);
  expect_monotone(c.dp.profile);
  EXPECT_DOUBLE_EQ(c.dp.profile.v.back(), 0.0);
}

TEST(DpSpeed, ARegionSweepingOverTheStoppedEgoEndsInAStopExtension) {
  // Stopped in front of a parked car with an oncoming car in the lane: no way out.
  SpeedCase c;
  c.obstacles = {car("parked", 20.0, 0.0, 0.0), car("oncoming", 60.0, 0.0, -10.0)};
  c.start = {0.0, 0.0, 0.0};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  EXPECT_TRUE(c.dp.extended_by_stop);
  EXPECT_LT(c.dp.columns_reached, 16);
  EXPECT_EQ(c.dp.profile.size(), 17);
  expect_monotone(c.dp.profile);
  EXPECT_TRUE(all_finite(c.dp.profile));
}

TEST(DpSpeed, NoReachableFirstColumnIsAFailure) {
  // 9.72 m/s and a stopped car whose region starts 1.95 m ahead: the first column (at least
  // 3.86 m on at a_min) is out of reach.
  SpeedCase c;
  c.obstacles = {car("too_close", 8.0, 0.0, 0.0)};
  c.run();
  EXPECT_FALSE(c.dp.ok);
  EXPECT_TRUE(c.dp.profile.empty());
  EXPECT_EQ(c.dp.decisions.size(), 1u);
}

TEST(DpSpeed, StartAboveTheCurvatureLimitBrakes) {
  SpeedCase c;
  c.limits = make_speed_limits(default_params().speed_qp, 9.72, {0.0, 100.0}, {0.1, 0.1});
  const double v_limit = std::sqrt(2.5 / 0.1);  // 5 m/s
  EXPECT_NEAR(c.limits.limit_at(50.0), v_limit, 1e-12);
  c.start = {0.0, 9.72, 0.0};
  c.run();
  ASSERT_TRUE(c.dp.ok);
  const SpeedProfile& p = c.dp.profile;
  EXPECT_LE((p.s.back() - p.s[p.s.size() - 2]) / 0.5, v_limit + 1e-6);
}

TEST(DpSpeed, DegenerateInputsGiveNoNaN) {
  LateralPath point;
  point.s = {10.0};
  point.l = {0.0};
  point.dl = {0.0};
  point.ddl = {0.0};
  for (const double v0 : {0.0, 9.72}) {
    for (const bool with_obstacle : {false, true}) {
      SpeedCase c;
      c.path = point;
      c.start = {10.0, v0, 0.0};
      if (with_obstacle) c.obstacles = {car("on_it", 10.0, 0.0, 0.0)};
      c.run();
      EXPECT_EQ(c.grid.stations().size(), 1u);
      if (v0 == 0.0 && !with_obstacle) {
        ASSERT_TRUE(c.dp.ok);
        for (double s : c.dp.profile.s) EXPECT_DOUBLE_EQ(s, 10.0);
      }
      EXPECT_TRUE(all_finite(c.dp.profile));
    }
  }
  SpeedCase empty_path;
  empty_path.path = LateralPath{};
  empty_path.run();
  EXPECT_TRUE(all_finite(empty_path.dp.profile));
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

using testing::car;
using testing::kEgoWidth;
using testing::pedestrian;
using testing::SpeedCase;
using testing::straight_path;

// A planner reuses one DpSpeedSearch and hands each cycle's ST grid storage to the next: the
// results must be those of a fresh object and a fresh grid, whatever ran before (here a case
// with a larger grid and obstacles, then a smaller free-road one, then the first again).
TEST(DpSpeed, AReusedSearchAndGridGiveTheResultsOfFreshOnes) {
  SpeedCase lead, free_road, ped;
  lead.obstacles = {car("slow", 25.0, 0.0, 5.0)};
  free_road.path = straight_path(0.0, 60.0);
  ped.obstacles = {pedestrian("ped", 50.0, -6.0, 1.2)};
  const Params p = default_params();
  DpSpeedSearch reused(p.dp_speed);
  StSamplingGrid spare;
  for (SpeedCase* c : {&lead, &free_road, &ped, &lead}) {
    c->run();  // fresh grid and fresh search
    const PotentialField field(p.apf, -1.75, 5.25, FieldEgo{c->start.v, c->start.a, kEgoWidth},
                               c->obstacles);
    const StSamplingGrid grid =
        StSamplingGrid::build(c->graph, field, c->path, p.st_sampling, c->mode, std::move(spare));
    EXPECT_EQ(grid.kept_count(), c->grid.kept_count());
    EXPECT_EQ(grid.total_count(), c->grid.total_count());
    for (std::size_t col = 0; col < grid.times().size(); ++col) {
      EXPECT_EQ(grid.kept(static_cast<int>(col)), c->grid.kept(static_cast<int>(col)));
    }
    const DpSpeedResult dp = reused.search(grid, c->graph, c->start, c->limits);
    EXPECT_EQ(dp.ok, c->dp.ok);
    EXPECT_EQ(dp.profile.s, c->dp.profile.s);
    EXPECT_EQ(dp.decisions, c->dp.decisions);
    EXPECT_EQ(dp.cost, c->dp.cost);
    spare = grid;
  }
}

}  // namespace
}  // namespace apfplan
