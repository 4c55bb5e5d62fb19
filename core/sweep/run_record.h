#pragma once

// One finished run of a sweep or tune, as it goes into the results database: the run's
// identity, its status, its wall time and every summary metric as a flat name -> value list.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/eval/metrics.h"
#include "core/sweep/sweep_spec.h"

namespace apfplan::sweep {

/// A summary metric by its flattened name. NaN stands for "not defined" (summary.json's
/// null: the gap to an obstacle that was never passed).
struct MetricValue {
  std::string name;
  double value = 0.0;
};

/// Every number of metrics_to_json (summary.json), keys joined with "." and obstacles named
/// by id: "obstacles.obs_1.gap_min_m", "smoothness.yaw_rate_rms_radps",
/// "timing.stage_median.dp_path_ms"; booleans as 0/1; the scenario/guide/sampling strings
/// are left out (they are columns of the runs table), and so is the list of collision events
/// (safety.collisions: what happened, not a metric; every run keeps the same metric names,
/// safety.collision_events and safety.at_fault_collisions count them). Then three aggregates
/// over the
/// obstacles that were passed (passing_steps > 0), NaN when none was:
///   summary.obstacles_passed   how many were passed
///   summary.gap_min_m          the least lateral gap to any of them [m]
///   summary.in_band_share      the mean of their in_band_share
/// Sorted by name. New metrics of the evaluation layer appear here without a change.
std::vector<MetricValue> flatten_metrics(const RunMetrics& metrics);

/// Metrics that measure the machine rather than the planner (planning and stage times,
/// "timing.*_ms*"): the only ones that may differ between two runs of the same run id.
bool is_timing_metric(std::string_view name);

/// ok: the run finished without touching an obstacle; collision: it finished but the ego
/// touched an obstacle in some step (a result, not a failure of the tool); error: the run
/// could not be done (an exception; the message is kept).
enum class RunStatus { kOk, kCollision, kError };
std::string_view to_string(RunStatus status);

struct RunRecord {
  std::string run_id;
  std::size_t run_index = 0;
  std::string scenario, scenario_sha256, guide, sampling;
  int seed = 0;
  std::vector<double> values;  ///< one per swept parameter (SweepPlan::params)
  RunStatus status = RunStatus::kOk;
  std::string error;
  double wall_s = 0.0;       ///< simulation and metrics [s]
  std::string finished_utc;  ///< "2026-12-14T17:13:06Z"
  std::vector<MetricValue> metrics;  ///< empty for errors
};

/// Runs one run of the plan on the calling thread (its own copy of the scenario, so runs on
/// other threads share nothing mutable) and never throws.
RunRecord execute_run(const SweepPlan& plan, const SweepRun& run);

}  // namespace apfplan::sweep
