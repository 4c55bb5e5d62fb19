#pragma once

// A predicted car (4.8 x 1.9 m, 1,500 kg) for the tests of the field, path and speed stages.

#include <cmath>
#include <numbers>
#include <string>

#include "core/field/predicted_obstacle.h"

namespace apfplan::testing {

/// A car at (s, l) moving at (s_dot, l_dot) in the Frenet frame; heading pi when it drives
/// against the road (s_dot < 0); dynamic when it moves at all.
inline PredictedObstacle car(const std::string& id, double s, double l, double s_dot,
                             double l_dot = 0.0) {
  PredictedObstacle ob;
  ob.id = id;
  ob.kind = ObstacleKind::kVehicle;
  ob.length = 4.8;
  ob.width = 1.9;
  ob.mass = 1500.0;
  ob.s = s;
  ob.l = l;
  ob.s_dot = s_dot;
  ob.l_dot = l_dot;
  ob.heading = s_dot < 0.0 ? std::numbers::pi : 0.0;
  ob.dynamic = s_dot != 0.0 || l_dot != 0.0;
  return ob;
}

}  // namespace apfplan::testing
