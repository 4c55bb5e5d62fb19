// Following a lead car at the time gap (st.follow_time_gap, issue 26), closed loop on a
// hand-made CommonRoad road: one lane along x (no room to pass) with a 20 m/s speed limit
// sign, a recorded car 60 m ahead of the ego at 10 m/s for 30 s, the goal far beyond it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/commonroad/importer.h"
#include "core/sim/simulator.h"
#include "tests/common/commonroad_scenario.h"
#include "tests/common/commonroad_xml.h"

namespace apfplan {
namespace {

namespace cr = testing::cr;

Scenario one_lane_behind_a_car() {
  const std::string body =
      cr::lanelet(1, 0, 1200, 0.0, 3.5, cr::ref("successor", 2) + cr::ref("trafficSignRef", 50)) +
      cr::lanelet(2, 1200, 1300, 0.0, 3.5, cr::ref("predecessor", 1)) + cr::speed_sign(50, 20.0) +
      cr::car(7, 0, 300, 80.0, 1.75, 10.0) +
      cr::problem(20.0, 1.75, 15.0, cr::ref("lanelet", 2), 0, 300);
  return testing::imported_scenario(body, "follow.xml");
}

struct Following {
  double gap_min = 1e9, gap_max = -1e9;      // footprint distance to the car over t in [20, 30) s
  double speed_min = 1e9, speed_max = -1e9;  // the ego's, same steps [m/s]
  int collisions = 0;
};

Following follow(double time_gap) {
  Scenario sc = one_lane_behind_a_car();
  sc.params.st.follow_time_gap = time_gap;
  PlannerConfig config;
  config.guide = Guide::kApf;
  const SimulationResult r = Simulator(sc, sc.params, config).run();
  Following f;
  f.collisions = r.collisions;
  for (const ObstacleRecord& o : r.obstacles) {
    if (o.id != "7" || !o.present || o.t < 20.0 - 1e-9 || o.t > 30.0 - 1e-9) continue;
    f.gap_min = std::min(f.gap_min, o.distance);
    f.gap_max = std::max(f.gap_max, o.distance);
  }
  for (const EgoRecord& e : r.ego) {
    if (e.t < 20.0 - 1e-9 || e.t > 30.0 - 1e-9) continue;
    f.speed_min = std::min(f.speed_min, e.speed);
    f.speed_max = std::max(f.speed_max, e.speed);
  }
  return f;
}

// Caught up after about 10 s, the ego drives at the car's 10 m/s and keeps T v = 15 m beyond
// the ST region's margin (half the ego width plus st.buffer: 1.05 m), plus at most 3 m of the
// DP's resolution: 16-19 m bumper to bumper (17.7-18.1 m when written). Without the time gap
// it closes to 2.7-3.8 m.
TEST(FollowGap, TheEgoFollowsALeadCarAtTheTimeGap) {
  const Following with_gap = follow(1.5);
  EXPECT_EQ(with_gap.collisions, 0);
  EXPECT_GE(with_gap.gap_min, 16.0);
  EXPECT_LE(with_gap.gap_max, 19.0);
  EXPECT_NEAR(with_gap.speed_min, 10.0, 0.3);
  EXPECT_NEAR(with_gap.speed_max, 10.0, 0.3);
  const Following without = follow(0.0);
  EXPECT_EQ(without.collisions, 0);
  EXPECT_LT(without.gap_max, 5.0);
}

}  // namespace
}  // namespace apfplan
