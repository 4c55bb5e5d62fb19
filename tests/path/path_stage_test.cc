// The cycle's path stage as a unit (core/path/path_stage.h): the QP path on a free road, a
// path around a parked car, the hold when a wall of cars leaves no way, and the comfort bound
// on the lateral motion's curvature (reading 45): kept on a move of the ego's own, not applied
// to a start near the reference, lifted to pass a car near the start, and dropped for a second
// solve where the corridor cannot be kept within it.
#include "core/path/path_stage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/frenet.h"
#include "core/params/registry.h"
#include "tests/common/predicted_car.h"

namespace apfplan {
namespace {

using testing::car;

const std::vector<double> kEdges = {-1.75, 1.75, 5.25};  // the ego's lane and one to its left

PathStage make_stage(Guide guide) {
  EgoSpec ego;
  ego.length = 4.8;
  ego.width = 1.9;
  ego.target_speed = 10.0;
  auto line = ReferenceLine::build({}, {RoadSegmentSpec{400.0, 0.0, 0.0}});
  EXPECT_TRUE(line.ok());
  return PathStage(path_stage_spec(default_params(), SamplingMode::kAdaptive, guide, ego,
                                   std::move(line).value()));
}

struct Case {
  std::vector<PredictedObstacle> obstacles;
  LateralPath previous;
  PathStageInput input() const {
    const Params p = default_params();
    PathStageInput in;
    in.state.s = 10.0;
    in.state.s_dot = 10.0;
    in.v0 = 10.0;
    in.lane_edges = kEdges;
    in.time = TimeMapping{10.0, 10.0, p.st.horizon, p.planner.time_speed_min};
    in.dddl_max = p.path_qp.dddl_max;
    in.obstacles = &obstacles;
    in.previous_path = &previous;
    return in;
  }
};

TEST(PathStage, OnAFreeRoadTheQpPathKeepsTheLane) {
  for (const Guide g : kAllGuides) {
    PathStage stage = make_stage(g);
    const Case c;
    const PathStageOutput out = stage.plan(c.input());
    ASSERT_EQ(out.source, PathSource::kQp) << to_string(g);
    EXPECT_EQ(out.qp_status, QpStatus::kOptimal);
    EXPECT_TRUE(out.have_path);
    EXPECT_FALSE(out.blocked);
    EXPECT_FALSE(out.sampling_retry);
    EXPECT_GT(out.samples_total, 0);
    // Each step's timing column is filled (the field and grid take microseconds at least).
    EXPECT_GT(out.sampling_ms, 0.0);
    EXPECT_GT(out.dp_path_ms, 0.0);
    EXPECT_GT(out.qp_path_ms, 0.0);
    EXPECT_GE(out.path.s.back(), 10.0 + default_params().sampling.horizon - 1e-6);
    // The RRT's sampled line wanders inside the lane; the others hold its centre.
    const double tolerance = g == Guide::kRrt ? 1.75 - 0.5 * 1.9 : 0.05;
    for (const double l : out.path.l) EXPECT_NEAR(l, 0.0, tolerance) << to_string(g);
  }
}

TEST(PathStage, AParkedCarInTheLaneIsPassedInTheNextLane) {
  PathStage stage = make_stage(Guide::kApf);
  Case c;
  c.obstacles = {car("parked", 45.0, 0.0, 0.0)};
  const PathStageOutput out = stage.plan(c.input());
  ASSERT_TRUE(out.have_path);
  // Beside the car the ego's footprint keeps clear of it: its right side left of the car's.
  for (std::size_t i = 0; i < out.path.s.size(); ++i) {
    if (std::abs(out.path.s[i] - 45.0) < 0.5 * 4.8) {
      EXPECT_GT(out.path.l[i] - 0.5 * 1.9, 0.5 * 1.9) << "s = " << out.path.s[i];
    }
  }
}

// On a left curve of radius 20 m, a car parked on the inner side of a one-lane road leaves the
// ego room only at the outer edge: every guide line's path keeps the ego's rectangle (straight
// along the road, as the corridor models it) inside the road, its outer corners included,
// measured by projecting the corners back onto the reference line.
TEST(PathStage, OnACurveTheEgosOuterCornersStayOnTheRoad) {
  EgoSpec ego;
  ego.length = 4.8;
  ego.width = 1.9;
  ego.target_speed = 5.0;
  const double radius = 20.0;
  auto built = ReferenceLine::build({}, {RoadSegmentSpec{100.0, 1.0 / radius, 1.0 / radius}});
  ASSERT_TRUE(built.ok());
  const ReferenceLine line = std::move(built).value();
  Case c;
  c.obstacles = {car("parked", 35.0, 1.55, 0.0)};  // its right side at l = 0.6
  PathStageInput in = c.input();
  in.lane_edges = {-1.75, 1.75};
  in.state.s_dot = in.v0 = 5.0;
  in.time =
      TimeMapping{10.0, 5.0, default_params().st.horizon, default_params().planner.time_speed_min};
  for (const Guide g : kAllGuides) {
    PathStage stage(path_stage_spec(default_params(), SamplingMode::kAdaptive, g, ego, line));
    const PathStageOutput out = stage.plan(in);
    ASSERT_TRUE(out.have_path) << to_string(g);
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < out.path.s.size(); ++i) {
      const RefPoint r = line.at(out.path.s[i]);
      double x = 0.0, y = 0.0;
      frenet_to_xy(line, out.path.s[i], out.path.l[i], x, y);
      const double ch = std::cos(r.heading), sh = std::sin(r.heading);
      for (const double along : {-2.4, 2.4}) {
        for (const double across : {-0.95, 0.95}) {
          double s = 0.0, l = 0.0;
          xy_to_frenet(line, x + along * ch - across * sh, y + along * sh + across * ch, s, l);
          least = std::min(least, l);
          EXPECT_LE(l, 1.75 + 1e-6) << to_string(g) << " s = " << out.path.s[i];
        }
      }
    }
    EXPECT_GE(least, -1.75 - 1e-3) << to_string(g);
    EXPECT_LT(least, -1.6) << to_string(g);  // it does squeeze to the outer edge
  }
}

TEST(PathStage, AWallOfCarsLeavesNoPathAndTheLateralOffsetIsHeld) {
  PathStage stage = make_stage(Guide::kApf);
  Case c;
  c.obstacles = {car("right", 16.0, 0.0, 0.0), car("left", 16.0, 3.5, 0.0)};
  const PathStageOutput out = stage.plan(c.input());
  EXPECT_FALSE(out.have_path);
  EXPECT_EQ(out.source, PathSource::kNone);
  ASSERT_FALSE(out.path.empty());  // the hold: no previous path to follow
  for (const double l : out.path.l) EXPECT_DOUBLE_EQ(l, 0.0);
}

// The largest |l''| of a path (the reference line is straight: the lateral motion's curvature).
double max_abs_ddl(const LateralPath& path) {
  double m = 0.0;
  for (const double ddl : path.ddl) m = std::max(m, std::abs(ddl));
  return m;
}

PathStageOutput plan_with_comfort(const Case& c, double l0, double dl0, double v, double comfort) {
  PathStage stage = make_stage(Guide::kApf);
  PathStageInput in = c.input();
  in.state.l = l0;
  in.state.dl = dl0;
  in.state.s_dot = v;
  in.v0 = v;
  in.time.speed = v;  // the corridor's stations mapped to times at the ego's speed
  in.ddl_comfort = comfort;
  return stage.plan(in);
}

TEST(PathStage, AMoveOfTheEgosOwnStaysWithinTheComfortBound) {
  // Back to the lane's centre from 1.2 m left of it at 20 m/s, on a free road: with a bound of
  // half the curvature that the unbounded path bends to, the path stays within it and still
  // reaches the centre.
  const Case c;
  const PathStageOutput free =
      plan_with_comfort(c, 1.2, 0.0, 20.0, std::numeric_limits<double>::infinity());
  ASSERT_EQ(free.source, PathSource::kQp);
  const double comfort = 0.5 * max_abs_ddl(free.path);
  ASSERT_GT(comfort, 1e-4);
  const PathStageOutput held = plan_with_comfort(c, 1.2, 0.0, 20.0, comfort);
  ASSERT_EQ(held.source, PathSource::kQp);
  EXPECT_FALSE(held.comfort_relaxed);
  EXPECT_LE(max_abs_ddl(held.path), comfort * (1.0 + 1e-3));
  EXPECT_NEAR(held.path.l.back(), 0.0, 0.05);
}

TEST(PathStage, AStartNearTheReferenceIsNotHeldToTheComfortBound) {
  // 0.2 m off the lane's centre and drifting out at l' = 0.1: a correction, not a move of the
  // ego's own (reading 45's 0.3 m), so the bound that would bend it otherwise is not applied;
  // 0.5 m off with the same drift it is.
  const Case c;
  const double inf = std::numeric_limits<double>::infinity();
  const PathStageOutput free = plan_with_comfort(c, 0.2, 0.1, 20.0, inf);
  ASSERT_EQ(free.source, PathSource::kQp);
  const double comfort = 0.5 * max_abs_ddl(free.path);
  const PathStageOutput held = plan_with_comfort(c, 0.2, 0.1, 20.0, comfort);
  EXPECT_FALSE(held.comfort_relaxed);
  ASSERT_EQ(free.path.l.size(), held.path.l.size());
  for (std::size_t i = 0; i < free.path.l.size(); ++i) {
    EXPECT_DOUBLE_EQ(held.path.l[i], free.path.l[i]);
  }
  const PathStageOutput off = plan_with_comfort(c, 0.5, 0.1, 20.0, comfort);
  ASSERT_EQ(off.source, PathSource::kQp);
  EXPECT_FALSE(off.comfort_relaxed);
  EXPECT_LE(max_abs_ddl(off.path), comfort * (1.0 + 1e-3));
}

TEST(PathStage, ACarToPassNearTheStartLiftsTheComfortBound) {
  Case c;
  c.obstacles = {car("parked", 45.0, 0.0, 0.0)};
  const double comfort = default_params().speed_qp.lat_acc_max / (10.0 * 10.0) / 10.0;
  const PathStageOutput free =
      plan_with_comfort(c, 0.5, 0.0, 10.0, std::numeric_limits<double>::infinity());
  const PathStageOutput held = plan_with_comfort(c, 0.5, 0.0, 10.0, comfort);
  ASSERT_EQ(free.source, PathSource::kQp);
  ASSERT_EQ(held.source, PathSource::kQp);
  EXPECT_FALSE(held.comfort_relaxed);
  ASSERT_EQ(free.path.l.size(), held.path.l.size());
  for (std::size_t i = 0; i < free.path.l.size(); ++i)
    EXPECT_DOUBLE_EQ(held.path.l[i], free.path.l[i]);
  EXPECT_GT(max_abs_ddl(held.path), comfort);  // the pass needs more than that bound
}

TEST(PathStage, ACarPassedWithinThreeSecondsLiftsTheComfortBoundBeyondItsDistance) {
  // A parked car 50 m ahead at 17 m/s: its pass starts beyond the distance a move of the ego's
  // width takes at the bound, but within 3 s of the start (both checked on the corridor).
  Case c;
  c.obstacles = {car("parked", 60.0, 0.0, 0.0)};
  const PathStageOutput free =
      plan_with_comfort(c, 0.5, 0.0, 17.0, std::numeric_limits<double>::infinity());
  ASSERT_EQ(free.source, PathSource::kQp);
  const double comfort = 0.5 * max_abs_ddl(free.path);  // a bound the pass would break
  double pass_s = std::numeric_limits<double>::infinity();
  for (int i = 0; i < free.corridor.size(); ++i) {
    if (free.corridor.passed_left[i].obstacle >= 0 || free.corridor.passed_right[i].obstacle >= 0) {
      pass_s = std::min(pass_s, free.corridor.s[i]);
    }
  }
  const double near = lateral_move_distance(1.9, comfort, default_params().path_qp.dddl_max);
  ASSERT_GT(pass_s - 10.0, near);
  ASSERT_LT((pass_s - 10.0) / 17.0, 3.0);
  const PathStageOutput held = plan_with_comfort(c, 0.5, 0.0, 17.0, comfort);
  ASSERT_EQ(held.source, PathSource::kQp);
  EXPECT_FALSE(held.comfort_relaxed);
  ASSERT_EQ(free.path.l.size(), held.path.l.size());
  for (std::size_t i = 0; i < free.path.l.size(); ++i) {
    EXPECT_DOUBLE_EQ(held.path.l[i], free.path.l[i]);
  }
}

TEST(PathStage, ACorridorTheComfortBoundCannotKeepIsSolvedAgainWithoutIt) {
  // Drifting left at l' = 0.2: within l'' <= 1e-3 the drift takes 20 m of lateral room to stop,
  // more than the two lanes have, so the QP within the bound is infeasible.
  const Case c;
  const PathStageOutput out = plan_with_comfort(c, 0.5, 0.2, 10.0, 1e-3);
  EXPECT_TRUE(out.comfort_relaxed);
  ASSERT_EQ(out.source, PathSource::kQp);
  EXPECT_EQ(out.qp_status, QpStatus::kOptimal);
  EXPECT_GT(max_abs_ddl(out.path), 1e-3);
  for (const double l : out.path.l) EXPECT_LT(l, 5.25 - 0.5 * 1.9);
}

}  // namespace
}  // namespace apfplan
