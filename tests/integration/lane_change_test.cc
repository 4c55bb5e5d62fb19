// A lane change to the goal's lane (issue 26; Planner::choose_lane, core/planner/lane_change.h)
// on hand-made CommonRoad roads: two lanes along x (right y 0-3.5, left y 3.5-7) with a 15 m/s
// speed limit sign, the ego in the right lane at x = 20, the goal a rectangle in the left lane
// further on, recorded cars in the left lane.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/commonroad/importer.h"
#include "core/eval/metrics.h"
#include "core/sim/simulator.h"
#include "tests/common/commonroad_scenario.h"
#include "tests/common/commonroad_xml.h"

namespace apfplan {
namespace {

namespace cr = testing::cr;

// `cars`: cr::car elements in the left lane (y 5.25). The goal: 40 m of the left lane centred
// at goal_x, within steps 0-400 (dt 0.1 s); the road `length` long, its limit `limit`.
Scenario two_lanes(const std::string& cars, double ego_speed = 15.0, double limit = 15.0,
                   double goal_x = 320.0, double length = 600.0) {
  const std::string sign = cr::speed_sign(50, limit);
  const std::string goal =
      "<rectangle><length>40.0</length><width>3.0</width><orientation>0.0</orientation>"
      "<center><x>" + cr::num(goal_x) + "</x><y>5.25</y></center></rectangle>";
  std::string body =
      cr::lanelet(1, 0, length, 0.0, 3.5, cr::ref("adjacentLeft", 2, "same") + cr::ref("trafficSignRef", 50)) +
      cr::lanelet(2, 0, length, 3.5, 7.0, cr::ref("adjacentRight", 1, "same")) + sign + cars +
      cr::problem(20.0, 1.75, ego_speed, goal, 0, 400);
  return testing::imported_scenario(body, "lanes.xml");
}

struct LaneRun {
  SimulationResult sim;
  RunMetrics metrics;
};

LaneRun run_lanes(const Scenario& sc, Guide guide) {
  PlannerConfig config;
  config.guide = guide;
  LaneRun r{Simulator(sc, sc.params, config).run(), {}};
  r.metrics = compute_metrics(sc, sc.params, r.sim, "apf", "adaptive");
  return r;
}

// The first step whose cycle has a lane change under way (-1: none).
int first_change(const SimulationResult& r) {
  for (std::size_t i = 0; i < r.ego.size(); ++i) {
    if (r.ego[i].lane.changing) return static_cast<int>(i);
  }
  return -1;
}

// A car in the left lane starts beside the ego and passes it at 18 m/s. The lane change waits
// until the gap ahead is the one the check asks for (lane_change_gap_min + the ego's speed times
// lane_change_time_gap; the leader is faster), then moves over and reaches the goal, with every
// guide line.
TEST(LaneChangeToGoal, TakenWhenTheGapOpensAndNotBefore) {
  const Scenario sc = two_lanes(cr::car(7, 0, 400, 15.0, 5.25, 18.0));
  const double gap_min = sc.params.planner.lane_change_gap_min;
  const double time_gap = sc.params.planner.lane_change_time_gap;
  for (const Guide g : kAllGuides) {
    const LaneRun r = run_lanes(sc, g);
    const int k = first_change(r.sim);
    ASSERT_GE(k, 0) << to_string(g);
    // Where the change starts the car is ahead by at least the required gap; one second
    // earlier it was not.
    const auto gap_at = [&](int step) {
      const double car_x = 15.0 + 18.0 * r.sim.ego[static_cast<std::size_t>(step)].t;
      return car_x - r.sim.ego[static_cast<std::size_t>(step)].x - 0.5 * (4.5 + sc.ego.length);
    };
    const double v = r.sim.ego[static_cast<std::size_t>(k)].speed;
    EXPECT_GE(gap_at(k), gap_min + time_gap * v - 0.5) << to_string(g);
    ASSERT_GE(k, 10) << to_string(g);
    EXPECT_LT(gap_at(k - 10), gap_min + time_gap * r.sim.ego[static_cast<std::size_t>(k - 10)].speed) << to_string(g);
    for (int i = 0; i < k; ++i) EXPECT_LT(r.sim.ego[static_cast<std::size_t>(i)].l, 1.0) << to_string(g) << " step " << i;
    EXPECT_EQ(r.metrics.goal_reached, 1) << to_string(g);
    EXPECT_EQ(r.metrics.collision_steps, 0) << to_string(g);
  }
}

// Without the lane change (planner.goal_lane_change = no) the same run keeps its lane and
// misses the goal: the lane change is what reaches it.
TEST(LaneChangeToGoal, WithoutItTheGoalInTheOtherLaneIsMissed) {
  Scenario sc = two_lanes(cr::car(7, 0, 400, 15.0, 5.25, 18.0));
  sc.params.planner.goal_lane_change = false;
  const LaneRun r = run_lanes(sc, Guide::kApf);
  EXPECT_EQ(first_change(r.sim), -1);
  EXPECT_EQ(r.metrics.goal_reached, 0);
}

// At 25 m/s the DP path moves into the new lane within its first 20 m, faster than the path QP
// may steer (reading 38). With the lane left shut where the DP footprint had left it, the path
// QP was infeasible in every cycle after a change started mid-run, the cycle followed the last
// (straight) path, and the change never happened (320 fallback cycles, goal missed, with
// every guide line but the RRT). The lane left stays open as far from where the change started
// as the path QP needs to cross (reading 43): every guide line reaches the goal.
TEST(LaneChangeToGoal, AChangeStartedAtSpeedDoesNotLockUp) {
  const Scenario sc = two_lanes(cr::car(7, 0, 400, 15.0, 5.25, 28.0), 25.0, 25.0, 470.0, 900.0);
  for (const Guide g : kAllGuides) {
    const LaneRun r = run_lanes(sc, g);
    const int k = first_change(r.sim);
    ASSERT_GT(k, 10) << to_string(g);  // mid-run, once the car has passed
    EXPECT_EQ(r.metrics.goal_reached, 1) << to_string(g);
    EXPECT_EQ(r.metrics.collision_steps, 0) << to_string(g);
    EXPECT_LT(r.metrics.status_fallback, 40) << to_string(g);
  }
}

// The left lane is free when the change starts, but a car closes from behind at 30 m/s: the
// check at half the time gap refuses it while the ego is still in its lane, and the ego goes
// back (lane = abort), without a collision; after the car has gone by, it changes again and
// reaches the goal.
TEST(LaneChangeToGoal, AbortedWhenACarClosesFromBehind) {
  const Scenario sc = two_lanes(cr::car(8, 0, 400, -95.0, 5.25, 30.0));
  const LaneRun r = run_lanes(sc, Guide::kApf);
  int aborted = -1;
  for (std::size_t i = 0; i < r.sim.ego.size(); ++i) {
    if (r.sim.ego[i].lane.aborted) {
      aborted = static_cast<int>(i);
      break;
    }
  }
  ASSERT_GE(first_change(r.sim), 0);
  ASSERT_GT(aborted, first_change(r.sim));
  // Given up before the ego's centre crossed the lane line, with the car still behind.
  EXPECT_LT(r.sim.ego[static_cast<std::size_t>(aborted)].l, 1.75);
  EXPECT_LT(-95.0 + 30.0 * r.sim.ego[static_cast<std::size_t>(aborted)].t, r.sim.ego[static_cast<std::size_t>(aborted)].x);
  EXPECT_EQ(r.metrics.collision_steps, 0);
  EXPECT_EQ(r.metrics.goal_reached, 1);
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

// A goal rectangle over the right part of the ego's lane only (y 0.3-1.3, x 300-304: the lane
// centre 1.75 misses it), no traffic: J_ref pulls into the area before it (reading 44), and
// the ego's centre is inside it there, with every guide line (before the corridor passed
// through the area, the traditional, RRT and APF guide lines held the lane centre and missed it).
TEST(GoalArea, APathPassesThroughAGoalAreaNarrowerThanItsLane) {
  const std::string sign = cr::speed_sign(50, 15.0);
  const std::string goal =
      "<rectangle><length>4.0</length><width>1.0</width><orientation>0.0</orientation>"
      "<center><x>302.0</x><y>0.8</y></center></rectangle>";
  const std::string body =
      cr::lanelet(1, 0, 600, 0.0, 3.5, cr::ref("trafficSignRef", 50)) + sign +
      cr::problem(20.0, 1.75, 15.0, goal, 0, 400);
  auto imported = import_commonroad(cr::document(body), "area.xml");
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  auto sc = load_imported(*imported, "area.xml");
  ASSERT_TRUE(sc.ok()) << sc.error().message;
  for (const Guide g : kAllGuides) {
    const LaneRun r = run_lanes(*sc, g);
    EXPECT_EQ(r.metrics.goal_reached, 1) << to_string(g);
    // Far before the area the ego keeps its lane's centre (l = 0 on the reference line).
    EXPECT_NEAR(r.sim.ego[100].l, 0.0, 0.05) << to_string(g);
  }
}

}  // namespace
}  // namespace apfplan
