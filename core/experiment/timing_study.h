#pragma once

// Timings that can be compared (`apfplan reproduce`, the paper's computation-time claim).
//
// A closed-loop run's planning inputs (Simulator::run(inputs_seen)) are replayed in order
// through a fresh Planner on the calling thread, so every configuration plans exactly the
// same inputs and nothing else competes for the core from this process. Each configuration
// is replayed `repeats` times, interleaved (repeat k of every configuration before repeat
// k + 1), so that a slow drift of the machine (another process, the clock) meets all of them
// alike and repeat k of one configuration pairs with repeat k of another.

#include <string>
#include <vector>

#include "core/eval/metrics.h"
#include "core/planner/planner.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// The fewest repeats a timing verdict is decided from.
inline constexpr int kMinTimingRepeats = 5;

/// One timed replay: per-cycle planning time statistics [ms] over the replayed cycles. The
/// comparisons use the medians over the cycles, which a cycle preempted by another process
/// on a shared machine does not move (the means and the max are shown beside them).
struct TimingRepeat {
  double plan_mean = kNaN, plan_median = kNaN, plan_max = kNaN;
  double dp_path_median = kNaN;
  double dp_speed_median = kNaN;
  /// The two DP searches of the paper's pipeline, path + speed, per cycle: what sampling thins.
  double dp_stages_median = kNaN;
};

/// What to replay: a scenario's recorded inputs through a planner with these parameters and
/// this configuration. `scenario`, `sampling` and `guide` label the result.
struct ReplayJob {
  const Scenario* scenario = nullptr;
  Params params;
  PlannerConfig config;
  const std::vector<PlanningInput>* inputs = nullptr;
};

/// The repeats of one configuration, and its (deterministic) sample counts.
struct RepeatedTiming {
  std::string scenario, guide, sampling;
  std::vector<TimingRepeat> repeats;
  int cycles = 0;
  double samples_total_mean = kNaN, samples_kept_mean = kNaN;        ///< SL grid, per cycle
  double st_samples_total_mean = kNaN, st_samples_kept_mean = kNaN;  ///< ST grid, per cycle

  /// Median over the repeats of one statistic (NaN without repeats).
  double median(double TimingRepeat::*field) const;
  /// The statistic of every repeat, in repeat order.
  std::vector<double> values(double TimingRepeat::*field) const;
};

/// Replays `job` once and summarises its cycles (sample counts into `counts`, when given).
TimingRepeat replay_once(const ReplayJob& job, RepeatedTiming* counts = nullptr);

/// Every job `repeats` times, interleaved, on the calling thread. Stops early (fewer
/// repeats, possibly none) once SIGINT or SIGTERM asked to (core/common/interrupt.h).
std::vector<RepeatedTiming> time_replays(const std::vector<ReplayJob>& jobs, int repeats);

/// The slow / fast ratio of two paired sets of repeats (slow[k] and fast[k] measured side by
/// side), e.g. uniform / adaptive plan time.
///
/// The ratio is the median over the repeats of slow[k] / fast[k]. Its margin is the spread
/// of the repeats, the largest |ratio_k - median|, but not less than `margin_floor` (a
/// relative share, e.g. 0.05): a difference counts as measured only when every repeat shows
/// it on the same side of 1 (with 5 repeats a coin would do so with probability 1/16) and
/// it is larger than the floor.
struct TimeRatio {
  int repeats = 0;
  double median = kNaN;
  double margin = kNaN;
  bool enough() const { return repeats >= kMinTimingRepeats; }
  /// Enough repeats and |median - 1| > margin.
  bool measured() const;
  double low() const { return median - margin; }
  double high() const { return median + margin; }
};
TimeRatio time_ratio(const std::vector<double>& slow, const std::vector<double>& fast,
                     double margin_floor);

/// The sum of several configurations' statistics, repeat by repeat (e.g. both scenarios), or
/// empty when their repeat counts differ.
std::vector<double> sum_by_repeat(const std::vector<std::vector<double>>& parts);

/// The sampling-density experiment's grid (eval.density_*): the parameters with the SL and
/// ST sampling grids made dense, everything else unchanged.
Params density_params(Params params);
/// "SL 2 m x 0.25 m, ST 0.25 s x 0.0625 m".
std::string density_grid_text(const Params& params);

/// "1.02x +/- 0.03", "-" without data.
std::string format_ratio(const TimeRatio& ratio);

}  // namespace apfplan
