#pragma once

#include <vector>

namespace apfplan {

/// s(t) along the planned path: station (the reference line's s, absolute), its time
/// derivatives, at times t (seconds from the start of the planning cycle). Speeds are Frenet
/// longitudinal rates s_dot (PAPER.md Eq. 1); the trajectory stage turns them into the
/// vehicle's speed with the path's l'.
struct SpeedProfile {
  std::vector<double> t, s, v, a;

  bool empty() const { return t.empty(); }
  int size() const { return static_cast<int>(t.size()); }
  /// Linear interpolation of s, v or a (order 0, 1, 2) at time tt; held constant beyond the end
  /// (s keeps moving at the last v for order 0).
  double eval(double tt, int order = 0) const;
};

}  // namespace apfplan
