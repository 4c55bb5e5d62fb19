#pragma once

#include <optional>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/path/path_qp.h"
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
};

/// The first time t in (0, profile end] (every spec.dt) at which the ego, at s = profile(t) on
/// `path` (its rectangle at heading atan l' relative to the road, in the SL plane), touches an
/// obstacle's predicted footprint that the ego runs into: its centre is then ahead of the
/// ego's and the ego is faster along the road than it (braking can only avoid those; a car
/// closing in from behind or cutting in faster than the ego is not the ego's to brake for);
/// nullopt when none. Stations beyond spec.s_max end the check.
std::optional<double> predicted_contact(const SpeedProfile& profile, const LateralPath& path,
                                        const std::vector<PredictedObstacle>& obstacles,
                                        const ContactSpec& spec);

}  // namespace apfplan
