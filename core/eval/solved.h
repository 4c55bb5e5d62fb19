#pragma once

// CommonRoad's "solved" for one closed-loop run: the planning problem's goal reached within its
// time interval, no collision with anything, the ego inside the drivable area at every step,
// and the trajectory kinematically feasible for the benchmark's vehicle model (KS2). This is
// what CommonRoad's solution checker asks of a submitted solution; `apfplan benchmark`
// reports it per file and guide.

#include <optional>

#include "core/common/nan.h"
#include "core/eval/metrics.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// What "solved" is judged on, taken from one run's metrics and its scenario's goal.
struct SolvedEvidence {
  /// Some step met the goal's area, speed and heading (RunMetrics::goal_reached == 1).
  bool goal_reached = false;
  double goal_reached_time = kNaN;              ///< the first such step [s]
  double goal_t_from = kNaN, goal_t_to = kNaN;  ///< the goal's time interval [s] (NaN: no goal)
  /// The rest is the solution's (RunMetrics::solution: the states up to the first step in the
  /// goal, reading 59; the whole run when it is not reached).
  double solution_t_end = kNaN;       ///< the solution's last state [s]
  int collision_steps = 0;            ///< steps with the ego touching any obstacle
  double drivable_area_share = kNaN;  ///< share of steps inside the road (1: every step)
  bool feasible = false;              ///< checked against KS2 and no limit broken
};

/// The evidence of a run's solution; without a goal, goal_reached is false and the interval NaN.
SolvedEvidence solved_evidence(const RunMetrics& metrics, const std::optional<GoalSpec>& goal);

/// Every condition at once: the goal reached at a time inside [goal_t_from, goal_t_to] (up to
/// kGoalTimeTolerance), no collision step, a drivable-area share of 1 and feasible.
bool solved(const SolvedEvidence& evidence);

}  // namespace apfplan
