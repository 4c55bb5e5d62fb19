#pragma once

#include <vector>

#include "core/geometry/frenet.h"
#include "core/geometry/reference_line.h"
#include "core/path/path_qp.h"
#include "core/speed/speed_profile.h"

namespace apfplan {

/// One timed point of a planned trajectory, in both frames.
struct TrajectoryPoint {
  double t = 0.0;  ///< absolute simulation time [s]
  double x = 0.0, y = 0.0, heading = 0.0, kappa = 0.0, v = 0.0, a = 0.0;
  double s = 0.0, s_dot = 0.0, s_ddot = 0.0, l = 0.0, dl = 0.0, ddl = 0.0;

  FrenetState frenet() const { return {s, s_dot, s_ddot, l, dl, ddl}; }
  CartesianState cartesian() const { return {x, y, heading, v, a, kappa}; }
};

/// Path and speed combined into timed points at a fixed step (Section 3.4 "the trajectory").
struct Trajectory {
  std::vector<TrajectoryPoint> points;

  bool empty() const { return points.empty(); }
  double start_time() const { return points.empty() ? 0.0 : points.front().t; }
  double end_time() const { return points.empty() ? 0.0 : points.back().t; }
  /// The point at absolute time t, interpolated linearly in every field (heading along the
  /// shorter arc); clamped to the ends.
  TrajectoryPoint at(double t) const;
};

/// Evaluates l(s) of the path at the speed profile's s(t) and converts each point to Cartesian
/// with Eq. 1 (frenet_to_cartesian). Times are t0 + the profile's times. Beyond the path's last
/// station the lateral position holds its last value.
Trajectory combine_trajectory(const ReferenceLine& line, const LateralPath& path,
                              const SpeedProfile& speed, double t0);

}  // namespace apfplan
