// The cycle's path stage as a unit (core/path/path_stage.h): the QP path on a free road, a
// path around a parked car, and the hold when a wall of cars leaves no way.
#include "core/path/path_stage.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace apfplan
