#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/eval/metrics.h"

namespace apfplan {

/// A table of text cells written both as CSV and as Markdown (tables/NAME.csv, NAME.md).
struct Table {
  std::string title;                 ///< Markdown heading
  std::string note;                  ///< Markdown paragraph under the heading (may be empty)
  std::vector<std::string> columns;  ///< with units, e.g. "gap min [m]"
  std::vector<std::vector<std::string>> rows;

  std::string csv() const;
  std::string markdown() const;
};

/// Fixed-point text: "0.912"; "-" for NaN.
std::string fixed(double value, int decimals);
/// A share as a percentage: "87.5 %"; "-" for NaN.
std::string percent(double share, int decimals = 1);

/// One row per run: progress, collisions, status counts, smoothness, timing.
Table runs_table(const std::vector<RunMetrics>& runs);
/// The clearance tables' definition of the lateral gap and the safe band [gap_min, gap_max]
/// (one sentence each, after the table's own sentence on its passing window).
std::string lateral_gap_note(double gap_min, double gap_max);
/// One row per run and obstacle: the passing-window clearance.
Table clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max);

/// One row per run: collision events, at-fault collisions and obstacles, least time to
/// collision, drivable-area and speed-limit compliance (safety_metrics.h).
Table safety_table(const std::vector<RunMetrics>& runs);
/// One row per collision event of any run: obstacle, kind, contact steps, class, at fault.
Table collisions_table(const std::vector<RunMetrics>& runs);

/// Writes NAME.csv and NAME.md into dir.
Status write_table(const std::filesystem::path& dir, const std::string& name, const Table& table);

}  // namespace apfplan
