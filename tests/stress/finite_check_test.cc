// The NaN / infinity checks of the stress test: they find a bad number in the records and in a
// summary, and let the nulls of undefined metrics pass.
#include "core/stress/finite_check.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/eval/metrics.h"
#include "core/experiment/batch.h"
#include "core/stress/random_scenario.h"
#include "core/stress/stress_runner.h"

namespace apfplan::stress {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SimulationResult two_steps() {
  SimulationResult r;
  for (int k = 0; k < 2; ++k) {
    EgoRecord e;
    e.t = 0.1 * k;
    r.ego.push_back(e);
    ObstacleRecord o;
    o.t = e.t;
    o.id = "obs";
    o.length = 4.8;
    o.width = 1.9;
    r.obstacles.push_back(o);
  }
  return r;
}

TEST(StressFiniteCheck, FindsANonFiniteNumberInTheRecords) {
  EXPECT_FALSE(find_non_finite(two_steps()));
  SimulationResult r = two_steps();
  r.ego[1].heading = kNaN;
  EXPECT_EQ(find_non_finite(r).value_or(""), "ego.csv t = 0.1 s: heading = nan");
  r = two_steps();
  r.ego[0].ms.qp_path = kInf;
  EXPECT_EQ(find_non_finite(r).value_or(""), "ego.csv t = 0 s: qp_path_ms = inf");
  r = two_steps();
  r.obstacles[1].distance = -kInf;
  EXPECT_EQ(find_non_finite(r).value_or(""), "obstacles.csv t = 0.1 s id obs: distance = -inf");
}

TEST(StressFiniteCheck, TheGapOfAStepWithoutOverlapIsNotAnOutput) {
  SimulationResult r = two_steps();
  r.obstacles[0].lateral_gap = kNaN;
  EXPECT_FALSE(find_non_finite(r));
  r.obstacles[0].overlap = true;
  EXPECT_TRUE(find_non_finite(r));
}

nlohmann::json summary_of_a_run() {
  RunMetrics m;
  m.steps = 2;
  m.safety.drivable_area_share = m.safety.speed_limit_share = 1.0;  // defined with steps
  m.safety.ttc_min = m.safety.ttc_min_t = 1.5;
  m.safety.ttc_min_obstacle = "near";
  ClearanceMetrics never_passed;
  never_passed.id = "far";
  never_passed.present_steps = 2;
  never_passed.min_distance = 30.0;
  m.obstacles.push_back(never_passed);
  ClearanceMetrics passed;
  passed.id = "near";
  passed.present_steps = 2;
  passed.passing_steps = 3;
  passed.passing_start = 1.0;
  passed.passing_end = 1.2;
  passed.gap_min = passed.gap_max = passed.gap_mean = 1.0;
  passed.in_band_share = 1.0;
  passed.max_lateral_offset = 3.5;
  passed.min_distance = 1.0;
  passed.ego_speed_min_near = 8.0;
  m.obstacles.push_back(passed);
  m.timing.plan_median = m.timing.plan_p95 = m.timing.plan_max = m.timing.plan_mean = 1.0;
  m.timing.stage_median["qp_path"] = m.timing.stage_mean["qp_path"] = 0.5;
  return metrics_to_json(m);
}

TEST(StressFiniteCheck, UndefinedMetricsOfAnObstacleNeverPassedAreNoFailure) {
  const nlohmann::json summary = summary_of_a_run();
  ASSERT_TRUE(summary["obstacles"][0]["gap_min_m"].is_null());
  ASSERT_TRUE(summary["obstacles"][0]["ego_speed_min_near_mps"].is_null());
  EXPECT_FALSE(find_non_finite(summary)) << find_non_finite(summary).value_or("");
}

TEST(StressFiniteCheck, TheBandFieldsMayBeUndefinedOnlyWhereThereIsNoPass) {
  // No obstacle is a counted pass here: the Eq. 4 shares of both, the lane-centre gaps and the
  // pooled shares are null, and that is no failure.
  nlohmann::json summary = summary_of_a_run();
  ASSERT_TRUE(summary["obstacles"][0]["band_eq4_in_share"].is_null());
  ASSERT_TRUE(summary["obstacles"][1]["lane_centre_gap_m"].is_null());
  ASSERT_TRUE(summary["band_eq4"]["in_share"].is_null());
  EXPECT_FALSE(find_non_finite(summary)) << find_non_finite(summary).value_or("");
  // A pass (band_eq4_steps > 0) has its shares.
  summary["obstacles"][1]["band_eq4_steps"] = 3;
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /obstacles/1/band_eq4_above_share = null (an undefined metric)");
  // The pooled shares of a run with counted steps are defined.
  summary = summary_of_a_run();
  summary["band_eq4"]["steps"] = 3;
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /band_eq4/above_share = null (an undefined metric)");
  summary = summary_of_a_run();
  summary["band_eq4"]["counted_passes"] = nullptr;
  EXPECT_TRUE(find_non_finite(summary));
}

TEST(StressFiniteCheck, AnUndefinedTimeToCollisionIsNoFailureButOtherSafetyNullsAre) {
  nlohmann::json summary = summary_of_a_run();
  summary["safety"]["ttc_min_s"] = summary["safety"]["ttc_min_at_s"] = nullptr;  // none touched
  summary["safety"]["ttc_min_obstacle"] = "";
  EXPECT_FALSE(find_non_finite(summary)) << find_non_finite(summary).value_or("");
  summary["safety"]["ttc_min_obstacle"] = "obs";  // a TTC with an obstacle has a value
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /safety/ttc_min_at_s = null (an undefined metric)");
  summary = summary_of_a_run();
  summary["safety"]["drivable_area_share"] = nullptr;  // a run with steps has a share
  EXPECT_TRUE(find_non_finite(summary));
  summary = summary_of_a_run();
  summary["safety"]["speed_excess_max_mps"] = kNaN;
  EXPECT_TRUE(find_non_finite(summary));
}

TEST(StressFiniteCheck, TheFirstFeasibilityViolationIsUndefinedOnlyWhereThereIsNone) {
  nlohmann::json summary = summary_of_a_run();  // no step checked, so no violation
  ASSERT_TRUE(summary["feasibility"]["first_violation_value"].is_null());
  EXPECT_FALSE(find_non_finite(summary)) << find_non_finite(summary).value_or("");
  summary["feasibility"]["first_violation_what"] = "position";  // a violation has numbers
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /feasibility/first_violation_limit = null (an undefined metric)");
  summary = summary_of_a_run();
  summary["feasibility"]["max_steering_rate_radps"] = nullptr;
  EXPECT_TRUE(find_non_finite(summary));
}

// A CommonRoad run's solution (reading 59) holds a feasibility object of its own: the same rule.
TEST(StressFiniteCheck, TheSolutionsFeasibilityIsCheckedAsTheRunsIs) {
  RunMetrics m;
  m.goal_reached = 1;
  m.goal_reached_time = 0.1;
  m.solution = {2, 0.1, 0, 1.0, m.feasibility};  // no step checked, so no violation
  const nlohmann::json solution = metrics_to_json(m).at("solution");
  nlohmann::json summary = summary_of_a_run();
  summary["solution"] = solution;
  ASSERT_TRUE(summary["solution"]["feasibility"]["first_violation_value"].is_null());
  EXPECT_FALSE(find_non_finite(summary)) << find_non_finite(summary).value_or("");
  summary["solution"]["feasibility"]["first_violation_what"] = "position";
  EXPECT_EQ(
      find_non_finite(summary).value_or(""),
      "summary.json /solution/feasibility/first_violation_limit = null (an undefined metric)");
  summary["solution"] = solution;
  summary["solution"]["drivable_area_share"] = nullptr;
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /solution/drivable_area_share = null (an undefined metric)");
}

TEST(StressFiniteCheck, FindsANonFiniteOrMissingMetric) {
  nlohmann::json summary = summary_of_a_run();
  summary["smoothness"]["yaw_rate_rms_radps"] = kNaN;  // as metrics_to_json would hold it
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /smoothness/yaw_rate_rms_radps = nan");
  summary = summary_of_a_run();
  summary["obstacles"][1]["gap_min_m"] = nullptr;  // passed, so its gap is defined
  EXPECT_EQ(find_non_finite(summary).value_or(""),
            "summary.json /obstacles/1/gap_min_m = null (an undefined metric)");
  summary = summary_of_a_run();
  summary["obstacles"][0]["min_distance_m"] = nullptr;  // present at steps, so it has distances
  EXPECT_TRUE(find_non_finite(summary));
  summary["obstacles"][0]["present_steps"] = 0;  // never there: no distance
  EXPECT_FALSE(find_non_finite(summary));
  summary = summary_of_a_run();
  summary["goal"] = {{"reached", false}, {"reached_time_s", nullptr}};  // no time when not reached
  EXPECT_FALSE(find_non_finite(summary));
  summary["goal"]["reached"] = true;
  EXPECT_TRUE(find_non_finite(summary));
  summary = summary_of_a_run();
  summary["timing"]["stage_median"]["qp_path_ms"] = kInf;
  EXPECT_TRUE(find_non_finite(summary));
}

TEST(StressFiniteCheck, AGeneratedScenarioRunsCleanWithEveryGuideLine) {
  auto generated = generate_scenario(1, 3, 3.0);
  ASSERT_TRUE(generated.ok()) << generated.error().message;
  for (const Guide guide : kAllGuides) {
    SimulationResult records;
    const RunOutcome outcome =
        run_one({&generated->scenario, guide, SamplingMode::kAdaptive}, {}, &records);
    EXPECT_EQ(records.ego.size(), 31u);
    EXPECT_EQ(records.obstacles.size(), 31u * generated->scenario.obstacles.size());
    EXPECT_FALSE(find_non_finite(records)) << find_non_finite(records).value_or("");
    EXPECT_FALSE(find_non_finite(metrics_to_json(outcome.metrics)));
  }
}

}  // namespace
}  // namespace apfplan::stress
