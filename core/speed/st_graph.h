#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/field/potential_field.h"
#include "core/field/predicted_obstacle.h"
#include "core/field/safety_margin.h"
#include "core/field/sampling_grid.h"
#include "core/params/params.h"
#include "core/path/path_qp.h"

namespace apfplan {

/// An interval of stations [lo, hi].
struct StInterval {
  double lo = 0.0, hi = 0.0;  ///< [m]
};

/// The region one obstacle occupies on the ST graph (Section 3.4): at each time step t[k]
/// the interval [s_lo[k], s_hi[k]] of ego-centre stations along the planned path at which the
/// ego's footprint would overlap the obstacle's footprint grown by half the ego width plus
/// st.buffer (so the ego's length is in the interval: it is the set of centre stations, not
/// of path points). occupied[k] is false where the obstacle is nowhere near the path; s_lo and
/// s_hi are 0 there. The vectors hold one entry per graph step t[k] = k dt, k = 0..horizon/dt.
struct StBoundary {
  int obstacle = -1;  ///< index into the obstacle list given to build_st_graph
  std::string id;
  std::vector<double> t, s_lo, s_hi;
  std::vector<bool> occupied;
  /// A crossing pedestrian's or cyclist's region with StGraphSpec::yield_to_crossing: the
  /// speed search may only stay behind it (DpSpeedSearch).
  bool yield_only = false;
  /// The time gap behind a car the ego follows (add_follow_bounds, core/speed/follow_gap.h):
  /// empty, or per graph step the highest station the ego may have at t[k] while it stays
  /// below the region (at most s_lo[k]). The speed search and QP keep to it on the yield side.
  std::vector<double> s_follow;
  bool empty() const;  ///< occupied nowhere
  /// The region at any time tt: linear between two neighbouring steps that are both occupied,
  /// the occupied one's interval where only one of the two is (so a region is never shorter in
  /// time than the steps show), nothing where neither is or tt is outside [t[0], t.back()].
  std::optional<StInterval> interval_at(double tt) const;
};

struct StGraphSpec {
  double horizon = 8.0;                      ///< [s]
  double dt = 0.1;                           ///< [s]
  double buffer = 0.3;                       ///< [m]
  double ego_length = 4.8, ego_width = 1.9;  ///< [m]
  double path_step = 0.1;  ///< [m] spacing of the path points tested against the obstacles (st.path_step)
  /// Eq. 4 read for speed (0 for each: pedestrians and cyclists are treated like the others).
  /// A pedestrian's or cyclist's box grows by ego_width/2 + max(buffer, vru_gap_min)
  /// (safety.pass_gap_min: nearer than that the ego does not pass; it follows or yields);
  /// a crossing one's region at t also holds its conflict zone (its box grown by the ordinary
  /// ego_width/2 + buffer) over [t - crossing_time_gap, t] (safety.crossing_time_gap: the
  /// ego reaches the conflict zone only that long after it has left it, a post-encroachment
  /// time; the prediction runs backwards for the times before the cycle); and where
  /// the footprint gap g to one is below cap_gap_max the ego's speed is capped at eq4_speed(g)
  /// (StGraph::caps).
  double vru_gap_min = 0.0;        ///< [m]
  double crossing_time_gap = 0.0;  ///< [s]
  double cap_gap_max = 0.0;        ///< [m] e(v) at the highest speed the ego may reach
  /// A crossing pedestrian's or cyclist's region is yield-only (safety.yield_to_crossing).
  bool yield_to_crossing = false;
};

/// The speed cap beside one pedestrian or cyclist (Eq. 4 read for speed): at graph step k
/// and ego-centre station s = s0[k] + i ds (i < cap[k].size()) the ego's speed is at
/// most cap[k][i] = eq4_speed(g), g the least distance between the ego's footprint at s on
/// the path and the obstacle's predicted footprint at t[k] (no cap elsewhere). Reading: the
/// ego's footprint is the stadium of radius half its width around its length of the path's
/// centre line: exact beside the obstacle, half its width longer at each end, which covers the
/// rectangle's corners and is the longitudinal growth its ST region has too (the length is
/// rounded up to whole path steps: at most one step (st.path_step) more, on the safe side); and the v of e(v) is
/// the speed the profile has there, so the cap is Eq. 4's margin e(v) <= g.
struct PassingCap {
  int obstacle = -1;  ///< index into the obstacle list given to build_st_graph
  std::string id;
  double ds = 0.1;                       ///< station spacing of cap[k] [m] (the path points')
  std::vector<double> s0;                ///< per graph step
  std::vector<std::vector<double>> cap;  ///< per graph step [m/s]
  /// The cap at step k and station s; +inf where there is none.
  double at(std::size_t k, double s) const;
};

struct StGraph {
  std::vector<StBoundary> boundaries;  ///< only obstacles that touch the path in the horizon
  std::vector<PassingCap> caps;        ///< only pedestrians and cyclists that cap somewhere
  double s_start = 0.0;                ///< the path's first station
  double s_end = 0.0;                  ///< the path's last station
  double horizon = 0.0, dt = 0.0;
  /// The least cap over `caps` at graph step k (clamped to the steps) and station s; +inf
  /// where none caps.
  double speed_cap(long k, double s) const;
  /// speed_cap at the graph step nearest to time t.
  double speed_cap_at(double t, double s) const;
};


/// Projects each obstacle's constant-velocity prediction onto the path l(s). A path point
/// (s', l(s')) is hit at time t when it lies inside the obstacle's SL box grown by ego_width/2 +
/// buffer (pedestrians and cyclists: see StGraphSpec); the region is [min hit s' - L/2, max hit
/// s' + L/2] (L the ego length; the hull per obstacle and step). The path is sampled every
/// spec.path_step and the first and last hit refined by bisection to about 1e-9 m, so on a path
/// that is linear between its stations the interval edges are exact to rounding. Only hits
/// within [path start, path end] count. Caps are on the same stations.
StGraph build_st_graph(const std::vector<PredictedObstacle>& obstacles, const LateralPath& path,
                       const StGraphSpec& spec);

/// ST sampling (paper Fig. 5 e/f): a grid of times every st_sampling.dt (columns, the first at
/// dt) and stations every st_sampling.ds from the path start (rows, the first at the start)
/// up to the path end. Both modes drop points inside an ST region (s within [s_lo, s_hi] at
/// the column time, StBoundary::interval_at); adaptive mode also drops points whose
/// U_dyn(s, l(s), t) exceeds st_sampling.u_max (state kHighPotential). u is U_dyn at every
/// point (+inf inside a region). The DP's acceleration resolution is ds / dt^2: keep it at or
/// below about 1 m/s^2 (the defaults, 0.25 m and 0.5 s, give 1 m/s^2) and ds <= a_max dt^2, or
/// a profile that starts from standstill cannot move.
struct StSample {
  double t = 0.0, s = 0.0, u = 0.0;
  SampleState state = SampleState::kKept;  ///< kInObstacle: inside an ST region
};

class StSamplingGrid {
 public:
  static StSamplingGrid build(const StGraph& graph, const PotentialField& field,
                              const LateralPath& path, const StSamplingParams& params,
                              SamplingMode mode);
  /// As above, in the storage of `reuse` (a grid of an earlier cycle, whose contents are
  /// discarded), so that a planner does not allocate the grid anew every cycle.
  static StSamplingGrid build(const StGraph& graph, const PotentialField& field,
                              const LateralPath& path, const StSamplingParams& params,
                              SamplingMode mode, StSamplingGrid reuse);
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& stations() const { return stations_; }
  const StSample& at(int column, int row) const {
    return samples_[static_cast<std::size_t>(column) * stations_.size() +
                    static_cast<std::size_t>(row)];
  }
  const std::vector<StSample>& samples() const { return samples_; }
  const std::vector<int>& kept(int column) const { return kept_[static_cast<std::size_t>(column)]; }
  int total_count() const { return static_cast<int>(samples_.size()); }
  int kept_count() const { return kept_count_; }

 private:
  std::vector<double> times_, stations_;
  std::vector<StSample> samples_;
  std::vector<std::vector<int>> kept_;
  int kept_count_ = 0;
};

}  // namespace apfplan
