#pragma once

#include <limits>
#include <vector>

#include "core/params/params.h"
#include "core/speed/speed_profile.h"
#include "core/speed/st_graph.h"

namespace apfplan {

/// For each ST boundary: does the ego pass before the obstacle (stay above the region) or
/// yield behind it (stay below)?
enum class StDecision { kYield, kOvertake };

struct SpeedStart {
  double s = 0.0;  ///< station [m]
  double v = 0.0;  ///< s_dot [m/s]
  double a = 0.0;  ///< s_ddot [m/s^2]
};

struct DpSpeedResult {
  bool ok = false;                    ///< false: no node of the first column is reachable
  SpeedProfile profile;               ///< at t = 0 and the grid's times
  std::vector<StDecision> decisions;  ///< per StGraph boundary
  double cost = 0.0;                  ///< J of the chosen chain (without any stop extension)
  int transitions_evaluated = 0;      ///< node pairs whose kinematics were tested
  int columns_reached = 0;            ///< grid columns the chain reaches by search
  /// The search did not reach the last column: the cheapest chain to the farthest column
  /// reached was extended by braking at a_min (finite differences) to v = 0, ignoring regions.
  bool extended_by_stop = false;
};

struct SpeedLimits {
  double v_ref = 9.72;    ///< V_ref of Eq. 22 (the ego's target speed) [m/s]
  double v_max = 16.7;    ///< [m/s]
  double a_max = 2.0;     ///< [m/s^2]
  double a_min = -4.0;    ///< [m/s^2]
  double jerk_max = 4.0;  ///< [m/s^3]
  /// v_max_at[k]: speed limit from the path curvature sqrt(a_lat / |kappa|) at station
  /// stations[k] (increasing); empty = no curvature limit.
  std::vector<double> stations, v_max_at;
  /// Reading 56 (dp_speed.rest_decel): where the ego comes to rest behind an obstacle that stands
  /// in its path at the horizon's end (its follow bound there) [m]; +inf: nowhere. Below it V_ref
  /// is at most the speed of a stop there at stop_decel (reference_at).
  double stop_s = std::numeric_limits<double>::infinity();
  double stop_decel = 2.0;  ///< [m/s^2]
  /// V_ref at station s: min(v_ref, sqrt(2 stop_decel (stop_s - s))), 0 at or beyond stop_s.
  double reference_at(double s) const;
  /// min(v_max, the curvature limit interpolated linearly at s, held beyond the ends).
  double limit_at(double s) const;
};

/// |kappa| at or below this [1/m] is straight: no curvature limit there.
inline constexpr double kStraightCurvature = 1e-6;

/// The limits from the speed-QP parameters (v_max, a_max, a_min, jerk_max) and the target
/// speed; with kappa[k] the path's curvature at stations[k], v_max_at[k] = sqrt(lat_acc_max /
/// |kappa[k]|) (v_max where |kappa[k]| <= kStraightCurvature). The planner's speed stage
/// builds its limits with it (SpeedStage::speed_limits).
SpeedLimits make_speed_limits(const SpeedQpParams& params, double v_ref,
                              const std::vector<double>& stations,
                              const std::vector<double>& kappa);

/// DP over the kept points of an StSamplingGrid, column by column in t (Eqs. 22-25):
///   J = w11 sum (v_i - V_ref)^2 + w12 sum a_i^2 + w13 sum j_i^2 + w14 sum_k cost_obs(k)
/// with v, a, jerk as finite differences of s (Eq. 22), transitions limited to 0 <= v <=
/// v_max and a_min <= a <= a_max, and cost_obs = +inf for d_min < 0.5 m, exp(1.5 - d_min) for
/// 0.5 <= d_min <= 1.5 m, 0 beyond (Eq. 25), d_min the distance along s to the region at that
/// time. The decisions follow from where the cheapest profile passes each region.
///
/// Details:
/// - The start (s0, v0, a0) at t = 0 supplies the points before it by constant-acceleration
///   extrapolation, s_{-k} = s0 - v0 k dt + a0 (k dt)^2 / 2, so the first column's a and
///   jerk are measured against v0 and a0.
/// - Each node keeps its cheapest predecessor only (as Apollo's DP speed optimizer does); the
///   jerk of an edge uses that predecessor's own chain, so the search is exact in (s_i,
///   s_{i-1}) and approximate in s_{i-2}.
/// - Feasible edges: s non-decreasing, a within [a_min, a_max] (1e-6 m/s^2 tolerance), v <=
///   limit_at(s) or, above the limit, braking at a_min to within one row (so a start above the
///   limit is not infeasible); standing still (ds = 0) is feasible whenever a >= a_min allows.
///   An edge may not pass through a region: at every ST-graph step from one end to the other
///   (s linear in t) it must be outside every region and stay on one side of it while the
///   region exists; at t = 0 a start inside a region is not checked. A yield-only region
///   (StBoundary::yield_only: a crossing pedestrian or cyclist) may not be passed ahead of
///   either: the edge must stay below it at every step it exists, when a comfortable stop
///   from the start (a_min after a jerk_max ramp) ends behind its lowest lower edge; when it
///   does not, it is an ordinary region (reading of issue 15's "the ego reaches the conflict
///   zone only after it has left it", as Apollo's speed decider stops for pedestrians, where
///   the ego can stop).
/// - A node inside a region, or nearer than 0.5 m to one (cost_obs = +inf), is unusable
///   whatever w14 is.
/// - Eq. 25's d_min for pedestrians and cyclists (reading, Eq. 4 read for speed): the ego's
///   footprint keeps at least e(v) from theirs, v the edge's speed: at every ST-graph step
///   of an edge after its start, v <= StGraph::speed_cap there, unless the chain is over the
///   cap where the edge starts and the edge brakes as hard as the rows allow (so a start
///   faster than a cap that has just appeared is not infeasible, and a chain below the caps
///   may not speed past one and brake later). Nearer than safety.pass_gap_min their regions
///   block as any other's do.
/// - At the last column the cheapest node is taken among those from which braking at a_min
///   (speed = the last finite difference) keeps d_min >= 0.5 m below every region above it,
///   each region's lower edge moving on at its last slope (>= 0); the cheapest node overall
///   when none can. Without this the horizon's end invites a profile that crawls up to a
///   stopped car and could not stop in the next cycle.
/// - Profile: s at t = 0 and every column; v and a by central differences of s, the start's
///   own v0 and a0 at t = 0, backward differences at the last point.
/// - Decision for a region: kOvertake when the profile is above it (s > s_hi) at every
///   ST-graph step where the region exists and the profile is outside it, and above at least
///   once; kYield otherwise (also for a region the profile never comes near).
///
/// The search keeps its node tables between calls, so a planner that reuses one object every
/// cycle allocates them once (a fresh table per cycle cost a fifth of the run time in page
/// faults). One object per thread.
class DpSpeedSearch {
 public:
  explicit DpSpeedSearch(const DpSpeedParams& params) : params_(params) {}
  DpSpeedResult search(const StSamplingGrid& grid, const StGraph& graph, const SpeedStart& start,
                       const SpeedLimits& limits);

 private:
  struct Node {
    double cost = std::numeric_limits<double>::infinity();
    int prev = -1;       // row in the previous column; -1 for the start
    double ds = 0.0;     // s - s_prev [m]
    double accel = 0.0;  // a of Eq. 22 at this node [m/s^2]
  };
  struct Frame;  // what the steps of one search share (dp_speed.cc)

  // The steps of search, in order (expand relaxes from one predecessor, for forward_pass).
  void fill_node_obstacles(const Frame& f);
  int forward_pass(const Frame& f);
  int expand(const Frame& f, int c, int prev_row, double t_p, double s_p, double ds_p, double a_p,
             double cost_p);
  int farthest_column(const Frame& f) const;
  int choose_end(const Frame& f, int last) const;
  std::vector<double> backtrack(const Frame& f, int last, int best) const;
  SpeedProfile build_profile(const Frame& f, int last, int best) const;

  DpSpeedParams params_;
  std::vector<Node> nodes_;              // column-major: [column * rows + row]
  std::vector<double> node_obstacle_;    // Eq. 25 per node, +inf for an unusable one
  std::vector<double> row_reference_;    // V_ref at every row (SpeedLimits::reference_at)
  std::vector<double> row_limit_;        // the speed limit at every row
};

}  // namespace apfplan
