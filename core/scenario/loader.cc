// The strict apfplan.scenario/1 loader (DESIGN.md "Scenario format"). Each block of the
// document has its own reader function; they throw scenario_json::InputError at the offending
// value, and parse_scenario turns that into the one-line Error.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <new>
#include <numbers>
#include <string>

#include "core/common/file_io.h"
#include "core/geometry/box.h"
#include "core/geometry/frenet.h"
#include "core/params/registry.h"
#include "core/scenario/json_reader.h"
#include "core/scenario/point_road.h"
#include "core/scenario/scenario.h"

namespace apfplan {

namespace {

using scenario_json::Bound;
using scenario_json::format_number;
using scenario_json::InputError;
using scenario_json::JsonReader;

constexpr std::string_view kSchema = "apfplan.scenario/1";
constexpr double kPi = std::numbers::pi;

// Limits of the format; generous, but they keep every number meaningful and the reference
// line (sampled every 0.25 m) small.
constexpr double kMaxCoordinate = 1e6;     // |origin x|, |origin y| [m]
constexpr double kMaxSegmentLength = 1e5;  // [m]
constexpr double kMaxRoadLength = 1e5;     // sum of the segment lengths [m]
constexpr double kMaxCurvature = 1.0;      // [1/m]
constexpr double kMaxLaneWidth = 10.0;     // [m]
constexpr int kMaxLanesPerSide = 10;
constexpr double kMaxSpeed = 70.0;           // [m/s]
constexpr double kMaxAccel = 10.0;           // |accel| [m/s^2]
constexpr double kMaxObstacleOffset = 50.0;  // |l| of obstacles and waypoints [m]
constexpr double kMaxStartTime = 1e4;        // [s]
constexpr std::size_t kMaxNameLength = 64;
constexpr std::size_t kMaxPoints = 100000;       // reference points, lane-edge samples, states
constexpr double kMinPointSpacing = 1e-3;        // reference points closer than this repeat [m]
// A point road's Frenet frame must stay regular over the band with margin: 1 - |kappa| reach
// >= kMinFrenetScale wherever the line is sampled (every 0.25 m), so that 1 / (1 - kappa l)
// in the conversions (Eq. 1) and the prediction stays below 1 / kMinFrenetScale.
constexpr double kMinFrenetScale = 0.2;
constexpr double kMaxGoalTime = 1e4;  // [s]

bool is_name_char(char c, bool allow_dot) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || (allow_dot && c == '.');
}

bool is_name(std::string_view text, bool allow_dot) {
  return !text.empty() && text.size() <= kMaxNameLength &&
         std::all_of(text.begin(), text.end(), [&](char c) { return is_name_char(c, allow_dot); });
}

// ---- road

Pose2 read_origin(const JsonReader& r) {
  r.check_keys({"x", "y", "heading"});
  Pose2 origin;
  origin.x = r.required_number("x", Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m"));
  origin.y = r.required_number("y", Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m"));
  origin.heading = r.required_number("heading", Bound::closed(-2.0 * kPi, 2.0 * kPi, "rad"));
  return origin;
}

RoadSegmentSpec read_segment(const JsonReader& r) {
  r.check_keys({"length", "curvature", "curvature_end"});
  RoadSegmentSpec seg;
  seg.length = r.required_number("length", Bound::above(0.0, kMaxSegmentLength, "m"));
  const Bound curvature = Bound::closed(-kMaxCurvature, kMaxCurvature, "1/m");
  seg.curvature = r.required_number("curvature", curvature);
  seg.curvature_end = r.optional_number("curvature_end", curvature, seg.curvature);
  return seg;
}

// The Frenet frame of the reference line is regular (one foot of the perpendicular, l'
// defined) only where 1 - kappa l > 0; the whole drivable band must satisfy it.
void check_band_regular(const JsonReader& segments, const RoadSpec& road) {
  const double reach = std::max(std::abs(road.l_lb()), std::abs(road.l_ub()));
  for (std::size_t i = 0; i < road.segments.size(); ++i) {
    const JsonReader seg = segments.element(i);
    const RoadSegmentSpec& spec = road.segments[i];
    for (const auto& [key, kappa] :
         {std::pair<std::string_view, double>{"curvature", spec.curvature},
          {"curvature_end", spec.curvature_end}}) {
      if (std::abs(kappa) * reach >= 1.0) {
        seg.fail_at(key, "the drivable band reaches " + format_number(reach) +
                             " m from the reference line, so |curvature| must be < " +
                             format_number(1.0 / reach) + " 1/m for a regular Frenet frame (got " +
                             format_number(kappa) + ")");
      }
    }
  }
}

std::array<double, 2> read_xy(const JsonReader& w) {
  if (!w.json().is_array() || w.json().size() != 2) {
    w.fail("must be an array [x, y] of two numbers (got " +
           (w.json().is_array() ? "an array of " + std::to_string(w.json().size())
                                : scenario_json::describe(w.json())) +
           ")");
  }
  const Bound coordinate = Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m");
  return {w.element(0).number(coordinate), w.element(1).number(coordinate)};
}

std::vector<std::array<double, 2>> read_reference_points(const JsonReader& r) {
  const std::size_t n = r.size();
  if (n < 2) r.fail("must have at least 2 [x, y] points (got " + std::to_string(n) + ")");
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " points");
  std::vector<std::array<double, 2>> points;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader w = r.element(i);
    const std::array<double, 2> p = read_xy(w);
    if (i > 0) {
      const auto& q = points.back();
      const double d = std::hypot(p[0] - q[0], p[1] - q[1]);
      if (d < kMinPointSpacing) {
        w.fail("repeats point " + std::to_string(i - 1) + " (" + format_number(d) +
               " m apart; points must be >= " + format_number(kMinPointSpacing) + " m apart)");
      }
      if (i > 1) {
        const auto& o = points[points.size() - 2];
        const double dot = (q[0] - o[0]) * (p[0] - q[0]) + (q[1] - o[1]) * (p[1] - q[1]);
        if (dot <= 0.0) {
          const double turn = std::abs(std::remainder(
              std::atan2(p[1] - q[1], p[0] - q[0]) - std::atan2(q[1] - o[1], q[0] - o[0]), 2 * kPi));
          w.fail("turns back: the polyline's direction changes by " +
                 format_number(turn * 180.0 / kPi) + " deg at point " + std::to_string(i - 1) +
                 " (at most 90 deg between consecutive segments)");
        }
      }
      total += d;
    }
    points.push_back(p);
  }
  if (total > kMaxRoadLength) {
    r.fail("total length must be <= " + format_number(kMaxRoadLength) + " m (got " +
           format_number(total) + ")");
  }
  return points;
}

std::vector<LaneEdgeSample> read_lane_edges(const JsonReader& r, const RoadSpec& road) {
  const std::size_t n = r.size();
  if (n == 0) r.fail("must have at least one {s, l} sample (got an empty array)");
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " samples");
  const std::size_t count = static_cast<std::size_t>(road.lanes_left + road.lanes_right) + 2;
  std::vector<LaneEdgeSample> samples;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader e = r.element(i);
    e.check_keys({"s", "l"});
    LaneEdgeSample sample;
    const JsonReader s_value = e.required("s");
    // Stations past the line's end are allowed (a point road's length is known only after
    // smoothing); the edges are linear between samples and held beyond the last.
    sample.s = s_value.number(Bound::closed(0.0, kMaxRoadLength, "m"));
    if (!samples.empty() && !(sample.s > samples.back().s)) {
      s_value.fail("stations must increase strictly: must be > " + format_number(samples.back().s) +
                   " m, the previous sample's (got " + format_number(sample.s) + ")");
    }
    const JsonReader l = e.required("l");
    if (!l.json().is_array() || l.json().size() != count) {
      l.fail("must be an array of " + std::to_string(count) +
             " edges (lanes_right + lanes_left + 2: road edges and lane lines, right to left) (got " +
             (l.json().is_array() ? std::to_string(l.json().size()) + " values"
                                  : scenario_json::describe(l.json())) +
             ")");
    }
    for (std::size_t k = 0; k < count; ++k) {
      const JsonReader v = l.element(k);
      sample.l.push_back(v.number(Bound::closed(-kMaxObstacleOffset, kMaxObstacleOffset, "m")));
      if (k > 0 && !(sample.l[k] > sample.l[k - 1])) {
        v.fail("edges must increase from right to left: must be > " + format_number(sample.l[k - 1]) +
               " m (got " + format_number(sample.l[k]) + ")");
      }
    }
    const auto ego_lane = static_cast<std::size_t>(road.lanes_right);
    if (!(sample.l[ego_lane] < 0.0 && sample.l[ego_lane + 1] > 0.0)) {
      l.fail("the reference line must lie inside the ego lane: edges " + std::to_string(ego_lane) +
             " and " + std::to_string(ego_lane + 1) + " must be < 0 and > 0 m (got " +
             format_number(sample.l[ego_lane]) + " and " + format_number(sample.l[ego_lane + 1]) + ")");
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

// A road with lane_edges or given by points: the Frenet frame sampled every 0.25 m must stay
// regular over the band there (kMinFrenetScale); the error points at the reference point (or
// lane-edge sample) nearest to where it is not.
void check_band_regular_sampled(const JsonReader& road_reader, const RoadSpec& road,
                                const ReferenceLine& line) {
  const double step = 0.25;
  const auto n = static_cast<std::size_t>(std::ceil(line.length() / step));
  for (std::size_t k = 0; k <= n; ++k) {
    const double s = std::min(line.length(), static_cast<double>(k) * step);
    const RefPoint p = line.at(s);
    const std::vector<double> edges = road.edges_at(s);
    const double reach = std::max(std::abs(edges.front()), std::abs(edges.back()));
    if (1.0 - std::abs(p.kappa) * reach >= kMinFrenetScale) continue;
    std::string where;
    std::size_t nearest = 0;
    JsonReader at = road_reader;
    if (!road.reference_points.empty()) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < road.reference_points.size(); ++i) {
        const double d = std::hypot(road.reference_points[i][0] - p.x, road.reference_points[i][1] - p.y);
        if (d < best) {
          best = d;
          nearest = i;
        }
      }
      at = road_reader.required("reference_points").element(nearest);
      where = "the line through these points";
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < road.lane_edges.size(); ++i) {
        if (std::abs(road.lane_edges[i].s - s) < best) {
          best = std::abs(road.lane_edges[i].s - s);
          nearest = i;
        }
      }
      at = road_reader.required("lane_edges").element(nearest);
      where = "the reference line";
    }
    at.fail("curvature too high for the band: " + where + " curves by " + format_number(p.kappa) +
            " 1/m at s = " + format_number(s) + " m, where the band reaches " + format_number(reach) +
            " m from it; 1 - |curvature| reach must be >= " + format_number(kMinFrenetScale) +
            " for a regular Frenet frame (got " + format_number(1.0 - std::abs(p.kappa) * reach) + ")");
  }
}

RoadSpec read_road(const JsonReader& r, ReferenceLine& line) {
  r.check_keys({"origin", "segments", "reference_points", "lane_width", "lane_edges", "lanes_left",
                "lanes_right"});
  RoadSpec road;
  const bool by_points = r.has("reference_points");
  if (by_points && r.has("segments")) {
    r.fail_at("segments", "give either segments (with origin) or reference_points, not both");
  }
  if (by_points && r.has("origin")) {
    r.fail_at("origin", "only with segments: reference_points are absolute positions");
  }
  if (!by_points && !r.has("segments")) {
    r.fail("missing required key 'segments' (or 'reference_points', a polyline of [x, y])");
  }
  road.lanes_left = r.required_integer("lanes_left", 0, kMaxLanesPerSide);
  road.lanes_right = r.required_integer("lanes_right", 0, kMaxLanesPerSide);
  if (by_points) {
    const JsonReader points = r.required("reference_points");
    road.reference_points = read_reference_points(points);
    auto built = smooth_reference_points(road.reference_points);
    if (!built) points.fail(built.error().message);
    line = std::move(built).value();
  } else {
    road.origin = read_origin(r.required("origin"));
    const JsonReader segments = r.required("segments");
    if (segments.size() == 0) segments.fail("must have at least one segment (got an empty array)");
    double total = 0.0;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      road.segments.push_back(read_segment(segments.element(i)));
      total += road.segments.back().length;
    }
    if (total > kMaxRoadLength) {
      segments.fail("total length must be <= " + format_number(kMaxRoadLength) + " m (got " +
                    format_number(total) + ")");
    }
    auto built = ReferenceLine::build(road.origin, road.segments);
    if (!built) segments.fail(built.error().message);
    line = std::move(built).value();
  }
  if (r.has("lane_edges")) {
    if (r.has("lane_width")) {
      r.fail_at("lane_width", "give either lane_width or lane_edges, not both");
    }
    road.lane_edges = read_lane_edges(r.required("lane_edges"), road);
    road.lane_width = std::numeric_limits<double>::infinity();
    for (const LaneEdgeSample& e : road.lane_edges) {
      for (std::size_t k = 0; k + 1 < e.l.size(); ++k) {
        road.lane_width = std::min(road.lane_width, e.l[k + 1] - e.l[k]);
      }
    }
  } else {
    road.lane_width = r.required_number("lane_width", Bound::above(0.0, kMaxLaneWidth, "m"));
  }
  if (!by_points && !road.varying_width()) {
    check_band_regular(r.required("segments"), road);
  } else {
    check_band_regular_sampled(r, road, line);
  }
  return road;
}

// ---- vehicles

double road_heading(const ReferenceLine& line, double s) { return line.at(s).heading; }

OrientedBox footprint(const ReferenceLine& line, double s, double l, double relative_heading,
                      double length, double width) {
  OrientedBox box;
  frenet_to_xy(line, s, l, box.cx, box.cy);
  box.heading = road_heading(line, s) + relative_heading;
  box.length = length;
  box.width = width;
  return box;
}

EgoSpec read_ego(const JsonReader& r, const ReferenceLine& line) {
  r.check_keys({"s", "l", "heading", "speed", "accel", "length", "width", "mass", "target_speed"});
  EgoSpec ego;
  ego.s = r.required_number("s", Bound::closed(0.0, line.length(), "m"));
  ego.l = r.required("l").finite_number();  // against the band in check_ego_in_band
  ego.heading = r.optional_number("heading", {-0.5 * kPi, 0.5 * kPi, true, true, "rad"}, 0.0);
  ego.speed = r.required_number("speed", Bound::closed(0.0, kMaxSpeed, "m/s"));
  ego.accel = r.optional_number("accel", Bound::closed(-kMaxAccel, kMaxAccel, "m/s^2"), 0.0);
  ego.length = r.required_number("length", Bound::above(0.0, 30.0, "m"));
  ego.width = r.required_number("width", Bound::above(0.0, 5.0, "m"));
  ego.mass = r.required_number("mass", Bound::above(0.0, 1e5, "kg"));
  ego.target_speed = r.required_number("target_speed", Bound::above(0.0, kMaxSpeed, "m/s"));
  return ego;
}

void check_lane_fits_ego(const JsonReader& road_reader, const RoadSpec& road, const EgoSpec& ego) {
  if (!(road.lane_width > ego.width)) {
    road_reader.fail_at(road.varying_width() ? "lane_edges" : "lane_width", "must be wider than the ego (width " +
                                          format_number(ego.width) + " m) (got " +
                                          format_number(road.lane_width) + ")");
  }
}

void check_ego_in_band(const JsonReader& ego_reader, const RoadSpec& road, const EgoSpec& ego) {
  const std::vector<double> edges = road.edges_at(ego.s);
  const double l_min = edges.front() + 0.5 * ego.width;
  const double l_max = edges.back() - 0.5 * ego.width;
  if (!(ego.l >= l_min && ego.l <= l_max)) {
    ego_reader.fail_at("l", "the ego footprint must lie inside the drivable band [" +
                                format_number(edges.front()) + ", " + format_number(edges.back()) +
                                "] m, so l must be in [" + format_number(l_min) + ", " +
                                format_number(l_max) + "] m (got " + format_number(ego.l) + ")");
  }
}

// |l| <= 50 m, and inside the regular part of the Frenet frame (see check_band_regular).
double read_offset(const JsonReader& value, const ReferenceLine& line) {
  const double l = value.number(Bound::closed(-kMaxObstacleOffset, kMaxObstacleOffset, "m"));
  const double kappa = line.max_abs_curvature();
  if (kappa * std::abs(l) >= 1.0) {
    value.fail("the Frenet frame of this road is singular at |l| >= 1 / max|curvature| = " +
               format_number(1.0 / kappa) + " m, so |l| must be smaller (got " + format_number(l) +
               ")");
  }
  return l;
}

std::vector<Waypoint> read_waypoints(const JsonReader& r, const ReferenceLine& line) {
  std::vector<Waypoint> waypoints;
  if (r.size() == 0) r.fail("must have at least one [t, s, l] waypoint (got an empty array)");
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JsonReader w = r.element(i);
    if (!w.json().is_array() || w.json().size() != 3) {
      w.fail("must be an array [t, s, l] of three numbers (got " +
             (w.json().is_array() ? "an array of " + std::to_string(w.json().size())
                                  : scenario_json::describe(w.json())) +
             ")");
    }
    Waypoint p;
    const JsonReader t = w.element(0);
    p.t = t.number(Bound::above(0.0, kMaxStartTime, "s"));
    if (!waypoints.empty() && !(p.t > waypoints.back().t)) {
      t.fail("waypoint times must increase strictly: must be > " +
             format_number(waypoints.back().t) + " s, the previous waypoint's (got " +
             format_number(p.t) + ")");
    }
    p.s = w.element(1).number(Bound::closed(0.0, line.length(), "m"));
    p.l = read_offset(w.element(2), line);
    waypoints.push_back(p);
  }
  return waypoints;
}

std::vector<TrajectoryState> read_trajectory(const JsonReader& r) {
  const std::size_t n = r.size();
  if (n == 0) r.fail("must have at least one [t, x, y, heading, speed] state (got an empty array)");
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " states");
  std::vector<TrajectoryState> states;
  const Bound coordinate = Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m");
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader w = r.element(i);
    if (!w.json().is_array() || w.json().size() != 5) {
      w.fail("must be an array [t, x, y, heading, speed] of five numbers (got " +
             (w.json().is_array() ? "an array of " + std::to_string(w.json().size())
                                  : scenario_json::describe(w.json())) +
             ")");
    }
    TrajectoryState p;
    const JsonReader t = w.element(0);
    p.t = t.number(Bound::closed(0.0, kMaxStartTime, "s"));
    if (!states.empty() && !(p.t > states.back().t)) {
      t.fail("state times must increase strictly: must be > " + format_number(states.back().t) +
             " s, the previous state's (got " + format_number(p.t) + ")");
    }
    p.x = w.element(1).number(coordinate);
    p.y = w.element(2).number(coordinate);
    p.heading = w.element(3).number(Bound::closed(-2.0 * kPi, 2.0 * kPi, "rad"));
    p.speed = w.element(4).number(Bound::closed(0.0, kMaxSpeed, "m/s"));
    states.push_back(p);
  }
  return states;
}

ObstacleSpec read_obstacle(const JsonReader& r, const ReferenceLine& line) {
  r.check_keys({"id", "kind", "length", "width", "mass", "s", "l", "heading", "speed", "accel",
                "motion", "start_time", "waypoints", "trajectory"});
  ObstacleSpec obs;
  const JsonReader id = r.required("id");
  obs.id = id.string();
  if (!is_name(obs.id, true)) {
    id.fail("must be 1-64 characters of A-Z a-z 0-9 _ - . (got " +
            scenario_json::describe(id.json()) + ")");
  }
  obs.kind = static_cast<ObstacleKind>(
      r.required_choice("kind", {"vehicle", "truck", "bicycle", "pedestrian", "barrier"}));
  obs.length = r.required_number("length", Bound::above(0.0, 50.0, "m"));
  obs.width = r.required_number("width", Bound::above(0.0, 10.0, "m"));
  obs.mass = r.required_number("mass", Bound::above(0.0, 1e6, "kg"));
  obs.motion = static_cast<MotionKind>(r.required_choice(
      "motion", {"static", "lane_follow", "constant_velocity", "waypoints", "trajectory"}));
  if (obs.motion == MotionKind::kTrajectory) {
    for (const std::string_view key : {"s", "l", "heading", "speed", "accel", "start_time", "waypoints"}) {
      if (r.has(key)) {
        r.fail_at(key, "not allowed with motion 'trajectory' (its states give position, heading and speed)");
      }
    }
    obs.trajectory = read_trajectory(r.required("trajectory"));
    const TrajectoryState& first = obs.trajectory.front();
    xy_to_frenet(line, first.x, first.y, obs.s, obs.l);
    obs.heading = normalize_angle(first.heading - line.at(obs.s).heading);
    return obs;
  }
  if (const auto trajectory = r.optional("trajectory")) {
    trajectory->fail("only allowed with motion 'trajectory' (motion is '" +
                     std::string(to_string(obs.motion)) + "')");
  }
  obs.s = r.required_number("s", Bound::closed(0.0, line.length(), "m"));
  obs.l = read_offset(r.required("l"), line);
  obs.heading = r.optional_number("heading", Bound::closed(-kPi, kPi, "rad"), 0.0);
  const Bound speed = Bound::closed(0.0, kMaxSpeed, "m/s");
  const Bound accel = Bound::closed(-kMaxAccel, kMaxAccel, "m/s^2");
  const bool moves_by_speed =
      obs.motion == MotionKind::kLaneFollow || obs.motion == MotionKind::kConstantVelocity;
  obs.speed =
      moves_by_speed ? r.required_number("speed", speed) : r.optional_number("speed", speed, 0.0);
  obs.accel = r.optional_number("accel", accel, 0.0);
  if (obs.motion == MotionKind::kStatic) {
    if (obs.speed != 0.0)
      r.fail_at("speed",
                "a static obstacle must have speed 0 (got " + format_number(obs.speed) + ")");
    if (obs.accel != 0.0)
      r.fail_at("accel",
                "a static obstacle must have accel 0 (got " + format_number(obs.accel) + ")");
  }
  obs.start_time = r.optional_number("start_time", Bound::closed(0.0, kMaxStartTime, "s"), 0.0);
  const auto waypoints = r.optional("waypoints");
  if (obs.motion == MotionKind::kWaypoints) {
    obs.waypoints = read_waypoints(r.required("waypoints"), line);
  } else if (waypoints) {
    waypoints->fail("only allowed with motion 'waypoints' (motion is '" +
                    std::string(to_string(obs.motion)) + "')");
  }
  return obs;
}

std::vector<ObstacleSpec> read_obstacles(const JsonReader& r, const ReferenceLine& line,
                                         const EgoSpec& ego) {
  std::vector<ObstacleSpec> obstacles;
  std::map<std::string, std::size_t> index_of_id;
  const OrientedBox ego_box = footprint(line, ego.s, ego.l, ego.heading, ego.length, ego.width);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JsonReader item = r.element(i);
    ObstacleSpec obs = read_obstacle(item, line);
    const auto [it, inserted] = index_of_id.emplace(obs.id, i);
    if (!inserted) {
      item.fail_at("id", "duplicate id '" + obs.id + "' (also at /obstacles/" +
                             std::to_string(it->second) + "), ids must be unique");
    }
    if (boxes_intersect(ego_box,
                        footprint(line, obs.s, obs.l, obs.heading, obs.length, obs.width))) {
      item.fail("footprint overlaps the ego at t = 0 (obstacle at s = " + format_number(obs.s) +
                ", l = " + format_number(obs.l) + " m; ego at s = " + format_number(ego.s) +
                ", l = " + format_number(ego.l) + " m)");
    }
    obstacles.push_back(std::move(obs));
  }
  return obstacles;
}

// ---- goal and CommonRoad source

std::array<double, 2> read_interval(const JsonReader& r, const Bound& bound) {
  if (!r.json().is_array() || r.json().size() != 2) {
    r.fail("must be an interval [from, to] of two numbers (got " + scenario_json::describe(r.json()) + ")");
  }
  const std::array<double, 2> v = {r.element(0).number(bound), r.element(1).number(bound)};
  if (!(v[1] >= v[0])) {
    r.element(1).fail("the interval's end must be >= its start " + format_number(v[0]) +
                      " (got " + format_number(v[1]) + ")");
  }
  return v;
}

std::vector<std::array<double, 2>> read_polyline(const JsonReader& r, std::size_t min_points) {
  const std::size_t n = r.size();
  if (n < min_points) {
    r.fail("must have at least " + std::to_string(min_points) + " [x, y] points (got " +
           std::to_string(n) + ")");
  }
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " points");
  std::vector<std::array<double, 2>> points;
  for (std::size_t i = 0; i < n; ++i) points.push_back(read_xy(r.element(i)));
  return points;
}

GoalSpec read_goal(const JsonReader& r) {
  r.check_keys({"time", "areas", "speed", "heading"});
  GoalSpec goal;
  const auto time = read_interval(r.required("time"), Bound::closed(0.0, kMaxGoalTime, "s"));
  goal.t_from = time[0];
  goal.t_to = time[1];
  if (const auto speed = r.optional("speed")) {
    goal.speed = read_interval(*speed, Bound::closed(-kMaxSpeed, kMaxSpeed, "m/s"));
  }
  if (const auto heading = r.optional("heading")) {
    goal.heading = read_interval(*heading, Bound::closed(-4.0 * kPi, 4.0 * kPi, "rad"));
  }
  if (const auto areas = r.optional("areas")) {
    if (areas->size() == 0) areas->fail("must have at least one area (or leave 'areas' out)");
    for (std::size_t i = 0; i < areas->size(); ++i) {
      const JsonReader a = areas->element(i);
      a.check_keys({"name", "polygon", "circle"});
      GoalArea area;
      area.name = a.optional_string("name", "");
      if (a.has("polygon") == a.has("circle")) a.fail("must have either 'polygon' or 'circle'");
      if (const auto polygon = a.optional("polygon")) {
        area.polygon = read_polyline(*polygon, 3);
      } else {
        const JsonReader c = a.required("circle");
        if (!c.json().is_array() || c.json().size() != 3) {
          c.fail("must be [x, y, radius] (got " + scenario_json::describe(c.json()) + ")");
        }
        const Bound coordinate = Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m");
        area.cx = c.element(0).number(coordinate);
        area.cy = c.element(1).number(coordinate);
        area.radius = c.element(2).number(Bound::above(0.0, kMaxCoordinate, "m"));
      }
      goal.areas.push_back(std::move(area));
    }
  }
  return goal;
}

CommonRoadSource read_commonroad(const JsonReader& r) {
  r.check_keys({"benchmark_id", "version", "planning_problem", "initial_time_step", "lanelets"});
  CommonRoadSource src;
  src.benchmark_id = r.required_string("benchmark_id");
  if (!is_name(src.benchmark_id, false)) {
    r.fail_at("benchmark_id", "must be 1-64 characters of A-Z a-z 0-9 _ - (got " +
                                  scenario_json::describe(r.required("benchmark_id").json()) + ")");
  }
  src.version = r.required_string("version");
  if (!is_name(src.version, false)) r.fail_at("version", "must be a version such as 2020a");
  src.planning_problem = r.required_string("planning_problem");
  if (!is_name(src.planning_problem, true)) {
    r.fail_at("planning_problem", "must be 1-64 characters of A-Z a-z 0-9 _ - .");
  }
  src.initial_time_step = r.required_integer("initial_time_step", 0, 1000000);
  if (const auto lanelets = r.optional("lanelets")) {
    for (std::size_t i = 0; i < lanelets->size(); ++i) {
      const JsonReader l = lanelets->element(i);
      l.check_keys({"id", "left", "right", "route"});
      LaneletShape shape;
      shape.id = l.required_string("id");
      shape.left = read_polyline(l.required("left"), 2);
      shape.right = read_polyline(l.required("right"), 2);
      const JsonReader route = l.required("route");
      if (!route.json().is_boolean()) route.fail("must be true or false (got " + scenario_json::describe(route.json()) + ")");
      shape.route = route.json().get<bool>();
      src.lanelets.push_back(std::move(shape));
    }
  }
  return src;
}

// ---- parameters

std::string param_names(std::string_view group, bool fields) {
  std::string out;
  std::string_view last;
  for (const auto& spec : param_registry()) {
    if (fields ? spec.group() != group : (spec.group() == last || spec.group() == "simulation")) {
      continue;
    }
    last = spec.group();
    if (!out.empty()) out += ", ";
    out += fields ? spec.field() : spec.group();
  }
  return out;
}

// A registered parameter from a JSON value: choices by name, the others as numbers (a bool is
// not a number); the registry checks the range.
void apply_param(const JsonReader& value, const ParamSpec& spec, Params& params) {
  Status status;
  if (spec.type == ParamType::kChoice) {
    const bool known = value.is_string() &&
                       std::find(spec.choices.begin(), spec.choices.end(),
                                 value.json().get_ref<const std::string&>()) != spec.choices.end();
    if (!known) {
      std::string names;
      for (const auto& c : spec.choices) names += (names.empty() ? "" : " | ") + std::string(c);
      value.fail("must be one of " + names + " (got " + scenario_json::describe(value.json()) +
                 ")");
    }
    status = set_param_text(params, spec.name, value.string());
  } else {
    status = set_param(params, spec.name, value.finite_number());
  }
  if (!status) {
    // The registry's message starts with the parameter's name; the pointer says it already.
    std::string message = status.error().message;
    const std::string prefix = std::string(spec.name) + ": ";
    if (message.starts_with(prefix)) message.erase(0, prefix.size());
    value.fail(message);
  }
}

void read_simulation(const JsonReader& r, Params& params) {
  r.expect_object();
  for (const auto& key : r.keys()) {
    const ParamSpec* spec = find_param("simulation." + key);
    if (spec == nullptr) {
      r.fail_at(key, "unknown key (expected one of " + param_names("simulation", true) + ")");
    }
    apply_param(r.required(key), *spec, params);
  }
}

void read_planner(const JsonReader& r, Params& params) {
  r.expect_object();
  for (const auto& group : r.keys()) {
    if (group == "simulation") {
      r.fail_at(group, "simulation parameters belong in /simulation, not in /planner");
    }
    const std::string fields = param_names(group, true);
    if (fields.empty()) {
      r.fail_at(group, "unknown parameter group (expected one of " + param_names("", false) + ")");
    }
    const JsonReader block = r.required(group);
    block.expect_object();
    for (const auto& field : block.keys()) {
      const std::string name = group + "." + field;
      const ParamSpec* spec = find_param(name);
      if (spec == nullptr) {
        block.fail_at(field, "unknown parameter '" + name + "' (expected one of " + fields + ")");
      }
      apply_param(block.required(field), *spec, params);
    }
  }
}

// check_params names the first parameter involved; point at its override if the document has
// one, else at the nearest enclosing block that exists.
void check_cross_params(const JsonReader& root, const Params& params) {
  const Status status = check_params(params);
  if (status) return;
  std::string message = status.error().message;
  const auto colon = message.find(": ");
  const std::string name = colon == std::string::npos ? "" : message.substr(0, colon);
  if (colon != std::string::npos) message.erase(0, colon + 2);
  const auto dot = name.find('.');
  const std::string group = name.substr(0, dot);
  const std::string field = dot == std::string::npos ? "" : name.substr(dot + 1);
  JsonReader at = root;
  const bool simulation = group == "simulation";
  if (const auto block = root.optional(simulation ? "simulation" : "planner")) {
    at = *block;
    if (const auto g = simulation ? block : block->optional(group); g && g->json().is_object()) {
      at = *g;
      if (const auto f = g->optional(field)) at = *f;
    }
  }
  at.fail(message);
}

// ---- the document

void check_schema(const JsonReader& root) {
  const JsonReader schema = root.required("schema");
  if (!schema.is_string() || schema.string() != kSchema) {
    schema.fail("must be \"" + std::string(kSchema) + "\" (got " +
                scenario_json::describe(schema.json()) + ")");
  }
}

Scenario read_scenario(const JsonReader& root) {
  root.expect_object();
  check_schema(root);  // before the keys: another schema has other keys
  root.check_keys({"schema", "name", "description", "road", "ego", "obstacles", "goal",
                   "commonroad", "simulation", "planner"});
  Scenario scenario;
  const JsonReader name = root.required("name");
  scenario.name = name.string();
  if (!is_name(scenario.name, false)) {
    name.fail("must be 1-64 characters of A-Z a-z 0-9 _ - (it names a results folder) (got " +
              scenario_json::describe(name.json()) + ")");
  }
  scenario.description = root.optional_string("description", "");

  const JsonReader road = root.required("road");
  scenario.road = read_road(road, scenario.reference_line);

  const JsonReader ego = root.required("ego");
  scenario.ego = read_ego(ego, scenario.reference_line);
  check_lane_fits_ego(road, scenario.road, scenario.ego);
  check_ego_in_band(ego, scenario.road, scenario.ego);
  if (const auto obstacles = root.optional("obstacles")) {
    scenario.obstacles = read_obstacles(*obstacles, scenario.reference_line, scenario.ego);
  }

  if (const auto goal = root.optional("goal")) scenario.goal = read_goal(*goal);
  if (const auto commonroad = root.optional("commonroad")) {
    scenario.commonroad = read_commonroad(*commonroad);
  }

  scenario.params = default_params();
  if (const auto simulation = root.optional("simulation")) {
    read_simulation(*simulation, scenario.params);
  }
  if (const auto planner = root.optional("planner")) read_planner(*planner, scenario.params);
  check_cross_params(root, scenario.params);
  return scenario;
}

Error make_error(std::string_view source, std::string_view pointer, std::string_view message) {
  // The path is kept whole (callers match on it); the rest is capped.
  return Error{scenario_json::sanitize(source, 4096) + ": " +
               scenario_json::sanitize(std::string(pointer) + ": " + std::string(message), 300)};
}

}  // namespace

Result<Scenario> parse_scenario(std::string_view text, std::string_view source) {
  try {
    const nlohmann::json document = scenario_json::parse_strict(text);
    Scenario scenario = read_scenario(JsonReader(document, "/"));
    scenario.source_path = std::string(source);
    scenario.sha256 = sha256_hex(text);
    return scenario;
  } catch (const InputError& e) {
    return make_error(source, e.pointer, e.message);
  } catch (const std::bad_alloc&) {
    return make_error(source, "/", "out of memory while loading the scenario");
  } catch (const std::exception& e) {
    return make_error(source, "/", std::string("internal error while loading: ") + e.what());
  }
}

Result<Scenario> load_scenario(const std::filesystem::path& path) {
  const std::string source = path.string();
  auto text = read_file(path, kMaxScenarioBytes);
  if (!text) {
    // read_file says "PATH: reason"; the reason concerns the whole document.
    std::string reason = text.error().message;
    if (reason.starts_with(source + ": ")) reason.erase(0, source.size() + 2);
    return make_error(source, "/", reason);
  }
  return parse_scenario(*text, source);
}

}  // namespace apfplan
