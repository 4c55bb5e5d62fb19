// predicted_contact: when the ego, moving along a path by a speed profile, would run into an
// obstacle's predicted footprint (what sends a cycle to a comfortable or an emergency stop).
#include <gtest/gtest.h>

#include <limits>

#include "core/speed/contact.h"
#include "core/speed/speed_qp.h"
#include "speed_test_util.h"

namespace apfplan {
namespace {

using testing::car;
using testing::straight_path;

SpeedProfile constant_speed(double v, double horizon = 8.0, double dt = 0.1) {
  SpeedProfile p;
  for (int k = 0; k <= static_cast<int>(horizon / dt + 0.5); ++k) {
    p.t.push_back(dt * k);
    p.s.push_back(v * dt * k);
    p.v.push_back(v);
    p.a.push_back(0.0);
  }
  return p;
}

ContactSpec spec() {
  ContactSpec c;
  c.ego_length = 4.8;
  c.ego_width = 1.9;
  c.s_max = std::numeric_limits<double>::infinity();
  c.dt = 0.1;
  return c;
}

PredictedObstacle box_at(double s, double l, double length, double width, double s_dot = 0.0) {
  PredictedObstacle ob = car("b", s, l, s_dot);
  ob.length = length;
  ob.width = width;
  ob.heading = 0.0;
  return ob;
}

TEST(PredictedContact, AStandingBoxAheadIsTouchedWhenTheFrontReachesIt) {
  // Front at 2.4 + 10 t meets the box's rear face at 29 m at t = 2.66 s: the first check
  // step after it is 2.7 s.
  const auto t = predicted_contact(constant_speed(10.0), straight_path(0.0, 200.0),
                                   {box_at(30.0, 0.0, 2.0, 2.0)}, spec());
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.7, 1e-9);
  // A slower car ahead (5 m/s): the gap of 25.2 m closes at 5 m/s: t = 5.04 -> 5.1 s.
  const auto t_car = predicted_contact(constant_speed(10.0), straight_path(0.0, 200.0),
                                       {box_at(30.0, 0.0, 4.8, 1.9, 5.0)}, spec());
  ASSERT_TRUE(t_car.has_value());
  EXPECT_NEAR(*t_car, 5.1, 1e-9);
}

TEST(PredictedContact, APedestrianOrCyclistIsTouchedWhenTheEgoComesNearerThanTheMargin) {
  // A standing pedestrian 30 m ahead whose box (0.6 m wide along l) ends 0.5 m beside the
  // ego's side: no contact of the footprints; with the least gap of 0.74 m as the margin, the
  // ego's front meets the grown box. A car in its place is not grown.
  const double l = 0.5 * 1.9 + 0.5 + 0.3;
  PredictedObstacle ped = testing::pedestrian("p", 30.0, l, 0.0);
  ped.dynamic = false;
  const LateralPath path = straight_path(0.0, 200.0);
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), path, {ped}, spec()));
  ContactSpec margin = spec();
  margin.vru_margin = 0.74;
  EXPECT_TRUE(predicted_contact(constant_speed(10.0), path, {ped}, margin));
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), path, {box_at(30.0, l, 0.6, 0.6)}, margin));
  margin.vru_margin = 0.45;  // below the 0.5 m gap
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), path, {ped}, margin));
}

TEST(PredictedContact, BesideBehindFasterOrBeyondTheCheckedPathIsNoContact) {
  const LateralPath path = straight_path(0.0, 200.0);
  // A car beside, 0.1 m from the ego's side.
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), path,
                                 {box_at(30.0, 0.95 + 0.1 + 0.95, 4.8, 1.9)}, spec()));
  // A faster car from behind that will run into the ego: not the ego's to brake for.
  EXPECT_FALSE(predicted_contact(constant_speed(5.0), path, {box_at(-20.0, 0.0, 4.8, 1.9, 15.0)},
                                 spec()));
  // A box beyond s_max.
  ContactSpec short_path = spec();
  short_path.s_max = 20.0;
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), path, {box_at(30.0, 0.0, 2.0, 2.0)},
                                 short_path));
}

// Two lanes of 3.5 m (lines at -1.75, 1.75, 5.25): the ego's lane and one to its left.
RoadSpec two_lanes() {
  RoadSpec road;
  road.lane_width = 3.5;
  road.lanes_left = 1;
  return road;
}

// A faster car beside the ego (1 m ahead), moving into the ego's lane at 1 m/s: while the ego
// keeps its lane the side contact (at 1.6 s) is the car's doing, not counted; with the ego across
// the lane line (l = 1.2) it is counted, from the road given on, and only within the side horizon.
TEST(PredictedContact, ASideContactCountsWhereTheEgoIsAcrossALaneLine) {
  const RoadSpec road = two_lanes();
  PredictedObstacle cut_in = box_at(1.0, 3.5, 4.8, 1.9, 12.0);
  cut_in.l_dot = -1.0;
  ContactSpec with_road = spec();
  with_road.road = &road;
  const LateralPath in_lane = straight_path(0.0, 200.0);
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), in_lane, {cut_in}, with_road));
  LateralPath across = in_lane;
  for (double& l : across.l) l = 1.2;
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), across, {cut_in}, spec()));
  const auto t = predicted_contact(constant_speed(10.0), across, {cut_in}, with_road);
  ASSERT_TRUE(t.has_value());
  // Footprints meet when the gap of 3.5 - 1.2 - 1.9 = 0.4 m has closed at 1 m/s (touching at
  // 0.4 s, overlapping at the step after).
  EXPECT_GE(*t, 0.4 - 1e-9);
  EXPECT_LE(*t, 0.5 + 1e-9);
  ContactSpec short_horizon = with_road;
  short_horizon.side_horizon = 0.2;
  EXPECT_FALSE(predicted_contact(constant_speed(10.0), across, {cut_in}, short_horizon));
}

// A car closing in from behind in line is never the ego's to brake for, across a line or not.
TEST(PredictedContact, ACarClosingFromBehindNeverCounts) {
  const RoadSpec road = two_lanes();
  ContactSpec with_road = spec();
  with_road.road = &road;
  LateralPath across = straight_path(0.0, 200.0);
  for (double& l : across.l) l = 1.2;
  EXPECT_FALSE(predicted_contact(constant_speed(5.0), across, {box_at(-20.0, 1.2, 4.8, 1.9, 15.0)},
                                 with_road));
}

TEST(PredictedContact, AStopShortOfTheBoxDoesNotTouchItAndOneThatCannotDoes) {
  // The jerk-limited stop from 9.72 m/s at -4 m/s^2 (jerk 4) travels 16.67 m: a wall whose
  // face is 0.5 m beyond the stopped front is not touched, one 0.5 m short of it is.
  const SpeedProfile stop = stop_profile({0.0, 9.72, 0.0}, -4.0, 4.0, 8.0, 0.1);
  const double front = stop.s.back() + 2.4;
  const LateralPath path = straight_path(0.0, 100.0);
  EXPECT_FALSE(predicted_contact(stop, path, {box_at(front + 0.5 + 0.5, 0.0, 1.0, 3.5)}, spec()));
  EXPECT_TRUE(predicted_contact(stop, path, {box_at(front - 0.5 + 0.5, 0.0, 1.0, 3.5)}, spec()));
  // At -8 m/s^2 (jerk 40) the stop is 6.9 m long: the nearer wall is clear too.
  const SpeedProfile hard = stop_profile({0.0, 9.72, 0.0}, -8.0, 40.0, 8.0, 0.1);
  EXPECT_FALSE(predicted_contact(hard, path, {box_at(front - 0.5 + 0.5, 0.0, 1.0, 3.5)}, spec()));
}

}  // namespace
}  // namespace apfplan
