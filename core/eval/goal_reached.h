#pragma once

#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan {

/// CommonRoad's notion of a solved planning problem: some step of the run lies in the goal's
/// time interval with the ego's centre in one of its areas (any position when it has none)
/// and the ego's speed and heading (modulo 2 pi) in their intervals where given.
/// How far outside the goal's time interval a step may lie and still count [s]: steps are
/// multiples of dt, up to rounding.
inline constexpr double kGoalTimeTolerance = 1e-6;

struct GoalOutcome {
  bool reached = false;
  double time = 0.0;     ///< first step that reaches it [s] (meaningful when reached)
  std::size_t step = 0;  ///< that step's index in the records (meaningful when reached)
};

GoalOutcome evaluate_goal(const GoalSpec& goal, const std::vector<EgoRecord>& ego);

}  // namespace apfplan
