// The time gap behind a car ahead (add_follow_bounds): the bound's closed form on a straight
// path, the comfortable-stop floor for a car nearer than the gap, the middle of the space to
// a car behind, and the speed search and QP keeping to the bound.
#include "core/speed/follow_gap.h"

#include <gtest/gtest.h>

#include "core/solver/qp_solver.h"
#include "tests/speed/speed_test_util.h"

namespace apfplan {
namespace {

using testing::car;
using testing::SpeedCase;

// The ST graph of `obstacles` on a straight 250 m path from s = 0.
StGraph graph_of(const std::vector<PredictedObstacle>& obstacles) {
  return build_st_graph(obstacles, testing::straight_path(0.0, 250.0),
                        testing::default_graph_spec());
}

FollowSpec spec_with_gap(double time_gap) {
  FollowSpec spec;
  spec.time_gap = time_gap;
  spec.a_comfort = -0.5;
  spec.jerk_max = 4.0;
  return spec;
}

// A leader 60 m ahead at 10 m/s, the ego at 10 m/s: the comfortable stop is far below the
// gap's line, so the bound is the region's lower edge less T * 10 m at every step.
TEST(FollowGap, FarBehindALeaderTheBoundIsItsTimeGapBelowTheRegion) {
  const std::vector<PredictedObstacle> obstacles = {car("lead", 60.0, 0.0, 10.0)};
  const SpeedStart start{0.0, 10.0, 0.0};
  StGraph graph = graph_of(obstacles);
  ASSERT_EQ(graph.boundaries.size(), 1u);
  add_follow_bounds(graph, obstacles, start, spec_with_gap(1.5));
  const StBoundary& b = graph.boundaries[0];
  ASSERT_EQ(b.s_follow.size(), b.t.size());
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    ASSERT_TRUE(b.occupied[k]);
    EXPECT_NEAR(b.s_follow[k], b.s_lo[k] - 15.0, 1e-9) << "t = " << b.t[k];
  }
}

// A car cut in 3 m ahead of the ego's region edge at the ego's speed: keeping 1.5 s at once
// would need hard braking; the bound asks for the comfortable stop at a_comfort only (never
// below it), and is the gap's line again once that line is above the stop.
TEST(FollowGap, ACutInAsksForNoMoreThanTheComfortableStop) {
  const std::vector<PredictedObstacle> obstacles = {car("cut_in", 10.0, 0.0, 10.0)};
  const SpeedStart start{0.0, 10.0, 0.0};
  StGraph graph = graph_of(obstacles);
  ASSERT_EQ(graph.boundaries.size(), 1u);
  const FollowSpec spec = spec_with_gap(1.5);
  add_follow_bounds(graph, obstacles, start, spec);
  const StBoundary& b = graph.boundaries[0];
  const SpeedProfile stop =
      stop_profile(start, spec.a_comfort, spec.jerk_max, b.t.back(), graph.dt);
  ASSERT_EQ(stop.s.size(), b.t.size());
  bool floor_binds = false, gap_binds = false;
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    EXPECT_GE(b.s_follow[k], std::min(b.s_lo[k], stop.s[k]) - 1e-9) << "t = " << b.t[k];
    EXPECT_LE(b.s_follow[k], b.s_lo[k] + 1e-9);
    const double line = b.s_lo[k] - 15.0;
    if (line < stop.s[k]) {
      floor_binds = floor_binds || b.s_follow[k] < b.s_lo[k];
      EXPECT_NEAR(b.s_follow[k], std::min(b.s_lo[k], stop.s[k]), 1e-9) << "t = " << b.t[k];
    } else {
      gap_binds = true;
      EXPECT_NEAR(b.s_follow[k], line, 1e-9) << "t = " << b.t[k];
    }
  }
  EXPECT_TRUE(floor_binds);
  EXPECT_TRUE(gap_binds);
}

// With a car close behind (recorded traffic does not react) the bound is no lower than the
// middle of the space between that car's clear station and the leader's region.
TEST(FollowGap, ACarBehindLimitsTheGapToTheMiddleOfTheSpace) {
  const std::vector<PredictedObstacle> obstacles = {car("lead", 40.0, 0.0, 10.0)};
  const SpeedStart start{0.0, 10.0, 0.0};
  StGraph graph = graph_of(obstacles);
  FollowSpec spec = spec_with_gap(3.0);
  spec.rear_s = -2.0;
  spec.rear_v = 10.0;
  add_follow_bounds(graph, obstacles, start, spec);
  const StBoundary& b = graph.boundaries[0];
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    const double mid = 0.5 * (spec.rear_s + spec.rear_v * b.t[k] + b.s_lo[k]);
    EXPECT_GE(b.s_follow[k], mid - 1e-9) << "t = " << b.t[k];
    EXPECT_GT(mid, b.s_lo[k] - 30.0);  // the case is one where the middle binds
  }
}

// Standing and oncoming obstacles, and a time gap of 0, get no bound: the graph is as built.
TEST(FollowGap, OnlyCarsMovingAlongTheRoadGetABound) {
  const std::vector<PredictedObstacle> obstacles = {car("parked", 40.0, 0.0, 0.0),
                                                    car("oncoming", 120.0, 0.0, -10.0),
                                                    car("lead", 70.0, 0.0, 8.0)};
  const SpeedStart start{0.0, 9.72, 0.0};
  StGraph graph = graph_of(obstacles);
  ASSERT_EQ(graph.boundaries.size(), 3u);
  StGraph none = graph;
  add_follow_bounds(none, obstacles, start, spec_with_gap(0.0));
  for (const StBoundary& b : none.boundaries) EXPECT_TRUE(b.s_follow.empty()) << b.id;
  add_follow_bounds(graph, obstacles, start, spec_with_gap(1.0));
  for (const StBoundary& b : graph.boundaries) {
    EXPECT_EQ(b.s_follow.empty(), b.id != "lead") << b.id;
  }
}

// Behind a slower leader, the speed search and the QP stay at or below the bound at every
// graph step (without it, they close to within Eq. 25's 0.5 m of the region).
TEST(FollowGap, TheSpeedSearchAndQpKeepToTheBound) {
  SpeedCase c;
  c.path = testing::straight_path(0.0, 250.0);
  c.obstacles = {car("lead", 25.0, 0.0, 6.0)};
  c.start = {0.0, 9.72, 0.0};
  const FollowSpec spec = spec_with_gap(1.5);
  const Params p = default_params();
  c.graph = graph_of(c.obstacles);
  add_follow_bounds(c.graph, c.obstacles, c.start, spec);
  const PotentialField field(p.apf, -1.75, 5.25, FieldEgo{c.start.v, c.start.a, testing::kEgoWidth},
                             c.obstacles);
  c.grid = StSamplingGrid::build(c.graph, field, c.path, p.st_sampling, c.mode);
  c.dp = DpSpeedSearch(p.dp_speed).search(c.grid, c.graph, c.start, c.limits);
  ASSERT_TRUE(c.dp.ok);
  ASSERT_EQ(c.dp.decisions.size(), 1u);
  EXPECT_EQ(c.dp.decisions[0], StDecision::kYield);
  auto solver = make_qp_solver(QpBackend::kIpopt, p.solver);
  const SpeedQpResult qp =
      SpeedQp(p.speed_qp, p.st).solve(*solver, c.dp, c.graph, c.start, c.limits, nullptr);
  ASSERT_EQ(qp.status, QpStatus::kOptimal);
  const StBoundary& b = c.graph.boundaries[0];
  double least_gap = 1e9;
  for (std::size_t k = 1; k < b.t.size(); ++k) {
    EXPECT_LE(c.dp.profile.eval(b.t[k]), b.s_follow[k] + 1e-6) << "DP, t = " << b.t[k];
    EXPECT_LE(qp.profile.eval(b.t[k]), b.s_follow[k] + 1e-4) << "QP, t = " << b.t[k];
    least_gap = std::min(least_gap, b.s_lo[k] - qp.profile.eval(b.t[k]));
  }
  // The leader's gap (9 m) is kept by the end of the horizon's approach, not Eq. 25's 0.5 m.
  EXPECT_GT(least_gap, 0.5 * 9.0);
}

}  // namespace
}  // namespace apfplan
