#pragma once

// Eq. 4 (PAPER.md "Safe lateral gap"), both ways: the regulatory least lateral gap at a speed,
// and the speed at which a gap is the least one (PAPER.md, end of "QP path").

namespace apfplan {

inline constexpr double kEq4GapAt40Kmh = 0.94;  ///< [m] Eq. 4's e at 40 km/h
inline constexpr double kEq4KmhPerM = 200.0;    ///< [km/h per m] Eq. 4's slope, inverted
inline constexpr double kKmhPerMps = 3.6;

/// e(v) = 0.94 + (v_kmh - 40) / 200 m with v_kmh = 3.6 v (v in m/s): 0.74 m at v = 0,
/// 0.915 m at 35 km/h.
double eq4_gap(double v_mps);

/// Eq. 4 solved for v: v_kmh = 40 + 200 (g - 0.94), in m/s; 0 at and below e(0) = 0.74 m
/// (no speed makes a smaller gap the least one).
double eq4_speed(double gap_m);

}  // namespace apfplan
