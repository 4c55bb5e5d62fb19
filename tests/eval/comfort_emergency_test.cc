// Comfort with and without the emergency cycles, and the status and reason of every cycle in
// ego.csv and summary.json (issue 15).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/eval/metrics.h"
#include "core/eval/run_files.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

// 50 steps along paper_static's straight reference line at 10 m/s; cycle 20 is an emergency
// whose braking (-8 m/s^2) shows at step 21.
SimulationResult braking_once() {
  SimulationResult r;
  for (int k = 0; k < 50; ++k) {
    EgoRecord e;
    e.t = 0.1 * k;
    e.s = 10.0 + 1.0 * k;
    e.x = e.s;
    e.speed = 10.0;
    e.status = PlanStatus::kOk;
    e.reason = PlanReason::kNone;
    if (k == 20) {
      e.status = PlanStatus::kEmergency;
      e.reason = PlanReason::kEmergency;
    }
    if (k == 21) e.accel = -8.0;
    if (k == 30) {
      e.status = PlanStatus::kFallback;
      e.reason = PlanReason::kRrtUnsolved;
    }
    r.ego.push_back(e);
  }
  return r;
}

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

TEST(EgoCsv, EveryCycleHasAStatusAndAOneWordReason) {
  const CsvTable t = ego_table(braking_once());
  const CsvData d = parse_csv(t.text());
  const int status = d.column("status"), reason = d.column("reason");
  ASSERT_GE(status, 0);
  ASSERT_EQ(reason, status + 1);
  ASSERT_EQ(d.rows.size(), 50u);
  EXPECT_EQ(d.rows[0][static_cast<std::size_t>(reason)], "none");
  EXPECT_EQ(d.rows[20][static_cast<std::size_t>(status)], "emergency");
  EXPECT_EQ(d.rows[20][static_cast<std::size_t>(reason)], "emergency");
  EXPECT_EQ(d.rows[30][static_cast<std::size_t>(status)], "fallback");
  EXPECT_EQ(d.rows[30][static_cast<std::size_t>(reason)], "rrt_unsolved");
}

}  // namespace
}  // namespace apfplan
