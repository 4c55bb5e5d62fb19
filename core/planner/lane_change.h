#pragma once

// The lane the planner keeps, and its changes to the goal's lane (issue 26): which lane the
// path stages' J_ref (Eq. 17) and corridor take as the ego lane, and when that lane moves to
// the next one towards the goal. Plain data in and out; the state is one run's.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/path/path_qp.h"

namespace apfplan {

/// What a gap in another lane must leave (planner.lane_change_*; reading: the time gap of
/// IDM's desired gap s0 + v T, plus the difference of two comfortable stops, so that the
/// follower stops comfortably behind the leader whichever brakes).
struct GapSpec {
  double ego_length = 4.5, ego_width = 1.8;  ///< [m]
  double time_gap = 1.0;  ///< T [s]
  double gap_min = 2.0;   ///< s0 [m]
  double decel = 4.0;     ///< the comfortable deceleration, > 0 [m/s^2]
  /// Eq. 4's margin at the ego's speed: the least lateral gap to a car beside the target lane
  /// that overlaps the ego along s [m].
  double lateral_min = 0.74;
};

/// The least gap (bumper to bumper) a follower at v_follower keeps to a leader at v_leader:
/// s0 + v_follower T + max(0, v_follower^2 - v_leader^2) / (2 decel) [m].
double required_gap(double v_follower, double v_leader, const GapSpec& spec);

/// The gap check of one lane [lo, hi] for an ego at station s, speed v, centred in that lane.
struct GapCheck {
  bool accepted = true;
  std::string blocker;  ///< id of the first obstacle that refuses it (empty when accepted)
  double ahead = 0.0, behind = 0.0;  ///< the nearest gaps in the lane [m] (inf: none)
};

/// Every vehicle in the lane (lateral extent overlapping it by more than kLaneOverlap) ahead of
/// the ego must leave required_gap(v, its s_dot), every one behind required_gap(its s_dot, v),
/// and none may overlap the ego along s; a vehicle beside the lane that overlaps the ego along
/// s must leave lateral_min to an ego at the lane's centre. Pedestrians and cyclists are left
/// to the speed planner; a vehicle moving across (PredictedObstacle::crossing: a recorded car's
/// heading noise makes one of many at speed) counts.
GapCheck check_gap(const std::vector<PredictedObstacle>& obstacles, double s, double v,
                   double lane_lo, double lane_hi, const GapSpec& spec);

/// A vehicle counts as in a lane when its lateral extent overlaps the lane by more than this.
inline constexpr double kLaneOverlap = 0.3;  // [m]

/// Index of the lane of `edges` (increasing: road edge, lane lines, road edge) holding l;
/// -1 off the road.
int lane_of(const std::vector<double>& edges, double l);

/// One cycle's lane decision.
struct LaneDecision {
  /// The l that J_ref pulls towards and whose lane the corridor keeps: 0 (the reference line)
  /// while the kept lane is the reference line's, else the kept lane's centre [m].
  double l_ref = 0.0;
  bool changing = false;  ///< a lane change is under way
  /// While changing: the centre of the lane being left (NaN otherwise) [m].
  double leaving_l = std::numeric_limits<double>::quiet_NaN();
  double started_s = 0.0;  ///< while changing: the station where it started [m]
  bool started = false;   ///< ... begun this cycle
  bool aborted = false;   ///< a lane change was given up this cycle (back to the lane it left)
};

/// Keeps a lane from cycle to cycle. The kept lane is the reference line's at first. While
/// the goal's lanes (goal_l: an l of each) do not include it, the next lane towards the
/// nearest of them becomes the kept one when check_gap accepts it (a lane change starts);
/// while the ego's centre is still in the lane it left, a check that refuses the new lane at
/// half the time gap and gap_min (hysteresis) gives it up (aborted). The change is done once
/// the ego's footprint (spec.ego_width) is inside the new lane.
class LaneKeeper {
 public:
  LaneDecision update(const std::vector<double>& edges, double s, double l, double v,
                      const std::vector<double>& goal_l,
                      const std::vector<PredictedObstacle>& obstacles, const GapSpec& spec);

 private:
  std::optional<double> kept_;  ///< an l inside the kept lane (none: the reference line's)
  std::optional<double> from_;  ///< while changing: an l inside the lane left
  double started_s_ = 0.0;      ///< where the change under way started [m]
};

}  // namespace apfplan
