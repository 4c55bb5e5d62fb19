#pragma once

#include <limits>
#include <vector>

#include "core/field/potential_field.h"
#include "core/field/safety_margin.h"
#include "core/field/sampling_grid.h"
#include "core/path/dp_path.h"
#include "core/params/params.h"

namespace apfplan {

/// The convex corridor the DP path opens (Section 3.2): at each QP station the free lateral
/// interval [l_min, l_max] for the ego centre that contains the DP path.
struct Corridor {
  std::vector<double> s, l_min, l_max;
  /// Index of the first station where no interval is left (an obstacle blocks the road);
  /// the corridor stops before it. -1 when the corridor spans the whole horizon.
  int blocked_at = -1;
  /// Per obstacle (in field order): +1 passed on its left, -1 on its right, 0 not in the way.
  std::vector<int> side;
  /// Per station: the obstacle being passed on the ego's right (its footprint's l_max is the
  /// `edge`) and on its left (l_min), or obstacle -1: the nearest on each side among those in
  /// the way (CorridorSpec::band), within band_lead of overlapping the ego along s.
  struct Passed {
    int obstacle = -1;
    double edge = 0.0;      ///< [m]
    double distance = 0.0;  ///< along s between the footprints, 0 where they overlap [m]
  };
  std::vector<Passed> passed_right, passed_left;

  int size() const { return static_cast<int>(s.size()); }
};

struct CorridorSpec {
  std::vector<double> stations;  ///< QP stations, increasing; stations[0] is the start
  double ego_length = 4.8;       ///< [m]
  double ego_width = 1.9;        ///< [m]
  /// The reference line's curvature at each station (empty: straight) [1/m]. On a curve the
  /// ego's outer corners reach beyond its outer side (outer_overhang).
  std::vector<double> kappa;
  double buffer = 0.2;           ///< [m] beyond the ego footprint
  /// Lane boundaries from the right road edge to the left one, increasing (at least the two
  /// edges). The corridor spans the lanes the DP path's footprint occupies.
  std::vector<double> lane_edges;
  /// A lane the DP path occupies at some station is open within this distance of it [m]
  /// (at least the ego length), so the QP may start and end a lane change before and after
  /// the coarse DP edge that makes it.
  double lane_window = 4.8;
  TimeMapping time;
  /// The safe band of lateral gaps (Eq. 4's margin to safety.gap_max). An obstacle is in the
  /// way when an ego at the ego-lane centre would pass it closer than band.hi; beside one (and
  /// band_lead before and after), the corridor's lane band widens, as far as the road goes,
  /// to admit every gap of the band on the side the DP chose. band.hi <= 0: no widening.
  SafeBand band;
  double band_lead = 5.0;  ///< [m]
  /// The lane the planner keeps holds this l: the reference line's (0) unless it changes to
  /// the goal's lane (LaneKeeper). The corridor always spans that lane ("the ego lane").
  double home_l = 0.0;  ///< [m]
  /// While a lane change leaves a lane: an l inside it (NaN: none). That lane is open only at
  /// the stations where the DP footprint touches it, not within lane_window after: else the
  /// corridor would span both lanes far ahead, and its midline (the traditional guide line)
  /// would hold the ego on the lane line.
  double leaving_l = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  /// ... and that lane stays open up to this far ahead of the start, where the path can have
  /// left it (the planner's reach at the path QP's l''' bound) [m].
  double leaving_open = 0.0;
  /// A goal area to pass through: at the stations [s_lo, s_hi] where the DP path is inside
  /// [l_lo, l_hi], the ego centre's room is [room_lo, room_hi] (every guide line then passes
  /// through the area); when it is at any of them, the room eases in linearly over `taper`
  /// before s_lo (from the start, when that is nearer), so that the path bends into a short
  /// area gently instead of at a notch. Empty (s_lo > s_hi) by default.
  struct GoalGate {
    double s_lo = 0.0, s_hi = -1.0, l_lo = 0.0, l_hi = 0.0, room_lo = 0.0, room_hi = 0.0;  ///< [m]
    double taper = 0.0;  ///< [m]
  } goal;
};

/// Builds the corridor around the DP path. The ego footprint is its rectangle at the road's
/// heading (issue 14: the coarse DP path's heading, steeper than the QP's path will be,
/// shut the band out beside obstacles). The lateral room at a station is the lanes the
/// ego lane plus the lanes the DP path's footprint occupies within lane_window of it
/// (reading: the DP path "opens" the corridor: it is the ego lane where the DP path keeps to
/// it, the ego lane and the borrowed one where it borrows, as Apollo's lane-borrow path bounds
/// are; the whole road would put the corridor midline on the lane line of a free two-lane
/// road), shrunk by half_l; each
/// obstacle that overlaps along s (moving ones at the time the ego gets there) cuts the band
/// at its lateral extent grown by half_l + buffer, on the side the DP path passes it (one
/// decision per obstacle, from the DP path where they overlap most, so the corridor never
/// flips sides). A moving obstacle that would leave no room is left to the speed planner.
Corridor build_corridor(const PotentialField& field, const DpPath& dp, const CorridorSpec& spec);

/// How far the outer corners of the ego's rectangle (half length `half_len`), straight along a
/// road of curvature `kappa` (> 0: turning left), reach beyond the outer side of its rectangle
/// when that side is at lateral offset `edge_l` (the outer band edge: the lower one turning
/// left, the upper one turning right) [m]: R - sqrt(R^2 - a^2), R the edge's radius about the
/// centre of curvature (the osculating circle's). 0 on a straight road; infinite when R <= a.
double outer_overhang(double kappa, double edge_l, double half_len);

}  // namespace apfplan
