#pragma once

// The lane choice of a planning cycle (Planner::plan's third step): the lane kept or changed
// to (LaneKeeper, towards the goal's lanes), where J_ref pulls (goal_objective: into a goal area
// in the kept lane) and the path QP's lateral bounds this cycle. Plain data in and out; the
// chooser keeps the lane decision and the goal gate from cycle to cycle.

#include <limits>
#include <optional>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/geometry/frenet.h"
#include "core/params/params.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/planner/goal_objective.h"
#include "core/planner/lane_change.h"

namespace apfplan {

/// What the chooser keeps for a whole run: the parameter groups it reads, the ego, the goal.
struct LaneChoiceSpec {
  PlannerParams planner;        ///< goal_lane_change, goal_weight, lane_change_time_gap, _gap_min
  SpeedQpParams speed_qp;       ///< a_min (the gap's stops), lat_acc_max (a change's curvature)
  double dddl_max = 1.0;        ///< path_qp.dddl_max [1/m^2]
  double steer_rate_max = 0.4;  ///< vehicle.steer_rate_max [rad/s]
  double wheelbase = 2.7;       ///< tracking.wheelbase [m]
  double ego_length = 4.8, ego_width = 1.9;  ///< [m]
  std::optional<GoalWindow> goal;
};

LaneChoiceSpec lane_choice_spec(const Params& p, const EgoSpec& ego,
                                std::optional<GoalWindow> goal);

struct LaneChoiceInput {
  FrenetState state;    ///< the cycle's start
  double v0 = 0.0;      ///< the start speed, at least 0 [m/s]
  double v_path = 1.0;  ///< the speed the path is driven at (the start's or the target) [m/s]
  std::vector<double> lane_edges;  ///< this cycle's road edges and lane lines, increasing [m]
  const std::vector<PredictedObstacle>* obstacles = nullptr;  ///< every predicted one
};

struct LaneChoice {
  LaneDecision lane;
  /// The l that J_ref pulls towards (LaneDecision::l_ref, then the middle of a goal area in
  /// the kept lane); the corridor keeps the lane of l_ref.l.
  LateralRef l_ref;
  CorridorSpec::GoalGate goal_gate;  ///< the goal area the corridor passes through (reading 44)
  double dddl_max = 0.0;             ///< the path QP's |l'''| bound this cycle (reading 38)
  /// The path QP's bound on the lateral motion's own curvature (PathQp): the curvature the
  /// speed planner allows at the path's speed without braking (speed_qp.lat_acc_max / v^2);
  /// none during a lane change that must be done before the goal's areas end [1/m].
  double ddl_comfort = std::numeric_limits<double>::infinity();
};

class LaneChooser {
 public:
  explicit LaneChooser(LaneChoiceSpec spec) : spec_(std::move(spec)) {}
  LaneChoice choose(const LaneChoiceInput& in);

 private:
  GapSpec gap_spec(double v) const;  ///< a lane change's gap check at ego speed v

  LaneChoiceSpec spec_;
  LaneKeeper keeper_;        ///< the lane kept, and a lane change towards the goal's
  bool goal_gated_ = false;  ///< the last cycle's corridor passed through a goal area
};

}  // namespace apfplan
