// Arriving inside the goal's time interval is part of the speed objective (SpeedStage::goal_v_ref):
// too early is as wrong as too late. Hand-made CommonRoad roads: one lane along x with a
// 20 m/s speed limit sign, the goal a short lanelet (x 200-230) further on, nothing else.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/commonroad/importer.h"
#include "core/eval/metrics.h"
#include "core/eval/solved.h"
#include "core/sim/simulator.h"
#include "tests/common/commonroad_scenario.h"
#include "tests/common/commonroad_xml.h"
#include "tests/common/shared_data.h"

namespace apfplan {
namespace {

namespace cr = testing::cr;

// The ego at x = 20 at `speed`; the goal lanelet 2 within steps [first, last] (dt 0.1 s).
Scenario goal_road(double speed, int first, int last, const std::string& goal_speed = "") {
  const std::string sign =
      "<trafficSign id=\"50\"><trafficSignElement><trafficSignID>274</trafficSignID><additionalValue>20.0"
      "</additionalValue></trafficSignElement><position>" + cr::point(0.0, -1.0) + "</position></trafficSign>\n";
  std::string body = cr::lanelet(1, 0, 200, 0.0, 3.5, cr::ref("successor", 2) + cr::ref("trafficSignRef", 50)) +
                     cr::lanelet(2, 200, 230, 0.0, 3.5, cr::ref("predecessor", 1) + cr::ref("successor", 3)) +
                     cr::lanelet(3, 230, 600, 0.0, 3.5, cr::ref("predecessor", 2)) + sign +
                     cr::problem(20.0, 1.75, speed, cr::ref("lanelet", 2), first, last);
  if (!goal_speed.empty()) body.replace(body.find("<time><intervalStart>"), 0, goal_speed);
  return testing::imported_scenario(body, "goal.xml");
}

RunMetrics run(const Scenario& sc, Guide guide) {
  PlannerConfig config;
  config.guide = guide;
  const SimulationResult r = Simulator(sc, sc.params, config).run();
  return compute_metrics(sc, sc.params, r, "apf", "adaptive");
}

// At the road's 20 m/s the ego would be through the goal lanelet by 10.5 s; the goal asks for
// 18-20 s: it holds back and is there inside the interval, with every guide line.
TEST(GoalArrival, TooEarlyIsAvoidedByHoldingBack) {
  const Scenario sc = goal_road(15.0, 180, 200);
  EXPECT_DOUBLE_EQ(sc.ego.target_speed, 20.0);
  for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kRrt, Guide::kApf}) {
    const RunMetrics m = run(sc, g);
    EXPECT_EQ(m.goal_reached, 1) << static_cast<int>(g);
    EXPECT_GE(m.goal_reached_time, 18.0 - 1e-9) << static_cast<int>(g);
    EXPECT_LE(m.goal_reached_time, 20.0 + 1e-9) << static_cast<int>(g);
    EXPECT_EQ(m.collision_steps, 0);
  }
}

// An ego whose own target speed is 5 m/s (below the road's 20) would reach the goal at 36 s;
// the goal asks for 14-16 s: it speeds up, within the road's limit, and arrives inside it.
TEST(GoalArrival, TooLateIsAvoidedBySpeedingUpWithinTheLimit) {
  Scenario sc = goal_road(5.0, 140, 160);
  sc.ego.target_speed = 5.0;
  const RunMetrics m = run(sc, Guide::kApf);
  EXPECT_EQ(m.goal_reached, 1);
  EXPECT_GE(m.goal_reached_time, 14.0 - 1e-9);
  EXPECT_LE(m.goal_reached_time, 16.0 + 1e-9);
}

// Recorded traffic (USA_US101-5_1, NGSIM): the goal's interval (9-10 s) is later than the flow
// would bring the ego there. Holding back below the cars behind, which do not react, had them run
// into the ego in every guide line's run (10-12 collision steps); held back no lower than the
// car behind in its path, no guide line collides.
TEST(GoalArrival, HoldingBackStopsAtTheSpeedOfTheCarBehind) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  auto sc = load_commonroad(testing::shared_real() / "USA_US101-5_1_T-1.xml");
  ASSERT_TRUE(sc.ok()) << sc.error().message;
  ASSERT_TRUE(sc->goal.has_value());
  for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kApf}) {
    EXPECT_EQ(run(*sc, g).collision_steps, 0) << static_cast<int>(g);
  }
}

// USA_US101-5_1 (NGSIM): the goal (9-10 s, at most 3.14 m/s) is 3.5 m behind a queue that
// stops in the ego's lane (527, 523, 507). The ego follows the queue instead of passing it in
// the next lane (reading 55), drives up and stands instead of crawling (56), is not chased off
// by the car behind's continuation past its recording (57), and leaves its start beside the
// band by the QP (58): the improved APF and DP reach the goal, without a collision and inside
// the drivable area. With the four readings off, the improved APF passes the queue and misses it.
TEST(GoalArrival, AGoalBehindAQueueThatStopsIsReachedByFollowingTheQueue) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  auto sc = load_commonroad(testing::shared_real() / "USA_US101-5_1_T-1.xml");
  ASSERT_TRUE(sc.ok()) << sc.error().message;
  for (const Guide g : {Guide::kDp, Guide::kApf}) {
    const RunMetrics m = run(*sc, g);
    EXPECT_EQ(m.goal_reached, 1) << static_cast<int>(g);
    EXPECT_EQ(m.collision_steps, 0) << static_cast<int>(g);
    EXPECT_EQ(m.safety.drivable_area_share, 1.0) << static_cast<int>(g);
  }
  Scenario before = *sc;
  before.params.planner.goal_follow = false;
  before.params.dp_speed.rest_decel = 0.0;
  before.params.st.follower_beyond_track = true;
  before.params.path_qp.start_funnel = false;
  EXPECT_EQ(run(before, Guide::kApf).goal_reached, 0);
}

// A goal speed of 0-5 m/s: the ego slows into it before the goal lanelet and is inside it there.
TEST(GoalArrival, TheGoalsSpeedIsReachedBeforeItsArea) {
  const Scenario sc = goal_road(15.0, 100, 300, "<velocity><intervalStart>0.0</intervalStart><intervalEnd>5.0</intervalEnd></velocity>");
  ASSERT_TRUE(sc.goal && sc.goal->speed);
  const RunMetrics m = run(sc, Guide::kApf);
  EXPECT_EQ(m.goal_reached, 1);
}

// Reading 59: a solution ends at the first step in the goal, as CommonRoad's reference planner
// submits it, and "solved" is judged on those states. The same run, with a parked car put where
// the ego is two steps after (or before) that step, touches it there and only there.
SimulationResult with_car_at(const Scenario& sc, const SimulationResult& run, std::size_t step,
                             Scenario& with_car) {
  with_car = sc;
  const EgoRecord& at = run.ego.at(step);
  ObstacleSpec car;
  car.id = "parked";
  car.length = 4.0;
  car.width = 1.8;
  car.s = at.s;
  car.l = at.l;
  with_car.obstacles = {car};
  SimulationResult out = run;
  out.obstacles.clear();
  out.collisions = 0;
  for (const EgoRecord& e : run.ego) {
    ObstacleRecord o;
    o.t = e.t;
    o.id = car.id;
    o.x = at.x;
    o.y = at.y;
    o.heading = at.heading;
    o.length = car.length;
    o.width = car.width;
    o.s = at.s;
    o.l = at.l;
    measure_clearance(sc.ego, e.s, e.l, e.x, e.y, e.heading, o);
    out.collisions += o.distance <= 0.0;
    out.obstacles.push_back(o);
  }
  return out;
}

TEST(GoalArrival, TheSolutionEndsAtTheFirstStepInTheGoal) {
  const Scenario sc = goal_road(15.0, 180, 200);
  PlannerConfig config;
  config.guide = Guide::kApf;
  const SimulationResult run = Simulator(sc, sc.params, config).run();
  const RunMetrics clean = compute_metrics(sc, sc.params, run, "apf", "adaptive");
  ASSERT_EQ(clean.goal_reached, 1);
  const auto goal_step = static_cast<std::size_t>(std::llround(clean.goal_reached_time / 0.1));
  ASSERT_LT(goal_step + 6, run.ego.size());  // the run goes on past the goal
  EXPECT_EQ(clean.solution.steps, static_cast<int>(goal_step) + 1);
  EXPECT_DOUBLE_EQ(clean.solution.t_end, clean.goal_reached_time);
  EXPECT_TRUE(clean.solution.feasibility.checked);
  EXPECT_TRUE(solved(solved_evidence(clean, sc.goal)));

  Scenario after_goal, before_goal;
  const SimulationResult hit_after = with_car_at(sc, run, goal_step + 5, after_goal);
  const RunMetrics after =
      compute_metrics(after_goal, after_goal.params, hit_after, "apf", "adaptive");
  EXPECT_GT(after.collision_steps, 0);           // the whole run touches the car...
  EXPECT_EQ(after.solution.collision_steps, 0);  // ...after the solution's last state
  EXPECT_TRUE(solved(solved_evidence(after, sc.goal)));

  const SimulationResult hit_before = with_car_at(sc, run, goal_step - 20, before_goal);
  const RunMetrics before =
      compute_metrics(before_goal, before_goal.params, hit_before, "apf", "adaptive");
  EXPECT_GT(before.solution.collision_steps, 0);
  EXPECT_FALSE(solved(solved_evidence(before, sc.goal)));
}

// A run that never reaches the goal is judged whole: its solution is every step.
TEST(GoalArrival, ARunThatMissesTheGoalIsItsOwnSolution) {
  const Scenario sc = goal_road(15.0, 20, 30);  // the goal lanelet 180 m away within 2-3 s
  PlannerConfig config;
  config.guide = Guide::kApf;
  const SimulationResult run = Simulator(sc, sc.params, config).run();
  const RunMetrics m = compute_metrics(sc, sc.params, run, "apf", "adaptive");
  ASSERT_EQ(m.goal_reached, 0);
  EXPECT_EQ(m.solution.steps, m.steps);
  EXPECT_DOUBLE_EQ(m.solution.t_end, run.ego.back().t);
  EXPECT_EQ(m.solution.feasibility.feasible, m.feasibility.feasible);
}

// Reading 61: a goal of time only (the road's map, three lanelets along x, ends at x = 230 m):
// at 15 m/s the ego would be past the map's end by 14 s. It stops before the end and is still
// on the map at the goal's time, 18-20 s; without the map's end (planner.map_end = no) it
// drives off it.
TEST(GoalArrival, AGoalOfTimeOnlyIsMetOnTheMap) {
  std::string body = cr::lanelet(1, 0, 200, 0.0, 3.5, cr::ref("successor", 2)) +
                     cr::lanelet(2, 200, 230, 0.0, 3.5, cr::ref("predecessor", 1)) +
                     cr::problem(20.0, 1.75, 15.0, "", 180, 200);
  Scenario sc = testing::imported_scenario(body, "time_only.xml");
  ASSERT_TRUE(sc.goal && sc.goal->areas.empty());
  ASSERT_TRUE(sc.road.ends);
  for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kRrt, Guide::kApf}) {
    const RunMetrics m = run(sc, g);
    EXPECT_EQ(m.goal_reached, 1) << static_cast<int>(g);
    EXPECT_EQ(m.solution.drivable_area_share, 1.0) << static_cast<int>(g);
    EXPECT_EQ(m.collision_steps, 0) << static_cast<int>(g);
    EXPECT_TRUE(solved(solved_evidence(m, sc.goal))) << static_cast<int>(g);
  }
  sc.params.planner.map_end = false;
  const RunMetrics off = run(sc, Guide::kApf);
  EXPECT_LT(off.solution.drivable_area_share, 1.0);
  EXPECT_FALSE(solved(solved_evidence(off, sc.goal)));
}

}  // namespace
}  // namespace apfplan
