#pragma once

// nuPlan-style safety metrics of one closed-loop run, from the simulator's records alone
// (nuplan-devkit, nuplan/planning/metrics/evaluation_metrics/common/: no_ego_at_fault_collisions,
// time_to_collision_within_bound, drivable_area_compliance, speed_limit_compliance), with
// this road's lanes in place of nuPlan's lane graph:
//
// - At-fault collisions. A collision is a maximal run of consecutive steps at which the ego's
//   footprint touches one obstacle's (distance 0); it is classified once, at its first contact
//   step k:
//     static  the obstacle stands (motion `static`, or speed <= eval.stopped_speed at k and
//             k - 1): at fault, whatever the ego does (a standing obstacle cannot move into it;
//             nuPlan's STOPPED_TRACK_COLLISION);
//     else the ego's side the obstacle came in through: the contact point (the centroid of the
//     two rectangles' intersection at k) traced back along the obstacle's displacement relative
//     to the ego over the step k - 1 -> k enters the ego's rectangle through its front, rear,
//     left or right edge (the nearest edge when there is no relative displacement):
//     front   at fault (nuPlan's ACTIVE_FRONT_COLLISION);
//     rear    not at fault: the other closed on the ego from behind (ACTIVE_REAR_COLLISION;
//             the ego never reverses, so this holds whether it was stopped, braking or not);
//     side    at fault only when the ego's footprint is not inside one lane (it straddles a
//             lane line or leaves the road): the ego was changing lanes into the other
//             (nuPlan: ACTIVE_LATERAL_COLLISION counts only "if ego was in multiple lanes");
//             a moving obstacle that hits the side of an ego keeping its lane is not its fault.
//   The ego stopped (speed <= eval.stopped_speed at k and at k - 1, so that it did not roll into
//   the contact during the step) is never at fault with a moving obstacle
//   (STOPPED_EGO_COLLISION).
// - Least time to collision: at each step with the ego moving, the ego and each obstacle not in
//   contact are projected at constant speed along their headings every eval.ttc_step up to
//   eval.ttc_horizon; the step's TTC is the first projected time at which the rectangles
//   intersect. As nuPlan: only obstacles ahead (the bearing of the obstacle's centre from the
//   ego's rear axle within eval.ttc_ahead_angle of its heading), or, while the ego is not inside
//   one lane, every obstacle not behind (bearing below eval.ttc_behind_angle); the first contact
//   step of an at-fault collision has TTC 0. The run's value is the least over the steps (NaN:
//   never within the horizon).
// - Drivable-area compliance: the share of steps at which the ego's footprint (its four corners
//   and the midpoints of its long sides, at x, y, heading) lies inside the road's band
//   [l_lb, l_ub] in the Frenet frame of the reference line (CommonRoad's road compliance: the
//   occupancy inside the road's boundary), and the largest excursion beyond it [m].
// - Speed-limit compliance: the share of steps with the ego's speed at or below the road's
//   limit speed_qp.v_max (nuPlan's lane speed limit), and the largest excess [m/s]. The
//   curvature bound sqrt(speed_qp.lat_acc_max / |kappa|) is the planner's comfort constraint,
//   not a limit of the road; the comfort shares report lateral acceleration.

#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/box.h"
#include "core/params/params.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan {

/// Where a collision is classified: a standing obstacle, or the ego's side it came in through.
enum class ContactClass { kStatic, kFront, kSide, kRear };
std::string_view to_string(ContactClass c);

/// One collision: a maximal run of consecutive steps with the footprints of the ego and one
/// obstacle touching.
struct CollisionEvent {
  std::string obstacle;  ///< obstacle id
  ObstacleKind kind = ObstacleKind::kVehicle;
  double t_start = 0.0, t_end = 0.0;  ///< first and last contact step [s]
  int steps = 0;
  ContactClass contact = ContactClass::kFront;
  bool at_fault = false;
  bool ego_stopped = false;  ///< at the first contact step (and the step before)
  bool ego_in_lane = true;   ///< the ego's footprint inside one lane at the first contact
  double ego_speed = 0.0, obstacle_speed = 0.0;  ///< at the first contact [m/s]
};

struct SafetyMetrics {
  static constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();
  std::vector<CollisionEvent> collisions;  ///< in order of first contact
  int collision_events = 0;
  int at_fault_collisions = 0;                  ///< at-fault events
  int at_fault_static_collisions = 0;           ///< at-fault events of class static
  std::vector<std::string> at_fault_obstacles;  ///< ids, each once, in order of first contact
  double ttc_min = kUndefined;    ///< least time to collision [s]; NaN: never within the horizon
  double ttc_min_t = kUndefined;  ///< the step at which it occurs [s]
  std::string ttc_min_obstacle;
  double drivable_area_share = kUndefined;  ///< share of steps with the footprint inside the road
  double drivable_excursion_max = 0.0;    ///< largest distance of the footprint beyond the road [m]
  double speed_limit = 0.0;               ///< the limit used, speed_qp.v_max [m/s]
  double speed_limit_share = kUndefined;  ///< share of steps at or below the limit
  double speed_excess_max = 0.0;          ///< largest speed above the limit [m/s]
};

/// Every safety metric of a run from its records (one EgoRecord per step; one ObstacleRecord
/// per step and obstacle, in scenario order within each step).
SafetyMetrics compute_safety_metrics(const Scenario& scenario, const Params& params,
                                     const SimulationResult& result);

/// SafetyMetrics::drivable_area_share of these ego steps alone (a run's first steps: its
/// solution, RunMetrics::solution).
double drivable_area_share(const Scenario& scenario, const EvalParams& ev,
                           const std::vector<EgoRecord>& ego);

/// The ego's side of `ego` through which the contact at `point` (plane coordinates) was
/// entered, given the obstacle's displacement relative to the ego over the last step in the
/// ego's frame (along its heading, to its left) [m]; the nearest edge when it is zero or does
/// not lead back outside. Returns kFront, kRear or kSide.
ContactClass contact_side(const OrientedBox& ego, Vec2 point, Vec2 relative_displacement);

/// The centroid of the intersection of two rectangles (plane coordinates); when they only
/// touch, a point where they touch; when they are apart, the point of `b` nearest a's centre.
Vec2 contact_point(const OrientedBox& a, const OrientedBox& b);

/// The first time t = step, 2 step, ... <= horizon at which the two rectangles, moving at
/// constant speed along their headings, intersect; NaN if none [s].
double time_to_collision(const OrientedBox& a, double speed_a, const OrientedBox& b, double speed_b,
                         double horizon, double step);

/// summary.json's "safety" object (units in the keys) and back.
nlohmann::json safety_to_json(const SafetyMetrics& safety);
SafetyMetrics safety_from_json(const nlohmann::json& json);

}  // namespace apfplan
