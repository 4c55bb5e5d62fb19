// The contact check's side contacts (safety.side_contact_horizon, reading 48), closed loop on a
// stress scenario kept as a file (tests/data/scenarios/stress_91817_0534_cut_in.json, drawn by
// `apfplan stress --seed 91817`): a car alongside the ego cuts in diagonally from t = 0 while
// the ego moves over, out of its lane. When only an obstacle the ego runs into counted, the
// contact check let the planner go on at a comfortable -4 m/s^2, and every guide line but RRT
// met the car's side across a lane line (at fault). Counting a side contact where the ego is
// not inside one lane, it brakes for the car and lets it pass: no guide line is at fault.
// Since reading 53 (a lane the SL threshold would close keeps its lowest point, 8912cee) DP and
// the improved APF no longer move out of their lane here: they brake inside it and the car,
// still cutting in, meets their side (not at fault by nuPlan's rule; CommonRoad counts every
// collision). The traditional line still lets it pass without contact.
#include <gtest/gtest.h>

#include <string>

#include "core/eval/metrics.h"
#include "core/eval/safety_metrics.h"
#include "integration_util.h"

namespace apfplan {
namespace {

TEST(SideContact, ACutInMetAcrossALaneLineIsBrakedFor) {
  auto sc = load_scenario(std::string(APFPLAN_SOURCE_DIR) +
                          "/tests/data/scenarios/stress_91817_0534_cut_in.json");
  ASSERT_TRUE(sc.ok()) << sc.error().message;
  for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kApf}) {
    const SimulationResult r = testing::simulate(*sc, g);
    const SafetyMetrics m = compute_safety_metrics(*sc, sc->params, r);
    EXPECT_EQ(m.at_fault_collisions, 0) << to_string(g);
    for (const CollisionEvent& e : m.collisions) {
      EXPECT_TRUE(e.ego_in_lane) << to_string(g) << " " << e.obstacle << " " << e.t_start;
    }
    if (g == Guide::kTraditional) {
      EXPECT_EQ(r.collisions, 0);
    }
  }
  // Without side contacts (the horizon 0) the same runs collide.
  Scenario without = *sc;
  without.params.safety.side_contact_horizon = 0.0;
  EXPECT_GT(testing::simulate(without, Guide::kApf).collisions, 0);
}

}  // namespace
}  // namespace apfplan
