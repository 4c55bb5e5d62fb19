#pragma once

// The goal's lateral position as the path stages' objective (reading 44): for a goal area in
// the lane the planner keeps, where J_ref (Eq. 17) pulls and how much it weighs, and whether the
// corridor passes through the area. Plain data in and out.

#include <array>
#include <optional>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/geometry/reference_line.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// A goal area's extent along and across the reference line [m].
struct GoalAreaSl {
  double s_lo = 0.0, s_hi = 0.0, l_lo = 0.0, l_hi = 0.0;
};

/// The goal as stations and times: its areas' extent along and across the reference line.
struct GoalWindow {
  double s_lo = 0.0, s_hi = 0.0;               ///< [m]
  double t_from = 0.0, t_to = 0.0;             ///< [s]
  std::optional<std::array<double, 2>> speed;  ///< [m/s]
  std::vector<GoalAreaSl> areas;  ///< each area's extent along and across the reference line
};

/// The goal's areas in the Frenet frame of `line`: each area's box in s and l (a polygon's
/// vertices, or a circle's centre padded by its radius), and their span along s. nullopt
/// without a goal, without areas, or when the areas span no stations.
std::optional<GoalWindow> goal_window(const std::optional<GoalSpec>& goal,
                                      const ReferenceLine& line);

struct GoalObjectiveInput {
  double s = 0.0, l = 0.0, v = 0.0;  ///< the ego's start [m], [m], [m/s]
  double lane_l_ref = 0.0;  ///< the kept lane's l_ref (LaneDecision::l_ref) [m]
  bool changing = false;    ///< a lane change is under way
  bool gated = false;       ///< the last cycle's corridor passed through the area
  double lead_time = 2.0;   ///< J_ref pulls into the area from this much driving before it [s]
  double min_ramp = 4.5;    ///< ... and from at least this far [m] (the ego's length)
  double weight = 100.0;    ///< planner.goal_weight
  double room_margin = 0.2;  ///< planner.goal_room_margin [m]
  double dddl_max = 1.0;    ///< the path QP's |l'''| bound this cycle [1/m^2]
};

struct GoalObjective {
  LateralRef l_ref;             ///< J_ref along s (l = lane_l_ref without a goal area in the lane)
  CorridorSpec::GoalGate gate;  ///< empty (s_lo > s_hi) when the corridor does not pass through
  bool gated = false;           ///< the gate is taken this cycle
};

/// The first area not yet passed whose lateral middle lies in the kept lane: J_ref pulls from
/// lane_l_ref to lane_l_ref clamped a quarter of the area's width inside its sides, over a
/// ramp of max(lead_time v, min_ramp) before the area, and weighs `weight` times as much along
/// it (an area around the ego from a ramp ahead of it on). The corridor passes through the
/// quarter-inside interval from there to the area's end, unless a lane change is under way or
/// the path cannot get inside in time (lateral_move_distance at |l'''| <= J, bang-bang
/// jerk); once taken (gated) it is kept.
/// lane_edges: this cycle's road edges and lane lines, increasing [m].
GoalObjective goal_objective(const std::vector<GoalAreaSl>& areas,
                             const std::vector<double>& lane_edges, const GoalObjectiveInput& in);

/// Reading 55 (planner.goal_follow): with a goal area in the kept lane (l_ref has one: its
/// s_goal_end is finite), marks as followed every vehicle or truck, moving or standing, ahead of
/// the ego (its rear beyond `ego_front`) in the lane of l_ref.l whose rear will be at or beyond
/// the area's start (l_ref.s_goal) `wait` seconds from now, when the goal's interval opens. The
/// ego cannot pass such a car and still be in the area then; the path stages leave it to the
/// speed planner, which follows it. lane_edges: this cycle's road edges and lane lines,
/// increasing [m].
void mark_followed(std::vector<PredictedObstacle>& obstacles, const LateralRef& l_ref,
                   const std::vector<double>& lane_edges, double ego_front, double wait);

}  // namespace apfplan
