#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>

#include "core/common/file_io.h"
#include "core/params/registry.h"
#include "core/scenario/scenario.h"

namespace apfplan {
namespace {

using nlohmann::json;

// The example of DESIGN.md, plus every optional field once.
const char* const kFullDocument = R"({
  "schema": "apfplan.scenario/1",
  "name": "static_two_obstacles",
  "description": "two static obstacles ahead",
  "road": {"origin": {"x": 10.0, "y": -5.0, "heading": 0.5},
           "segments": [{"length": 120.0, "curvature": 0.0},
                        {"length": 60.0, "curvature": 0.0, "curvature_end": 0.01}],
           "lane_width": 3.75, "lanes_left": 1, "lanes_right": 0},
  "ego": {"s": 0.0, "l": 0.0, "speed": 9.72, "accel": 0.5, "length": 4.8, "width": 1.9,
          "mass": 1500.0, "target_speed": 11.0, "heading": 0.1},
  "obstacles": [
    {"id": "obs_1", "kind": "vehicle", "length": 4.8, "width": 1.9, "mass": 1500.0,
     "s": 60.0, "l": 0.4, "heading": 0.0, "speed": 0.0, "accel": 0.0, "motion": "static"},
    {"id": "obs_3", "kind": "pedestrian", "length": 0.6, "width": 0.6, "mass": 70.0,
     "s": 90.0, "l": -2.5, "heading": 1.5708, "speed": 1.2, "accel": 0.0,
     "motion": "constant_velocity", "start_time": 2.0},
    {"id": "obs.7-b", "kind": "bicycle", "length": 1.8, "width": 0.6, "mass": 90, "s": 40,
     "l": -1.0, "motion": "waypoints", "waypoints": [[2.0, 50.0, -1.0], [6.0, 60.0, 1.0]]},
    {"id": "truck", "kind": "truck", "length": 12, "width": 2.5, "mass": 20000, "s": 150,
     "l": 3.75, "speed": 8, "accel": -0.5, "motion": "lane_follow"},
    {"id": "wall", "kind": "barrier", "length": 1, "width": 3, "mass": 2000, "s": 170,
     "l": 0, "motion": "static"}
  ],
  "simulation": {"duration": 12.5, "dt": 0.05, "tracking": "kinematic_bicycle", "seed": 7},
  "planner": {"apf": {"d0": 45.0}, "safety": {"gap_min": 0.9, "gap_max": 1.2},
              "solver": {"backend": "ipopt", "max_iterations": 50}}
})";

// A small valid document that the error tests change in one place.
json base_document() {
  return json::parse(R"({
    "schema": "apfplan.scenario/1",
    "name": "base",
    "road": {"origin": {"x": 0.0, "y": 0.0, "heading": 0.0},
             "segments": [{"length": 100.0, "curvature": 0.0},
                          {"length": 100.0, "curvature": 0.0, "curvature_end": 0.01}],
             "lane_width": 3.5, "lanes_left": 1, "lanes_right": 0},
    "ego": {"s": 10.0, "l": 0.0, "speed": 9.72, "length": 4.8, "width": 1.9, "mass": 1500.0,
            "target_speed": 9.72},
    "obstacles": [
      {"id": "a", "kind": "vehicle", "length": 4.8, "width": 1.9, "mass": 1500.0, "s": 60.0,
       "l": 0.0, "motion": "static"},
      {"id": "b", "kind": "vehicle", "length": 4.8, "width": 1.9, "mass": 1500.0, "s": 80.0,
       "l": 3.5, "speed": 5.0, "motion": "lane_follow"},
      {"id": "c", "kind": "pedestrian", "length": 0.6, "width": 0.6, "mass": 70.0, "s": 120.0,
       "l": -3.0, "motion": "waypoints", "waypoints": [[1.0, 120.0, 0.0], [3.0, 120.0, 3.0]]}
    ]
  })");
}

std::string error_of(const json& doc) {
  const auto result = parse_scenario(doc.dump(), "t.json");
  return result ? std::string("(loaded)") : result.error().message;
}

json with(json doc, const std::string& pointer, const json& value) {
  doc[json::json_pointer(pointer)] = value;
  return doc;
}

json without(json doc, const std::string& pointer) {
  const json::json_pointer ptr(pointer);
  doc[ptr.parent_pointer()].erase(ptr.back());
  return doc;
}

bool is_one_printable_line(const std::string& s) {
  for (const char c : s) {
    if (c < 0x20 || c > 0x7E) return false;
  }
  return !s.empty();
}

TEST(ScenarioLoader, FullDocumentLoadsIntoTheStructs) {
  const auto result = parse_scenario(kFullDocument, "full.json");
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Scenario& sc = *result;
  EXPECT_EQ(sc.name, "static_two_obstacles");
  EXPECT_EQ(sc.description, "two static obstacles ahead");
  EXPECT_EQ(sc.source_path, "full.json");
  EXPECT_EQ(sc.sha256, sha256_hex(kFullDocument));

  EXPECT_DOUBLE_EQ(sc.road.origin.x, 10.0);
  EXPECT_DOUBLE_EQ(sc.road.origin.y, -5.0);
  EXPECT_DOUBLE_EQ(sc.road.origin.heading, 0.5);
  ASSERT_EQ(sc.road.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.road.segments[0].curvature_end, 0.0);  // defaults to curvature
  EXPECT_DOUBLE_EQ(sc.road.segments[1].curvature_end, 0.01);
  EXPECT_DOUBLE_EQ(sc.road.lane_width, 3.75);
  EXPECT_EQ(sc.road.lanes_left, 1);
  EXPECT_EQ(sc.road.lanes_right, 0);
  EXPECT_DOUBLE_EQ(sc.reference_line.length(), 180.0);

  EXPECT_DOUBLE_EQ(sc.ego.speed, 9.72);
  EXPECT_DOUBLE_EQ(sc.ego.accel, 0.5);
  EXPECT_DOUBLE_EQ(sc.ego.heading, 0.1);
  EXPECT_DOUBLE_EQ(sc.ego.target_speed, 11.0);
  EXPECT_DOUBLE_EQ(sc.ego.mass, 1500.0);

  ASSERT_EQ(sc.obstacles.size(), 5u);
  EXPECT_EQ(sc.obstacles[0].kind, ObstacleKind::kVehicle);
  EXPECT_EQ(sc.obstacles[0].motion, MotionKind::kStatic);
  EXPECT_DOUBLE_EQ(sc.obstacles[0].l, 0.4);
  EXPECT_EQ(sc.obstacles[1].kind, ObstacleKind::kPedestrian);
  EXPECT_EQ(sc.obstacles[1].motion, MotionKind::kConstantVelocity);
  EXPECT_DOUBLE_EQ(sc.obstacles[1].start_time, 2.0);
  EXPECT_DOUBLE_EQ(sc.obstacles[1].heading, 1.5708);
  const ObstacleSpec& bike = sc.obstacles[2];
  EXPECT_EQ(bike.id, "obs.7-b");
  EXPECT_EQ(bike.kind, ObstacleKind::kBicycle);
  EXPECT_EQ(bike.motion, MotionKind::kWaypoints);
  EXPECT_DOUBLE_EQ(bike.speed, 0.0);  // defaults
  EXPECT_DOUBLE_EQ(bike.heading, 0.0);
  EXPECT_DOUBLE_EQ(bike.start_time, 0.0);
  ASSERT_EQ(bike.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(bike.waypoints[1].t, 6.0);
  EXPECT_DOUBLE_EQ(bike.waypoints[1].s, 60.0);
  EXPECT_DOUBLE_EQ(bike.waypoints[1].l, 1.0);
  EXPECT_EQ(sc.obstacles[3].kind, ObstacleKind::kTruck);
  EXPECT_EQ(sc.obstacles[3].motion, MotionKind::kLaneFollow);
  EXPECT_DOUBLE_EQ(sc.obstacles[3].accel, -0.5);
  EXPECT_EQ(sc.obstacles[4].kind, ObstacleKind::kBarrier);

  // Registry defaults, overridden by /simulation and /planner, nothing else changed.
  Params expected = default_params();
  ASSERT_TRUE(set_param(expected, "simulation.duration", 12.5).ok());
  ASSERT_TRUE(set_param(expected, "simulation.dt", 0.05).ok());
  ASSERT_TRUE(set_param_text(expected, "simulation.tracking", "kinematic_bicycle").ok());
  ASSERT_TRUE(set_param(expected, "simulation.seed", 7).ok());
  ASSERT_TRUE(set_param(expected, "apf.d0", 45.0).ok());
  ASSERT_TRUE(set_param(expected, "safety.gap_min", 0.9).ok());
  ASSERT_TRUE(set_param(expected, "safety.gap_max", 1.2).ok());
  ASSERT_TRUE(set_param_text(expected, "solver.backend", "ipopt").ok());
  ASSERT_TRUE(set_param(expected, "solver.max_iterations", 50).ok());
  EXPECT_TRUE(params_equal(sc.params, expected));
  EXPECT_EQ(sc.params.simulation.tracking, Tracking::kKinematicBicycle);
  EXPECT_EQ(sc.params.solver.backend, QpBackend::kIpopt);
  EXPECT_EQ(sc.params.simulation.seed, 7);
}

TEST(ScenarioLoader, OmittedBlocksGiveDefaults) {
  json doc = base_document();
  const auto result = parse_scenario(doc.dump(), "t.json");
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->description, "");
  EXPECT_DOUBLE_EQ(result->ego.heading, 0.0);
  EXPECT_DOUBLE_EQ(result->ego.accel, 0.0);
  EXPECT_FALSE(result->road.ends);  // a written road's line runs on past its end
  EXPECT_TRUE(params_equal(result->params, default_params()));

  doc.erase("obstacles");
  const auto empty = parse_scenario(doc.dump(), "t.json");
  ASSERT_TRUE(empty.ok()) << empty.error().message;
  EXPECT_TRUE(empty->obstacles.empty());
}

TEST(ScenarioLoader, ArcRoadMatchesTheClosedForm) {
  // One arc of curvature k from the origin: end at (sin(kL)/k, (1 - cos(kL))/k), heading kL.
  const double k = 1.0 / 150.0, length = 200.0;
  json doc = with(base_document(), "/road/segments",
                  json::array({{{"length", length}, {"curvature", k}}}));
  doc["obstacles"] = json::array();
  const auto result = parse_scenario(doc.dump(), "t.json");
  ASSERT_TRUE(result.ok()) << result.error().message;
  const RefPoint end = result->reference_line.at(length);
  EXPECT_NEAR(end.x, std::sin(k * length) / k, 1e-9);
  EXPECT_NEAR(end.y, (1.0 - std::cos(k * length)) / k, 1e-9);
  EXPECT_NEAR(end.heading, k * length, 1e-12);
  EXPECT_NEAR(result->reference_line.max_abs_curvature(), k, 1e-15);
}

TEST(ScenarioLoader, ClothoidRoadHasLinearCurvatureAndQuadraticHeading) {
  // kappa(s) = k0 + (k1 - k0) s / L, so heading(s) = h0 + k0 s + (k1 - k0) s^2 / (2 L).
  const double k0 = 0.002, k1 = -0.008, length = 150.0, h0 = 0.3;
  json doc = base_document();
  doc["road"]["origin"]["heading"] = h0;
  doc["road"]["segments"] =
      json::array({{{"length", length}, {"curvature", k0}, {"curvature_end", k1}}});
  doc["obstacles"] = json::array();
  const auto result = parse_scenario(doc.dump(), "t.json");
  ASSERT_TRUE(result.ok()) << result.error().message;
  for (const double s : {0.0, 37.5, 75.0, 150.0}) {
    const RefPoint p = result->reference_line.at(s);
    EXPECT_NEAR(p.kappa, k0 + (k1 - k0) * s / length, 1e-12) << s;
    EXPECT_NEAR(p.heading, h0 + k0 * s + (k1 - k0) * s * s / (2.0 * length), 1e-9) << s;
  }
}

struct ErrorCase {
  const char* what;
  json doc;
  std::string expected;  // the whole line
};

TEST(ScenarioLoader, EachClassOfErrorNamesThePointerAndTheExpectation) {
  const json base = base_document();
  const std::vector<ErrorCase> cases = {
      {"negative width", with(base, "/obstacles/0/width", -1.5),
       "t.json: /obstacles/0/width: must be > 0 m (got -1.5)"},
      {"missing key", without(base, "/ego/width"), "t.json: /ego: missing required key 'width'"},
      {"unknown key", with(base, "/road/segments/0/curvatrue", 0.1),
       "t.json: /road/segments/0/curvatrue: unknown key (expected one of length, curvature, "
       "curvature_end)"},
      {"string for a number", with(base, "/ego/speed", "NaN"),
       "t.json: /ego/speed: must be a number (got string \"NaN\")"},
      {"bool for a number", with(base, "/ego/mass", true),
       "t.json: /ego/mass: must be a number (got true)"},
      {"above range", with(base, "/ego/speed", 1e308),
       "t.json: /ego/speed: must be <= 70 m/s (got 1e+308)"},
      {"wrong schema", with(base, "/schema", "apfplan.scenario/2"),
       "t.json: /schema: must be \"apfplan.scenario/1\" (got string \"apfplan.scenario/2\")"},
      {"missing schema", without(base, "/schema"), "t.json: /: missing required key 'schema'"},
      {"road end not a boolean", with(base, "/road/ends", 1),
       "t.json: /road/ends: must be true or false (got 1)"},
      {"non-integer lanes", with(base, "/road/lanes_left", 1.5),
       "t.json: /road/lanes_left: must be an integer (got 1.5)"},
      {"too many lanes", with(base, "/road/lanes_right", 11),
       "t.json: /road/lanes_right: must be <= 10 (got 11)"},
      {"ego heading", with(base, "/ego/heading", -1.6),
       "t.json: /ego/heading: must be > -1.57079632679 rad (got -1.6)"},
      {"empty segments", with(base, "/road/segments", json::array()),
       "t.json: /road/segments: must have at least one segment (got an empty array)"},
      {"segments not an array", with(base, "/road/segments", json::object()),
       "t.json: /road/segments: must be an array (got object)"},
      {"unknown kind", with(base, "/obstacles/0/kind", "car"),
       "t.json: /obstacles/0/kind: must be one of vehicle | truck | bicycle | pedestrian | "
       "barrier (got string \"car\")"},
      {"kind not a string", with(base, "/obstacles/0/kind", 3),
       "t.json: /obstacles/0/kind: must be one of vehicle | truck | bicycle | pedestrian | "
       "barrier (got 3)"},
      {"missing motion", without(base, "/obstacles/0/motion"),
       "t.json: /obstacles/0: missing required key 'motion'"},
      {"lane_follow needs speed", without(base, "/obstacles/1/speed"),
       "t.json: /obstacles/1: missing required key 'speed'"},
      {"static with accel", with(base, "/obstacles/0/accel", 1.0),
       "t.json: /obstacles/0/accel: a static obstacle must have accel 0 (got 1)"},
      {"waypoints on lane_follow", with(base, "/obstacles/1/waypoints", json::array()),
       "t.json: /obstacles/1/waypoints: only allowed with motion 'waypoints' (motion is "
       "'lane_follow')"},
      {"waypoint time zero", with(base, "/obstacles/2/waypoints/0/0", 0.0),
       "t.json: /obstacles/2/waypoints/0/0: must be > 0 s (got 0)"},
      {"waypoint beyond the road", with(base, "/obstacles/2/waypoints/1/1", 250.0),
       "t.json: /obstacles/2/waypoints/1/1: must be <= 200 m (got 250)"},
      {"waypoint not a triple", with(base, "/obstacles/2/waypoints/1", json::array({1, 2, 3, 4})),
       "t.json: /obstacles/2/waypoints/1: must be an array [t, s, l] of three numbers (got an "
       "array of 4)"},
      {"duplicate id", with(base, "/obstacles/1/id", "a"),
       "t.json: /obstacles/1/id: duplicate id 'a' (also at /obstacles/0), ids must be unique"},
      {"id with a space", with(base, "/obstacles/0/id", "a b"),
       "t.json: /obstacles/0/id: must be 1-64 characters of A-Z a-z 0-9 _ - . (got string \"a "
       "b\")"},
      {"lane narrower than the car", with(base, "/road/lane_width", 1.8),
       "t.json: /road/lane_width: must be wider than the ego (width 1.9 m) (got 1.8)"},
      {"unknown planner parameter", with(base, "/planner", {{"apf", {{"d00", 1}}}}),
       "t.json: /planner/apf/d00: unknown parameter 'apf.d00' (expected one of k_rep, d0, m_d, "
       "m_ref, eta, k_v, k_a, k_att, boundary, guide, k_band, eta_band, band_lead, band_ramp, "
       "moving_speed)"},
      {"planner override out of range", with(base, "/planner", {{"apf", {{"d0", 70}}}}),
       "t.json: /planner/apf/d0: must be in [30, 60] m (got 70)"},
      {"planner group not an object", with(base, "/planner", {{"apf", 40}}),
       "t.json: /planner/apf: must be an object (got 40)"},
      {"simulation in planner", with(base, "/planner", {{"simulation", {{"dt", 0.05}}}}),
       "t.json: /planner/simulation: simulation parameters belong in /simulation, not in "
       "/planner"},
      {"unknown simulation key", with(base, "/simulation", {{"dtt", 0.1}}),
       "t.json: /simulation/dtt: unknown key (expected one of duration, dt, seed, tracking)"},
      {"dt out of range", with(base, "/simulation", {{"dt", 1.5}}),
       "t.json: /simulation/dt: must be in [0.001, 1] s (got 1.5)"},
      {"choice not a string", with(base, "/simulation", {{"tracking", 0}}),
       "t.json: /simulation/tracking: must be one of ideal | kinematic_bicycle | ks2 (got 0)"},
      {"unknown choice", with(base, "/simulation", {{"tracking", "teleport"}}),
       "t.json: /simulation/tracking: must be one of ideal | kinematic_bicycle | ks2 (got string "
       "\"teleport\")"},
      {"bool for an integer parameter", with(base, "/simulation", {{"seed", false}}),
       "t.json: /simulation/seed: must be a number (got false)"},
      {"gap band upside down", with(base, "/planner", {{"safety", {{"gap_max", 0.5}}}}),
       "t.json: /planner/safety: must be < safety.gap_max = 0.5 m (got 0.87)"},
      {"gap_min above gap_max", with(base, "/planner", {{"safety", {{"gap_min", 1.3}}}}),
       "t.json: /planner/safety/gap_min: must be < safety.gap_max = 1.25 m (got 1.3)"},
      {"duration below dt", with(base, "/simulation", {{"duration", 0.5}, {"dt", 1.0}}),
       "t.json: /simulation/duration: must be >= simulation.dt = 1 s (got 0.5)"},
      {"root not an object", json::array({1, 2}), "t.json: /: must be an object (got array)"},
      {"pointer escaping", with(base, "/a~1b~0c", 1),
       "t.json: /a~1b~0c: unknown key (expected one of schema, name, description, road, ego, "
       "obstacles, goal, commonroad, simulation, planner)"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(error_of(c.doc), c.expected) << c.what;
  }
}

TEST(ScenarioLoader, GeometryErrors) {
  const json base = base_document();
  // The band reaches 5.25 m from the line, so the Frenet frame needs |kappa| < 1/5.25.
  EXPECT_EQ(error_of(with(base, "/road/segments/1/curvature_end", 0.2)),
            "t.json: /road/segments/1/curvature_end: the drivable band reaches 5.25 m from the "
            "reference line, so |curvature| must be < 0.190476190476 1/m for a regular Frenet "
            "frame (got 0.2)");
  EXPECT_TRUE(parse_scenario(with(base, "/road/segments/1/curvature_end", -0.19).dump(), "t").ok());
  // More lanes to the right widen the band on that side: 3.5 (2 + 0.5) 0.1 < 1 but
  // 3.5 (3 + 0.5) 0.1 > 1.
  const json sharper = with(base, "/road/segments/1/curvature_end", 0.1);
  EXPECT_TRUE(parse_scenario(with(sharper, "/road/lanes_right", 2).dump(), "t").ok());
  EXPECT_NE(error_of(with(sharper, "/road/lanes_right", 3)).find("/road/segments/1/curvature_end"),
            std::string::npos);
  // The ego footprint must be inside [-1.75, 5.25]: l in [-0.8, 4.3].
  EXPECT_TRUE(parse_scenario(with(base, "/ego/l", 4.3).dump(), "t").ok());
  EXPECT_EQ(error_of(with(base, "/ego/l", 4.31)),
            "t.json: /ego/l: the ego footprint must lie inside the drivable band [-1.75, 5.25] "
            "m, so l must be in [-0.8, 4.3] m (got 4.31)");
  EXPECT_NE(error_of(with(base, "/ego/l", -0.81)).find("/ego/l: "), std::string::npos);
  // Obstacles may stand off the band but not where 1 - kappa l <= 0: |l| < 1 / 0.03 m.
  EXPECT_TRUE(parse_scenario(with(base, "/obstacles/0/l", -40.0).dump(), "t").ok());
  const json curved = with(base, "/road/segments/1/curvature_end", 0.03);
  EXPECT_TRUE(parse_scenario(with(curved, "/obstacles/0/l", -33.0).dump(), "t").ok());
  EXPECT_EQ(error_of(with(curved, "/obstacles/0/l", -34.0)),
            "t.json: /obstacles/0/l: the Frenet frame of this road is singular at |l| >= 1 / "
            "max|curvature| = 33.3333333333 m, so |l| must be smaller (got -34)");
  EXPECT_EQ(error_of(with(base, "/obstacles/0/l", 50.5)),
            "t.json: /obstacles/0/l: must be <= 50 m (got 50.5)");
  // Total length.
  EXPECT_EQ(error_of(with(base, "/road/segments/0/length", 99950.0)),
            "t.json: /road/segments: total length must be <= 100000 m (got 100050)");
}

TEST(ScenarioLoader, ObstacleOverlappingTheEgoIsRejected) {
  const json base = base_document();
  // Ego at s = 10, 4.8 x 1.9. Side by side with 0.05 m between the long sides: fine; 0.05 m of
  // overlap: rejected. Same with the ends.
  EXPECT_TRUE(
      parse_scenario(with(with(base, "/obstacles/0/s", 10.0), "/obstacles/0/l", 1.95).dump(), "t")
          .ok());
  EXPECT_EQ(error_of(with(with(base, "/obstacles/0/s", 10.0), "/obstacles/0/l", 1.85)),
            "t.json: /obstacles/0: footprint overlaps the ego at t = 0 (obstacle at s = 10, l = "
            "1.85 m; ego at s = 10, l = 0 m)");
  EXPECT_TRUE(parse_scenario(with(base, "/obstacles/0/s", 14.85).dump(), "t").ok());
  EXPECT_NE(error_of(with(base, "/obstacles/0/s", 14.75)).find("/obstacles/0: footprint overlaps"),
            std::string::npos);
  // A crossing obstacle (heading pi/2) in front: its length now runs across the road.
  json crossing =
      with(with(base, "/obstacles/0/s", 14.0), "/obstacles/0/heading", std::numbers::pi / 2);
  crossing = with(crossing, "/obstacles/0/width", 0.5);
  EXPECT_TRUE(parse_scenario(crossing.dump(), "t").ok());  // 14 - 0.25 > 12.4
  crossing = with(crossing, "/obstacles/0/width", 3.5);
  EXPECT_NE(error_of(crossing).find("footprint overlaps"), std::string::npos);
}

TEST(ScenarioLoader, WaypointTimesMustIncreaseStrictly) {
  json doc = with(base_document(), "/obstacles/2/waypoints",
                  json::array({{1.0, 120.0, 0.0}, {1.0, 121.0, 0.0}}));
  EXPECT_EQ(error_of(doc),
            "t.json: /obstacles/2/waypoints/1/0: waypoint times must increase strictly: must be "
            "> 1 s, the previous waypoint's (got 1)");
  doc = with(base_document(), "/obstacles/2/waypoints", json::array());
  EXPECT_EQ(error_of(doc),
            "t.json: /obstacles/2/waypoints: must have at least one [t, s, l] waypoint (got an "
            "empty array)");
  doc = without(base_document(), "/obstacles/2/waypoints");
  EXPECT_EQ(error_of(doc), "t.json: /obstacles/2: missing required key 'waypoints'");
}

TEST(ScenarioLoader, DuplicateKeysAreRejectedAtEveryLevel) {
  const std::string text = base_document().dump();
  auto inject = [&](const std::string& anchor, const std::string& extra) {
    std::string t = text;
    const auto at = t.find(anchor);
    EXPECT_NE(at, std::string::npos) << anchor;
    t.insert(at + anchor.size(), extra);
    return parse_scenario(t, "t.json");
  };
  auto top = inject("{", "\"name\":\"x\",");
  ASSERT_FALSE(top.ok());
  EXPECT_EQ(top.error().message, "t.json: /name: duplicate key 'name' (each key may appear once)");
  auto ego = inject("\"ego\":{", "\"width\":1.0,");
  ASSERT_FALSE(ego.ok());
  EXPECT_EQ(ego.error().message,
            "t.json: /ego/width: duplicate key 'width' (each key may appear once)");
  auto deep = inject("\"waypoints\":[[1.0,120.0,0.0],[3.0,120.0,3.0]]", ",\"id\":\"c\"");
  ASSERT_FALSE(deep.ok());
  EXPECT_EQ(deep.error().message,
            "t.json: /obstacles/2/id: duplicate key 'id' (each key may appear once)");
}

TEST(ScenarioLoader, SyntaxErrorsNameThePointerAndThePosition) {
  const std::string text =
      "{\"schema\": \"apfplan.scenario/1\",\n \"ego\": {\"s\": 1.0,\n \"l\": }}";
  const auto result = parse_scenario(text, "t.json");
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().message.rfind("t.json: /ego/l: invalid JSON at line 3, column ", 0), 0u)
      << result.error().message;
  const auto overflow = parse_scenario("{\"schema\": 1e400}", "t.json");
  ASSERT_FALSE(overflow.ok());
  EXPECT_EQ(overflow.error().message.rfind("t.json: /schema: number out of range", 0), 0u)
      << overflow.error().message;
}

TEST(ScenarioLoader, MessagesAreOnePrintableLineOfBoundedLength) {
  json doc = base_document();
  doc["ego"][std::string(2000, 'k') + "\n\xc3\xa9"] = 1;
  const std::string message = error_of(doc);
  EXPECT_TRUE(is_one_printable_line(message)) << message;
  EXPECT_LE(message.size(), std::string("t.json: ").size() + 300);
  EXPECT_EQ(message.rfind("t.json: /ego/kkkk", 0), 0u);
  EXPECT_EQ(message.substr(message.size() - 3), "...");

  // Every mutation of every field of the base document into a bad value of each type gives
  // one line that names the file and a pointer, and never throws.
  const std::vector<json> bad_values = {json(),       json(true),    json(-1e300),   json(1e300),
                                        json("x\nY"), json::array(), json::object(), json(-1)};
  const json flat = base_document().flatten();
  int rejected = 0;
  for (const auto& item : flat.items()) {
    for (const auto& bad : bad_values) {
      json mutated = base_document();
      mutated[json::json_pointer(item.key())] = bad;
      const auto result = parse_scenario(mutated.dump(), "t.json");
      if (result) continue;
      ++rejected;
      const std::string& m = result.error().message;
      EXPECT_TRUE(is_one_printable_line(m)) << m;
      EXPECT_EQ(m.rfind("t.json: /", 0), 0u) << m;
    }
  }
  EXPECT_GT(rejected, 100);
}

TEST(ScenarioLoader, RandomByteEditsNeverEscapeAsExceptionsOrMultiLineErrors) {
  const std::string original = kFullDocument;
  std::mt19937 rng(12345);
  std::uniform_int_distribution<std::size_t> position(0, original.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), edits(1, 3), op(0, 2);
  int rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = original;
    for (int e = edits(rng); e > 0; --e) {
      const std::size_t at = position(rng) % text.size();
      switch (op(rng)) {
        case 0:
          text[at] = static_cast<char>(byte(rng));
          break;
        case 1:
          text.erase(at, 1);
          break;
        default:
          text.insert(at, 1, "{}[],:\"0-e."[static_cast<std::size_t>(byte(rng)) % 12]);
      }
    }
    const auto result = parse_scenario(text, "t.json");
    if (result) continue;
    ++rejected;
    const std::string& m = result.error().message;
    EXPECT_TRUE(is_one_printable_line(m)) << m;
    EXPECT_EQ(m.rfind("t.json: /", 0), 0u) << m;
    EXPECT_EQ(m.find("internal error"), std::string::npos) << m;
  }
  EXPECT_GT(rejected, 1000);
}

TEST(ScenarioLoader, NonJsonInputGivesACleanError) {
  EXPECT_EQ(parse_scenario("", "e.json").error().message,
            "e.json: /: empty file, expected a JSON object");
  EXPECT_EQ(parse_scenario(" \n\t", "e.json").error().message,
            "e.json: /: empty file, expected a JSON object");
  EXPECT_EQ(parse_scenario(std::string("{\"a\"\0:1}", 8), "b.json").error().message,
            "b.json: /: binary data, expected JSON text (byte 0x00 at line 1, column 5)");
  const auto utf8 = parse_scenario("{\"schema\": \"\xff\"}", "u.json");
  ASSERT_FALSE(utf8.ok());
  EXPECT_EQ(utf8.error().message.rfind("u.json: /schema: invalid JSON at line 1", 0), 0u)
      << utf8.error().message;
  EXPECT_TRUE(is_one_printable_line(utf8.error().message));
  const auto deep = parse_scenario(std::string(1000000, '['), "d.json");
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.error().message.find("nesting deeper than 64 levels"), std::string::npos);
}

}  // namespace
}  // namespace apfplan
