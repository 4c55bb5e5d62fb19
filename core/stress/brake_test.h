#pragma once

// The brake test of a generated start: is the scenario avoidable by braking alone?
//
// The ego keeps its start speed and lateral offset for `reaction_s` (the issue's "1 s beyond
// its stopping distance"), then brakes along the road on a jerk ramp (vehicle.jerk_emergency)
// into vehicle.a_emergency until it stands, while every obstacle follows its scripted motion
// (obstacle_state_at: the truth, not the planner's prediction). The records of that run go
// through compute_safety_metrics, so "at fault" means exactly what it means in a closed-loop
// run. A start whose brake run has an at-fault collision is an inevitable collision for any
// planner that reacts within `reaction_s`: `apfplan stress` redraws it rather than count the
// planner at fault for it (stress.md says how many were redrawn).

#include <optional>
#include <string>

#include "core/scenario/scenario.h"

namespace apfplan::stress {

/// The brake run's first at-fault collision as "<obstacle id> <class> <t> s", or nothing when
/// braking alone avoids every at-fault contact.
std::optional<std::string> brake_test_failure(const Scenario& scenario, double reaction_s = 1.0);

}  // namespace apfplan::stress
