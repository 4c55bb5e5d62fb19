#pragma once

// The contact check of a planning cycle (Planner::plan's sixth step): whether the cycle's
// profile, or else a comfortable stop, keeps clear of every predicted obstacle along its path,
// and the emergency stop when neither does. Plain data in; the profile and path it keeps out.

#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/params/params.h"
#include "core/path/path_qp.h"
#include "core/scenario/scenario.h"
#include "core/speed/contact.h"
#include "core/speed/speed_profile.h"
#include "core/speed/speed_qp.h"

namespace apfplan {

/// What the check keeps for a whole run: the ego, the road and the parameter groups it reads.
struct ContactCheckSpec {
  double ego_length = 4.8, ego_width = 1.9;  ///< [m]
  const RoadSpec* road = nullptr;            ///< the run's road (outlives the check)
  StParams st;                               ///< dt and horizon of the stop profiles
  SpeedQpParams speed_qp;                    ///< a_min, jerk_max: the comfortable stop
  VehicleParams vehicle;                     ///< a_emergency, jerk_emergency
  SafetyParams safety;                       ///< pass_gap_min, side_contact_horizon
  double hold_length = 1.0;                  ///< planner.hold_length [m]
  double stopped_speed = 0.0;                ///< eval.stopped_speed [m/s]
};

ContactCheckSpec contact_check_spec(const Params& p, const EgoSpec& ego, const RoadSpec* road);

/// One cycle's input.
struct ContactCheckInput {
  SpeedStart start;  ///< s, v (at least 0), a at the cycle's start
  double l = 0.0;    ///< the ego's lateral offset at the start [m]
  /// Stations beyond this are not checked: the end of a free path (the next cycles' paths go
  /// around what lies beyond), +inf before a blockage or without a path [m].
  double s_max = 0.0;
  bool stopping = false;            ///< the profile is already a stop (SpeedSource::kStop)
  bool previous_emergency = false;  ///< the last cycle braked at vehicle.a_emergency
  const std::vector<PredictedObstacle>* obstacles = nullptr;
};

/// What the check decided. The profile (and, for a hold, the path) it was given are replaced
/// in place when it brakes.
struct ContactCheckOutput {
  bool emergency = false;     ///< braking at vehicle.a_emergency
  bool contact_stop = false;  ///< a comfortable stop replaced a profile that touched an obstacle
  bool stopped = false;       ///< the profile became a stop (the cycle's SpeedSource::kStop)
  bool held = false;          ///< the path became a hold of the lateral offset (PathSource::kHold)
};

/// Reading of "no comfortable profile avoids the predicted contact": the speed planner's
/// profile and the stop at speed_qp.a_min are the comfortable candidates; when both touch an
/// obstacle (predicted_contact), the cycle brakes at vehicle.a_emergency after a
/// vehicle.jerk_emergency ramp, holding the lateral offset when its path still leads into the
/// contact and the hold does not. An emergency stop, once begun, brakes to a standstill.
ContactCheckOutput check_contact(const ContactCheckSpec& spec, const ContactCheckInput& in,
                                 SpeedProfile& profile, LateralPath& path);

}  // namespace apfplan
