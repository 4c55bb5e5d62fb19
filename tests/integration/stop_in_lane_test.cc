// No stop across a lane line (issue 26; core/planner/stop_settle.h, planner.stop_in_lane,
// reason stop_across_line), closed loop on a fixed scenario
// (tests/data/scenarios/overtake_pedestrian.json): the ego has begun to move over to pass a
// slow car when a pedestrian crossing ahead makes it yield. A guide line that comes to rest
// does so inside one lane, or its cycles say why (emergency or stop_across_line).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/eval/metrics.h"
#include "integration_util.h"

namespace apfplan {
namespace {

// Steps at rest (below 0.05 m/s) whose footprint, at the ego's heading, crosses a lane line
// of the scenario's road; with `unexplained`, only those whose cycle's reason is neither
// emergency nor stop_across_line.
int rest_steps_across(const Scenario& sc, const SimulationResult& r, bool unexplained = false) {
  const double half_w = 0.5 * sc.ego.width, half_len = 0.5 * sc.ego.length;
  int across = 0;
  for (const EgoRecord& e : r.ego) {
    if (!(e.speed < 0.05)) continue;
    if (unexplained &&
        (e.reason == PlanReason::kEmergency || e.reason == PlanReason::kStopAcrossLine)) {
      continue;
    }
    const double h = e.heading - sc.reference_line.at(e.s).heading;
    const double half = half_w * std::abs(std::cos(h)) + half_len * std::abs(std::sin(h));
    if (!sc.road.inside_one_lane(e.s, e.l - half + 0.01, e.l + half - 0.01)) ++across;
  }
  return across;
}

TEST(StopInLane, AYieldDuringAnOvertakeStopsInsideOneLaneOrSaysWhy) {
  auto sc = load_scenario(std::string(APFPLAN_SOURCE_DIR) +
                          "/tests/data/scenarios/overtake_pedestrian.json");
  ASSERT_TRUE(sc.ok()) << sc.error().message;
  for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kRrt, Guide::kApf}) {
    const SimulationResult r = testing::simulate(*sc, g);
    EXPECT_EQ(r.collisions, 0) << to_string(g);
    // A rest across a lane line is an emergency stop's, or its cycles say so.
    EXPECT_EQ(rest_steps_across(*sc, r, true), 0) << to_string(g);
    // The RRT's path has drifted to 1.2 m short of the left lane's room when the pedestrian
    // starts, 9.7 m before where it must stop: less than the 13 m the path QP's |l'''| bound
    // needs for that move, so it rests across the line (stop_across_line). Every other guide
    // line rests inside one lane or does not stop.
    if (g != Guide::kRrt) {
      EXPECT_EQ(rest_steps_across(*sc, r), 0) << to_string(g);
    }
  }
  // Without planner.stop_in_lane the corridor midline (traditional) comes to rest across it
  // (1 cm over the line at its heading; held, 2.5 cm inside the left lane).
  Scenario without = *sc;
  without.params.planner.stop_in_lane = false;
  const SimulationResult r = testing::simulate(without, Guide::kTraditional);
  EXPECT_GT(rest_steps_across(without, r), 0);
  EXPECT_EQ(rest_steps_across(without, r, true), 0);  // and says so
}

}  // namespace
}  // namespace apfplan
