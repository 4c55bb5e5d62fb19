#pragma once

#include <limits>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/speed/dp_speed.h"
#include "core/speed/st_graph.h"

namespace apfplan {

/// Following a car at a time gap (issue 26; Apollo's follow decision, whose follow distance
/// is the leader's speed times a time buffer).
struct FollowSpec {
  double time_gap = 0.0;  ///< T [s] (st.follow_time_gap); 0: no follow bounds
  /// The comfortable braking the ego may be asked for when it is nearer than the gap
  /// (a cut-in): a_comfort < 0 [m/s^2] after a ramp at jerk_max [m/s^3].
  double a_comfort = -2.0;
  double jerk_max = 4.0;
  /// The car behind the ego in its lane (recorded traffic does not react): the lowest
  /// ego-centre station clear of it at t = 0 and its speed. The ego is asked for no more than
  /// the middle of the space between it and the leader's region.
  double rear_s = -std::numeric_limits<double>::infinity();  ///< [m]
  double rear_v = 0.0;                                       ///< [m/s]
};

/// Sets StBoundary::s_follow for the region of every obstacle that moves along the road
/// (s_dot > 0; obstacles[b.obstacle] is the boundary's obstacle): at graph step k
///   s_follow[k] = min(s_lo[k], max(s_lo[k] - T s_dot, s_comfort(t[k])))
/// with s_comfort the stop from `start` at a_comfort after a jerk_max ramp (stop_profile).
/// So the ego stays the leader's time-gap distance T s_dot behind the region's lower edge
/// (which already lies half the ego width plus st.buffer short of contact), and where it is
/// nearer than that it is asked for a comfortable stop at most, never for more braking than
/// that: the bound is never below the comfortable stop, so it cannot make the speed problem
/// infeasible that the region alone leaves feasible. Reading: the gap uses the leader's speed
/// (Apollo), not the ego's as IDM's desired gap s0 + v T does, so that it is linear in the
/// ego's station and the QP stays a QP; when following, the two speeds are the same.
/// Obstacles that stand or move against the ego's direction get no follow bound.
void add_follow_bounds(StGraph& graph, const std::vector<PredictedObstacle>& obstacles,
                       const SpeedStart& start, const FollowSpec& spec);

}  // namespace apfplan
