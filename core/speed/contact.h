#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/path/path_qp.h"
#include "core/scenario/scenario.h"
#include "core/speed/speed_profile.h"

namespace apfplan {

/// What the contact check looks at: the ego's footprint and how far along the path it trusts
/// the path (the ST graph's regions come from the planned path only).
struct ContactSpec {
  double ego_length = 4.8, ego_width = 1.9;  ///< [m]
  double s_max = 0.0;  ///< stations beyond this are not checked [m]
  double dt = 0.1;     ///< check step [s]
  /// A pedestrian's or cyclist's footprint grows by this [m] (safety.pass_gap_min: nearer
  /// than that the ego does not pass one, so coming nearer counts as touching it).
  double vru_margin = 0.0;
  /// The road's lanes (optional): with them, an obstacle the ego does not run into counts too
  /// where the ego is then not inside one lane (see predicted_contact).
  const RoadSpec* road = nullptr;
  /// Such a contact counts only this far ahead [s] (safety.side_contact_horizon).
  double side_horizon = std::numeric_limits<double>::infinity();
};

/// The first time t in (0, profile end] (every spec.dt) at which the ego, at s = profile(t) on
/// `path` (its rectangle at heading atan l' relative to the road, in the SL plane), touches an
/// obstacle's predicted footprint that the ego runs into: its centre is then ahead of the
/// ego's and the ego is faster along the road than it (braking avoids those); or, with
/// spec.road, one beside the ego or faster than it while the ego's footprint is not inside one
/// lane (a side contact the ego is at fault for: its own lateral move, or a cut-in it meets
/// across a lane line; braking lets a faster one pass, and the emergency stop then holds the
/// lane), up to spec.side_horizon. A car whose centre is behind the ego's rear that is not
/// slower than the ego (it closes in from behind) never counts: braking cannot avoid it. Nor
/// does an obstacle at the steps after one that did not count (a car closing in from behind,
/// or a side contact while the ego is inside one lane), where its prediction runs on through
/// the ego. nullopt when none. Stations beyond spec.s_max end the check.
std::optional<double> predicted_contact(const SpeedProfile& profile, const LateralPath& path,
                                        const std::vector<PredictedObstacle>& obstacles,
                                        const ContactSpec& spec);

}  // namespace apfplan
