#pragma once

// The paths a cycle falls back on when its path stages give none, and the straight
// continuation the speed stage runs past a path's end on.

#include "core/path/path_qp.h"

namespace apfplan {

/// A path that holds the start's lateral position: what the ego follows when no path is found.
LateralPath hold_lane(double s0, double l, double length);

/// The rest of `last` from the start (s0, l0, dl0, ddl0) on, when the start lies on it (within
/// `tolerance` laterally) and it goes on beyond: what a stop follows when this cycle finds no
/// path, so that braking keeps to the way the last cycles found around an obstacle instead of
/// straightening into it. Empty otherwise.
LateralPath rest_of(const LateralPath& last, double s0, double l0, double dl0, double ddl0,
                    double tolerance);

/// The path continued straight beyond its last station up to `s_end`, so that the speed
/// planner is not held back by the end of the path horizon when nothing blocks the road.
LateralPath extend_path(LateralPath path, double s_end, double ds);

}  // namespace apfplan
