// The contact check's side contacts (safety.side_contact_horizon, reading 48), closed loop on a
// stress scenario kept as a file (tests/data/scenarios/stress_91817_0534_cut_in.json, drawn by
// `apfplan stress --seed 91817`): a car alongside the ego cuts in diagonally from t = 0 while
// the ego moves over, out of its lane. When only an obstacle the ego runs into counted, the
// contact check let the planner go on at a comfortable -4 m/s^2, and every guide line but RRT
// met the car's side across a lane line (at fault). Counting a side contact where the ego is
// not inside one lane, it brakes for the car and lets it pass.
#include <gtest/gtest.h>

#include <string>

#include "core/eval/metrics.h"
#include "integration_util.h"

namespace apfplan {
namespace {

TEST(SideContact, ACutInMetAcrossALaneLineIsBrakedFor) {
  auto sc = load_scenario(std::string(APFPLAN_SOURCE_DIR) +
                          "/tests/data/scenarios/stress_91817_0534_cut_in.json");
  ASSERT_TRUE(sc.ok()) << sc.error().message;
  for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kApf}) {
    const SimulationResult r = testing::simulate(*sc, g);
    EXPECT_EQ(r.collisions, 0) << to_string(g);
  }
  // Without side contacts (the horizon 0) the same runs collide.
  Scenario without = *sc;
  without.params.safety.side_contact_horizon = 0.0;
  EXPECT_GT(testing::simulate(without, Guide::kApf).collisions, 0);
}

}  // namespace
}  // namespace apfplan
