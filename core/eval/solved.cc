#include "core/eval/solved.h"

#include "core/eval/goal_reached.h"

namespace apfplan {

SolvedEvidence solved_evidence(const RunMetrics& metrics, const std::optional<GoalSpec>& goal) {
  SolvedEvidence e;
  e.goal_reached = goal.has_value() && metrics.goal_reached == 1;
  if (e.goal_reached) e.goal_reached_time = metrics.goal_reached_time;
  if (goal) {
    e.goal_t_from = goal->t_from;
    e.goal_t_to = goal->t_to;
  }
  const SolutionMetrics& sol = metrics.solution;
  e.solution_t_end = sol.t_end;
  e.collision_steps = sol.collision_steps;
  e.drivable_area_share = sol.drivable_area_share;
  e.feasible = sol.feasibility.checked && sol.feasibility.feasible;
  return e;
}

bool solved(const SolvedEvidence& e) {
  // The interval is checked again here, not only by evaluate_goal, so that "solved" stands on
  // its evidence alone: a reached time outside the interval (NaN included) is not a solution.
  const bool in_time = e.goal_reached_time >= e.goal_t_from - kGoalTimeTolerance &&
                       e.goal_reached_time <= e.goal_t_to + kGoalTimeTolerance;
  return e.goal_reached && in_time && e.collision_steps == 0 && e.drivable_area_share == 1.0 &&
         e.feasible;
}

}  // namespace apfplan
