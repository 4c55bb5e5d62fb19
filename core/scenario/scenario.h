#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/geometry/reference_line.h"
#include "core/params/params.h"

namespace apfplan {

/// The lane edges at one station of a road whose lanes vary in width (`road.lane_edges`):
/// the road's right edge, the lane lines and its left edge, increasing in l [m]
/// (lanes_right + lanes_left + 2 values; the reference line lies inside the ego lane).
struct LaneEdgeSample {
  double s = 0.0;         ///< [m]
  std::vector<double> l;  ///< [m]
};

/// A speed limit from station s on (`road.speed_limits`).
struct SpeedLimitSample {
  double s = 0.0;  ///< [m]
  double v = 0.0;  ///< [m/s]
};

/// The road of a scenario (DESIGN.md "Scenario format"): the ego-lane centre line as arcs and
/// clothoids from an origin, or as points smoothed into a line (`reference_points`,
/// core/scenario/point_road.h), and the lanes beside it, of one width or with edges given
/// along s. SI units throughout.
struct RoadSpec {
  Pose2 origin;
  std::vector<RoadSegmentSpec> segments;                ///< empty for a point road
  std::vector<std::array<double, 2>> reference_points;  ///< empty for a segment road
  /// How far the smoothed line may leave reference_points, per axis (`road.reference_tolerance`,
  /// default kPointRoadMaxDeviation of core/scenario/point_road.h) [m].
  double reference_tolerance = 0.02;
  /// The one lane width; with lane_edges, the narrowest lane anywhere on the road.
  double lane_width = 3.75;  ///< [m]
  int lanes_left = 1;        ///< lanes left of the ego lane
  int lanes_right = 0;       ///< lanes right of the ego lane
  /// Empty: every lane lane_width wide. Else the edges at increasing s, linear in between and
  /// held beyond the first and last sample. A lane may have no width somewhere (it begins or
  /// ends along the road: two edges coincide); the reference line's lane is wider than the ego
  /// everywhere.
  std::vector<LaneEdgeSample> lane_edges;
  /// The outermost lanes on each side that are driven the other way (oncoming lanes).
  int oncoming_left = 0, oncoming_right = 0;
  /// The road's speed limit from each sample's station on (the first one's before it); empty:
  /// none given (the planner's speed_qp.v_max stands for it).
  std::vector<SpeedLimitSample> speed_limits;
  /// The road ends where its reference line does (`ends`; an imported CommonRoad map, whose
  /// line runs to its last lanelet): nothing beyond is drivable. False: the line's straight
  /// extensions carry its last edges on (a written road).
  bool ends = false;

  bool varying_width() const { return !lane_edges.empty(); }
  /// Drivable band in l: [-lane_width (0.5 + lanes_right), lane_width (0.5 + lanes_left)];
  /// with lane_edges, the outermost edges anywhere on the road.
  double l_lb() const;
  double l_ub() const;
  /// Lane lines (not the edges) in l, right to left; with lane_edges, those at s = 0.
  std::vector<double> lane_lines() const;
  /// Road edges and lane lines at station s, increasing (l_lb, lane_lines, l_ub without
  /// lane_edges).
  std::vector<double> edges_at(double s) const;
  /// Whether the l extent [lo, hi] at station s is on the road and within one lane (edges_at,
  /// to within 1e-9 m).
  bool inside_one_lane(double s, double lo, double hi) const;
  /// What the planner uses over its horizon [s0, s1] (one set per cycle): without lane_edges
  /// exactly edges_at(s); with them, the road edges at their narrowest over [s0, s1] and each
  /// lane line at its mean there (sampled every metre or finer), every lane kept >= 0.5 m.
  /// Design note: the narrowest band keeps the cycle's path inside the road wherever the
  /// horizon reaches; a lane line's mean keeps the lane centres (U_b's wells) where the lane
  /// mostly is, instead of on one end of a widening lane.
  std::vector<double> edges_over(double s0, double s1) const;
  /// The band the planner may use over [s0, s1], as edges_over, without the oncoming lanes
  /// (unless use_oncoming) and without the outer lanes (from the outside in, never the
  /// reference line's) narrower than min_lane somewhere there: a lane that begins or ends
  /// within the horizon is a road edge until it is a lane over all of it.
  std::vector<double> planning_edges(double s0, double s1, double min_lane, bool use_oncoming) const;
  /// The speed limit at s [m/s], `fallback` where the road gives none.
  double speed_limit_at(double s, double fallback) const;
  /// The highest speed limit anywhere [m/s], `fallback` where the road gives none.
  double speed_limit_max(double fallback) const;
};

/// The ego vehicle at t = 0: footprint centre in the Frenet frame, heading relative to the road.
/// In the file, heading and accel are optional (default 0); the others are required.
struct EgoSpec {
  double s = 0.0, l = 0.0;  ///< [m]
  double heading = 0.0;     ///< relative to the road tangent [rad]
  double speed = 0.0;       ///< [m/s]
  double accel = 0.0;       ///< [m/s^2]
  double length = 4.8, width = 1.9;  ///< [m]
  double mass = 1500.0;              ///< [kg]
  double target_speed = 0.0;         ///< V_ref of the speed planner [m/s]
};

enum class ObstacleKind { kVehicle, kTruck, kBicycle, kPedestrian, kBarrier };
enum class MotionKind { kStatic, kLaneFollow, kConstantVelocity, kWaypoints, kTrajectory };

std::string_view to_string(ObstacleKind kind);
std::string_view to_string(MotionKind motion);
/// Pedestrians and cyclists: the road users whose lateral gap Eq. 4 protects.
bool is_vulnerable(ObstacleKind kind);

/// A waypoint of `waypoints` motion: at time t after start_time the obstacle is at (s, l).
struct Waypoint {
  double t = 0.0, s = 0.0, l = 0.0;
};

/// A recorded state of `trajectory` motion, in the plane.
struct TrajectoryState {
  double t = 0.0;        ///< [s]
  double x = 0.0, y = 0.0;  ///< footprint centre [m]
  double heading = 0.0;  ///< [rad]
  double speed = 0.0;    ///< [m/s]
};

/// An obstacle at t = 0 and how it moves (DESIGN.md): `static`; `lane_follow` keeps l and
/// moves along s with speed and accel, never backwards; `constant_velocity` moves on a
/// straight Cartesian line along its initial heading (speed + accel t, stopping at 0);
/// `waypoints` goes linearly from (s, l) through the waypoints. Until start_time it stands.
/// `trajectory` replays recorded Cartesian states (a CommonRoad or NGSIM track, as nuPlan's
/// open-loop agents): linear in position and speed between states, the heading along the
/// shorter turn; s, l and
/// heading are then those of the first state (for the loader's checks and the tables), and
/// the file gives `trajectory` instead of s, l, heading, speed, accel and start_time. A
/// recorded obstacle exists only from its first state to its last (exists_at). The planner sees
/// its current state and, with planner.known_tracks (the default), predicts it along this track
/// (core/field/known_track.h, reading 52); otherwise at constant velocity.
/// In the file: id, kind, length, width, mass, s, l and motion are required; speed is required
/// for lane_follow and constant_velocity (it is what moves them) and defaults to 0 otherwise;
/// heading, accel and start_time default to 0; a static obstacle must have speed and accel 0;
/// `waypoints` is required for motion waypoints and rejected for the others. Ids are 1-64
/// characters of [A-Za-z0-9_.-], unique within the scenario.
struct ObstacleSpec {
  std::string id;
  ObstacleKind kind = ObstacleKind::kVehicle;
  double length = 0.0, width = 0.0;  ///< [m]
  double mass = 0.0;                 ///< [kg]
  double s = 0.0, l = 0.0;           ///< footprint centre [m]
  double heading = 0.0;              ///< relative to the road tangent at s [rad]
  double speed = 0.0;                ///< [m/s]
  double accel = 0.0;                ///< [m/s^2]
  MotionKind motion = MotionKind::kStatic;
  double start_time = 0.0;           ///< [s]
  std::vector<Waypoint> waypoints;   ///< kWaypoints only; times strictly increasing, > 0
  std::vector<TrajectoryState> trajectory;  ///< kTrajectory only; times >= 0, increasing

  /// Whether the obstacle exists at time t: a recorded track (`trajectory`) only from its first
  /// state to its last (CommonRoad: from its initial time step to its last state; before and
  /// after it is in no footprint, field, ST graph, contact check or metric); every other
  /// motion throughout.
  bool exists_at(double t) const;
};

/// One region of a goal: a polygon (>= 3 points) or a circle (radius > 0).
struct GoalArea {
  std::string name;  ///< e.g. "lanelet 31"
  std::vector<std::array<double, 2>> polygon;
  double cx = 0.0, cy = 0.0, radius = 0.0;
  bool contains(double x, double y) const;
};

/// CommonRoad's goal of a planning problem (`goal`): reached at a step whose time lies in
/// [t_from, t_to] with the ego centre in one of the areas (any position when there is none)
/// and, where given, the speed and heading in their intervals.
struct GoalSpec {
  double t_from = 0.0, t_to = 0.0;  ///< [s]
  std::vector<GoalArea> areas;
  std::optional<std::array<double, 2>> speed;    ///< [m/s]
  std::optional<std::array<double, 2>> heading;  ///< [rad]
};

/// A lanelet of the CommonRoad map the scenario came from (drawn by the XY figure).
struct LaneletShape {
  std::string id;
  std::vector<std::array<double, 2>> left, right;
  bool route = false;      ///< on the ego's route (the way to the goal's lanelets)
  bool reference = false;  ///< the reference line runs along it (in spine order)
};

/// Where a scenario imported from CommonRoad came from (`commonroad`): what its solution file
/// names, and the map for the figures.
struct CommonRoadSource {
  std::string benchmark_id;      ///< the scenario id, e.g. USA_US101-3_3_T-1
  std::string version;           ///< commonRoadVersion, e.g. 2018b
  std::string planning_problem;  ///< the planning problem's id
  int initial_time_step = 0;     ///< time step of the ego's initial state
  std::vector<LaneletShape> lanelets;
};

/// A validated scenario: everything a run needs, with the parameters resolved (registry
/// defaults, then the scenario's `simulation` and `planner` blocks).
struct Scenario {
  std::string name;
  std::string description;
  RoadSpec road;
  ReferenceLine reference_line;  ///< built from road
  EgoSpec ego;
  std::vector<ObstacleSpec> obstacles;
  Params params;
  std::optional<GoalSpec> goal;
  std::optional<CommonRoadSource> commonroad;

  std::string source_path;  ///< as given to the loader
  std::string sha256;       ///< of the file's bytes
};

/// Scenario files larger than this are rejected before parsing.
inline constexpr std::size_t kMaxScenarioBytes = 4u << 20;

/// Reads, parses and validates an `apfplan.scenario/1` file. Every error is one line:
/// "PATH: JSON_POINTER: what was wrong, what was expected (got ...)", the pointer RFC 6901 with
/// "/" for the whole document; no exception escapes. Besides the ranges of DESIGN.md: no
/// unknown or duplicate keys at any level, at most 64 levels of nesting, the segment lengths
/// add up to at most 100 km, and check_params holds after the overrides.
Result<Scenario> load_scenario(const std::filesystem::path& path);

/// As load_scenario, from text; `source` names it in errors and becomes source_path, and
/// sha256 is that of `text`.
Result<Scenario> parse_scenario(std::string_view text, std::string_view source);

}  // namespace apfplan
