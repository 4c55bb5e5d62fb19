#pragma once

#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"

namespace apfplan {

/// Eq. 4 in the corridor (reading): beside a pedestrian or cyclist that the path passes (not a
/// crossing one: the speed planner yields to those), the corridor keeps the ego's footprint a
/// lateral gap g from the obstacle's: g = gap_want (e(v) at the target speed, so the ego need
/// not slow), but at most halfway from gap_min (safety.pass_gap_min) to all the room the
/// corridor leaves (so the corridor keeps half the spare room as width for the QP), and at
/// least gap_min; a station without room for gap_min keeps its interval (the
/// speed planner, which does not pass nearer than gap_min, then follows or yields). The
/// side is the one the corridor passes it on (Corridor::side), else the DP path's where it
/// comes nearest; moving obstacles are placed at the time the ego gets there (spec.time).
/// Footprints as build_corridor's: the ego's rectangle at the DP heading and the obstacle's
/// box, each by its extents along and across the road. Stations where the footprints do not
/// overlap along the road are left as they are.
void keep_pedestrian_cyclist_gap(Corridor& corridor,
                                 const std::vector<PredictedObstacle>& obstacles, const DpPath& dp,
                                 const CorridorSpec& spec, double gap_min, double gap_want);

}  // namespace apfplan
