#pragma once

// Reading 61: the end of a map's road, as the planner sees it. Past a CommonRoad map's last
// lanelet nothing is drivable (RoadSpec::ends, reading 60). A goal with an area ends the
// solution inside it, on the map (reading 59); a goal of time only (or of speed or heading
// only) is met wherever the ego is at that time, so the ego must still be on the map then.
// With such a goal the planner sees standing barriers across the road just before its end, one
// per lane, so that the path stages find the road blocked there and the speed planner stops
// before it.

#include <optional>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/geometry/reference_line.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// How deep each barrier is along the road [m]; its rear lies at the road's end.
inline constexpr double kMapEndDepth = 1.0;

/// The barriers (kind barrier, standing, "map_end:<lane>"), right lane first; none when the
/// road does not end (a written road), or the goal has an area, or there is no goal.
std::vector<PredictedObstacle> map_end_barriers(const RoadSpec& road, const ReferenceLine& line,
                                                const std::optional<GoalSpec>& goal);

}  // namespace apfplan
