// The strict apfplan.scenario/1 loader (DESIGN.md "Scenario format"). Each block of the
// document has its own reader function; they throw scenario_json::InputError at the offending
// value, and parse_scenario turns that into the one-line Error.

#include <algorithm>
#include <cmath>
#include <map>
#include <new>
#include <numbers>
#include <string>

#include "core/common/file_io.h"
#include "core/geometry/box.h"
#include "core/geometry/frenet.h"
#include "core/params/registry.h"
#include "core/scenario/json_reader.h"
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

RoadSpec read_road(const JsonReader& r) {
  r.check_keys({"origin", "segments", "lane_width", "lanes_left", "lanes_right"});
  RoadSpec road;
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
  road.lane_width = r.required_number("lane_width", Bound::above(0.0, kMaxLaneWidth, "m"));
  road.lanes_left = r.required_integer("lanes_left", 0, kMaxLanesPerSide);
  road.lanes_right = r.required_integer("lanes_right", 0, kMaxLanesPerSide);
  check_band_regular(segments, road);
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
    road_reader.fail_at("lane_width", "must be wider than the ego (width " +
                                          format_number(ego.width) + " m) (got " +
                                          format_number(road.lane_width) + ")");
  }
}

void check_ego_in_band(const JsonReader& ego_reader, const RoadSpec& road, const EgoSpec& ego) {
  const double l_min = road.l_lb() + 0.5 * ego.width;
  const double l_max = road.l_ub() - 0.5 * ego.width;
  if (!(ego.l >= l_min && ego.l <= l_max)) {
    ego_reader.fail_at("l", "the ego footprint must lie inside the drivable band [" +
                                format_number(road.l_lb()) + ", " + format_number(road.l_ub()) +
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

ObstacleSpec read_obstacle(const JsonReader& r, const ReferenceLine& line) {
  r.check_keys({"id", "kind", "length", "width", "mass", "s", "l", "heading", "speed", "accel",
                "motion", "start_time", "waypoints"});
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
  obs.s = r.required_number("s", Bound::closed(0.0, line.length(), "m"));
  obs.l = read_offset(r.required("l"), line);
  obs.heading = r.optional_number("heading", Bound::closed(-kPi, kPi, "rad"), 0.0);
  obs.motion = static_cast<MotionKind>(
      r.required_choice("motion", {"static", "lane_follow", "constant_velocity", "waypoints"}));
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
  root.check_keys(
      {"schema", "name", "description", "road", "ego", "obstacles", "simulation", "planner"});
  Scenario scenario;
  const JsonReader name = root.required("name");
  scenario.name = name.string();
  if (!is_name(scenario.name, false)) {
    name.fail("must be 1-64 characters of A-Z a-z 0-9 _ - (it names a results folder) (got " +
              scenario_json::describe(name.json()) + ")");
  }
  scenario.description = root.optional_string("description", "");

  const JsonReader road = root.required("road");
  scenario.road = read_road(road);
  auto line = ReferenceLine::build(scenario.road.origin, scenario.road.segments);
  if (!line) road.fail_at("segments", line.error().message);
  scenario.reference_line = std::move(line).value();

  const JsonReader ego = root.required("ego");
  scenario.ego = read_ego(ego, scenario.reference_line);
  check_lane_fits_ego(road, scenario.road, scenario.ego);
  check_ego_in_band(ego, scenario.road, scenario.ego);
  if (const auto obstacles = root.optional("obstacles")) {
    scenario.obstacles = read_obstacles(*obstacles, scenario.reference_line, scenario.ego);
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
