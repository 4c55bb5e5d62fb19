// A stop inside one lane (core/planner/stop_settle.h) on a two-lane road (edges -1.75, 1.75,
// 5.25) against hand-computed footprints.
#include "core/planner/stop_settle.h"

#include <gtest/gtest.h>

#include <cmath>

namespace apfplan {
namespace {

const std::vector<double> kSettleEdges = {-1.75, 1.75, 5.25};
constexpr double kEgoLength = 4.8, kEgoWidth = 1.9;

// A straight path at offset l, from s = 0 to 100 m, stations every 1 m.
LateralPath flat_line(double l) {
  LateralPath p;
  for (int i = 0; i <= 100; ++i) {
    p.s.push_back(i);
    p.l.push_back(l);
    p.dl.push_back(0.0);
    p.ddl.push_back(0.0);
  }
  return p;
}

// Braking at 2 m/s^2 from v0 at s0, sampled every 0.1 s for 8 s.
SpeedProfile braking_from(double s0, double v0) {
  SpeedProfile p;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k, tt = std::min(t, v0 / 2.0);
    p.t.push_back(t);
    p.s.push_back(s0 + v0 * tt - tt * tt);
    p.v.push_back(std::max(v0 - 2.0 * t, 0.0));
    p.a.push_back(t < v0 / 2.0 ? -2.0 : 0.0);
  }
  return p;
}

TEST(StopSettle, TheRestStationIsWhereTheProfileStopsForGood) {
  // From 8 m/s at 2 m/s^2: at rest after 4 s, 16 m on.
  EXPECT_NEAR(rest_station(braking_from(10.0, 8.0)).value(), 26.0, 1e-9);
  // A profile that starts at rest and drives off does not rest.
  SpeedProfile off = braking_from(0.0, 0.0);
  for (std::size_t k = 10; k < off.v.size(); ++k) off.v[k] = 1.0;
  EXPECT_FALSE(rest_station(off).has_value());
  EXPECT_FALSE(rest_station(SpeedProfile{}).has_value());
}

TEST(StopSettle, AFootprintCrossesALaneLineButNotARoadEdge) {
  // Half the width 0.95: the lane line at 1.75 lies inside the footprint for 0.8 < l < 2.7
  // (tested 1 cm inside those limits and beyond them); over the road edges (-1.75, 5.25) it
  // crosses no lane line.
  for (const double l : {0.81, 1.75, 2.3, 2.69}) {
    EXPECT_TRUE(footprint_across_line(flat_line(l), 50.0, kSettleEdges, kEgoLength, kEgoWidth, 0.0)) << l;
  }
  for (const double l : {0.0, 0.79, 2.71, 3.5, 4.29, 4.31, -0.81, 6.0}) {
    EXPECT_FALSE(footprint_across_line(flat_line(l), 50.0, kSettleEdges, kEgoLength, kEgoWidth, 0.0)) << l;
  }
  // The spare: 2 cm over the line is across with 1 cm to spare, not with 3 cm.
  EXPECT_TRUE(footprint_across_line(flat_line(2.68), 50.0, kSettleEdges, kEgoLength, kEgoWidth, 0.01));
  EXPECT_FALSE(footprint_across_line(flat_line(2.68), 50.0, kSettleEdges, kEgoLength, kEgoWidth, 0.03));
  // At a heading the rectangle's corners reach further: at atan(0.1) the half extent across is
  // 0.95 cos + 2.4 sin = 1.184 m, so l = 2.9 is across the line and 2.95 is not.
  LateralPath slanted = flat_line(2.9);
  for (double& d : slanted.dl) d = 0.1;
  EXPECT_TRUE(footprint_across_line(slanted, 50.0, kSettleEdges, kEgoLength, kEgoWidth, 0.0));
  slanted.l.assign(slanted.l.size(), 2.95);
  EXPECT_FALSE(footprint_across_line(slanted, 50.0, kSettleEdges, kEgoLength, kEgoWidth, 0.0));
}

TEST(StopSettle, AStandingOrRestingEgoIsAcrossOnlyWhenSlowAndOverTheLine) {
  const LateralPath across = flat_line(2.3), inside = flat_line(3.5);
  EXPECT_TRUE(stands_across_line(across, 50.0, 0.0, kSettleEdges, kEgoLength, kEgoWidth));
  EXPECT_FALSE(stands_across_line(across, 50.0, 1.0, kSettleEdges, kEgoLength, kEgoWidth));
  EXPECT_FALSE(stands_across_line(inside, 50.0, 0.0, kSettleEdges, kEgoLength, kEgoWidth));
  EXPECT_TRUE(rests_across_line(braking_from(10.0, 8.0), across, kSettleEdges, kEgoLength, kEgoWidth));
  EXPECT_FALSE(rests_across_line(braking_from(10.0, 8.0), inside, kSettleEdges, kEgoLength, kEgoWidth));
  EXPECT_FALSE(rests_across_line(braking_from(10.0, 30.0), across, kSettleEdges, kEgoLength, kEgoWidth));
}

TEST(StopSettle, AStopAcrossTheLineGatesTheLaneOfTheEgosCentre) {
  StopSettleInput in;
  in.s = 10.0;
  in.l = 2.3;
  const SpeedProfile profile = braking_from(10.0, 8.0);  // rests at s = 26
  const LateralPath path = flat_line(2.3);
  in.profile = &profile;
  in.path = &path;
  in.lane_edges = kSettleEdges;
  in.ego_length = kEgoLength;
  in.ego_width = kEgoWidth;
  in.dddl_max = 0.01;
  const auto gate = stop_gate(in);
  ASSERT_TRUE(gate.has_value());
  EXPECT_DOUBLE_EQ(gate->l_lo, 1.75);
  EXPECT_DOUBLE_EQ(gate->l_hi, 5.25);
  EXPECT_DOUBLE_EQ(gate->room_lo, 1.75 + 0.95 + kStopSettleSpare);
  EXPECT_DOUBLE_EQ(gate->room_hi, 5.25 - 0.95 - kStopSettleSpare);
  EXPECT_NEAR(gate->s_lo, 26.0 - 2.4, 1e-9);
  EXPECT_NEAR(gate->taper, 26.0 - 2.4 - 10.0, 1e-9);

  // Inside one lane at the stop: no gate; nor when the profile ends moving.
  const LateralPath centred = flat_line(3.5);
  in.path = &centred;
  EXPECT_FALSE(stop_gate(in).has_value());
  in.path = &path;
  const SpeedProfile moving = braking_from(10.0, 30.0);
  in.profile = &moving;
  EXPECT_FALSE(stop_gate(in).has_value());
  // A move of 0.5 m at |l'''| <= 1e-4 takes (32 * 0.5 / 1e-4)^(1/3) = 54 m, more than the
  // 13.6 m to the gate: no gate.
  in.profile = &profile;
  in.dddl_max = 1e-4;
  EXPECT_FALSE(stop_gate(in).has_value());
}

}  // namespace
}  // namespace apfplan
