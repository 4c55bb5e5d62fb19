// The cycle's lane choice as a unit (core/planner/lane_choice.h): the path QP's lateral
// bounds against their closed forms, and a lane change towards a goal area in the next lane,
// taken when the gap there is free and not while a car stands beside the ego.
#include "core/planner/lane_choice.h"

#include <gtest/gtest.h>

#include "core/params/registry.h"
#include "tests/common/predicted_car.h"

namespace apfplan {
namespace {

using testing::car;

const std::vector<double> kEdges = {-1.75, 1.75, 5.25};  // the ego's lane and one to its left

LaneChoiceSpec spec(std::optional<GoalWindow> goal = std::nullopt) {
  EgoSpec ego;
  ego.length = 4.8;
  ego.width = 1.9;
  return lane_choice_spec(default_params(), ego, std::move(goal));
}

GoalWindow goal_in_left_lane() {
  GoalWindow g;
  g.s_lo = 150.0;
  g.s_hi = 160.0;
  g.t_from = 0.0;
  g.t_to = 30.0;
  g.areas = {GoalAreaSl{150.0, 160.0, 2.0, 5.0}};
  return g;
}

LaneChoiceInput input(const std::vector<PredictedObstacle>& obstacles, double v = 10.0) {
  LaneChoiceInput in;
  in.v0 = v;
  in.v_path = v;
  in.state.s_dot = v;
  in.lane_edges = kEdges;
  in.obstacles = &obstacles;
  return in;
}

TEST(LaneChoice, WithoutAGoalTheLaneIsKeptAndTheJerkBoundIsTheSteeringRates) {
  LaneChooser chooser(spec());
  const std::vector<PredictedObstacle> none;
  const LaneChoice c = chooser.choose(input(none, 20.0));
  EXPECT_FALSE(c.lane.changing);
  EXPECT_DOUBLE_EQ(c.l_ref.l, 0.0);
  const Params p = default_params();
  // |l'''| <= steer_rate_max / (wheelbase v) where that is below path_qp.dddl_max (reading 38).
  EXPECT_DOUBLE_EQ(c.dddl_max, std::min(p.path_qp.dddl_max,
                                        p.vehicle.steer_rate_max / (p.tracking.wheelbase * 20.0)));
  // The lane kept, the lateral motion bends no more than the speed planner allows at 20 m/s
  // (reading 45; the path stage lifts it where the corridor passes an obstacle).
  EXPECT_DOUBLE_EQ(c.ddl_comfort, p.speed_qp.lat_acc_max / 400.0);
}

TEST(LaneChoice, AGoalInTheNextLaneIsChangedToWhenTheGapIsFree) {
  const Params p = default_params();
  LaneChooser blocked(spec(goal_in_left_lane()));
  const std::vector<PredictedObstacle> beside = {car("beside", 0.0, 3.5, 10.0)};
  EXPECT_FALSE(blocked.choose(input(beside)).lane.changing);

  LaneChooser free(spec(goal_in_left_lane()));
  const std::vector<PredictedObstacle> none;
  const LaneChoice c = free.choose(input(none));
  ASSERT_TRUE(c.lane.changing);
  EXPECT_NEAR(c.lane.l_ref, 3.5, 1e-9);  // the left lane's centre
  // A change of comfort: its curvature is what the speed planner allows at 10 m/s.
  EXPECT_DOUBLE_EQ(c.ddl_comfort, p.speed_qp.lat_acc_max / 100.0);
}

}  // namespace
}  // namespace apfplan
