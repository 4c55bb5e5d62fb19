#pragma once

#include <array>
#include <vector>

#include "core/common/result.h"
#include "core/geometry/reference_line.h"

namespace apfplan {

/// A road's reference line given by points (`road.reference_points`): the polyline is
/// resampled every kPointRoadKnotSpacing along its length, and x(u), y(u) are each smoothed by
/// a piecewise-jerk QP (core/solver: the problem the path QP uses) that minimises the squared
/// second and third derivatives, with every knot held within kPointRoadMaxDeviation of the
/// polyline in x and in y; the result is a C2 curve (continuous heading and curvature,
/// piecewise continuous dkappa/ds) re-parameterised by arc length (ReferenceLine::from_curve).
/// Design note: a smoothing QP with a hard deviation bound rather than an interpolating
/// spline, because lanelet centre lines from maps (OpenStreetMap, NGSIM) come as kinked
/// polylines whose interpolating spline oscillates in curvature; the bound keeps the line
/// within 0.03 m of the points (x and y each within 0.02 m), so lane edges measured from the
/// line stay true to the map.
///
/// The two constants are part of the format (a file must mean one line), not planner
/// parameters: the registry's parameters can be overridden after loading, the road cannot.
inline constexpr double kPointRoadKnotSpacing = 0.5;   ///< [m]
inline constexpr double kPointRoadMaxDeviation = 0.02; ///< per axis [m]

/// Fewer than 2 points, or points the loader's checks reject (repeated, turning back), give
/// an error; so does a smoothing QP that fails (one line, without a location: the caller adds
/// the JSON pointer).
Result<ReferenceLine> smooth_reference_points(const std::vector<std::array<double, 2>>& points);

/// Largest distance [m] from the line, sampled every `step` metres, to the polyline.
double max_distance_to_polyline(const ReferenceLine& line,
                                const std::vector<std::array<double, 2>>& points,
                                double step = 0.1);

}  // namespace apfplan
