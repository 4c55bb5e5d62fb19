// The behaviours the paper reports, asserted from the simulated states of whole closed-loop
// runs of the shipped scenarios (issue "Speed planning ... closed-loop simulation").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/eval/metrics.h"
#include "integration_util.h"
#include "tests/common/workload.h"

namespace apfplan {
namespace {

using testing::clearance_of;
using testing::shipped;
using testing::simulate;

TEST(ClosedLoop, PaperStaticPassesBothObstaclesAndReturnsToItsLane) {
  const Scenario s = shipped("paper_static");
  const SimulationResult r = simulate(s, GuideKind::kApf);
  EXPECT_EQ(r.collisions, 0);
  const RunMetrics m = compute_metrics(s, s.params, r, "apf", "adaptive");
  for (const char* id : {"obs_1", "obs_2"}) {
    const ClearanceMetrics& c = clearance_of(m, id);
    EXPECT_GT(c.passing_steps, 0) << id;
    EXPECT_TRUE(c.overtaken) << id;
    EXPECT_GT(c.gap_min, 0.0) << id;
    EXPECT_EQ(c.collision_steps, 0) << id;
  }
  // Back in the ego lane (|l| well inside its half-width) by the end, and after obs_2.
  EXPECT_LT(std::abs(r.ego.back().l), 0.5 * s.road.lane_width - 0.5 * s.ego.width);
  EXPECT_GT(r.ego.back().s, 140.0 + 2.6 + 2.4);
}

// Run for 30 s, not the scenario's 20 s: since the ego keeps Eq. 4's gap and a post-
// encroachment time to the crossing pedestrian (issue 15) it reaches the slow car about 20 m
// later and overtakes it after t = 20 s. The shipped scenario is not retimed to hide that:
// reproduce's paper_vs_ours behaviour row is decided over its 20 s (README).
TEST(ClosedLoop, PaperDynamicSlowsYieldsAndOvertakes) {
  Scenario s = shipped("paper_dynamic");
  s.params.simulation.duration = 30.0;
  const SimulationResult r = simulate(s, GuideKind::kApf);
  EXPECT_EQ(r.collisions, 0);
  const RunMetrics m = compute_metrics(s, s.params, r, "apf", "adaptive");
  const double v_ref = s.ego.target_speed;
  // Slows down for the crossing pedestrian and for the crossing bicycle.
  EXPECT_LT(clearance_of(m, "obs_3").ego_speed_min_near, 0.9 * v_ref);
  EXPECT_LT(clearance_of(m, "obs_5").ego_speed_min_near, 0.95 * v_ref);
  // Yields to the fast car from behind: it stays out of the left lane while obs_4 is beside.
  for (std::size_t k = 0; k < r.obstacles.size(); ++k) {
    const ObstacleRecord& o = r.obstacles[k];
    if (o.id != "obs_4" || !o.overlap) continue;
    const EgoRecord& e = r.ego[k / s.obstacles.size()];
    EXPECT_LT(e.l + 0.5 * s.ego.width, 0.5 * s.road.lane_width + 0.1) << "t = " << o.t;
  }
  // Overtakes the slow car.
  EXPECT_TRUE(clearance_of(m, "obs_6").overtaken);
  EXPECT_GT(clearance_of(m, "obs_6").gap_min, 0.0);
}

TEST(ClosedLoop, BlockedRoadStopsBeforeTheObstruction) {
  const Scenario s = shipped("blocked_road");
  const SimulationResult r = simulate(s, GuideKind::kApf);
  EXPECT_EQ(r.collisions, 0);
  double barrier_face = 1e9;
  for (const auto& o : s.obstacles) barrier_face = std::min(barrier_face, o.s - 0.5 * o.length);
  const EgoRecord& last = r.ego.back();
  EXPECT_LT(last.speed, 0.1);
  EXPECT_LT(last.s + 0.5 * s.ego.length, barrier_face);
  for (const EgoRecord& e : r.ego) EXPECT_LT(e.s + 0.5 * s.ego.length, barrier_face) << e.t;
}

// Under the sanitizers, the first 8 s of each (tests/common/workload.h).
TEST(ClosedLoop, EveryShippedScenarioRunsWithoutCollisionForEveryVariant) {
  for (const char* name : {"paper_static", "paper_dynamic", "curved_static", "s_curve",
                           "dense_traffic", "blocked_road"}) {
    Scenario s = shipped(name);
    if (testing::kInstrumented)
      s.params.simulation.duration = std::min(s.params.simulation.duration, 8.0);
    for (const GuideKind g : kAllGuideKinds) {
      const SimulationResult r = simulate(s, g);
      EXPECT_EQ(r.collisions, 0) << name << " " << to_string(g);
      for (const EgoRecord& e : r.ego) {
        ASSERT_TRUE(std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.speed))
            << name << " " << to_string(g) << " t=" << e.t;
      }
    }
  }
}

// What this guarantees: one binary on one machine gives bit-identical trajectories run after
// run. Across compilers and CPUs the build's -ffp-contract=off and no fast-math
// (CMakeLists.txt) keep our own arithmetic the same IEEE-754 operations in the same order;
// the C library's exp/pow/atan2/sin/cos and Eigen's SIMD kernels may still differ in the last
// bit on another machine, and this test does not claim otherwise (docs/reliability.md).
TEST(ClosedLoop, IsDeterministic) {
  const Scenario s = shipped("paper_dynamic");
  for (const GuideKind g : {GuideKind::kRrt, GuideKind::kApf}) {
    const SimulationResult a = simulate(s, g), b = simulate(s, g);
    ASSERT_EQ(a.ego.size(), b.ego.size());
    for (std::size_t k = 0; k < a.ego.size(); ++k) {
      EXPECT_EQ(a.ego[k].x, b.ego[k].x);
      EXPECT_EQ(a.ego[k].y, b.ego[k].y);
      EXPECT_EQ(a.ego[k].heading, b.ego[k].heading);
      EXPECT_EQ(a.ego[k].speed, b.ego[k].speed);
      EXPECT_EQ(a.ego[k].status, b.ego[k].status);
    }
  }
}

TEST(ClosedLoop, KinematicBicycleTracksThePlanWithoutCollision) {
  Scenario s = shipped("paper_static");
  s.params.simulation.tracking = Tracking::kKinematicBicycle;
  const SimulationResult r = simulate(s, GuideKind::kApf);
  EXPECT_EQ(r.collisions, 0);
  const RunMetrics m = compute_metrics(s, s.params, r, "apf", "adaptive");
  EXPECT_TRUE(clearance_of(m, "obs_1").overtaken);
  EXPECT_TRUE(clearance_of(m, "obs_2").overtaken);
}

}  // namespace
}  // namespace apfplan
