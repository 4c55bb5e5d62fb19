#pragma once

// The regulatory lateral margin of Eq. 4 (PAPER.md "Safe lateral gap") and the safe band built
// on it. Shared by the path stages (the APF guide line's walls, the corridor, adaptive
// sampling), the speed stage and the evaluation, so that all read Eq. 4 the same way.

#include <algorithm>

namespace apfplan {

/// Eq. 4: e = 0.94 + (v - 40) / 200 [m], v in km/h.
inline constexpr double kEq4Offset = 0.94;      // [m]
inline constexpr double kEq4SpeedKmh = 40.0;    // [km/h]
inline constexpr double kEq4SpeedScale = 200.0; // [km/h per m]

/// Eq. 4 at an ego speed in m/s.
inline double eq4_margin(double speed_mps) {
  return kEq4Offset + (3.6 * std::max(speed_mps, 0.0) - kEq4SpeedKmh) / kEq4SpeedScale;
}

/// Eq. 4 solved for the speed (PAPER.md, end of "QP path"): the speed [m/s] at which a lateral
/// gap g [m] is the margin; 0 at and below e(0) = 0.74 m (no speed makes a smaller gap the
/// least one).
inline double eq4_speed(double gap_m) {
  return std::max(0.0, (kEq4SpeedKmh + kEq4SpeedScale * (gap_m - kEq4Offset)) / 3.6);
}

/// The safe band of lateral gaps at one speed: Eq. 4's margin below, safety.gap_max above.
/// Reading (ours): above about 100 km/h e(v) reaches gap_max; the band then keeps a width of
/// at least `min_width` by moving its upper edge, so that it never closes.
struct SafeBand {
  double lo = 0.0, hi = 0.0;  ///< [m]
  double mid() const { return 0.5 * (lo + hi); }
  bool contains(double gap) const { return gap >= lo && gap <= hi; }
};

inline SafeBand safe_band(double speed_mps, double gap_max, double min_width) {
  const double lo = eq4_margin(speed_mps);
  return {lo, std::max(gap_max, lo + min_width)};
}

}  // namespace apfplan
