// A recorded obstacle exists only from its first state to its last (ObstacleSpec::exists_at):
// before and after, it is in no planning input, field, ST graph, contact check or metric, and
// obstacles.csv marks those steps. Built so that the earlier reading (standing at its first
// state before the recording and at its last after it) collides: car 20 drives 4 m ahead of
// the ego at its speed until its recording ends at 3 s; left standing there, no stop in 4 m
// from 10 m/s avoids it. Car 21 appears at 4 s, 40 m ahead: before that it is nowhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/commonroad/importer.h"
#include "core/eval/metrics.h"
#include "core/experiment/run_files.h"
#include "core/sim/simulator.h"
#include "tests/common/commonroad_scenario.h"
#include "tests/common/commonroad_xml.h"

namespace apfplan {
namespace {

namespace cr = testing::cr;

Scenario lifetime_scenario() {
  // Two lanes along x; the ego at x = 20 at 10 m/s; car 20 (4.5 m long) with its centre 8.5 m
  // ahead, so 4 m of gap; car 21 recorded from step 40 (4 s) 40 m ahead of where the ego is then.
  const std::string body = cr::lanelet(1, 0, 400, 0.0, 3.5, cr::ref("adjacentLeft", 3, "same")) +
                           cr::lanelet(3, 0, 400, 3.5, 7.0, cr::ref("adjacentRight", 1, "same")) +
                           cr::car(20, 0, 30, 28.5, 1.75, 10.0) + cr::car(21, 40, 80, 100.0, 1.75, 10.0) +
                           cr::problem(20.0, 1.75, 10.0, cr::ref("lanelet", 1), 0, 80);
  return testing::imported_scenario(body, "lifetime.xml");
}

bool sees(const std::vector<ObstacleState>& obstacles, const std::string& id) {
  return std::any_of(obstacles.begin(), obstacles.end(), [&](const ObstacleState& o) { return o.id == id; });
}

TEST(ObstacleLifetime, ARecordedCarIsNowhereBeforeItsFirstStateOrAfterItsLast) {
  const Scenario sc = lifetime_scenario();
  ASSERT_EQ(sc.obstacles.size(), 2u);
  Simulator sim(sc, sc.params, PlannerConfig{});
  std::vector<PlanningInput> inputs;
  const SimulationResult r = sim.run(&inputs);
  ASSERT_EQ(inputs.size(), r.ego.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const double t = inputs[k].time;
    // The planner sees each car only within its recording.
    EXPECT_EQ(sees(inputs[k].obstacles, "20"), t <= 3.0 + 1e-9) << "t = " << t;
    EXPECT_EQ(sees(inputs[k].obstacles, "21"), t >= 4.0 - 1e-9) << "t = " << t;
  }
  // Its records say so, and obstacles.csv marks the steps.
  int absent = 0;
  for (const ObstacleRecord& o : r.obstacles) {
    const bool expected = o.id == "20" ? o.t <= 3.0 + 1e-9 : o.t >= 4.0 - 1e-9;
    EXPECT_EQ(o.present, expected) << o.id << " t = " << o.t;
    absent += !o.present;
  }
  EXPECT_GT(absent, 40);
  const CsvTable csv = obstacle_table(r);
  const std::string text = csv.text();
  EXPECT_NE(text.find(",present\n"), std::string::npos);
  EXPECT_NE(text.find(",21,vehicle,,,,,4.5,1.8,,,0,,,0\n"), std::string::npos) << text.substr(0, 400);
  // No contact and no collision with either: not with car 20 standing after its recording.
  EXPECT_EQ(r.collisions, 0);
  const RunMetrics m = compute_metrics(sc, sc.params, r, "apf", "adaptive");
  EXPECT_EQ(m.collision_steps, 0);
  EXPECT_EQ(m.safety.collision_events, 0);
  for (const ClearanceMetrics& c : m.obstacles) EXPECT_GT(c.min_distance, 0.0) << c.id;
}

TEST(ObstacleLifetime, NoFieldOrStRegionOfACarOutsideItsRecording) {
  const Scenario sc = lifetime_scenario();
  PlannerConfig config;
  config.keep_debug = true;
  for (const auto& [t, absent, present] : {std::tuple{2.0, "21", "20"}, std::tuple{3.5, "20", "21"},
                                           std::tuple{4.5, "20", "21"}}) {
    Simulator sim(sc, sc.params, config);
    PlanningInput input;
    const PlanningResult plan = sim.run_until(t, input);
    ASSERT_TRUE(plan.debug) << t;
    const auto& predicted = plan.debug->obstacles;
    const auto in = [&](const std::string& id) {
      return std::any_of(predicted.begin(), predicted.end(), [&](const PredictedObstacle& o) { return o.id == id; });
    };
    EXPECT_FALSE(in(absent)) << "t = " << t << ": " << absent << " is predicted";
    for (const StBoundary& b : plan.debug->st_graph.boundaries) EXPECT_NE(b.id, absent) << "t = " << t;
    if (std::string(present) == "20" || t >= 4.0) {
      EXPECT_TRUE(in(present)) << "t = " << t << ": " << present;
    }
  }
}

}  // namespace
}  // namespace apfplan
