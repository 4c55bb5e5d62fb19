#pragma once

// `apfplan sweep-report`: what a sweep found, as Markdown tables and figures.
//
// Four headline metrics (flatten_metrics names):
//   summary.gap_min_m             least lateral gap to a passed obstacle [m]   higher is better
//   summary.in_band_share         mean in-band share over passed obstacles     higher is better
//   smoothness.yaw_rate_rms_radps yaw-rate RMS [rad/s]                        lower is better
//   timing.plan_ms_median         median planning time per cycle [ms]          lower is better
// For each: the best and the worst runs. For each factor that takes more than one value
// (guide, sampling, and every swept parameter): the mean of each headline metric per
// level of the factor, over all runs at that level (so over every scenario, seed and value
// of the other factors: for a full grid these are the marginal means of the design), and a
// summary of effect sizes (the spread of the level means). Levels are the distinct values;
// a parameter with more than 12 distinct values (a random draw) is cut into 6 equal-width
// bins (in log10 when its values span two decades or more). Runs with status "error" have no
// metrics and are only counted.
//
// Figures (PNG, with the plotting layer): for each swept parameter, the four metrics against
// it (every run as a dot, the level means as a line); for each pair of swept parameters (the
// first 6 pairs in registry order), heat maps of the mean in-band share and the mean least
// gap over the two.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/sweep/sweep_db.h"

namespace apfplan::sweep {

struct ReportMetric {
  std::string name;   ///< flatten_metrics name
  std::string label;  ///< with unit
  bool higher_is_better = true;
  int decimals = 3;
};
/// The four headline metrics, in the order above.
const std::vector<ReportMetric>& report_metrics();

/// A factor of the sweep and the level of each run.
struct Factor {
  std::string name;                 ///< "guide", "sampling" or a parameter name
  std::vector<std::string> labels;  ///< one per level, in increasing order
  std::vector<double> coordinates;  ///< per level: value or bin centre (NaN: categorical)
  bool log_bins = false;            ///< levels are bins in log10 of the value
  std::vector<int> level;           ///< per run of SweepResults::runs (-1: no value)
  bool is_parameter = false;
};

/// The factors with more than one level: guide, sampling, then the parameter columns.
std::vector<Factor> sweep_factors(const SweepResults& results);

/// Mean of `metric` over the runs at each level of the factor (finite values only; NaN when
/// a level has none), and the number of runs with a value per level.
struct LevelMeans {
  std::vector<double> mean;
  std::vector<std::size_t> count;
};
LevelMeans level_means(const SweepResults& results, const Factor& factor,
                       const std::string& metric);

/// Indices into results.runs of the `n` best runs by a metric (best first) and of the `n`
/// worst (worst first); runs without a finite value are left out, ties go to the lower
/// run_index.
std::vector<std::size_t> best_runs(const SweepResults& results, const ReportMetric& metric,
                                   std::size_t n);
std::vector<std::size_t> worst_runs(const SweepResults& results, const ReportMetric& metric,
                                    std::size_t n);

/// The Markdown report (figures referenced by file name; none when the list is empty).
std::string report_markdown(const SweepResults& results, const std::vector<std::string>& figures,
                            std::size_t top);

struct ReportFiles {
  std::filesystem::path markdown;
  std::vector<std::filesystem::path> figures;
};
/// Writes out_dir/report.md and, when `figures`, out_dir/*.png.
Result<ReportFiles> write_report(const SweepResults& results, const std::filesystem::path& out_dir,
                                 std::size_t top, bool figures);

}  // namespace apfplan::sweep
