#pragma once

// The improved-APF guide point beside an obstacle being passed (issue 14; reading, PAPER.md
// "QP path"): the minimum over l of
//   U(l) = 1/2 k_att (l - l_att)^2 + sum over the passed obstacles of U_low + U_up,
//   U_low = 1/2 k_band max(0, k_Mi / delta - 1/d0)^2,  delta = g(l) - e(v)      (Eq. 7's form)
//   U_up  = 1/2 eta_band / (g_max - g(l))^2                                      (Eq. 9's form)
// with g(l) the lateral gap between the ego footprint at l and the obstacle, e(v) Eq. 4's
// margin and g_max the band's upper end (safety.gap_max). Both walls are singular at the band's
// edges, so the minimum lies strictly inside the band for any k_att, l_att and mass; the
// equivalent mass k_Mi (Eqs. 6-7) sets where inside it settles (heavier: further); the
// attraction only nudges it (by |U_att'| / U'', which stiff walls keep to centimetres).

#include "core/field/safety_margin.h"

namespace apfplan {

/// One passed obstacle at a station: the lateral extent of its footprint on the ego's side.
struct BandWall {
  /// +1: the ego passes on the obstacle's left (l > edge); -1: on its right (l < edge).
  int side = 0;
  double edge = 0.0;  ///< the obstacle's l_max for side +1, its l_min for side -1 [m]
  double k_mi = 1.0;  ///< equivalent mass factor k_Mi of Eqs. 6-7 (dimensionless)
};

struct BandPotential {
  double k_att = 10.0;          ///< [1/m^2] attraction to l_att
  double k_band = 10.0;         ///< [m^2] gain of the lower wall
  double eta_band = 10.0;       ///< [m^2] gain of the upper wall
  double d0 = 40.0;             ///< [m] Eq. 7's influence distance (its 1/d0 term)
  SafeBand band;                ///< gaps [e(v), g_max]
  double ego_half_width = 0.95; ///< [m]
};

struct BandPoint {
  double l = 0.0;
  /// The band fits inside [l_min, l_max] (and, with obstacles on both sides, both bands
  /// overlap): l is the potential's minimum. Otherwise l is the corridor point nearest the
  /// band's middle (one obstacle) or halfway between the two obstacles (two).
  bool in_band = false;
};

/// The guide point at one station. `right` is the obstacle passed on the ego's right (side
/// +1), `left` the one passed on its left (side -1); either may be null, not both. The
/// minimum is found by a safeguarded Newton iteration on U' (U is convex: each term is) inside
/// the bracket the walls and the corridor [l_min, l_max] give.
BandPoint band_guide_point(const BandPotential& p, const BandWall* right, const BandWall* left,
                           double l_att, double l_min, double l_max);

/// The lateral gap between an ego centred at l and the wall's obstacle [m].
inline double band_gap(const BandWall& w, double l, double ego_half_width) {
  return w.side * (l - w.edge) - ego_half_width;
}

}  // namespace apfplan
