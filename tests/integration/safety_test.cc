// Safety in the closed loop, for every guide line: a pedestrian who starts to cross
// late is missed by braking at vehicle.a_emergency, and a cyclist on a one-lane road is passed
// no faster than Eq. 4 allows at the gap the ego keeps (or not passed at all).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "core/field/safety_margin.h"
#include "core/params/registry.h"
#include "integration_util.h"

namespace apfplan {
namespace {

using testing::simulate;

// A straight one-lane road of `lane_width` (l in [-w/2, w/2]), the ego at s = 10 cruising at
// 9.72 m/s for `duration` s, and the given obstacles.
Scenario one_lane(double lane_width, const nlohmann::json& obstacles, double duration,
                  const nlohmann::json& planner = nlohmann::json::object()) {
  nlohmann::json doc = {
      {"schema", "apfplan.scenario/1"},
      {"name", "safety"},
      {"road",
       {{"origin", {{"x", 0.0}, {"y", 0.0}, {"heading", 0.0}}},
        {"segments", {{{"length", 400.0}, {"curvature", 0.0}}}},
        {"lane_width", lane_width},
        {"lanes_left", 0},
        {"lanes_right", 0}}},
      {"ego",
       {{"s", 10.0}, {"l", 0.0}, {"speed", 9.72}, {"accel", 0.0}, {"length", 4.8},
        {"width", 1.9}, {"mass", 1500.0}, {"target_speed", 9.72}}},
      {"obstacles", obstacles},
      {"simulation", {{"duration", duration}, {"dt", 0.1}, {"tracking", "ideal"}, {"seed", 1}}}};
  if (!planner.empty()) doc["planner"] = planner;
  auto s = parse_scenario(doc.dump(), "safety_test");
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return std::move(s).value();
}

int collision_steps_with(const SimulationResult& r, const std::string& id) {
  int n = 0;
  for (const ObstacleRecord& o : r.obstacles) n += o.id == id && o.distance <= 0.0;
  return n;
}

// A pedestrian who waits beside the road (l = -2.2) and starts to cross at 0.8 m/s at t = 2 s,
// when the ego's front (cruising at 9.72 m/s since t = 0) is one second of travel beyond the
// stopping distance at vehicle.a_emergency (with its jerk ramp) from the pedestrian's near
// edge. It is in the ego's lane from t = 3.2 s to 6.3 s: a comfortable stop (16.7 m) reaches
// its line while it is there.
Scenario late_crosser(const nlohmann::json& planner = nlohmann::json::object()) {
  const Params p = default_params();
  const double v = 9.72, a = -p.vehicle.a_emergency, j = p.vehicle.jerk_emergency;
  const double stopping = v * v / (2.0 * a) + v * a / (2.0 * j);  // stop_profile's distance
  const double front_at_start = 10.0 + 2.4 + v * 2.0;
  const double s_ped = front_at_start + stopping + v * 1.0 + 0.3;
  const nlohmann::json ped = {
      {"id", "ped"}, {"kind", "pedestrian"}, {"length", 0.6}, {"width", 0.6}, {"mass", 70.0},
      {"s", s_ped}, {"l", -2.2}, {"heading", 1.5708}, {"speed", 0.8}, {"accel", 0.0},
      {"motion", "constant_velocity"}, {"start_time", 2.0}};
  return one_lane(3.5, nlohmann::json::array({ped}), 8.0, planner);
}

TEST(Safety, APedestrianWhoStartsToCrossLateIsMissedByEmergencyBraking) {
  const Scenario sc = late_crosser();
  for (const Guide g : kAllGuides) {
    const SimulationResult r = simulate(sc, g);
    EXPECT_EQ(collision_steps_with(r, "ped"), 0) << to_string(g);
    int emergency = 0;
    for (const EgoRecord& e : r.ego) emergency += e.status == PlanStatus::kEmergency;
    EXPECT_GT(emergency, 0) << to_string(g);  // the comfortable limits do not suffice here
    for (const EgoRecord& e : r.ego) {
      if (e.status == PlanStatus::kEmergency) {
        EXPECT_EQ(e.reason, PlanReason::kEmergency);
      }
    }
  }
}

TEST(Safety, WithoutEmergencyBrakingTheLateCrosserIsHit) {
  // The same scenario with the emergency limits set to the comfortable ones: the check that
  // the case above needs more than speed_qp.a_min and jerk_max.
  const Params p = default_params();
  const Scenario sc = late_crosser(
      {{"vehicle", {{"a_emergency", p.speed_qp.a_min}, {"jerk_emergency", p.speed_qp.jerk_max}}}});
  int hit = 0;
  for (const Guide g : kAllGuides) hit += collision_steps_with(simulate(sc, g), "ped") > 0;
  EXPECT_EQ(hit, 4);
}

// Every step beside the cyclist (longitudinal overlap), the ego's speed is at most Eq. 4's
// speed at the gap it keeps there, plus 0.3 m/s; returns the steps beside it. The gap is the
// footprints' least distance (obstacles.csv `distance`), which is the lateral gap while the
// ego is parallel to the road and the true clearance while it turns back into its lane (its
// centre's lateral gap is then smaller than its rear's).
int expect_eq4_beside(const SimulationResult& r, const std::string& id, const std::string& what) {
  int beside = 0;
  for (std::size_t k = 0; k < r.obstacles.size(); ++k) {
    const ObstacleRecord& o = r.obstacles[k];
    if (o.id != id || !o.overlap) continue;
    const EgoRecord& e = r.ego[k];  // one obstacle: records align with the steps
    ++beside;
    EXPECT_LE(e.speed, eq4_speed(o.distance) + 0.3)
        << what << " t = " << o.t << " gap " << o.distance << " (lateral " << o.lateral_gap << ")";
  }
  return beside;
}

nlohmann::json cyclist(double s, double l, double speed) {
  return {{"id", "bike"}, {"kind", "bicycle"}, {"length", 1.8}, {"width", 0.6}, {"mass", 90.0},
          {"s", s}, {"l", l}, {"heading", 0.0}, {"speed", speed}, {"accel", 0.0},
          {"motion", "lane_follow"}};
}

// The least distance along s from the ego's front to the obstacle's rear over the steps at
// which the obstacle is ahead (infinity when it never is).
double least_distance_behind(const Scenario& sc, const SimulationResult& r, const std::string& id) {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.obstacles.size(); ++k) {
    const ObstacleRecord& o = r.obstacles[k];
    if (o.id != id) continue;
    const double d = (o.s - 0.5 * o.length) - (r.ego[k].s + 0.5 * sc.ego.length);
    if (d >= 0.0) least = std::min(least, d);
  }
  return least;
}

TEST(Safety, ACyclistAtTheEdgeOfAOneLaneRoadIsPassedNoFasterThanEq4AllowsOrNotAtAll) {
  // A cyclist at the right edge of a 3.5 m lane (l = -1.2) at 4 m/s, 30 m ahead. Passed, the
  // ego keeps to Eq. 4's speed at every step beside it; not passed, it came up behind the
  // cyclist (within 10 m: 2.5 s of the cyclist's travel) and was never beside it.
  const Scenario sc = one_lane(3.5, nlohmann::json::array({cyclist(45.0, -1.2, 4.0)}), 12.0);
  for (const Guide g : kAllGuides) {
    const SimulationResult r = simulate(sc, g);
    EXPECT_EQ(r.collisions, 0) << to_string(g);
    const int beside = expect_eq4_beside(r, "bike", std::string(to_string(g)));
    const RunMetrics m = compute_metrics(sc, sc.params, r, std::string(to_string(g)), "adaptive");
    if (beside == 0) {
      EXPECT_FALSE(testing::clearance_of(m, "bike").overtaken) << to_string(g);
      EXPECT_LT(least_distance_behind(sc, r, "bike"), 10.0) << to_string(g);
    }
  }
}

TEST(Safety, ASlowCyclistOnTheEdgeIsPassedSlowly) {
  // A cyclist at 1 m/s near the right edge of a 3.5 m lane (l = -1.3): with its centre at
  // most 0.77 m left of the lane centre (the band ends 0.8 m off it) the ego keeps at most
  // 0.82 m from it, where Eq. 4 allows 4.4 m/s. The ego passes it, and no faster.
  const Scenario sc = one_lane(3.5, nlohmann::json::array({cyclist(45.0, -1.3, 1.0)}), 14.0);
  for (const Guide g : kAllGuides) {
    const SimulationResult r = simulate(sc, g);
    EXPECT_EQ(r.collisions, 0) << to_string(g);
    const int beside = expect_eq4_beside(r, "bike", std::string(to_string(g)));
    EXPECT_GT(beside, 0) << to_string(g);
    const RunMetrics m = compute_metrics(sc, sc.params, r, std::string(to_string(g)), "adaptive");
    EXPECT_TRUE(testing::clearance_of(m, "bike").overtaken) << to_string(g);
  }
}

}  // namespace
}  // namespace apfplan
