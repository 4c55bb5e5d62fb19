// The CommonRoad import against the files themselves, read here with pugixml apart from the
// importer: the smoothed reference line follows the route's lanelet centre polyline, Frenet
// round trips hold on it, the imported obstacles are where the file's states put them at
// their time steps, and the lane widths are those between the lanelets' bounds.
#include "core/commonroad/importer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>
#include <string>

#include "core/eval/goal_reached.h"
#include "core/geometry/frenet.h"
#include "core/scenario/point_road.h"
#include "core/sim/obstacle_motion.h"
#include "tests/common/shared_data.h"

namespace apfplan {
namespace {

using Polyline = std::vector<std::array<double, 2>>;

// The three CommonRoad files of the import tests are read in ../shared; the broken files made
// here are in tests/data/commonroad/bad.
const std::string kData = testing::shared_commonroad().string() + "/";
const std::string kBad = std::string(APFPLAN_SOURCE_DIR) + "/tests/data/commonroad/bad/";
const char* const kFiles[] = {"USA_US101-3_3_T-1.xml", "ZAM_Tutorial-1_2_T-1.xml", "DEU_Test-1_1_T-1.xml"};

Scenario load(const std::string& file) {
  auto s = load_commonroad(kData + file);
  EXPECT_TRUE(s.ok()) << (s ? "" : s.error().message);
  return std::move(s).value();
}

pugi::xml_document parse(const std::string& file) {
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_file((kData + file).c_str()));
  return doc;
}

double num(pugi::xml_node n) { return std::stod(n.child_value()); }

Polyline bound(pugi::xml_node lanelet, const char* side) {
  Polyline out;
  for (auto p : lanelet.child(side).children("point")) out.push_back({num(p.child("x")), num(p.child("y"))});
  return out;
}

pugi::xml_node lanelet(const pugi::xml_document& doc, const std::string& id) {
  return doc.child("commonRoad").find_child_by_attribute("lanelet", "id", id.c_str());
}

double distance_to(const Polyline& line, double x, double y) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const double ex = line[i + 1][0] - line[i][0], ey = line[i + 1][1] - line[i][1];
    const double f = std::clamp(((x - line[i][0]) * ex + (y - line[i][1]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    best = std::min(best, std::hypot(x - line[i][0] - f * ex, y - line[i][1] - f * ey));
  }
  return best;
}

// The reference lanelets' centre polyline straight from the file: midpoints of the bounds'
// vertex pairs, lanelet after lanelet; each must be the file's successor of the one before.
Polyline route_centre(const Scenario& sc, const pugi::xml_document& doc) {
  Polyline centre;
  std::string previous;
  for (const LaneletShape& l : sc.commonroad->lanelets) {
    if (!l.reference) continue;
    const pugi::xml_node n = lanelet(doc, l.id);
    if (!previous.empty()) {
      EXPECT_TRUE(lanelet(doc, previous).find_child_by_attribute("successor", "ref", l.id.c_str()))
          << "lanelet " << l.id << " is not a successor of " << previous;
    }
    previous = l.id;
    const Polyline left = bound(n, "leftBound"), right = bound(n, "rightBound");
    for (std::size_t i = 0; i < left.size(); ++i) {
      centre.push_back({0.5 * (left[i][0] + right[i][0]), 0.5 * (left[i][1] + right[i][1])});
    }
  }
  return centre;
}

TEST(CommonRoadImport, ReferenceLineFollowsTheRouteCentre) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  for (const char* file : kFiles) {
    const Scenario sc = load(file);
    const auto doc = parse(file);
    const Polyline centre = route_centre(sc, doc);
    ASSERT_GE(centre.size(), 2u) << file;
    // Within the map's tolerance (reading 49) in x and y, and the distance between samples.
    const double near = std::sqrt(2.0) * kMapReferenceTolerance + 0.01;
    const double worst = max_distance_to_polyline(sc.reference_line, centre, 0.1);
    EXPECT_LT(worst, near) << file;
    // And the other way: every centre vertex the line spans lies near it.
    for (const auto& p : centre) {
      double s = 0.0, l = 0.0;
      xy_to_frenet(sc.reference_line, p[0], p[1], s, l);
      if (s > 0.0 && s < sc.reference_line.length()) {
        EXPECT_LT(std::abs(l), near) << file;
      }
    }
  }
}

TEST(CommonRoadImport, FrenetRoundTripsOnTheImportedLine) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  for (const char* file : kFiles) {
    const Scenario sc = load(file);
    const ReferenceLine& line = sc.reference_line;
    for (double s = 0.5; s < line.length() - 0.5; s += 1.7) {
      const std::vector<double> edges = sc.road.edges_at(s);
      for (double l = edges.front(); l <= edges.back(); l += 0.5) {
        double x = 0, y = 0, s2 = 0, l2 = 0;
        frenet_to_xy(line, s, l, x, y);
        xy_to_frenet(line, x, y, s2, l2);
        ASSERT_NEAR(s2, s, 1e-6) << file << " s=" << s << " l=" << l;
        ASSERT_NEAR(l2, l, 1e-6) << file << " s=" << s << " l=" << l;
      }
    }
  }
}

TEST(CommonRoadImport, ObstaclesAreWhereTheFileSays) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  for (const char* file : kFiles) {
    const Scenario sc = load(file);
    const auto doc = parse(file);
    const double dt = sc.params.simulation.dt;
    int checked = 0;
    for (const ObstacleSpec& obs : sc.obstacles) {
      pugi::xml_node node;
      for (auto o : doc.child("commonRoad").children()) {
        if (std::string(o.attribute("id").value()) == obs.id && std::string(o.name()).find("bstacle") != std::string::npos) node = o;
      }
      ASSERT_TRUE(node) << file << " " << obs.id;
      std::vector<pugi::xml_node> states = {node.child("initialState")};
      for (auto st : node.child("trajectory").children("state")) states.push_back(st);
      const auto rect = node.child("shape").child("rectangle");
      EXPECT_DOUBLE_EQ(obs.length, num(rect.child("length")));
      EXPECT_DOUBLE_EQ(obs.width, num(rect.child("width")));
      for (auto st : states) {
        const double t = num(st.child("time").child("exact")) * dt;
        const ObstacleState o = obstacle_state_at(obs, sc.reference_line, t);
        double x = num(st.child("position").child("point").child("x"));
        double y = num(st.child("position").child("point").child("y"));
        const double heading = num(st.child("orientation").child("exact"));
        if (const auto c = rect.child("center")) {  // the shape's offset, in the obstacle's frame
          x += std::cos(heading) * num(c.child("x")) - std::sin(heading) * num(c.child("y"));
          y += std::sin(heading) * num(c.child("x")) + std::cos(heading) * num(c.child("y"));
        }
        EXPECT_NEAR(o.x, x, 1e-6) << file << " " << obs.id << " t=" << t;
        EXPECT_NEAR(o.y, y, 1e-6) << file << " " << obs.id << " t=" << t;
        EXPECT_NEAR(normalize_angle(o.heading - heading), 0.0, 1e-6) << file << " " << obs.id;
        if (obs.motion == MotionKind::kTrajectory) {
          EXPECT_NEAR(o.speed, num(st.child("velocity").child("exact")), 1e-9);
        }
        ++checked;
      }
    }
    EXPECT_GT(checked, 0) << file;
  }
}

TEST(CommonRoadImport, LaneWidthsAreThoseBetweenTheBounds) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  for (const char* file : kFiles) {
    const Scenario sc = load(file);
    const auto doc = parse(file);
    int checked = 0;
    // Every lanelet beside the route: its width at each centre vertex (the distances to its
    // two bounds) against the lane of the imported road it falls in.
    for (const LaneletShape& shape : sc.commonroad->lanelets) {
      const pugi::xml_node n = lanelet(doc, shape.id);
      const Polyline left = bound(n, "leftBound"), right = bound(n, "rightBound");
      for (std::size_t i = 0; i < left.size(); ++i) {
        const double cx = 0.5 * (left[i][0] + right[i][0]), cy = 0.5 * (left[i][1] + right[i][1]);
        const double width = distance_to(left, cx, cy) + distance_to(right, cx, cy);
        double s = 0.0, l = 0.0;
        xy_to_frenet(sc.reference_line, cx, cy, s, l);
        if (s < 1.0 || s > sc.reference_line.length() - 1.0) continue;
        const std::vector<double> e = sc.road.edges_at(s);
        const std::vector<double> before = sc.road.edges_at(s - 1.0), after = sc.road.edges_at(s + 1.0);
        for (std::size_t k = 0; k + 1 < e.size(); ++k) {
          // Where a lane ends (the map names no neighbour beyond), its width drops to 0 within a
          // metre: that joint is the lane's end, not a width to compare.
          const bool ends_here = std::abs((after[k + 1] - after[k]) - (before[k + 1] - before[k])) > 0.5;
          if (!ends_here && l > e[k] && l < e[k + 1] && std::abs(l - 0.5 * (e[k] + e[k + 1])) < 0.5) {
            EXPECT_NEAR(e[k + 1] - e[k], width, 0.05) << file << " lanelet " << shape.id << " vertex " << i;
            ++checked;
          }
        }
      }
    }
    EXPECT_GT(checked, 10) << file;
  }
}

TEST(CommonRoadImport, KeepsTheGoalAndTheSource) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  const Scenario sc = load("USA_US101-3_3_T-1.xml");
  ASSERT_TRUE(sc.goal && sc.commonroad);
  EXPECT_DOUBLE_EQ(sc.goal->t_from, 3.0);
  EXPECT_DOUBLE_EQ(sc.goal->t_to, 3.1);
  ASSERT_TRUE(sc.goal->speed);
  EXPECT_DOUBLE_EQ((*sc.goal->speed)[1], 8.6007);
  ASSERT_EQ(sc.goal->areas.size(), 1u);
  EXPECT_EQ(sc.goal->areas[0].name, "lanelet 31");
  EXPECT_EQ(sc.commonroad->benchmark_id, "USA_US101-3_3_T-1");
  EXPECT_EQ(sc.commonroad->version, "2018b");
  EXPECT_EQ(sc.commonroad->planning_problem, "396");
  EXPECT_EQ(sc.obstacles.size(), 12u);
  EXPECT_EQ(sc.road.lanes_left, 0);
  EXPECT_EQ(sc.road.lanes_right, 5);  // the most any lanelet of the road has beside it
  EXPECT_TRUE(sc.road.ends);          // a map's road ends with its last lanelet (reading 60)
  EXPECT_NEAR(sc.params.simulation.duration, 3.1, 1e-12);
  // The ego starts on the reference line's lanelet, at the file's position.
  double x = 0, y = 0;
  frenet_to_xy(sc.reference_line, sc.ego.s, sc.ego.l, x, y);
  EXPECT_NEAR(x, 0.0, 1e-6);
  EXPECT_NEAR(y, 0.0, 1e-6);
  EXPECT_TRUE(sc.goal->areas[0].contains(x, y));

  const Scenario zam = load("ZAM_Tutorial-1_2_T-1.xml");
  EXPECT_EQ(zam.commonroad->version, "2020a");
  ASSERT_EQ(zam.obstacles.size(), 3u);
  int statics = 0;
  for (const ObstacleSpec& o : zam.obstacles) statics += o.motion == MotionKind::kStatic;
  EXPECT_EQ(statics, 1);  // the parked vehicle
}

TEST(Goal, ReachedOnlyInsideTimeAreaAndIntervals) {
  GoalSpec goal;
  goal.t_from = 1.0;
  goal.t_to = 2.0;
  GoalArea box;
  box.polygon = {{10, -2}, {20, -2}, {20, 2}, {10, 2}};
  goal.areas = {box};
  goal.speed = std::array<double, 2>{5.0, 8.0};
  goal.heading = std::array<double, 2>{5.9, 6.7};  // around 2 pi: heading 0.1 is inside
  std::vector<EgoRecord> ego(4);
  for (std::size_t i = 0; i < ego.size(); ++i) {
    ego[i].t = 0.5 * static_cast<double>(i);
    ego[i].x = 6.0 * ego[i].t + 5.0;
    ego[i].speed = 6.0;
    ego[i].heading = 0.1;
  }
  // x: 5, 8, 11, 14 at t 0, 0.5, 1, 1.5: first inside the box at t = 1.
  GoalOutcome out = evaluate_goal(goal, ego);
  EXPECT_TRUE(out.reached);
  EXPECT_DOUBLE_EQ(out.time, 1.0);
  for (auto& e : ego) e.speed = 9.0;
  EXPECT_FALSE(evaluate_goal(goal, ego).reached);
  for (auto& e : ego) {
    e.speed = 6.0;
    e.heading = -0.5;
  }
  EXPECT_FALSE(evaluate_goal(goal, ego).reached);
  for (auto& e : ego) e.heading = 0.1;
  goal.t_to = 0.9;
  goal.t_from = 0.0;
  EXPECT_FALSE(evaluate_goal(goal, ego).reached);  // in time only before the box
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

TEST(TrajectoryMotion, InterpolatesBetweenStatesAndExistsFromTheFirstToTheLast) {
  auto line = ReferenceLine::build({}, {{200.0, 0.0, 0.0}});
  ASSERT_TRUE(line.ok());
  ObstacleSpec obs;
  obs.motion = MotionKind::kTrajectory;
  obs.trajectory = {{0.5, 10.0, 1.0, 3.0, 4.0}, {1.5, 14.0, 3.0, -3.0, 6.0}};
  // It exists from its first state to its last, not before or after.
  EXPECT_FALSE(obs.exists_at(0.0));
  EXPECT_FALSE(obs.exists_at(0.49));
  EXPECT_TRUE(obs.exists_at(0.5));
  EXPECT_TRUE(obs.exists_at(1.5));
  EXPECT_FALSE(obs.exists_at(1.51));
  ObstacleState o = obstacle_state_at(obs, *line, 0.5);
  EXPECT_DOUBLE_EQ(o.speed, 4.0);
  // Halfway: linear in position and speed, the heading along the shorter turn (3 -> -3 rad
  // passes pi), the acceleration of the interval.
  o = obstacle_state_at(obs, *line, 1.0);
  EXPECT_NEAR(o.x, 12.0, 1e-12);
  EXPECT_NEAR(o.y, 2.0, 1e-12);
  EXPECT_NEAR(o.speed, 5.0, 1e-12);
  EXPECT_NEAR(o.accel, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(o.heading), 3.14159265358979, 1e-9);
  // At the last state: there.
  o = obstacle_state_at(obs, *line, 1.5);
  EXPECT_DOUBLE_EQ(o.x, 14.0);
  EXPECT_DOUBLE_EQ(o.speed, 6.0);
  EXPECT_NEAR(o.heading, -3.0, 1e-12);
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The corpus's broken file with its one fault undone: the small scenario of generate.py.
std::string small_scenario() {
  return replaced(read_text(kBad + "negative_size.xml"), "<length>-4.5</length>", "<length>4.5</length>");
}

TEST(CommonRoadImport, TypesShapesAndBothFormats) {
  auto base = import_commonroad(small_scenario(), "s.xml");
  ASSERT_TRUE(base.ok()) << base.error().message;
  const auto& obs = base->scenario["obstacles"];
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs[0]["motion"], "trajectory");
  EXPECT_EQ(obs[1]["motion"], "static");  // parkedVehicle
  EXPECT_EQ(obs[1]["kind"], "vehicle");
  // Lanelet 1 has a neighbour on the left, its successor 2 none: the road keeps that lane, of no
  // width beside lanelet 2.
  EXPECT_EQ(base->scenario["road"]["lanes_left"], 1);
  EXPECT_TRUE(base->warnings.empty());
  const auto& edges = base->scenario["road"]["lane_edges"];
  const auto& last = edges[edges.size() - 1]["l"];
  EXPECT_NEAR(last[2].get<double>() - last[1].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(edges[0]["l"][2].get<double>() - edges[0]["l"][1].get<double>(), 3.5, 0.01);

  // A circle becomes its bounding square, with a warning; a bus a truck.
  std::string text = replaced(small_scenario(), "<rectangle><length>4.5</length><width>2.0</width></rectangle>",
                              "<circle><radius>1.5</radius></circle>");
  text = replaced(text, "<type>car</type>", "<type>bus</type>");
  auto circle = import_commonroad(text, "s.xml");
  ASSERT_TRUE(circle.ok()) << circle.error().message;
  EXPECT_DOUBLE_EQ(circle->scenario["obstacles"][0]["length"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(circle->scenario["obstacles"][0]["width"].get<double>(), 3.0);
  EXPECT_EQ(circle->scenario["obstacles"][0]["kind"], "truck");
  ASSERT_EQ(circle->warnings.size(), 1u);
  EXPECT_NE(circle->warnings[0].find("shape/circle: circle taken as its bounding square"), std::string::npos)
      << circle->warnings[0];

  // The same scenario in format 2018b: <obstacle> with <role>.
  std::string old = replaced(small_scenario(), "commonRoadVersion=\"2020a\"", "commonRoadVersion=\"2018b\"");
  old = replaced(old, "<dynamicObstacle id=\"10\">", "<obstacle id=\"10\"><role>dynamic</role>");
  old = replaced(old, "</dynamicObstacle>", "</obstacle>");
  old = replaced(old, "<staticObstacle id=\"11\">", "<obstacle id=\"11\"><role>static</role>");
  old = replaced(old, "</staticObstacle>", "</obstacle>");
  old = replaced(old, "<type>car</type>", "<type>motorcycle</type>");
  auto v2018 = import_commonroad(old, "s.xml");
  ASSERT_TRUE(v2018.ok()) << v2018.error().message;
  EXPECT_EQ(v2018->scenario["obstacles"][0]["kind"], "vehicle");
  EXPECT_EQ(v2018->scenario["obstacles"][0]["mass"], 250.0);
  EXPECT_EQ(v2018->scenario["obstacles"][1]["motion"], "static");
  EXPECT_EQ(v2018->scenario["commonroad"]["version"], "2018b");
  // A 2020a element in a 2018b file is refused.
  const auto mixed = import_commonroad(replaced(old, "<obstacle id=\"11\"><role>static</role>", "<staticObstacle id=\"11\">"), "s.xml");
  EXPECT_FALSE(mixed.ok());
}

TEST(CommonRoadImport, PlanningProblemById) {
  EXPECT_TRUE(import_commonroad(small_scenario(), "s.xml", "100").ok());
  const auto missing = import_commonroad(small_scenario(), "s.xml", "7");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "s.xml: /commonRoad: no <planningProblem> with id '7'");
}

}  // namespace
}  // namespace apfplan
