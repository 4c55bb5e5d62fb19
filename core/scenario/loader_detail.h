#pragma once

// The scenario loader's readers, shared by its files: the road (loader_road.cc), the ego and
// the obstacles (loader_vehicles.cc), the goal and the CommonRoad source (loader_goal.cc);
// loader.cc reads the parameters and the document. Each reader throws scenario_json::InputError
// at the offending value.

#include <array>
#include <cstddef>
#include <numbers>
#include <string_view>
#include <vector>

#include "core/geometry/reference_line.h"
#include "core/scenario/json_reader.h"
#include "core/scenario/scenario.h"

namespace apfplan::loader_detail {

using scenario_json::Bound;
using scenario_json::format_number;
using scenario_json::JsonReader;

inline constexpr double kPi = std::numbers::pi;

// Limits of the format; generous, but they keep every number meaningful and the reference
// line (sampled every 0.25 m) small.
inline constexpr double kMaxCoordinate = 1e6;     // |origin x|, |origin y| [m]
inline constexpr double kMaxSegmentLength = 1e5;  // [m]
inline constexpr double kMaxRoadLength = 1e5;     // sum of the segment lengths [m]
inline constexpr double kMaxCurvature = 1.0;      // [1/m]
inline constexpr double kMaxLaneWidth = 10.0;     // [m]
inline constexpr int kMaxLanesPerSide = 10;
inline constexpr double kMaxSpeed = 70.0;           // [m/s]
inline constexpr double kMaxAccel = 10.0;           // |accel| [m/s^2]
inline constexpr double kMaxObstacleOffset = 50.0;  // |l| of obstacles and waypoints [m]
inline constexpr double kMaxStartTime = 1e4;        // [s]
inline constexpr std::size_t kMaxNameLength = 64;
inline constexpr std::size_t kMaxPoints = 100000;       // reference points, lane-edge samples, states
inline constexpr double kMinPointSpacing = 1e-3;        // reference points closer than this repeat [m]
// A point road's Frenet frame must stay regular over the band with margin: 1 - |kappa| reach
// >= kMinFrenetScale wherever the line is sampled (every 0.25 m), so that 1 / (1 - kappa l)
// in the conversions (Eq. 1) and the prediction stays below 1 / kMinFrenetScale.
inline constexpr double kMinFrenetScale = 0.2;
inline constexpr double kMaxGoalTime = 1e4;  // [s]

/// 1-64 characters of A-Z a-z 0-9 _ - (and . if allow_dot).
bool is_name(std::string_view text, bool allow_dot);

// ---- road (loader_road.cc)

/// /road; line receives the reference line it gives.
RoadSpec read_road(const JsonReader& r, ReferenceLine& line);
/// A point [x, y] within the format's coordinates.
std::array<double, 2> read_xy(const JsonReader& w);

// ---- vehicles (loader_vehicles.cc)

EgoSpec read_ego(const JsonReader& r, const ReferenceLine& line);
void check_lane_fits_ego(const JsonReader& road_reader, const RoadSpec& road, const EgoSpec& ego);
void check_ego_in_band(const JsonReader& ego_reader, const RoadSpec& road, const EgoSpec& ego);
std::vector<ObstacleSpec> read_obstacles(const JsonReader& r, const ReferenceLine& line,
                                         const EgoSpec& ego);

// ---- goal and CommonRoad source (loader_goal.cc)

GoalSpec read_goal(const JsonReader& r);
CommonRoadSource read_commonroad(const JsonReader& r);

}  // namespace apfplan::loader_detail
