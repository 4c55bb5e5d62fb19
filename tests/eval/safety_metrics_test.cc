// The safety metrics (core/eval/safety_metrics.h) on constructed closed-loop records whose
// answers are known: who hit whom and where (rear-end of a stopped or braking ego, a side
// swipe either way, a front contact offset so little laterally that the nearest edge alone
// would call it a side contact, a static barrier and a standing car), time to collision on
// one line (analytic) and on parallel lanes (never), an ego leaving the road by a known amount
// (also on a curve, where the long side's midpoint leaves first), a known speed profile, and
// the summary.json round trip.
#include "core/eval/safety_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/eval/metrics.h"
#include "core/geometry/frenet.h"
#include "core/params/registry.h"

namespace apfplan {
namespace {

constexpr double kDt = 0.1;
constexpr double kL = 4.8, kW = 1.9;  // the ego's footprint

// A road along x (or an arc of the given curvature): lane width 3.75, one lane left of the ego
// lane, so the band is [-1.875, 5.625] and the lane line is at 1.875.
Scenario make_scenario(std::vector<ObstacleSpec> obstacles, double curvature = 0.0) {
  Scenario s;
  s.name = "constructed";
  s.road.segments = {{curvature == 0.0 ? 400.0 : 150.0, curvature, curvature}};
  s.road.lane_width = 3.75;
  s.road.lanes_left = 1;
  s.road.lanes_right = 0;
  auto line = ReferenceLine::build(s.road.origin, s.road.segments);
  EXPECT_TRUE(line.ok());
  s.reference_line = std::move(line).value();
  s.ego.length = kL;
  s.ego.width = kW;
  s.obstacles = std::move(obstacles);
  s.params = default_params();
  return s;
}

ObstacleSpec car(const std::string& id, MotionKind motion = MotionKind::kLaneFollow,
                 ObstacleKind kind = ObstacleKind::kVehicle, double length = 4.8,
                 double width = 1.9) {
  ObstacleSpec o;
  o.id = id;
  o.kind = kind;
  o.length = length;
  o.width = width;
  o.motion = motion;
  return o;
}

// A pose and speed on the straight road (x = s, y = l).
struct Pose {
  double x = 0.0, y = 0.0, heading = 0.0, speed = 0.0, accel = 0.0;
};

// Records of `steps` steps: the ego and each obstacle at time t, with the simulator's own
// clearance measures.
SimulationResult make_records(const Scenario& s, int steps, const std::function<Pose(double)>& ego,
                              const std::vector<std::function<Pose(double)>>& obstacles) {
  SimulationResult r;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    const Pose e = ego(t);
    EgoRecord rec;
    rec.t = t;
    rec.x = e.x;
    rec.y = e.y;
    rec.heading = e.heading;
    rec.speed = e.speed;
    rec.accel = e.accel;
    xy_to_frenet(s.reference_line, rec.x, rec.y, rec.s, rec.l);
    r.ego.push_back(rec);
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      const Pose p = obstacles[j](t);
      ObstacleRecord o;
      o.t = t;
      o.id = s.obstacles[j].id;
      o.kind = s.obstacles[j].kind;
      o.x = p.x;
      o.y = p.y;
      o.heading = p.heading;
      o.speed = p.speed;
      o.length = s.obstacles[j].length;
      o.width = s.obstacles[j].width;
      xy_to_frenet(s.reference_line, o.x, o.y, o.s, o.l);
      measure_clearance(s.ego, rec.s, rec.l, rec.x, rec.y, rec.heading, o);
      r.collisions += o.distance <= 0.0;
      r.obstacles.push_back(o);
    }
  }
  return r;
}

int contact_steps(const SimulationResult& r) {
  int n = 0;
  for (const ObstacleRecord& o : r.obstacles) n += o.distance <= 0.0;
  return n;
}

int event_steps(const SafetyMetrics& m) {
  int n = 0;
  for (const CollisionEvent& c : m.collisions) n += c.steps;
  return n;
}

// ---- at-fault classification

TEST(AtFault, StoppedEgoRearEndedIsNotAtFault) {
  const Scenario s = make_scenario({car("behind")});
  // The ego stands at x = 50; a car 20 m behind drives into its rear at 8 m/s and keeps pushing.
  const auto r = make_records(s, 40,
                              [](double) {
                                return Pose{50.0, 0.0, 0.0, 0.0};
                              },
                              {[](double t) {
                                return Pose{30.05 + 8.0 * t, 0.0, 0.0, 8.0};
                              }});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 1u);
  const CollisionEvent& c = m.collisions[0];
  EXPECT_EQ(c.contact, ContactClass::kRear);
  EXPECT_FALSE(c.at_fault);
  EXPECT_TRUE(c.ego_stopped);
  // First contact: the car's front (x + 2.4) passes the ego's rear (47.6) at t = 1.89 s.
  EXPECT_NEAR(c.t_start, 1.9, 1e-9);
  EXPECT_EQ(c.steps, contact_steps(r));
  EXPECT_EQ(m.collision_events, 1);
  EXPECT_EQ(m.at_fault_collisions, 0);
  EXPECT_TRUE(m.at_fault_obstacles.empty());
}

TEST(AtFault, BrakingEgoRearEndedIsNotAtFault) {
  const Scenario s = make_scenario({car("behind")});
  // The ego brakes from 6 m/s at 2 m/s^2; a car behind comes on at 12 m/s.
  auto ego = [](double t) { return Pose{40.0 + 6.0 * t - t * t, 0.0, 0.0, 6.0 - 2.0 * t, -2.0}; };
  const auto r = make_records(s, 25, ego, {[](double t) {
                                return Pose{25.0 + 12.0 * t, 0.0, 0.0, 12.0};
                              }});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 1u);
  EXPECT_EQ(m.collisions[0].contact, ContactClass::kRear);
  EXPECT_FALSE(m.collisions[0].ego_stopped);
  EXPECT_FALSE(m.collisions[0].at_fault);
  EXPECT_EQ(m.at_fault_collisions, 0);
}

TEST(AtFault, EgoDriftingIntoACarBesideItIsAtFault) {
  const Scenario s = make_scenario({car("beside")});
  // Both at 10 m/s; the ego drifts left at 0.5 m/s towards a car in the left lane (l = 3.75).
  const double drift = std::atan2(0.5, 10.0);
  auto ego = [&](double t) { return Pose{20.0 + 10.0 * t, 0.5 * t, drift, std::hypot(10.0, 0.5)}; };
  const auto r = make_records(s, 60, ego, {[](double t) {
                                return Pose{20.0 + 10.0 * t, 3.75, 0.0, 10.0};
                              }});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 1u);
  const CollisionEvent& c = m.collisions[0];
  EXPECT_EQ(c.contact, ContactClass::kSide);
  EXPECT_FALSE(c.ego_in_lane);  // its left corners are over the lane line at 1.875
  EXPECT_TRUE(c.at_fault);
  EXPECT_EQ(m.at_fault_collisions, 1);
  ASSERT_EQ(m.at_fault_obstacles.size(), 1u);
  EXPECT_EQ(m.at_fault_obstacles[0], "beside");
  EXPECT_EQ(m.ttc_min, 0.0);  // nuPlan: TTC 0 at an at-fault contact
}

TEST(AtFault, ACarDriftingIntoTheSideOfAnEgoKeepingItsLaneIsNotTheEgosFault) {
  const Scenario s = make_scenario({car("merging")});
  // The mirror of the test above: the ego keeps l = 0, the car comes across from l = 3.75.
  const double drift = std::atan2(-0.5, 10.0);
  auto other = [&](double t) {
    return Pose{20.0 + 10.0 * t, 3.75 - 0.5 * t, drift, std::hypot(10.0, 0.5)};
  };
  const auto r = make_records(s, 60,
                              [](double t) {
                                return Pose{20.0 + 10.0 * t, 0.0, 0.0, 10.0};
                              },
                              {other});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 1u);
  EXPECT_EQ(m.collisions[0].contact, ContactClass::kSide);
  EXPECT_TRUE(m.collisions[0].ego_in_lane);
  EXPECT_FALSE(m.collisions[0].at_fault);
}

TEST(AtFault, EgoDrivingIntoASlowerCarAheadIsAFrontContactEvenWithLittleLateralOverlap) {
  const Scenario s = make_scenario({car("slow")});
  // Closing at 8 m/s on a car whose right edge overlaps the ego's left edge by 0.2 m. The gap
  // is 0.3 m at t = 1.9 s and -0.5 m at 2.0 s: at the first contact the ego's front is 0.5 m
  // into the car's rear and its side 0.2 m into it, so the nearest edge of the contact region
  // is the side; the obstacle came in through the front.
  const double l_obs = kW - 0.2;
  auto other = [&](double t) { return Pose{20.0 + kL + 15.5 + 2.0 * t, l_obs, 0.0, 2.0}; };
  const auto r = make_records(s, 30,
                              [](double t) {
                                return Pose{20.0 + 10.0 * t, 0.0, 0.0, 10.0};
                              },
                              {other});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 1u);
  const CollisionEvent& c = m.collisions[0];
  EXPECT_NEAR(c.t_start, 2.0, 1e-9);
  EXPECT_TRUE(c.ego_in_lane);
  EXPECT_EQ(c.contact, ContactClass::kFront);
  EXPECT_TRUE(c.at_fault);
  EXPECT_EQ(m.at_fault_collisions, 1);
  // And the same contact without relative motion falls back to the nearest edge: the side.
  OrientedBox ego{20.0 + 10.0 * 2.0, 0.0, 0.0, kL, kW};
  OrientedBox obs{other(2.0).x, l_obs, 0.0, 4.8, 1.9};
  EXPECT_EQ(contact_side(ego, contact_point(ego, obs), {0.0, 0.0}), ContactClass::kSide);
}

TEST(AtFault, StaticBarrierAndStandingCarAreAtFaultAndStatic) {
  const Scenario s = make_scenario(
      {car("barrier", MotionKind::kStatic, ObstacleKind::kBarrier, 0.5, 3.0), car("parked")});
  // The ego drives at 10 m/s into a barrier at x = 60, then (another run) into a car standing
  // in its lane (lane_follow at speed 0).
  auto ego = [](double t) { return Pose{30.0 + 10.0 * t, 0.0, 0.0, 10.0}; };
  auto far_away = [](double) { return Pose{300.0, 3.75, 0.0, 0.0}; };
  const auto r = make_records(s, 40, ego,
                              {[](double) {
                                 return Pose{60.0, 0.0, 0.0, 0.0};
                               },
                               far_away});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 1u);
  EXPECT_EQ(m.collisions[0].obstacle, "barrier");
  EXPECT_EQ(m.collisions[0].contact, ContactClass::kStatic);
  EXPECT_TRUE(m.collisions[0].at_fault);
  EXPECT_EQ(m.at_fault_static_collisions, 1);

  const auto r2 = make_records(s, 40, ego,
                               {[](double) {
                                  return Pose{300.0, 3.75, 0.0, 0.0};
                                },
                                [](double) {
                                  return Pose{60.0, 0.0, 0.0, 0.0};
                                }});
  const SafetyMetrics m2 = compute_safety_metrics(s, s.params, r2);
  ASSERT_EQ(m2.collisions.size(), 1u);
  EXPECT_EQ(m2.collisions[0].obstacle, "parked");
  EXPECT_EQ(m2.collisions[0].contact, ContactClass::kStatic);
  EXPECT_TRUE(m2.collisions[0].at_fault);
}

TEST(AtFault, EachMaximalRunOfContactStepsIsOneEvent) {
  const Scenario s = make_scenario({car("bumper")});
  // The ego stands; a car behind bumps its rear for 3 steps, backs off for 5, bumps again.
  auto other = [](double t) {
    const int k = static_cast<int>(std::lround(t / kDt));
    const bool touching = (k >= 5 && k < 8) || (k >= 13 && k < 17);
    return Pose{touching ? 45.5 : 44.0, 0.0, 0.0, touching ? 1.0 : 0.5};
  };
  const auto r = make_records(s, 25, [](double) { return Pose{50.0, 0.0, 0.0, 0.0}; }, {other});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  ASSERT_EQ(m.collisions.size(), 2u);
  EXPECT_EQ(m.collisions[0].steps, 3);
  EXPECT_EQ(m.collisions[1].steps, 4);
  EXPECT_NEAR(m.collisions[1].t_start, 1.3, 1e-9);
  EXPECT_EQ(event_steps(m), contact_steps(r));
  EXPECT_EQ(m.at_fault_collisions, 0);
}

// ---- time to collision

TEST(TimeToCollision, TwoCarsOnOneLineMeetAtTheAnalyticTime) {
  // Gap 6.25 m between the rear car's front and the front car's rear, closing at 5 m/s:
  // contact at 1.25 s, first reported on the projection grid at or after it.
  const OrientedBox rear{0.0, 0.0, 0.0, 4.8, 1.9}, front{4.8 + 6.25, 0.0, 0.0, 4.8, 1.9};
  EXPECT_NEAR(time_to_collision(rear, 10.0, front, 5.0, 3.0, 0.1), 1.3, 1e-9);
  const double fine = time_to_collision(rear, 10.0, front, 5.0, 3.0, 0.01);
  EXPECT_GE(fine, 1.25 - 1e-9);
  EXPECT_LE(fine, 1.26 + 1e-9);
  // Head on at 10 m/s each, 30 m apart: 1.5 s (on the grid: 1.5 or 1.6 with round-off).
  const OrientedBox oncoming{4.8 + 30.0, 0.0, std::numbers::pi, 4.8, 1.9};
  const double head_on = time_to_collision(rear, 10.0, oncoming, 10.0, 3.0, 0.1);
  EXPECT_GE(head_on, 1.5 - 1e-9);
  EXPECT_LE(head_on, 1.6 + 1e-9);
  // Beyond the horizon: none.
  EXPECT_TRUE(std::isnan(time_to_collision(rear, 10.0, front, 5.0, 1.2, 0.1)));
}

TEST(TimeToCollision, CarsOnParallelLanesNeverCollide) {
  const OrientedBox a{0.0, 0.0, 0.0, 4.8, 1.9}, b{8.0, 3.75, 0.0, 4.8, 1.9};
  EXPECT_TRUE(std::isnan(time_to_collision(a, 15.0, b, 5.0, 3.0, 0.1)));
  EXPECT_TRUE(std::isnan(time_to_collision(a, 15.0, b, 5.0, 20.0, 0.01)));
}

TEST(TimeToCollision, RunMinimumFollowsTheClosingCarAndIgnoresTheParallelLaneAndTheCarBehind) {
  const Scenario s = make_scenario({car("ahead"), car("beside"), car("behind")});
  // The ego at 10 m/s; a car ahead at 5 m/s, 12.05 m of gap at t = 0; the run ends at 1.5 s,
  // when the gap is 4.55 m: TTC 0.91 s, 1.0 s on the 0.1 s grid, the least of the run. A
  // faster car beside it in the left lane and a faster car behind it in its lane are no TTC
  // obstacles (the one behind would touch in 1.9 s: nuPlan's "ahead" rule while the ego keeps
  // its lane).
  auto ego = [](double t) { return Pose{10.0 * t, 0.0, 0.0, 10.0}; };
  const auto r = make_records(s, 16, ego,
                              {[](double t) {
                                 return Pose{4.8 + 12.05 + 5.0 * t, 0.0, 0.0, 5.0};
                               },
                               [](double t) {
                                 return Pose{-2.0 + 14.0 * t, 3.75, 0.0, 14.0};
                               },
                               [](double t) {
                                 return Pose{-15.0 + 13.0 * t, 0.0, 0.0, 13.0};
                               }});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  EXPECT_EQ(m.collision_events, 0);
  EXPECT_NEAR(m.ttc_min, 1.0, 1e-9);
  EXPECT_NEAR(m.ttc_min_t, 1.5, 1e-9);
  EXPECT_EQ(m.ttc_min_obstacle, "ahead");

  const Scenario only_others = make_scenario({car("beside"), car("behind")});
  const auto r2 = make_records(only_others, 16, ego,
                               {[](double t) {
                                  return Pose{-2.0 + 14.0 * t, 3.75, 0.0, 14.0};
                                },
                                [](double t) {
                                  return Pose{-15.0 + 13.0 * t, 0.0, 0.0, 13.0};
                                }});
  EXPECT_TRUE(std::isnan(compute_safety_metrics(only_others, only_others.params, r2).ttc_min));
}

// ---- drivable area and speed limit

TEST(DrivableArea, EgoLeavingTheRoadByAKnownAmount) {
  const Scenario s = make_scenario({});
  // 10 steps in the lane, then 10 steps with the left side 0.3 m beyond l_ub = 5.625, then 10
  // with heading 0.1 rad at l = 4.5, whose front-left corner is 2.4 sin 0.1 + 0.95 cos 0.1 -
  // 1.125 = 0.0598 m beyond.
  auto ego = [](double t) {
    const int k = static_cast<int>(std::lround(t / kDt));
    if (k < 10) return Pose{10.0 + t, 0.0, 0.0, 1.0};
    if (k < 20) return Pose{10.0 + t, 5.625 - 0.95 + 0.3, 0.0, 1.0};
    return Pose{10.0 + t, 4.5, 0.1, 1.0};
  };
  const auto r = make_records(s, 30, ego, {});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  EXPECT_NEAR(m.drivable_area_share, 10.0 / 30.0, 1e-12);
  EXPECT_NEAR(m.drivable_excursion_max, 0.3, 1e-9);
  const auto r2 = make_records(s, 10, [](double t) { return Pose{10.0 + t, 4.5, 0.1, 1.0}; }, {});
  const SafetyMetrics m2 = compute_safety_metrics(s, s.params, r2);
  EXPECT_EQ(m2.drivable_area_share, 0.0);
  EXPECT_NEAR(m2.drivable_excursion_max, 4.5 + 2.4 * std::sin(0.1) + 0.95 * std::cos(0.1) - 5.625,
              1e-9);
}

TEST(DrivableArea, OnACurveTheLongSideLeavesBeforeItsCorners) {
  // Left curve of radius 50: the left edge l_ub = 5.625 is the inner one. The ego along the
  // tangent with its left side's midpoint 0.02 m beyond it; its corners, further from the
  // centre, are inside (l = 50 - hypot(50 - 5.645, 2.4) = 5.580).
  const Scenario s = make_scenario({}, 0.02);
  const double l_mid = 5.625 + 0.02, l_centre = l_mid - 0.95, s0 = 100.0;
  double x = 0.0, y = 0.0;
  frenet_to_xy(s.reference_line, s0, l_centre, x, y);
  const double heading = s.reference_line.at(s0).heading;
  const auto r = make_records(s, 1, [&](double) { return Pose{x, y, heading, 1.0}; }, {});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  EXPECT_EQ(m.drivable_area_share, 0.0);
  EXPECT_NEAR(m.drivable_excursion_max, 0.02, 1e-6);
}

TEST(DrivableArea, EachPointOfTheOutlineIsJudgedWhereItIs) {
  // The left edge narrows from 5.625 to 5.125 between s = 100 and s = 110 (0.05 per metre). An
  // ego (4.8 m long) centred at s = 100 with its left side at 5.4 is inside: its rear half lies
  // where the road is wider, and its front-left corner at s = 102.4 has the edge at 5.505. Judged
  // against the edges at its centre (5.625) a side at 5.7 would pass; its front-left corner at
  // s = 102.4 is 0.195 m beyond the edge there, 5.505.
  Scenario s = make_scenario({});
  s.road.lane_edges = {{0.0, {0.0, 3.75, 5.625}},
                       {100.0, {0.0, 3.75, 5.625}},
                       {110.0, {0.0, 3.75, 5.125}},
                       {400.0, {0.0, 3.75, 5.125}}};
  const auto inside = make_records(s, 1,
                                   [](double) {
                                     return Pose{100.0, 5.4 - 0.95, 0.0, 1.0};
                                   },
                                   {});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, inside);
  EXPECT_EQ(m.drivable_area_share, 1.0);
  EXPECT_EQ(m.drivable_excursion_max, 0.0);
  const auto beyond = make_records(s, 1,
                                   [](double) {
                                     return Pose{100.0, 5.7 - 0.95, 0.0, 1.0};
                                   },
                                   {});
  const SafetyMetrics m2 = compute_safety_metrics(s, s.params, beyond);
  EXPECT_EQ(m2.drivable_area_share, 0.0);
  EXPECT_NEAR(m2.drivable_excursion_max, 5.7 - (5.625 - 0.05 * 2.4), 1e-9);
}

// Reading 60: where a map's road ends (RoadSpec::ends) nothing is drivable beyond the reference
// line's end; a written road's straight extension carries its edges on. The 400 m road, the ego
// centred at s = 398 with its front 2.4 m ahead: 0.4 m past the end.
TEST(DrivableArea, PastTheEndOfAMapsRoadIsOutside) {
  Scenario s = make_scenario({});
  const auto past = make_records(s, 1, [](double) { return Pose{398.0, 0.0, 0.0, 1.0}; }, {});
  EXPECT_EQ(compute_safety_metrics(s, s.params, past).drivable_area_share, 1.0);
  s.road.ends = true;
  const SafetyMetrics m = compute_safety_metrics(s, s.params, past);
  EXPECT_EQ(m.drivable_area_share, 0.0);
  EXPECT_NEAR(m.drivable_excursion_max, 0.4, 1e-9);
  const auto before = make_records(s, 1, [](double) { return Pose{397.5, 0.0, 0.0, 1.0}; }, {});
  EXPECT_EQ(compute_safety_metrics(s, s.params, before).drivable_area_share, 1.0);
}

TEST(SpeedLimit, KnownProfile) {
  Scenario s = make_scenario({});
  ASSERT_TRUE(set_param(s.params, "speed_qp.v_max", 16.75).ok());
  // v = 10 + t over 0..10 s: at or below 16.75 for k = 0..67 (68 of 101 steps), 3.25 above at
  // the end.
  const auto r = make_records(s, 101,
                              [](double t) {
                                return Pose{10.0 * t, 0.0, 0.0, 10.0 + t};
                              },
                              {});
  const SafetyMetrics m = compute_safety_metrics(s, s.params, r);
  EXPECT_EQ(m.speed_limit, 16.75);
  EXPECT_NEAR(m.speed_limit_share, 68.0 / 101.0, 1e-12);
  EXPECT_NEAR(m.speed_excess_max, 3.25, 1e-9);
  EXPECT_EQ(m.drivable_area_share, 1.0);
  EXPECT_EQ(m.drivable_excursion_max, 0.0);
}

// ---- summary.json

TEST(SafetySummary, RoundTripsThroughSummaryJsonWithUnitsInTheKeys) {
  const Scenario s = make_scenario({car("beside")});
  const double drift = std::atan2(0.5, 10.0);
  auto ego = [&](double t) { return Pose{20.0 + 10.0 * t, 0.5 * t, drift, 10.0}; };
  const auto r = make_records(s, 60, ego, {[](double t) {
                                return Pose{20.0 + 10.0 * t, 3.75, 0.0, 10.0};
                              }});
  const RunMetrics m = compute_metrics(s, s.params, r, "apf", "adaptive");
  const nlohmann::json j = metrics_to_json(m);
  const auto& safety = j.at("safety");
  for (const char* key : {"at_fault_collisions", "collision_events", "at_fault_obstacles",
                          "ttc_min_s", "drivable_area_share", "drivable_excursion_max_m",
                          "speed_limit_share", "speed_excess_max_mps", "speed_limit_mps"}) {
    EXPECT_TRUE(safety.contains(key)) << key;
  }
  EXPECT_EQ(safety["collisions"][0]["class"], "side");
  const RunMetrics back = metrics_from_json(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(back.timing.stage_median, m.timing.stage_median);
  EXPECT_EQ(back.safety.at_fault_collisions, m.safety.at_fault_collisions);
  EXPECT_EQ(back.safety.at_fault_obstacles, m.safety.at_fault_obstacles);
  ASSERT_EQ(back.safety.collisions.size(), m.safety.collisions.size());
  EXPECT_EQ(back.safety.collisions[0].contact, m.safety.collisions[0].contact);
  EXPECT_EQ(back.safety.collisions[0].at_fault, m.safety.collisions[0].at_fault);
  EXPECT_EQ(back.safety.collisions[0].t_start, m.safety.collisions[0].t_start);
  EXPECT_EQ(back.safety.ttc_min, m.safety.ttc_min);
  EXPECT_EQ(back.safety.drivable_area_share, m.safety.drivable_area_share);
  EXPECT_EQ(back.safety.speed_excess_max, m.safety.speed_excess_max);
  // No collision: TTC null when nothing is ever close.
  const Scenario empty = make_scenario({});
  const auto quiet = make_records(empty, 5, [](double t) { return Pose{t, 0.0, 0.0, 1.0}; }, {});
  const nlohmann::json jq =
      metrics_to_json(compute_metrics(empty, empty.params, quiet, "apf", "adaptive"));
  EXPECT_TRUE(jq["safety"]["ttc_min_s"].is_null());
  EXPECT_EQ(jq["safety"]["ttc_min_obstacle"], "");
  EXPECT_EQ(jq["safety"]["collision_events"], 0);
}

}  // namespace
}  // namespace apfplan
