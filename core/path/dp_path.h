#pragma once

#include <limits>
#include <vector>

#include "core/field/sampling_grid.h"
#include "core/geometry/polynomial.h"
#include "core/params/params.h"

namespace apfplan {

/// The start of a path: station and lateral state (l, l', l'').
struct PathStart {
  double s = 0.0;
  double l = 0.0;
  double dl = 0.0;
  double ddl = 0.0;
};

/// The lateral offset J_ref pulls towards along s: `l` up to s_goal - ramp, `l_goal` from
/// s_goal on, linear between; over [s_weight, s_goal_end] (a goal area in the kept lane; one
/// around the ego from a ramp ahead of it) J_ref weighs goal_weight times as much, so the path
/// passes through the area where it can. By default 0 everywhere at weight 1: the reference
/// line.
struct LateralRef {
  double l = 0.0;  ///< [m]
  double s_goal = std::numeric_limits<double>::infinity();  ///< [m]
  double s_weight = std::numeric_limits<double>::infinity();    ///< [m]
  double s_goal_end = -std::numeric_limits<double>::infinity();  ///< [m]
  double l_goal = 0.0;  ///< [m]
  double ramp = 0.0;    ///< [m]
  double goal_weight = 1.0;
  double at(double s) const {
    if (s >= s_goal) return l_goal;
    if (s <= s_goal - ramp) return l;
    return l + (l_goal - l) * (s - (s_goal - ramp)) / ramp;
  }
  double weight(double s) const { return s >= s_weight && s <= s_goal_end ? goal_weight : 1.0; }
};

/// The coarse DP path: one knot per grid station joined by quintic polynomials in s
/// (Section 3.2); beyond the last knot it continues straight at the last l.
struct DpPath {
  std::vector<double> knot_s, knot_l;   ///< the start, then one knot per station
  std::vector<int> knot_lateral;        ///< grid lateral index of each knot after the start
  std::vector<QuinticPolynomial> edges; ///< edges[i] joins knot i and knot i + 1
  double cost = 0.0;                    ///< J_dp of the path (Eq. 14)

  bool empty() const { return edges.empty(); }
  double end_s() const { return knot_s.empty() ? 0.0 : knot_s.back(); }
  /// l and its derivatives (order 0..3) in s at station s.
  double eval(double s, int order = 0) const;
};

enum class DpPathStatus { kOk, kNoPath };

struct DpPathResult {
  DpPathStatus status = DpPathStatus::kNoPath;
  DpPath path;
  int edges_evaluated = 0;  ///< quintic edges the search considered
  /// ... of which were costed to their end without leaving the band or hitting an obstacle (an
  /// edge is cut as soon as its cost so far cannot beat the best one to its end point)
  int edges_feasible = 0;
};

/// Forward DP over the kept points of a SamplingGrid (Eqs. 14-17): quintic edges from the
/// start state to every kept point of the first station, then between kept points of
/// consecutive stations (l' = l'' = 0 at the grid points), each costed on points every
/// dp_path.eval_ds along it:
///   J = w1 sum f'^2 + w2 sum f''^2 + w3 sum f'''^2            (J_smooth, Eq. 15)
///     + sum g,  g = w4 / d  for d <= d_safe, else 0           (J_safe, Eq. 16; reading: w4/d)
///     + w5 sum (f - l_ref(s))^2                                (J_ref, Eq. 17)
/// with d the distance to the nearest obstacle footprint grown by half the ego width (the
/// field's d), moving obstacles placed at the time the ego reaches that s at its current
/// speed. An edge with a point outside the band, or at which the ego's rectangle (ego_length
/// x the field's ego width, centred on the point, heading atan l' of the edge relative to the
/// road, in the SL plane) touches an obstacle footprint, is infeasible and never taken;
/// a pedestrian's or cyclist's footprint (not a crossing one's) counts grown by vru_gap_min
/// (safety.pass_gap_min: the speed planner does not pass them nearer) where a path can keep
/// it: when no path keeping it reaches the last station, the search without it is taken if
/// it goes farther (the speed planner then follows, yields or slows beside them). The
/// cheapest path to the last station that has a reachable point wins. l_ref is the lateral
/// offset J_ref pulls towards: 0 (the reference line) unless the planner keeps another lane
/// (a lane change to the goal's lane, LaneKeeper: that lane's centre) or nears a goal area
/// narrower than its lane (LateralRef).
class DpPathSearch {
 public:
  DpPathSearch(const DpPathParams& params, double ego_length, double vru_gap_min = 0.0,
               LateralRef l_ref = {})
      : params_(params), ego_length_(ego_length), vru_gap_min_(vru_gap_min), l_ref_(l_ref) {}
  DpPathResult search(const PotentialField& field, const SamplingGrid& grid,
                      const PathStart& start) const;

 private:
  DpPathResult search(const PotentialField& field, const SamplingGrid& grid,
                      const PathStart& start, double vru_gap_min) const;
  DpPathParams params_;
  double ego_length_;   ///< [m]
  double vru_gap_min_;  ///< [m]
  LateralRef l_ref_;
};

}  // namespace apfplan
