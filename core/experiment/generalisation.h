#pragma once

// The generalisation table of `apfplan evaluate` (issue 14) from per-pass rows.
//
// generalisation_passes.csv holds one PassRow per scenario x guide x obstacle (passes,
// crossing and not passed obstacles alike, so that every run of a suite appears: a generated
// scenario has at least one obstacle), with every number the aggregate uses. The aggregate is
// computed from the rows as they read back from that CSV text (aggregate_passes over
// parse_pass_rows), so anyone can recompute generalisation.csv from the passes file alone,
// and a test does.
//
// Aggregates, per guide (group "all") and per guide x obstacle group (passes.h):
//   runs                 distinct scenarios with a row (of that group)
//   obstacles, passes, crossing, not passed   rows by PassKind
//   counted passes, not counted: not in the way / no room
//   counted steps and the shares of them in band / below / above (pooled over steps)
//   windows >= 80 % in band: share of the counted passes with in_band >= 0.8 steps
//   least gap over the counted passes and over all passes [m]
//   steps below e - 0.05 m (counted passes)
//   runs with a collision: runs of the guide with a collision step (group rows: runs in
//       which the ego touched an obstacle of that group)
//   yaw-rate RMS and progress: means over the runs (group rows: over the runs holding an
//       obstacle of that group)
//   slope: OLS of a counted pass's mean gap against its lane-centre gap, over the counted
//       passes (of the group) that have one, with its standard error and the number of points

#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/eval/metrics.h"
#include "core/eval/passes.h"
#include "core/experiment/tables.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// One scenario x guide x obstacle of a suite evaluation.
struct PassRow {
  std::string scenario, guide;  ///< guide: its folder name ("apf", "apf-uniform")
  std::string obstacle, group, kind, motion;
  std::string pass;    ///< PassKind: pass | crossing | not_passed
  std::string filter;  ///< PassFilter: counted | not_in_way | no_room | not_a_pass
  int side = 0;
  int steps = 0, in_band = 0, below = 0, above = 0, below_5cm = 0;
  double gap_min_m = kNaN, gap_mean_m = kNaN, gap_max_m = kNaN;  ///< over the window
  double margin_min_m = kNaN, margin_max_m = kNaN;
  double centre_gap_m = kNaN, room_min_m = kNaN, room_excess_min_m = kNaN;
  double lane_centre_gap_m = kNaN;
  int obstacle_collision_steps = 0;
  int run_collision_steps = 0;
  double run_yaw_rate_rms_radps = 0.0, run_progress_m = 0.0;
};

/// The rows of one run (scenario order of its obstacles).
std::vector<PassRow> pass_rows(const Scenario& scenario, const RunMetrics& metrics);

/// The columns of generalisation_passes.csv, in order.
const std::vector<std::string>& pass_row_columns();
/// generalisation_passes.csv (numbers as CsvTable prints them, NaN as "nan").
std::string pass_rows_csv(const std::vector<PassRow>& rows);
/// Reads generalisation_passes.csv back; an error names `source`, the row and the column.
Result<std::vector<PassRow>> parse_pass_rows(std::string_view csv_text, std::string_view source);

struct GroupAggregate {
  std::string guide, group;  ///< group "all" for the guide rows
  int runs = 0, obstacles = 0, passes = 0, crossing = 0, not_passed = 0;
  int counted = 0, not_in_way = 0, no_room = 0;
  long long counted_steps = 0, in_band = 0, below = 0, above = 0, below_5cm = 0;
  int mostly_in_band = 0;  ///< counted passes with >= 80 % of their window in band
  double least_gap_counted_m = kNaN, least_gap_passes_m = kNaN;
  int runs_collided = 0;
  double yaw_rate_rms_mean_radps = kNaN, progress_mean_m = kNaN;
  LineFit fit;

  double in_band_share() const;
  double below_share() const;
  double above_share() const;
  double mostly_in_band_share() const;
};

/// The guide rows (in the order guides first appear in `rows`), then the guide x group
/// rows (groups in kAllObstacleGroups order, only those with a row).
std::vector<GroupAggregate> aggregate_passes(const std::vector<PassRow>& rows);

/// The aggregates as one table (generalisation.csv; the Markdown splits it in two).
Table generalisation_table(const std::vector<GroupAggregate>& aggregates);

/// The definitions above in Markdown, with the parameters' values, for the head of
/// generalisation.md.
std::string generalisation_definitions(double gap_max_m, double crossing_speed_mps);

/// generalisation.md: `heading` (Markdown: what was run), the definitions, the table of the
/// guide rows and the table of the guide x group rows.
std::string generalisation_markdown(const std::string& heading,
                                    const std::vector<GroupAggregate>& aggregates, double gap_max_m,
                                    double crossing_speed_mps);

}  // namespace apfplan
