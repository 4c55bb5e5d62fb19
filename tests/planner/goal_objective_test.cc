// The goal's lateral objective (core/planner/goal_objective.h, reading 44) on a two-lane road
// (edges -1.75, 1.75, 5.25) against hand-computed values.
#include "core/planner/goal_objective.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace apfplan {
namespace {

const std::vector<double> kTwoLanes = {-1.75, 1.75, 5.25};

GoalObjectiveInput goal_input(double s, double l, double v) {
  GoalObjectiveInput in;
  in.s = s;
  in.l = l;
  in.v = v;
  in.lane_l_ref = 0.0;
  in.min_ramp = 4.5;
  in.weight = 100.0;
  in.dddl_max = 0.01;
  return in;
}

TEST(GoalWindow, IsEachAreasBoxInTheFrenetFrameAndTheirSpanAlongTheLine) {
  auto line = ReferenceLine::build({}, {RoadSegmentSpec{300.0, 0.0, 0.0}});
  ASSERT_TRUE(line.ok());
  GoalSpec goal;
  goal.t_from = 7.0;
  goal.t_to = 8.0;
  goal.speed = std::array<double, 2>{5.0, 10.0};
  GoalArea circle;
  circle.cx = 100.0;
  circle.cy = 3.5;
  circle.radius = 2.0;
  GoalArea polygon;
  polygon.polygon = {{140.0, -1.0}, {150.0, -1.0}, {150.0, 1.5}, {140.0, 1.5}};
  goal.areas = {circle, polygon};
  const std::optional<GoalWindow> w = goal_window(goal, line.value());
  ASSERT_TRUE(w);
  EXPECT_NEAR(w->s_lo, 98.0, 1e-9);
  EXPECT_NEAR(w->s_hi, 150.0, 1e-9);
  ASSERT_EQ(w->areas.size(), 2u);
  EXPECT_NEAR(w->areas[0].l_lo, 1.5, 1e-9);
  EXPECT_NEAR(w->areas[0].l_hi, 5.5, 1e-9);
  EXPECT_NEAR(w->areas[1].s_lo, 140.0, 1e-9);
  EXPECT_NEAR(w->areas[1].l_lo, -1.0, 1e-9);
  EXPECT_EQ(w->t_from, 7.0);
  EXPECT_EQ((*w->speed)[1], 10.0);
  EXPECT_FALSE(goal_window(std::nullopt, line.value()));
  goal.areas.clear();  // a goal without areas has no window: it is reached anywhere
  EXPECT_FALSE(goal_window(goal, line.value()));
}

TEST(GoalObjective, WithoutAnAreaInTheKeptLaneJRefIsTheLanesAlone) {
  // No area; an area in the other lane; an area already passed.
  for (const std::vector<GoalAreaSl>& areas :
       {std::vector<GoalAreaSl>{}, std::vector<GoalAreaSl>{{100.0, 120.0, 2.0, 5.0}},
        std::vector<GoalAreaSl>{{10.0, 20.0, -1.0, 1.0}}}) {
    const GoalObjective g = goal_objective(areas, kTwoLanes, goal_input(50.0, 0.0, 10.0));
    EXPECT_EQ(g.l_ref.at(200.0), 0.0);
    EXPECT_EQ(g.l_ref.weight(110.0), 1.0);
    EXPECT_GT(g.gate.s_lo, g.gate.s_hi);
    EXPECT_FALSE(g.gated);
  }
}

TEST(GoalObjective, JRefRampsIntoAnAreaNarrowerThanTheLaneAndWeighsMoreAlongIt) {
  // The area l -1.5..-0.3 at s 100-104: planner.goal_room_margin (0.2 m) inside is
  // [-1.3, -0.5]; the lane's 0 clamps to -0.5; the ramp is 2 s x 10 m/s = 20 m before the area.
  const GoalObjective g = goal_objective({{100.0, 104.0, -1.5, -0.3}}, kTwoLanes, goal_input(50.0, 0.0, 10.0));
  EXPECT_DOUBLE_EQ(g.l_ref.at(70.0), 0.0);
  EXPECT_DOUBLE_EQ(g.l_ref.at(90.0), -0.25);
  EXPECT_DOUBLE_EQ(g.l_ref.at(102.0), -0.5);
  EXPECT_DOUBLE_EQ(g.l_ref.weight(99.0), 1.0);
  EXPECT_DOUBLE_EQ(g.l_ref.weight(102.0), 100.0);
  EXPECT_DOUBLE_EQ(g.l_ref.weight(105.0), 1.0);
  // A move of 0.6 m in 50 m at J = 0.01: 32 x 0.6 = 19.2 <= 0.01 x 125000: the gate is taken.
  ASSERT_TRUE(g.gated);
  EXPECT_DOUBLE_EQ(g.gate.room_lo, -1.3);
  EXPECT_DOUBLE_EQ(g.gate.room_hi, -0.5);
  EXPECT_DOUBLE_EQ(g.gate.s_lo, 100.0);
}

TEST(GoalObjective, TheRoomIsTheAreaLessTheMarginOrLessAQuarterOfANarrowArea) {
  // A margin larger than a quarter of the width: the quarter ([-1.2, -0.6] of -1.5..-0.3).
  GoalObjectiveInput wide = goal_input(50.0, 0.0, 10.0);
  wide.room_margin = 100.0;
  const GoalObjective quarter = goal_objective({{100.0, 104.0, -1.5, -0.3}}, kTwoLanes, wide);
  EXPECT_DOUBLE_EQ(quarter.gate.room_lo, -1.2);
  EXPECT_DOUBLE_EQ(quarter.gate.room_hi, -0.6);
  // An area 0.6 m wide: a quarter (0.15 m) is less than the margin.
  const GoalObjective narrow =
      goal_objective({{100.0, 104.0, -0.9, -0.3}}, kTwoLanes, goal_input(50.0, 0.0, 10.0));
  EXPECT_DOUBLE_EQ(narrow.gate.room_lo, -0.75);
  EXPECT_DOUBLE_EQ(narrow.gate.room_hi, -0.45);
  // USA_US101-11_4's goal, 1.69 m wide around l = 0.06: the ego 0.55 m right of the lane's
  // centre (held there by the improved APF's band) is inside the room; the quarter was not.
  const GoalAreaSl box{180.0, 182.2, 0.06 - 0.845, 0.06 + 0.845};
  GoalObjectiveInput offset = goal_input(150.0, -0.55, 17.0);
  const GoalObjective room = goal_objective({box}, kTwoLanes, offset);
  ASSERT_TRUE(room.gated);
  EXPECT_LE(room.gate.room_lo, -0.55);
  offset.room_margin = 100.0;
  const GoalObjective quarter_room = goal_objective({box}, kTwoLanes, offset);
  ASSERT_TRUE(quarter_room.gated);
  EXPECT_GT(quarter_room.gate.room_lo, -0.55);
}

TEST(GoalObjective, TheGateWaitsUntilItCanBeReachedAndIsKeptOnceTaken) {
  // 10 m before the area: 32 x 0.6 = 19.2 > 0.01 x 1000 = 10: not taken.
  EXPECT_FALSE(goal_objective({{100.0, 104.0, -1.5, -0.3}}, kTwoLanes, goal_input(90.0, 0.0, 10.0)).gated);
  GoalObjectiveInput kept = goal_input(90.0, 0.0, 10.0);
  kept.gated = true;
  EXPECT_TRUE(goal_objective({{100.0, 104.0, -1.5, -0.3}}, kTwoLanes, kept).gated);
  // Not during a lane change.
  GoalObjectiveInput changing = goal_input(50.0, 0.0, 10.0);
  changing.changing = true;
  EXPECT_FALSE(goal_objective({{100.0, 104.0, -1.5, -0.3}}, kTwoLanes, changing).gated);
}

TEST(GoalObjective, AnAreaAroundTheEgoWeighsFromARampAheadOn) {
  // A whole-lane area from s 0 to 300 around an ego at 50: the weight from 50 + 20 m on.
  const GoalObjective g = goal_objective({{0.0, 300.0, -1.75, 1.75}}, kTwoLanes, goal_input(50.0, 0.3, 10.0));
  EXPECT_DOUBLE_EQ(g.l_ref.weight(60.0), 1.0);
  EXPECT_DOUBLE_EQ(g.l_ref.weight(80.0), 100.0);
  EXPECT_DOUBLE_EQ(g.l_ref.at(80.0), 0.0);  // the lane's 0 is inside [-1.55, 1.55]
  EXPECT_DOUBLE_EQ(g.gate.s_lo, 70.0);
}

// Reading 55: with a goal area in the kept lane at s 100-110 (l_ref's), the cars ahead in that
// lane whose rear will be at or beyond s = 100 when the interval opens (`wait` s from now) are
// followed; a car that will still be before the area, a car in the next lane, a car behind the
// ego's front and a pedestrian are not; without a goal area in the kept lane none is.
TEST(GoalFollow, TheCarsAGoalAreaInTheKeptLaneLiesBehindAreFollowed) {
  auto car = [](const char* id, double s, double l, double s_dot) {
    PredictedObstacle ob;
    ob.id = id;
    ob.length = 4.0;
    ob.width = 1.8;
    ob.s = s;
    ob.l = l;
    ob.s_dot = s_dot;
    ob.dynamic = s_dot != 0.0;
    return ob;
  };
  std::vector<PredictedObstacle> obstacles = {
      car("beyond", 60.0, 0.3, 5.0),     // rear at 58 + 5 * 10 = 108 after 10 s
      car("short", 60.0, -0.2, 3.0),     // rear at 88: still before the area
      car("standing", 102.5, 0.0, 0.0),  // rear at 100.5, inside the area
      car("next lane", 60.0, 3.5, 5.0),
      car("behind", 20.0, 0.0, 10.0),  // rear 18, behind the ego's front at 32.25
  };
  PredictedObstacle walker = car("walker", 120.0, 0.0, 1.0);
  walker.kind = ObstacleKind::kPedestrian;
  obstacles.push_back(walker);
  LateralRef l_ref;
  l_ref.s_goal = 100.0;
  l_ref.s_goal_end = 110.0;
  std::vector<PredictedObstacle> marked = obstacles;
  mark_followed(marked, l_ref, kTwoLanes, 32.25, 10.0);
  std::vector<std::string> followed;
  for (const PredictedObstacle& ob : marked) {
    if (ob.followed) followed.push_back(ob.id);
  }
  EXPECT_EQ(followed, (std::vector<std::string>{"beyond", "standing"}));
  // At 8 s the first car's rear is at 98: not yet.
  marked = obstacles;
  mark_followed(marked, l_ref, kTwoLanes, 32.25, 8.0);
  EXPECT_FALSE(marked[0].followed);
  EXPECT_TRUE(marked[2].followed);
  // No goal area in the kept lane: nothing is followed.
  marked = obstacles;
  mark_followed(marked, LateralRef{}, kTwoLanes, 32.25, 10.0);
  EXPECT_TRUE(std::none_of(marked.begin(), marked.end(),
                           [](const PredictedObstacle& ob) { return ob.followed; }));
}

}  // namespace
}  // namespace apfplan
