// The cycle's start (core/planner/cycle_start.h): Apollo's stitcher continues the last plan
// where the ego should be now unless the ego has drifted beyond the stitch limits (then the
// measured state, analytic on a straight road); the lane edges and time mapping follow the
// start; the stage inputs carry the lane decision as the chooser made it.
#include "core/planner/cycle_start.h"

#include <gtest/gtest.h>

#include "core/params/registry.h"

namespace apfplan {
namespace {

struct StitchRoad {
  StitchRoad() {
    road.lane_width = 3.5;
    road.lanes_left = 1;
    road.lanes_right = 1;
    road.segments = {{200.0, 0.0, 0.0}};
    line = *ReferenceLine::build({}, road.segments);
    ego.width = 1.9;
    params = default_params();
    spec = stitch_spec(params, ego, line, road);
  }
  // A last plan along l = 0.5 at 10 m/s from t = 0, x = s.
  Trajectory last_plan() const {
    Trajectory t;
    for (int k = 0; k <= 50; ++k) {
      TrajectoryPoint p;
      p.t = 0.1 * k;
      p.s = p.x = 10.0 * p.t;
      p.l = p.y = 0.5;
      p.v = p.s_dot = 10.0;
      t.points.push_back(p);
    }
    return t;
  }
  RoadSpec road;
  ReferenceLine line;
  EgoSpec ego;
  Params params;
  StitchSpec spec;
};

TEST(CycleStart, WithoutALastPlanTheStartIsTheMeasuredState) {
  const StitchRoad w;
  const CartesianState ego{12.0, -0.3, 0.0, 8.0, 0.5, 0.0};
  const CycleStart c = stitch(w.spec, Trajectory{}, 1.5, ego);
  EXPECT_TRUE(c.replanned);
  EXPECT_DOUBLE_EQ(c.tracking_error, 0.0);
  EXPECT_NEAR(c.state.s, 12.0, 1e-9);
  EXPECT_NEAR(c.state.l, -0.3, 1e-9);
  EXPECT_NEAR(c.v0, 8.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.clock, 1.5);
  // A road of one lane width: the edges and lane lines of the road itself.
  EXPECT_EQ(c.lane_edges, (std::vector<double>{-5.25, -1.75, 1.75, 5.25}));
}

TEST(CycleStart, TheLastPlanIsContinuedWithinTheStitchLimitsAndLeftBeyondThem) {
  const StitchRoad w;
  const Trajectory last = w.last_plan();
  // 0.1 m beside where the plan says the ego is at t = 2 s (s = 20): continued.
  const CycleStart on = stitch(w.spec, last, 2.0, {20.0, 0.6, 0.0, 10.0, 0.0, 0.0});
  EXPECT_FALSE(on.replanned);
  EXPECT_NEAR(on.tracking_error, 0.1, 1e-9);
  EXPECT_NEAR(on.state.s, 20.0, 1e-9);
  EXPECT_NEAR(on.state.l, 0.5, 1e-9);  // the plan's, not the measured 0.6
  EXPECT_NEAR(on.time.s0, 20.0, 1e-9);
  // Beyond planner.stitch_lateral beside it: the measured state.
  const double off_l = 0.5 + w.params.planner.stitch_lateral + 0.05;
  const CycleStart off = stitch(w.spec, last, 2.0, {20.0, off_l, 0.0, 10.0, 0.0, 0.0});
  EXPECT_TRUE(off.replanned);
  EXPECT_NEAR(off.state.l, off_l, 1e-9);
  // Beyond planner.stitch_longitudinal along it: the measured state too.
  const double off_s = 20.0 + w.params.planner.stitch_longitudinal + 0.05;
  EXPECT_TRUE(stitch(w.spec, last, 2.0, {off_s, 0.5, 0.0, 10.0, 0.0, 0.0}).replanned);
  // After the plan's end: the measured state.
  EXPECT_TRUE(stitch(w.spec, last, 6.0, {60.0, 0.5, 0.0, 10.0, 0.0, 0.0}).replanned);
}

TEST(CycleStart, TheStageInputsCarryTheStartAndTheLaneDecision) {
  const StitchRoad w;
  CycleStart c = stitch(w.spec, Trajectory{}, 0.0, {5.0, 0.2, 0.0, 4.0, 0.0, 0.0});
  c.lane.lane.changing = true;
  c.lane.lane.l_ref = 3.5;
  c.lane.lane.leaving_l = 0.0;
  c.lane.lane.started_s = 3.0;
  c.lane.dddl_max = 0.7;
  const std::vector<PredictedObstacle> none;
  const LateralPath previous;
  const PathStageInput in = path_stage_input(c, none, previous, true, 7);
  EXPECT_DOUBLE_EQ(in.state.s, c.state.s);
  EXPECT_TRUE(in.changing);
  EXPECT_DOUBLE_EQ(in.lane_l_ref, 3.5);
  EXPECT_DOUBLE_EQ(in.change_started_s, 3.0);
  EXPECT_DOUBLE_EQ(in.dddl_max, 0.7);
  EXPECT_EQ(in.cycle, 7u);
  EXPECT_EQ(in.obstacles, &none);
  EXPECT_TRUE(in.previous_drivable);
  PathStageOutput path(PotentialField(w.params.apf, -5.25, 5.25, FieldEgo{4.0, 0.0, 1.9}, {}));
  path.have_path = true;
  path.blocked = false;
  const SpeedStageInput speed = speed_stage_input(c, none, path);
  EXPECT_DOUBLE_EQ(speed.start.v, 4.0);
  EXPECT_DOUBLE_EQ(speed.l, c.state.l);
  EXPECT_EQ(speed.path, &path.path);
  EXPECT_TRUE(speed.have_path);
  EXPECT_FALSE(speed.blocked);
}

}  // namespace
}  // namespace apfplan
