#pragma once

#include "core/geometry/reference_line.h"

namespace apfplan {

/// Vehicle state in the plane: position, heading, speed, acceleration, path curvature.
struct CartesianState {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  ///< [rad]
  double v = 0.0;        ///< [m/s]
  double a = 0.0;        ///< [m/s^2]
  double kappa = 0.0;    ///< [1/m]
};

/// The same state in the Frenet frame of a reference line (PAPER.md Eq. 1):
/// longitudinal s, s_dot, s_ddot (time derivatives) and lateral l, l' = dl/ds, l'' = d2l/ds2.
struct FrenetState {
  double s = 0.0;
  double s_dot = 0.0;
  double s_ddot = 0.0;
  double l = 0.0;
  double dl = 0.0;   ///< l'
  double ddl = 0.0;  ///< l''

  double l_dot() const { return dl * s_dot; }
  double l_ddot() const { return dl * s_ddot + ddl * s_dot * s_dot; }
};

/// Eq. 1 (Werling's / Apollo's conversion), with `ref` the reference point at the foot of the
/// perpendicular from the vehicle (ref.s is taken as s).
FrenetState cartesian_to_frenet(const RefPoint& ref, const CartesianState& state);

/// The inverse of cartesian_to_frenet at the reference point ref = line.at(state.s).
CartesianState frenet_to_cartesian(const RefPoint& ref, const FrenetState& state);

/// Projects onto the line, then converts.
FrenetState to_frenet(const ReferenceLine& line, const CartesianState& state);
CartesianState to_cartesian(const ReferenceLine& line, const FrenetState& state);

/// Position only: (s, l) -> (x, y) and back.
void frenet_to_xy(const ReferenceLine& line, double s, double l, double& x, double& y);
void xy_to_frenet(const ReferenceLine& line, double x, double y, double& s, double& l);

/// Wraps an angle into (-pi, pi].
double normalize_angle(double angle);

}  // namespace apfplan
