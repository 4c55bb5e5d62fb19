// Comfort with and without the emergency cycles, and the status and reason of every cycle in
// summary.json (issue 15; ego.csv: tests/experiment/run_files_test.cc).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/eval/metrics.h"
#include "tests/common/braking_run.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

using testing::braking_once;

TEST(EmergencyMotion, StepsWhoseAccelerationOrJerkAnEmergencyCycleMadeAreMarked) {
  const SimulationResult r = braking_once();
  const std::vector<bool> marked = emergency_motion_steps(r.ego);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(marked[static_cast<std::size_t>(k)], k >= 20 && k <= 22) << k;
}

TEST(EmergencyMotion, ComfortIsReportedWithAndWithoutTheEmergencyCycles) {
  const Scenario sc = testing::shipped("paper_static");
  const SimulationResult r = braking_once();
  const RunMetrics m = compute_metrics(sc, sc.params, r, "apf", "adaptive");
  // Step 21 breaks the longitudinal limit, steps 20 and 22 the jerk limits (central
  // differences of -8 m/s^2 over 0.2 s): 47 of 50 steps are comfortable.
  EXPECT_NEAR(m.comfort.all, 47.0 / 50.0, 1e-12);
  EXPECT_EQ(m.comfort_steps_without_emergency, 47);
  EXPECT_NEAR(m.comfort_without_emergency.all, 1.0, 1e-12);
  EXPECT_EQ(m.status_emergency, 1);
  EXPECT_EQ(m.status_fallback, 1);
  EXPECT_EQ(m.reason_cycles.at("emergency"), 1);
  EXPECT_EQ(m.reason_cycles.at("rrt_unsolved"), 1);
  EXPECT_EQ(m.reason_cycles.at("none"), 48);
  EXPECT_EQ(m.reason_cycles.at("qp_infeasible"), 0);  // every reason is listed
  // summary.json carries them, and reads them back.
  const nlohmann::json j = metrics_to_json(m);
  EXPECT_EQ(j.at("status").at("emergency"), 1);
  EXPECT_NEAR(j.at("comfort_share_without_emergency").at("all").get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j.at("comfort_steps_without_emergency"), 47);
  const RunMetrics back = metrics_from_json(j);
  EXPECT_EQ(back.status_emergency, 1);
  EXPECT_EQ(back.comfort_steps_without_emergency, 47);
  EXPECT_NEAR(back.comfort_without_emergency.all, 1.0, 1e-12);
  EXPECT_EQ(back.reason_cycles, m.reason_cycles);
}

}  // namespace
}  // namespace apfplan
