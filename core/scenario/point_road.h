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
/// within 0.03 m of the points (x and y each within 0.02 m) by default.
///
/// The bound is the file's (`road.reference_tolerance`, default kPointRoadMaxDeviation): a map's
/// centre line carries digitisation noise, and a line held closer to it than the noise follows
/// it in curvature. NGSIM US-101's lanelet centre lines wiggle by about 5 cm every 8 m: held
/// within 0.02 m the line's curvature swings by +-0.01 1/m on a straight freeway, which caps the
/// speed at sqrt(speed_qp.lat_acc_max / 0.01) = 15.8 m/s; within 0.1 m by +-0.0025 1/m (31.6 m/s).
/// The CommonRoad importer writes kMapReferenceTolerance. Lane edges are measured from the
/// line (projected onto it), so they stay where the map has them whatever the tolerance.
///
/// These constants are part of the format (a file must mean one line), not planner
/// parameters: the registry's parameters can be overridden after loading, the road cannot.
inline constexpr double kPointRoadKnotSpacing = 0.5;   ///< [m]
inline constexpr double kPointRoadMaxDeviation = 0.02;  ///< per axis [m], the default
/// The tolerance of a road from a map (the CommonRoad importer's): per axis [m], so the line
/// stays within 0.14 m of the centre line, under the 0.15 m that CommonRoad's velocity planner
/// allows its elastic-band smoothing of a reference path (commonroad_velocity_planner,
/// elastic_band_smoothing's max_deviation). Reading 49.
inline constexpr double kMapReferenceTolerance = 0.1;
/// The range `road.reference_tolerance` may take [m].
inline constexpr double kMinReferenceTolerance = 0.001, kMaxReferenceTolerance = 1.0;

/// Fewer than 2 points, or points the loader's checks reject (repeated, turning back), give
/// an error; so does a smoothing QP that fails (one line, without a location: the caller adds
/// the JSON pointer).
/// `tolerance`: the per-axis bound on the knots' distance to the polyline [m].
Result<ReferenceLine> smooth_reference_points(const std::vector<std::array<double, 2>>& points,
                                              double tolerance = kPointRoadMaxDeviation);

/// Largest distance [m] from the line, sampled every `step` metres, to the polyline.
double max_distance_to_polyline(const ReferenceLine& line,
                                const std::vector<std::array<double, 2>>& points,
                                double step = 0.1);

}  // namespace apfplan
