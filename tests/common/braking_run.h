#pragma once

// A hand-made run record for the tests of the metrics and of the run files.

#include "core/sim/simulator.h"

namespace apfplan::testing {

/// 50 steps along a straight reference line at 10 m/s; cycle 20 is an emergency whose braking
/// (-8 m/s^2) shows at step 21, cycle 30 a fallback (rrt_unsolved).
inline SimulationResult braking_once() {
  SimulationResult r;
  for (int k = 0; k < 50; ++k) {
    EgoRecord e;
    e.t = 0.1 * k;
    e.s = 10.0 + 1.0 * k;
    e.x = e.s;
    e.speed = 10.0;
    e.status = PlanStatus::kOk;
    e.reason = PlanReason::kNone;
    if (k == 20) {
      e.status = PlanStatus::kEmergency;
      e.reason = PlanReason::kEmergency;
    }
    if (k == 21) e.accel = -8.0;
    if (k == 30) {
      e.status = PlanStatus::kFallback;
      e.reason = PlanReason::kRrtUnsolved;
    }
    r.ego.push_back(e);
  }
  return r;
}

}  // namespace apfplan::testing
