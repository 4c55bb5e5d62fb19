#pragma once
// A stop inside one lane (issue 26): when a cycle's speed profile comes to rest with the ego's
// footprint across a lane line (an overtake or lane change under way meets a crossing
// pedestrian or a car ahead that stops), the planner plans the path once more with the
// corridor held inside the lane that holds the ego's centre at the stop, and takes that plan
// when its path is the QP's, its speed profile is found and it stops inside one lane.
#include <optional>
#include <vector>

#include "core/path/corridor.h"
#include "core/path/path_qp.h"
#include "core/speed/speed_profile.h"

namespace apfplan {

/// Below this speed [m/s] a profile's end is at rest.
inline constexpr double kStopSettleSpeed = 0.05;

/// The station where `profile` comes to rest and stays (its first point from which v stays
/// below kStopSettleSpeed to the end); none when it ends moving.
std::optional<double> rest_station(const SpeedProfile& profile);

/// Whether the ego's footprint (its rectangle at the path's heading atan l', the road's
/// curvature neglected) with its centre on `path` at station s crosses a lane line of
/// `lane_edges` (road edges and lane lines, increasing; a road edge is not a lane line): some
/// lane line lies more than `spare` [m] inside its lateral extent on both sides.
bool footprint_across_line(const LateralPath& path, double s, const std::vector<double>& lane_edges,
                           double ego_length, double ego_width, double spare);

/// Whether `profile` comes to rest (rest_station) with the footprint on `path` across a lane
/// line (footprint_across_line, with 1 cm to spare).
bool rests_across_line(const SpeedProfile& profile, const LateralPath& path,
                       const std::vector<double>& lane_edges, double ego_length, double ego_width);

/// Whether the ego at station s on `path` with speed v stands (below kStopSettleSpeed) with
/// its footprint across a lane line (footprint_across_line, with 1 cm to spare).
bool stands_across_line(const LateralPath& path, double s, double v,
                        const std::vector<double>& lane_edges, double ego_length, double ego_width);

struct StopSettleInput {
  double s = 0.0, l = 0.0;  ///< the cycle's start [m]
  const SpeedProfile* profile = nullptr;
  const LateralPath* path = nullptr;  ///< the path the profile runs along
  std::vector<double> lane_edges;     ///< this cycle's road edges and lane lines, increasing
  double ego_length = 0.0, ego_width = 0.0;
  double dddl_max = 0.0;  ///< the path QP's |l'''| bound this cycle [1/m^2]
};

/// The corridor gate that holds the ego inside the lane of its centre at the stop: the
/// stations from half the ego length before the stop on, the room its centre has there (the
/// lane less half the ego width and kStopSettleSpare on each side), eased in from the start.
/// None when the profile does not come to rest, when it rests inside one lane, or when the
/// path QP's |l'''| bound cannot bring the ego into that room before the gate.
std::optional<CorridorSpec::GoalGate> stop_gate(const StopSettleInput& in);

/// The room's spare to each lane line, for the heading the path has at a stop [m].
inline constexpr double kStopSettleSpare = 0.1;

}  // namespace apfplan
