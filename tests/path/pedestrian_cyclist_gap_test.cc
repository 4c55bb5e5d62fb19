// keep_pedestrian_cyclist_gap: the corridor keeps the ego's footprint Eq. 4's gap from a pedestrian
// or cyclist it passes, where the corridor has room for it (issue 15).
#include "core/path/pedestrian_cyclist_gap.h"

#include <gtest/gtest.h>

#include "path_fixture.h"

namespace apfplan {
namespace {

// A straight DP path along l = 0 from s = 0 to 80 and a corridor [lo, hi] at every metre.
struct Straight {
  DpPath dp;
  Corridor corridor;
  CorridorSpec spec;
  Straight(double lo, double hi) {
    dp.knot_s = {0.0, 80.0};
    dp.knot_l = {0.0, 0.0};
    dp.edges.emplace_back(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 80.0);
    for (int i = 0; i <= 80; ++i) {
      corridor.s.push_back(i);
      corridor.l_min.push_back(lo);
      corridor.l_max.push_back(hi);
    }
    spec.ego_length = 4.8;
    spec.ego_width = 1.9;
    spec.time = TimeMapping{0.0, 9.72, 8.0};
  }
};

PredictedObstacle walker_at(double s, double l, ObstacleKind kind = ObstacleKind::kPedestrian) {
  PredictedObstacle ob = testing::parked_car(s, l, 0.6, 0.6);
  ob.kind = kind;
  return ob;
}

TEST(VulnerableGap, TheCorridorKeepsTheWantedGapBesideAPedestrian) {
  // Pedestrian at s = 40, l = -1.6 (near edge -1.3); the ego's side touches it at l = -0.35.
  // The corridor [-0.8, 2.0] leaves 2.35 m of room: the wanted 0.915 m is kept, l_min =
  // 0.565, wherever the footprints overlap along the road (|s - 40| <= 0.3 + 2.4).
  Straight w(-0.8, 2.0);
  keep_pedestrian_cyclist_gap(w.corridor, {walker_at(40.0, -1.6)}, w.dp, w.spec, 0.74, 0.915);
  for (std::size_t i = 0; i < w.corridor.s.size(); ++i) {
    const double s = w.corridor.s[i];
    const double expected = std::abs(s - 40.0) <= 2.7 ? -1.3 + 0.95 + 0.915 : -0.8;
    EXPECT_NEAR(w.corridor.l_min[i], expected, 1e-9) << "s = " << s;
    EXPECT_EQ(w.corridor.l_max[i], 2.0);
  }
}

TEST(VulnerableGap, LittleRoomKeepsHalfOfItAndNoRoomKeepsTheCorridor) {
  // Room 1.0 m (l_max = 0.65): halfway from 0.74 to 1.0 is 0.87 < 0.915.
  Straight a(-0.8, 0.65);
  keep_pedestrian_cyclist_gap(a.corridor, {walker_at(40.0, -1.6)}, a.dp, a.spec, 0.74, 0.915);
  EXPECT_NEAR(a.corridor.l_min[40], -0.35 + 0.87, 1e-9);
  // Room 0.5 m < 0.74: unchanged (the speed planner follows or yields instead).
  Straight b(-0.8, 0.15);
  keep_pedestrian_cyclist_gap(b.corridor, {walker_at(40.0, -1.6)}, b.dp, b.spec, 0.74, 0.915);
  EXPECT_EQ(b.corridor.l_min[40], -0.8);
}

TEST(VulnerableGap, OnTheOtherSideCarsAndCrossersAsTheyAre) {
  // On the left (l = +1.6) the upper bound comes down instead.
  Straight left(-2.0, 0.8);
  keep_pedestrian_cyclist_gap(left.corridor, {walker_at(40.0, 1.6, ObstacleKind::kBicycle)},
                              left.dp, left.spec, 0.74, 0.915);
  EXPECT_NEAR(left.corridor.l_max[40], 0.35 - 0.915, 1e-9);
  // A car, or a pedestrian crossing (the speed planner's), leaves the corridor alone.
  PredictedObstacle crossing = walker_at(40.0, -1.6);
  crossing.crossing = true;
  for (const PredictedObstacle& ob : {walker_at(40.0, -1.6, ObstacleKind::kVehicle), crossing}) {
    Straight w(-0.8, 2.0);
    keep_pedestrian_cyclist_gap(w.corridor, {ob}, w.dp, w.spec, 0.74, 0.915);
    EXPECT_EQ(w.corridor.l_min[40], -0.8);
  }
}

}  // namespace
}  // namespace apfplan
