// The behaviours the paper reports, asserted from the simulated states of whole closed-loop
// runs of the shipped scenarios.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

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
  const SimulationResult r = simulate(s, Guide::kApf);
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

// The steps of one obstacle with the ego's record of the same step.
struct Step {
  const ObstacleRecord* obstacle = nullptr;
  const ObstacleRecord* previous = nullptr;  // the obstacle one step before (null at t = 0)
  const EgoRecord* ego = nullptr;
};

std::vector<Step> steps_of(const Scenario& s, const SimulationResult& r, const std::string& id) {
  const std::size_t n = s.obstacles.size();
  std::vector<Step> out;
  const ObstacleRecord* previous = nullptr;
  for (std::size_t k = 0; k < r.obstacles.size(); ++k) {
    if (r.obstacles[k].id != id) continue;
    out.push_back({&r.obstacles[k], previous, &r.ego[k / n]});
    previous = &r.obstacles[k];
  }
  return out;
}

// Crossing: it moved across the road since the last step, and it is on the road, 0-30 m
// ahead of the ego (the window paper_vs_ours's behaviour row reads its least speed in).
bool crossing_ahead(const Scenario& s, const Step& k) {
  const ObstacleRecord& o = *k.obstacle;
  const double road_right = -0.5 * s.road.lane_width;
  const double road_left = road_right + s.road.lane_width * (1 + s.road.lanes_left);
  const bool moved_across = k.previous && std::abs(o.l - k.previous->l) > 1e-3;
  const double ahead = o.s - k.ego->s;
  return moved_across && o.l >= road_right && o.l <= road_left && ahead > 0.0 && ahead <= 30.0;
}

// The least ego speed over the steps at which `id` crosses ahead of it, and how many there are.
std::pair<double, int> least_speed_while_crossing(const Scenario& s, const SimulationResult& r,
                                                  const std::string& id) {
  double v_min = std::numeric_limits<double>::infinity();
  int steps = 0;
  for (const Step& k : steps_of(s, r, id)) {
    if (!crossing_ahead(s, k)) continue;
    ++steps;
    v_min = std::min(v_min, k.ego->speed);
  }
  return {v_min, steps};
}

// The sequence the paper reports for its dynamic scenario (Section 4.2), each part with the
// steps that show it: the ego slows for the pedestrian obs_3 while it crosses and stays behind
// it while it is in the ego's lane; slows for the bicycle obs_5 while it crosses; keeps its
// lane while the fast car obs_4 passes it in the left lane; and overtakes the slow car obs_6
// with its gap inside the band, all within the scenario's 30 s (docs/readings.md, reading 31).
TEST(ClosedLoop, PaperDynamicSlowsYieldsAndOvertakes) {
  const Scenario s = shipped("paper_dynamic");
  ASSERT_EQ(s.params.simulation.duration, 30.0);
  const SimulationResult r = simulate(s, Guide::kApf);
  EXPECT_EQ(r.collisions, 0);
  const RunMetrics m = compute_metrics(s, s.params, r, "apf", "adaptive");
  const double v_ref = s.ego.target_speed;

  const auto [v3, crossing3] = least_speed_while_crossing(s, r, "obs_3");
  EXPECT_GT(crossing3, 0);
  EXPECT_LT(v3, 0.9 * v_ref);
  int in_ego_lane = 0;
  for (const Step& k : steps_of(s, r, "obs_3")) {
    const ObstacleRecord& o = *k.obstacle;
    if (std::abs(o.l) > 0.5 * s.road.lane_width) continue;
    ++in_ego_lane;
    EXPECT_LT(k.ego->s + 0.5 * s.ego.length, o.s - 0.5 * o.width) << "t = " << o.t;
  }
  EXPECT_GT(in_ego_lane, 0);

  const auto [v5, crossing5] = least_speed_while_crossing(s, r, "obs_5");
  EXPECT_GT(crossing5, 0);
  EXPECT_LT(v5, 0.9 * v_ref);

  // obs_4 comes from behind in the left lane and ends ahead; while beside, the ego is in its
  // own lane (its left side at most 0.1 m over the lane line).
  int beside = 0;
  for (const Step& k : steps_of(s, r, "obs_4")) {
    if (!k.obstacle->overlap) continue;
    ++beside;
    EXPECT_LT(k.ego->l + 0.5 * s.ego.width, 0.5 * s.road.lane_width + 0.1) << "t = " << k.obstacle->t;
  }
  EXPECT_GT(beside, 0);
  const std::vector<Step> obs_4 = steps_of(s, r, "obs_4");
  ASSERT_FALSE(obs_4.empty());
  EXPECT_LT(obs_4.front().obstacle->s, obs_4.front().ego->s);
  EXPECT_GT(obs_4.back().obstacle->s - 0.5 * obs_4.back().obstacle->length,
            obs_4.back().ego->s + 0.5 * s.ego.length);

  const ClearanceMetrics& c6 = clearance_of(m, "obs_6");
  EXPECT_GT(c6.passing_steps, 0);
  EXPECT_TRUE(c6.overtaken);
  EXPECT_GE(c6.gap_min, s.params.safety.gap_min);
  EXPECT_LE(c6.gap_max, s.params.safety.gap_max);
}

TEST(ClosedLoop, BlockedRoadStopsBeforeTheObstruction) {
  const Scenario s = shipped("blocked_road");
  const SimulationResult r = simulate(s, Guide::kApf);
  EXPECT_EQ(r.collisions, 0);
  double barrier_face = 1e9;
  for (const auto& o : s.obstacles) barrier_face = std::min(barrier_face, o.s - 0.5 * o.length);
  const EgoRecord& last = r.ego.back();
  EXPECT_LT(last.speed, 0.1);
  EXPECT_LT(last.s + 0.5 * s.ego.length, barrier_face);
  for (const EgoRecord& e : r.ego) EXPECT_LT(e.s + 0.5 * s.ego.length, barrier_face) << e.t;
}

// Under the sanitizers, the first 8 s of each (tests/common/workload.h).
TEST(ClosedLoop, EveryShippedScenarioRunsWithoutCollisionForEveryGuide) {
  for (const char* name : {"paper_static", "paper_dynamic", "curved_static", "s_curve",
                           "dense_traffic", "blocked_road"}) {
    Scenario s = shipped(name);
    if (testing::kInstrumented)
      s.params.simulation.duration = std::min(s.params.simulation.duration, 8.0);
    for (const Guide g : kAllGuides) {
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
  for (const Guide g : {Guide::kRrt, Guide::kApf}) {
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
  const SimulationResult r = simulate(s, Guide::kApf);
  EXPECT_EQ(r.collisions, 0);
  const RunMetrics m = compute_metrics(s, s.params, r, "apf", "adaptive");
  EXPECT_TRUE(clearance_of(m, "obs_1").overtaken);
  EXPECT_TRUE(clearance_of(m, "obs_2").overtaken);
}

}  // namespace
}  // namespace apfplan
