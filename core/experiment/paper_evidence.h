#pragma once

// What the paper's tables and statements (paper_tables.h) look up in their evidence: a run, an
// obstacle's clearance, a timed configuration, the dense-grid timings of both sampling modes,
// and how a gap range and a gain are written. Internal to core/experiment, in
// apfplan::paper_evidence.

#include <string>
#include <vector>

#include "core/eval/metrics.h"
#include "core/experiment/timing_study.h"

namespace apfplan::paper_evidence {

/// The guides in table order.
extern const std::vector<std::string> kGuides;

// The paper's computation-time numbers (Section 4): conventional sampling's mean cycle
// against every adaptive cycle below 100 ms, so uniform / adaptive >= 3.66.
inline constexpr double kPaperUniformMeanMs = 365.7;
inline constexpr double kPaperAdaptiveBoundMs = 100.0;
inline constexpr double kPaperTimeRatio = kPaperUniformMeanMs / kPaperAdaptiveBoundMs;

/// The run of (scenario, guide, sampling), nullptr when there is none.
const RunMetrics* find_run(const std::vector<RunMetrics>& runs, const std::string& scenario,
                           const std::string& guide, const std::string& sampling);
/// The clearance to obstacle `id` in run m (nullptr for no run or no such obstacle).
const ClearanceMetrics* find_obstacle(const RunMetrics* m, const std::string& id);
/// The scenarios of the runs, in the order they first appear.
std::vector<std::string> scenarios_of(const std::vector<RunMetrics>& runs);
/// The timed replays of (scenario, guide, sampling), nullptr when there are none.
const RepeatedTiming* find_timing(const std::vector<RepeatedTiming>& timing,
                                  const std::string& scenario, const std::string& guide,
                                  const std::string& sampling);

/// "0.91-1.06", or "not passed".
std::string range(const ClearanceMetrics* c, int decimals = 2);
/// "+12.34 %", "-" for NaN.
std::string signed_percent(double share);
/// Mean gap over the obstacles both runs passed, each obstacle weighted equally: a's when
/// first, else b's.
double pooled_mean_gap(const RunMetrics& a, const RunMetrics& b, bool first);

/// The dense-grid timings of both modes, summed over `scenarios` repeat by repeat.
struct DensityPair {
  std::vector<double> dp_path_a, dp_path_u, dp_speed_a, dp_speed_u, dp_a, dp_u, plan_a, plan_u;
  bool complete = false;
};
DensityPair density_pair(const std::vector<RepeatedTiming>& density,
                         const std::vector<std::string>& scenarios);
double median_value(std::vector<double> v);

}  // namespace apfplan::paper_evidence
