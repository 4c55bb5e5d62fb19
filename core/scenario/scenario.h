#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/geometry/reference_line.h"
#include "core/params/params.h"

namespace apfplan {

/// The road of a scenario (DESIGN.md "Scenario format"): the ego-lane centre line as arcs and
/// clothoids, and the lanes beside it. SI units throughout.
struct RoadSpec {
  Pose2 origin;
  std::vector<RoadSegmentSpec> segments;
  double lane_width = 3.75;  ///< [m]
  int lanes_left = 1;        ///< lanes left of the ego lane
  int lanes_right = 0;       ///< lanes right of the ego lane

  /// Drivable band in l: [-lane_width (0.5 + lanes_right), lane_width (0.5 + lanes_left)].
  double l_lb() const { return -lane_width * (0.5 + lanes_right); }
  double l_ub() const { return lane_width * (0.5 + lanes_left); }
  /// Lane lines (not the edges) in l, right to left.
  std::vector<double> lane_lines() const;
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
enum class MotionKind { kStatic, kLaneFollow, kConstantVelocity, kWaypoints };

std::string_view to_string(ObstacleKind kind);
std::string_view to_string(MotionKind motion);
/// Pedestrians and cyclists: the road users whose lateral gap Eq. 4 protects.
bool is_vulnerable(ObstacleKind kind);

/// A waypoint of `waypoints` motion: at time t after start_time the obstacle is at (s, l).
struct Waypoint {
  double t = 0.0, s = 0.0, l = 0.0;
};

/// An obstacle at t = 0 and how it moves (DESIGN.md): `static`; `lane_follow` keeps l and
/// moves along s with speed and accel, never backwards; `constant_velocity` moves on a
/// straight Cartesian line along its initial heading (speed + accel t, stopping at 0);
/// `waypoints` goes linearly from (s, l) through the waypoints. Until start_time it stands.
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
