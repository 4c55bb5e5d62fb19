#pragma once

#include "core/planner/planner.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// The true state of a scenario obstacle at simulation time t under its motion
/// (DESIGN.md "Scenario format"): position, heading, speed and acceleration along its heading.
ObstacleState obstacle_state_at(const ObstacleSpec& spec, const ReferenceLine& line, double t);

/// The obstacle's footprint centre in the Frenet frame at time t.
void obstacle_frenet_at(const ObstacleSpec& spec, const ReferenceLine& line, double t, double& s,
                        double& l);

}  // namespace apfplan
