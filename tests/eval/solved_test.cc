// CommonRoad's "solved" (core/eval/solved.h): true only when every condition holds, and each
// condition alone flips it.
#include "core/eval/solved.h"

#include <gtest/gtest.h>

#include "core/eval/goal_reached.h"

namespace apfplan {
namespace {

SolvedEvidence solved_run() {
  SolvedEvidence e;
  e.goal_reached = true;
  e.goal_reached_time = 4.0;
  e.goal_t_from = 3.0;
  e.goal_t_to = 5.0;
  e.collision_steps = 0;
  e.drivable_area_share = 1.0;
  e.feasible = true;
  return e;
}

TEST(Solved, EveryConditionHeld) { EXPECT_TRUE(solved(solved_run())); }

TEST(Solved, GoalNotReached) {
  SolvedEvidence e = solved_run();
  e.goal_reached = false;
  EXPECT_FALSE(solved(e));
}

TEST(Solved, GoalReachedOutsideItsInterval) {
  SolvedEvidence e = solved_run();
  e.goal_reached_time = 5.5;
  EXPECT_FALSE(solved(e));
  e.goal_reached_time = 2.9;
  EXPECT_FALSE(solved(e));
  e.goal_reached_time = 5.0 + 0.5 * kGoalTimeTolerance;  // the last step, up to rounding
  EXPECT_TRUE(solved(e));
}

TEST(Solved, OneCollisionStep) {
  SolvedEvidence e = solved_run();
  e.collision_steps = 1;
  EXPECT_FALSE(solved(e));
}

TEST(Solved, OutsideTheDrivableAreaOnce) {
  SolvedEvidence e = solved_run();
  e.drivable_area_share = 0.999;
  EXPECT_FALSE(solved(e));
  e.drivable_area_share = kNaN;  // no step measured
  EXPECT_FALSE(solved(e));
}

TEST(Solved, NotFeasible) {
  SolvedEvidence e = solved_run();
  e.feasible = false;
  EXPECT_FALSE(solved(e));
}

// The evidence as solved_evidence takes it from a run's metrics and its goal.
RunMetrics solved_metrics() {
  RunMetrics m;
  m.goal_reached = 1;
  m.goal_reached_time = 4.0;
  m.collision_steps = 0;
  m.safety.drivable_area_share = 1.0;
  m.feasibility.checked = true;
  m.feasibility.feasible = true;
  m.solution = {80, 8.0, 0, 1.0, m.feasibility};
  return m;
}

GoalSpec goal_3_to_5() {
  GoalSpec g;
  g.t_from = 3.0;
  g.t_to = 5.0;
  return g;
}

TEST(SolvedEvidenceOfARun, TakesEachConditionFromTheMetrics) {
  EXPECT_TRUE(solved(solved_evidence(solved_metrics(), goal_3_to_5())));
  RunMetrics m = solved_metrics();
  m.goal_reached = 0;
  EXPECT_FALSE(solved(solved_evidence(m, goal_3_to_5())));
  m = solved_metrics();
  m.solution.collision_steps = 2;
  EXPECT_FALSE(solved(solved_evidence(m, goal_3_to_5())));
  m = solved_metrics();
  m.solution.drivable_area_share = 0.5;
  EXPECT_FALSE(solved(solved_evidence(m, goal_3_to_5())));
  m = solved_metrics();
  m.solution.feasibility.feasible = false;
  EXPECT_FALSE(solved(solved_evidence(m, goal_3_to_5())));
  // Feasibility that was never checked (fewer than two steps) is no evidence of it.
  m = solved_metrics();
  m.solution.feasibility.checked = false;
  EXPECT_FALSE(solved(solved_evidence(m, goal_3_to_5())));
  // The whole run's record after the solution's last state is not judged (reading 59).
  m = solved_metrics();
  m.collision_steps = 2;
  m.safety.drivable_area_share = 0.5;
  m.feasibility.feasible = false;
  EXPECT_TRUE(solved(solved_evidence(m, goal_3_to_5())));
  // A scenario without a goal has nothing to solve.
  EXPECT_FALSE(solved(solved_evidence(solved_metrics(), std::nullopt)));
}

TEST(SolvedEvidenceOfARun, TheGoalAreaReachedAfterTheIntervalIsNotSolved) {
  // The ego enters the goal area at 6 s, after the goal's interval [3, 5] s.
  GoalSpec goal = goal_3_to_5();
  GoalArea area;
  area.name = "box";
  area.polygon = {{59.0, -2.0}, {61.0, -2.0}, {61.0, 2.0}, {59.0, 2.0}};
  goal.areas.push_back(area);
  std::vector<EgoRecord> ego;
  for (int k = 0; k <= 80; ++k) {
    EgoRecord r;
    r.t = 0.1 * k;
    r.x = 10.0 * r.t;
    ego.push_back(r);
  }
  const GoalOutcome outcome = evaluate_goal(goal, ego);
  EXPECT_FALSE(outcome.reached);
  RunMetrics m = solved_metrics();
  m.goal_reached = outcome.reached ? 1 : 0;
  EXPECT_FALSE(solved(solved_evidence(m, goal)));
  goal.t_to = 7.0;  // the same run with a later interval reaches it, from 5.9 s on
  const GoalOutcome later = evaluate_goal(goal, ego);
  ASSERT_TRUE(later.reached);
  m.goal_reached = 1;
  m.goal_reached_time = later.time;
  EXPECT_TRUE(solved(solved_evidence(m, goal)));
}

}  // namespace
}  // namespace apfplan
