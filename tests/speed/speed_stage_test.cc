// The speed stage as a unit (core/speed/speed_stage.h): its fallbacks, the QP profile on a free
// road, and the goal's V_ref against closed forms.
#include "core/speed/speed_stage.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/params/registry.h"
#include "tests/common/predicted_car.h"
#include "tests/speed/speed_test_util.h"

namespace apfplan {
namespace {

using testing::car;

SpeedStageSpec stage_spec(double target_speed, std::optional<GoalTiming> goal = std::nullopt) {
  EgoSpec ego;
  ego.length = testing::kEgoLength;
  ego.width = testing::kEgoWidth;
  ego.target_speed = target_speed;
  auto line = ReferenceLine::build({}, {RoadSegmentSpec{400.0, 0.0, 0.0}});
  EXPECT_TRUE(line.ok());
  return speed_stage_spec(default_params(), SamplingMode::kAdaptive, ego, RoadSpec{},
                          std::move(line).value(), goal);
}

struct StageCase {
  std::vector<PredictedObstacle> obstacles;
  LateralPath path = testing::straight_path(0.0, 100.0);
  PotentialField field;

  explicit StageCase(std::vector<PredictedObstacle> obs)
      : obstacles(std::move(obs)),
        field(default_params().apf, -1.875, 5.625, FieldEgo{10.0, 0.0, testing::kEgoWidth},
              obstacles) {}

  SpeedStageInput input(bool have_path) const {
    SpeedStageInput in;
    in.start = {0.0, 10.0, 0.0};
    in.obstacles = &obstacles;
    in.field = &field;
    in.path = &path;
    in.have_path = have_path;
    in.blocked = false;
    return in;
  }
};

TEST(SpeedStage, WithoutAPathItIsAComfortableStopAndNoSolve) {
  SpeedStage stage(stage_spec(10.0));
  const StageCase c({});
  const SpeedStageOutput out = stage.plan(c.input(false));
  EXPECT_EQ(out.source, SpeedSource::kStop);
  EXPECT_EQ(out.qp_status, QpStatus::kNotRun);
  EXPECT_FALSE(out.st_grid.has_value());
  ASSERT_FALSE(out.profile.empty());
  // The stop of stop_profile: at rest by the end, never faster than at the start.
  EXPECT_NEAR(out.profile.v.back(), 0.0, 1e-9);
  for (const double v : out.profile.v) EXPECT_LE(v, 10.0 + 1e-9);
}

TEST(SpeedStage, OnAFreeRoadTheQpHoldsTheTargetSpeed) {
  SpeedStage stage(stage_spec(10.0));
  const StageCase c({});
  const SpeedStageOutput out = stage.plan(c.input(true));
  ASSERT_EQ(out.source, SpeedSource::kQp);
  EXPECT_EQ(out.qp_status, QpStatus::kOptimal);
  EXPECT_TRUE(out.dp.ok);
  EXPECT_GT(out.st_samples_total, 0);
  // Not blocked: the path is continued to cover the horizon at the road's top speed.
  EXPECT_GE(out.path.s.back(), stage.v_top() * default_params().st.horizon - 1e-9);
  for (const double v : out.profile.v) EXPECT_NEAR(v, 10.0, 0.05);
}

TEST(SpeedStage, ACarStandingAheadIsYieldedTo) {
  SpeedStage stage(stage_spec(10.0));
  const StageCase c({car("parked", 40.0, 0.0, 0.0)});
  const SpeedStageOutput out = stage.plan(c.input(true));
  ASSERT_EQ(out.source, SpeedSource::kQp);
  ASSERT_EQ(out.graph.boundaries.size(), 1u);
  // The profile stays behind the region's lower edge at every step it has one.
  const StBoundary& b = out.graph.boundaries[0];
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    EXPECT_LE(out.profile.eval(b.t[k]), b.s_lo[k] + 1e-4) << "t = " << b.t[k];
  }
}

TEST(SpeedStage, ACarClosingFromBehindThatCannotBeOutrunIsLeftToAvoidTheEgo) {
  // 8 m behind at 16 m/s against the ego's 10: no comfortable acceleration keeps the ego ahead
  // of its region, so the search with it finds nothing; without it the ego drives on
  // (reading 50) instead of the comfortable stop that would let the car run into it.
  SpeedStage stage(stage_spec(10.0));
  const StageCase c({car("closing", -8.0, 0.0, 16.0)});
  const SpeedStageOutput out = stage.plan(c.input(true));
  EXPECT_TRUE(out.followers_dropped);
  ASSERT_TRUE(out.dp.ok);
  EXPECT_NE(out.source, SpeedSource::kStop);
  EXPECT_TRUE(out.graph.boundaries.empty());
  EXPECT_GT(out.profile.v.back(), 9.0);
  // A car behind that the ego stays ahead of keeps its region, and nothing is dropped.
  SpeedStage slow_stage(stage_spec(10.0));
  const StageCase slow({car("following", -12.0, 0.0, 10.0)});
  const SpeedStageOutput kept = slow_stage.plan(slow.input(true));
  EXPECT_FALSE(kept.followers_dropped);
  EXPECT_TRUE(kept.dp.ok);
  // A car closing in the next lane is not in the ego's path: never dropped, never a region.
  SpeedStage side_stage(stage_spec(10.0));
  const StageCase side({car("beside", -8.0, 3.75, 16.0)});
  EXPECT_FALSE(side_stage.plan(side.input(true)).followers_dropped);
}

TEST(SpeedStage, GoalVRefKeepsToTheGoalSpeedIntervalAndLeavesAFreeRoadAlone) {
  const SpeedStage free_road(stage_spec(10.0));
  EXPECT_EQ(free_road.goal_v_ref(0.0, 0.0, 10.0, 16.7, 0.0), 10.0);
  // A goal 50-60 m ahead at the instant t = 0 (no arrival window to keep), speed in [2, 3] m/s:
  // V_ref is at most the speed from which a stop at half of speed_qp.a_min ends at 3 m/s at
  // the goal, sqrt(3^2 + 2 * 0.5 |a_min| * 50).
  const GoalTiming goal{50.0, 60.0, 0.0, 0.0, std::array<double, 2>{2.0, 3.0}};
  const SpeedStage with_goal(stage_spec(10.0, goal));
  const double brake = 0.5 * std::abs(default_params().speed_qp.a_min);
  const double cap = std::sqrt(9.0 + 2.0 * brake * 50.0);
  ASSERT_LT(cap, 25.0);
  EXPECT_NEAR(with_goal.goal_v_ref(0.0, 0.0, 25.0, 30.0, 0.0), cap, 1e-12);
  // Inside the goal's stations: within the interval.
  EXPECT_NEAR(with_goal.goal_v_ref(0.0, 55.0, 10.0, 16.7, 0.0), 3.0, 1e-12);
  EXPECT_NEAR(with_goal.goal_v_ref(0.0, 55.0, 1.0, 16.7, 0.0), 2.0, 1e-12);
  // Past it: unchanged.
  EXPECT_EQ(with_goal.goal_v_ref(0.0, 61.0, 10.0, 16.7, 0.0), 10.0);
}

TEST(SpeedStage, GoalVRefAimsAQuarterIntoTheGoalsStationsAndTimes) {
  // Stations 50-60 m, times 10-20 s: a quarter in, 52.5 m by 17.5 s at the latest and 57.5 m
  // from 12.5 s at the earliest.
  const GoalTiming goal{50.0, 60.0, 10.0, 20.0, std::nullopt};
  const SpeedStage stage(stage_spec(10.0, goal));
  EXPECT_NEAR(stage.goal_v_ref(0.0, 0.0, 10.0, 16.7, 0.0), 57.5 / 12.5, 1e-12);  // not too early
  EXPECT_NEAR(stage.goal_v_ref(0.0, 0.0, 1.0, 16.7, 0.0), 52.5 / 17.5, 1e-12);   // not too late
  // Never held back below the car behind: 8 m/s.
  EXPECT_NEAR(stage.goal_v_ref(0.0, 0.0, 10.0, 16.7, 8.0), 8.0, 1e-12);
}

}  // namespace
}  // namespace apfplan
