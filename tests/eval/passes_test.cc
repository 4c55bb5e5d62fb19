// The per-pass computation of core/eval/passes.h on constructed records: the band of Eq. 4
// step by step, the crossing test, the room filter on both sides (with and without another
// obstacle beside), the lane-centre gap on one- and two-lane roads, the OLS fit; and, on a
// real closed-loop run, the identities the counts must satisfy.
#include "core/eval/passes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/eval/metrics.h"
#include "core/sim/simulator.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

constexpr double kEgoWidth = 1.9, kEgoLength = 4.8;

struct ObstacleAt {
  std::string id = "o";
  std::string kind = "vehicle";
  double length = 4.8, width = 1.9, l = 0.6, speed = 0.0, heading = 0.0;
  std::string motion = "static";
};

// A straight road of lanes `lane_width` wide, the ego at s = 10.
Scenario make_scenario(double lane_width, int lanes_left, int lanes_right,
                       const std::vector<ObstacleAt>& obstacles) {
  nlohmann::ordered_json doc = {{"schema", "apfplan.scenario/1"},
                                {"name", "passes_test"},
                                {"road",
                                 {{"origin", {{"x", 0.0}, {"y", 0.0}, {"heading", 0.0}}},
                                  {"segments", {{{"length", 400.0}, {"curvature", 0.0}}}},
                                  {"lane_width", lane_width},
                                  {"lanes_left", lanes_left},
                                  {"lanes_right", lanes_right}}},
                                {"ego",
                                 {{"s", 10.0},
                                  {"l", 0.0},
                                  {"speed", 10.0},
                                  {"length", kEgoLength},
                                  {"width", kEgoWidth},
                                  {"mass", 1500.0},
                                  {"target_speed", 10.0}}},
                                {"obstacles", nlohmann::ordered_json::array()}};
  double s = 100.0;
  for (const ObstacleAt& o : obstacles) {
    nlohmann::ordered_json j = {{"id", o.id},       {"kind", o.kind},    {"length", o.length},
                                {"width", o.width}, {"mass", 1500.0},    {"s", s},
                                {"l", o.l},         {"motion", o.motion}};
    if (o.motion != "static") j["speed"] = o.speed;
    j["heading"] = o.heading;
    doc["obstacles"].push_back(j);
    s += 50.0;
  }
  auto parsed = parse_scenario(doc.dump(), "passes_test.json");
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  return std::move(parsed).value();
}

// One step: the ego at (s, l) with a speed; each obstacle as placed by `at`.
struct StepObstacle {
  double s, l, width = 1.9, length = 4.8, speed = 0.0, heading = 0.0;
};

void add_step(SimulationResult& r, double ego_s, double ego_l, double ego_speed,
              const std::vector<StepObstacle>& obstacles, const Scenario& scenario) {
  EgoRecord e;
  e.t = 0.1 * static_cast<double>(r.ego.size());
  e.s = ego_s;
  e.l = ego_l;
  e.speed = ego_speed;
  r.ego.push_back(e);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const StepObstacle& so = obstacles[i];
    ObstacleRecord o;
    o.t = e.t;
    o.id = scenario.obstacles[i].id;
    o.s = so.s;
    o.l = so.l;
    o.width = so.width;
    o.length = so.length;
    o.speed = so.speed;
    o.heading = so.heading;  // the road runs along +x from heading 0
    o.overlap = std::abs(ego_s - so.s) <= 0.5 * (kEgoLength + so.length);
    o.lateral_gap = std::abs(ego_l - so.l) - 0.5 * (kEgoWidth + so.width);
    o.distance = 1.0;
    r.obstacles.push_back(o);
  }
}

TEST(Passes, StepsAreInBandBelowOrAboveTheSpeedDependentBand) {
  const Scenario sc = make_scenario(3.5, 1, 0, {ObstacleAt{}});
  SimulationResult r;
  add_step(r, 10.0, 0.0, 10.0, {{100.0, 0.6}}, sc);  // no overlap: not in the window
  // Speeds 10 m/s (e = 0.87) and 12 m/s (e = 0.906); the obstacle at l = 0.6, W 1.9.
  const double e10 = eq4_margin(10.0), e12 = eq4_margin(12.0);
  const double base = 0.6 + 1.9;                                    // ego l at which the gap is 0
  add_step(r, 98.0, base + e10 + 0.01, 10.0, {{100.0, 0.6}}, sc);   // in band (just above e)
  add_step(r, 99.0, base + e10 - 0.01, 10.0, {{100.0, 0.6}}, sc);   // below, by 1 cm
  add_step(r, 100.0, base + e12 - 0.01, 12.0, {{100.0, 0.6}}, sc);  // below at 12 m/s, in at 10
  add_step(r, 101.0, base + e12 - 0.06, 12.0, {{100.0, 0.6}}, sc);  // below by more than 5 cm
  add_step(r, 102.0, base + 1.24, 12.0, {{100.0, 0.6}}, sc);        // just inside gap_max
  add_step(r, 103.0, base + 1.26, 12.0, {{100.0, 0.6}}, sc);        // above
  const auto passes = compute_passes(sc, sc.params, r);
  ASSERT_EQ(passes.size(), 1u);
  const PassMetrics& p = passes[0];
  EXPECT_EQ(p.kind, PassKind::kPass);
  EXPECT_EQ(p.steps, 6);
  EXPECT_EQ(p.in_band, 2);
  EXPECT_EQ(p.below, 3);
  EXPECT_EQ(p.below_5cm, 1);
  EXPECT_EQ(p.above, 1);
  EXPECT_NEAR(p.margin_min_m, e10, 1e-12);
  EXPECT_NEAR(p.margin_max_m, e12, 1e-12);
  EXPECT_EQ(p.side, 1);
  ASSERT_EQ(p.step_gap_m.size(), 6u);
  EXPECT_NEAR(p.step_gap_m[0], e10 + 0.01, 1e-12);
  EXPECT_NEAR(p.step_margin_m[2], e12, 1e-12);
  // A car 0.6 m off the centre is in the way (gap 0.6 - 1.9 < 1.25 to an ego at l = 0), and a
  // left lane of 3.5 m leaves 5.25 - 1.55 = 3.7 m >= 1.9 + e: counted.
  EXPECT_NEAR(p.centre_gap_m, 0.6 - 1.9, 1e-12);
  EXPECT_NEAR(p.room_min_m, 5.25 - 1.55, 1e-12);
  EXPECT_NEAR(p.room_excess_min_m, 5.25 - 1.55 - 1.9 - e12, 1e-12);
  EXPECT_EQ(p.filter, PassFilter::kCounted);
}

TEST(Passes, AnObstacleNeverOverlappedIsNotPassedAndAFastCrossingOneIsCrossing) {
  ObstacleAt walker{"walker", "pedestrian", 0.5, 0.5, -3.0, 1.2, 1.5707963, "constant_velocity"};
  ObstacleAt slow{"slow", "pedestrian", 0.5, 0.5, -3.0, 0.4, 1.5707963, "constant_velocity"};
  ObstacleAt far{"far", "vehicle", 4.8, 1.9, 0.0, 0.0, 0.0, "static"};
  const Scenario sc = make_scenario(3.5, 1, 0, {walker, slow, far});
  SimulationResult r;
  for (int k = 0; k < 5; ++k) {
    // walker crosses at 1.2 m/s (> planner.crossing_speed 0.5), slow at 0.4 m/s (<= 0.5)
    add_step(r, 100.0, 3.5, 8.0,
             {{100.0, -1.0 + 0.12 * k, 0.5, 0.5, 1.2, 1.5707963},
              {100.0, -1.0 + 0.04 * k, 0.5, 0.5, 0.4, 1.5707963},
              {300.0, 0.0}},
             sc);
  }
  const auto passes = compute_passes(sc, sc.params, r);
  ASSERT_EQ(passes.size(), 3u);
  EXPECT_EQ(passes[0].kind, PassKind::kCrossing);
  EXPECT_EQ(passes[0].steps, 0);
  EXPECT_EQ(passes[0].filter, PassFilter::kNotAPass);
  EXPECT_EQ(passes[1].kind, PassKind::kPass);
  EXPECT_EQ(passes[1].steps, 5);
  EXPECT_EQ(passes[2].kind, PassKind::kNotPassed);
  EXPECT_EQ(passes[2].filter, PassFilter::kNotAPass);
}

TEST(Passes, AnObstacleInTheNextLaneIsNotInTheWay) {
  const Scenario sc = make_scenario(3.5, 1, 0, {ObstacleAt{"o", "vehicle", 4.8, 1.9, 3.4}});
  SimulationResult r;
  add_step(r, 100.0, 0.0, 10.0, {{100.0, 3.4}}, sc);
  const PassMetrics p = compute_passes(sc, sc.params, r).at(0);
  EXPECT_EQ(p.kind, PassKind::kPass);
  EXPECT_EQ(p.side, -1);
  EXPECT_NEAR(p.centre_gap_m, 3.4 - 1.9, 1e-12);  // 1.5 m >= gap_max 1.25
  EXPECT_EQ(p.filter, PassFilter::kNotInWay);
}

TEST(Passes, RoomIsMeasuredToTheBandEdgeOnTheSideTheEgoPasses) {
  // Left side: lane 3.25 m, one left lane: band edge at 4.875 m. A truck 2.5 m wide at
  // l = 0.6 leaves 4.875 - 1.85 = 3.025 m; at 14 m/s e = 0.992, 1.9 + e = 2.892: room.
  {
    const Scenario sc = make_scenario(3.25, 1, 0, {ObstacleAt{"t", "truck", 10.0, 2.5, 0.6}});
    SimulationResult r;
    add_step(r, 100.0, 3.7, 14.0, {{100.0, 0.6, 2.5, 10.0}}, sc);
    const PassMetrics p = compute_passes(sc, sc.params, r).at(0);
    EXPECT_NEAR(p.room_min_m, 3.025, 1e-12);
    EXPECT_NEAR(p.room_excess_min_m, 3.025 - 1.9 - eq4_margin(14.0), 1e-12);
    EXPECT_EQ(p.filter, PassFilter::kCounted);
  }
  // The same truck 0.3 m further left (l = 0.9) leaves 2.725 m < 2.892: no room.
  {
    const Scenario sc = make_scenario(3.25, 1, 0, {ObstacleAt{"t", "truck", 10.0, 2.5, 0.9}});
    SimulationResult r;
    add_step(r, 100.0, 3.7, 14.0, {{100.0, 0.9, 2.5, 10.0}}, sc);
    const PassMetrics p = compute_passes(sc, sc.params, r).at(0);
    EXPECT_NEAR(p.room_min_m, 2.725, 1e-12);
    EXPECT_EQ(p.filter, PassFilter::kNoRoom);
  }
  // Right side: a car at l = -0.6 passed on its right with no lane to the right: the band
  // edge at -1.75 leaves -1.55 - (-1.75) = 0.2 m: no room.
  {
    const Scenario sc = make_scenario(3.5, 1, 0, {ObstacleAt{"c", "vehicle", 4.8, 1.9, -0.6}});
    SimulationResult r;
    add_step(r, 100.0, -1.0, 10.0, {{100.0, -0.6}}, sc);
    const PassMetrics p = compute_passes(sc, sc.params, r).at(0);
    EXPECT_EQ(p.side, -1);
    EXPECT_NEAR(p.room_min_m, 0.2, 1e-12);
    EXPECT_EQ(p.filter, PassFilter::kNoRoom);
  }
  // With one lane to the right the right edge is at -5.25: 3.7 m of room.
  {
    const Scenario sc = make_scenario(3.5, 0, 1, {ObstacleAt{"c", "vehicle", 4.8, 1.9, -0.6}});
    SimulationResult r;
    add_step(r, 100.0, -3.5, 10.0, {{100.0, -0.6}}, sc);
    const PassMetrics p = compute_passes(sc, sc.params, r).at(0);
    EXPECT_NEAR(p.room_min_m, 3.7, 1e-12);
    EXPECT_EQ(p.filter, PassFilter::kCounted);
  }
}

TEST(Passes, AnotherObstacleBesideTheEgoOnThePassingSideNarrowsTheRoom) {
  ObstacleAt parked{"parked", "vehicle", 4.8, 1.9, 0.0};
  ObstacleAt beside{"beside", "vehicle", 4.8, 1.9, 4.0};
  ObstacleAt right{"right", "bicycle", 1.8, 0.6, -1.5};
  const Scenario sc = make_scenario(3.5, 1, 0, {parked, beside, right});
  // Step 0: the car in the left lane overlaps the ego too: room 3.05 - 0.95 = 2.1 < 1.9 + e.
  // Step 1: it is 30 m ahead (no overlap): room to the band edge, 4.3 m.
  // The bicycle on the right (the other side) never matters.
  SimulationResult r;
  add_step(r, 100.0, 3.0, 10.0, {{100.0, 0.0}, {101.0, 4.0}, {100.0, -1.5, 0.6, 1.8}}, sc);
  add_step(r, 101.0, 3.0, 10.0, {{100.0, 0.0}, {131.0, 4.0}, {100.0, -1.5, 0.6, 1.8}}, sc);
  const PassMetrics p = compute_passes(sc, sc.params, r).at(0);
  EXPECT_EQ(p.side, 1);
  EXPECT_NEAR(p.room_min_m, 4.0 - 0.95 - 0.95, 1e-12);
  EXPECT_EQ(p.filter, PassFilter::kNoRoom);
  // Without the first step the pass has room.
  SimulationResult later;
  add_step(later, 101.0, 3.0, 10.0, {{100.0, 0.0}, {131.0, 4.0}, {100.0, -1.5, 0.6, 1.8}}, sc);
  const PassMetrics q = compute_passes(sc, sc.params, later).at(0);
  EXPECT_NEAR(q.room_min_m, 5.25 - 0.95, 1e-12);
  EXPECT_EQ(q.filter, PassFilter::kCounted);
}

TEST(FreeRoom, UsesTheNearestEdgeOnThatSideOnly) {
  const LateralExtent obstacle{-0.5, 0.5};
  const std::vector<LateralExtent> others = {{2.0, 3.0}, {1.5, 2.5}, {-3.0, -2.0}, {6.0, 7.0}};
  EXPECT_DOUBLE_EQ(free_room_m(-5.0, 5.0, obstacle, 1, others), 1.0);
  EXPECT_DOUBLE_EQ(free_room_m(-5.0, 5.0, obstacle, -1, others), 1.5);
  EXPECT_DOUBLE_EQ(free_room_m(-5.0, 5.0, obstacle, 1, {}), 4.5);
  EXPECT_DOUBLE_EQ(free_room_m(-5.0, 5.0, obstacle, -1, {}), 4.5);
  // Beyond the band edge: negative.
  EXPECT_DOUBLE_EQ(free_room_m(-5.0, 0.3, obstacle, 1, {}), -0.2);
}

TEST(LaneCentreGap, OnOneAndTwoLaneRoads) {
  RoadSpec one;
  one.lane_width = 3.5;
  one.lanes_left = 0;
  one.lanes_right = 0;
  RoadSpec two = one;
  two.lanes_left = 1;
  // A cyclist (0.6 m wide) 0.6 m inside the right lane edge: l = -1.15.
  EXPECT_TRUE(std::isnan(lane_centre_gap_m(one, 1.9, -1.15, 0.6, 1)));  // centre 0: gap -0.1
  EXPECT_NEAR(lane_centre_gap_m(two, 1.9, -1.15, 0.6, 1), 3.5 + 1.15 - 1.25, 1e-12);
  // A car 0.55 m left of the centre (paper_static obs_1): the left lane's centre leaves
  // 3.5 - 0.55 - 1.9 = 1.05 m (its description says so); on its right nothing clears.
  EXPECT_NEAR(lane_centre_gap_m(two, 1.9, 0.55, 1.9, 1), 1.05, 1e-12);
  EXPECT_TRUE(std::isnan(lane_centre_gap_m(two, 1.9, 0.55, 1.9, -1)));
  // Three lanes: the nearest clearing centre wins, not the farthest.
  RoadSpec three = two;
  three.lanes_left = 2;
  EXPECT_NEAR(lane_centre_gap_m(three, 1.9, 0.55, 1.9, 1), 1.05, 1e-12);
  // A car right of the centre passed on its left: the ego lane's own centre clears it.
  EXPECT_NEAR(lane_centre_gap_m(two, 1.8, -2.2, 0.5, 1), 2.2 - 1.15, 1e-12);
}

TEST(FitLine, RecoversAKnownLineAndTheTextbookStandardError) {
  const std::vector<double> x = {0.5, 1.0, 1.5, 2.0, 3.0};
  std::vector<double> y;
  for (const double v : x) y.push_back(0.3 + 0.9 * v);
  const LineFit exact = fit_line(x, y);
  EXPECT_EQ(exact.n, 5);
  EXPECT_NEAR(exact.slope, 0.9, 1e-12);
  EXPECT_NEAR(exact.intercept, 0.3, 1e-12);
  EXPECT_NEAR(exact.slope_se, 0.0, 1e-7);
  // (0, 0), (1, 1), (2, 3): slope 3/2, intercept -1/6, SSR 1/6, SE sqrt(1/6 / 1 / 2).
  const LineFit three = fit_line({0.0, 1.0, 2.0}, {0.0, 1.0, 3.0});
  EXPECT_NEAR(three.slope, 1.5, 1e-12);
  EXPECT_NEAR(three.intercept, -1.0 / 6.0, 1e-12);
  EXPECT_NEAR(three.slope_se, std::sqrt(1.0 / 12.0), 1e-12);
  // Two points: a slope but no standard error; equal x: neither; NaN points are left out.
  const LineFit two = fit_line({1.0, 2.0}, {1.0, 1.5});
  EXPECT_NEAR(two.slope, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(two.slope_se));
  EXPECT_TRUE(std::isnan(fit_line({1.1, 1.1, 1.1}, {0.0, 1.0, 2.0}).slope));
  const LineFit with_nan = fit_line({0.0, kNaN, 1.0, 2.0}, {0.0, 5.0, 1.0, 3.0});
  EXPECT_EQ(with_nan.n, 3);
  EXPECT_NEAR(with_nan.slope, 1.5, 1e-12);
}

TEST(Passes, ARealRunsCountsAddUpAndAgreeWithTheClearanceMetrics) {
  const Scenario sc = testing::shipped("paper_static");
  PlannerConfig config;
  config.guide = Guide::kApf;
  Simulator sim(sc, sc.params, config);
  const SimulationResult result = sim.run();
  const RunMetrics m = compute_metrics(sc, sc.params, result, "apf", "adaptive");
  int counted = 0;
  for (const ClearanceMetrics& c : m.obstacles) {
    const PassMetrics& p = c.pass;
    ASSERT_EQ(p.kind, PassKind::kPass) << c.id;
    EXPECT_EQ(p.steps, c.passing_steps);
    EXPECT_EQ(p.in_band + p.below + p.above, p.steps);
    EXPECT_LE(p.below_5cm, p.below);
    EXPECT_EQ(c.group, ObstacleGroup::kCar);
    EXPECT_EQ(p.side, 1);  // both are passed on the left
    // The improved APF keeps 1.13-1.23 m to obs_1 (README); e at <= 9.72 m/s is <= 0.915 m.
    if (c.id == "obs_1") {
      EXPECT_EQ(p.in_band, p.steps);
    }
    counted += p.counted();
  }
  EXPECT_EQ(counted, 2);
  EXPECT_EQ(m.band_eq4.counted_passes, 2);
  EXPECT_EQ(m.band_eq4.steps, m.obstacles[0].passing_steps + m.obstacles[1].passing_steps);
  // summary.json carries the fields and metrics_from_json reads them back.
  const RunMetrics back = metrics_from_json(metrics_to_json(m));
  for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
    const PassMetrics& a = m.obstacles[i].pass;
    const PassMetrics& b = back.obstacles[i].pass;
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.filter, b.filter);
    EXPECT_EQ(a.in_band, b.in_band);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_DOUBLE_EQ(a.lane_centre_gap_m, b.lane_centre_gap_m);
    EXPECT_EQ(m.obstacles[i].group, back.obstacles[i].group);
  }
  EXPECT_EQ(back.band_eq4.in_band, m.band_eq4.in_band);
  const nlohmann::json summary = metrics_to_json(m);
  EXPECT_EQ(summary["obstacles"][0]["band_counted"], true);
  EXPECT_NEAR(m.obstacles[0].pass.lane_centre_gap_m, 1.05, 1e-9) << summary["obstacles"][0].dump();
  EXPECT_EQ(summary["band_eq4"]["counted_passes"], 2);
}

}  // namespace
}  // namespace apfplan
