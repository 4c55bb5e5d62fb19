#include "core/eval/tables.h"

#include <cmath>
#include <cstdio>

#include "core/common/csv.h"
#include "core/common/file_io.h"

namespace apfplan {

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  // No "-0.00".
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s = s.substr(1);
  return s;
}

std::string percent(double share, int decimals) {
  if (!std::isfinite(share)) return "-";
  return fixed(100.0 * share, decimals) + " %";
}

std::string Table::csv() const {
  CsvTable t(columns);
  for (const auto& row : rows) {
    for (const auto& cell : row) t.add(std::string_view(cell));
    t.end_row();
  }
  return t.text();
}

std::string Table::markdown() const {
  std::string out = "## " + title + "\n\n";
  if (!note.empty()) out += note + "\n\n";
  auto line = [&out](const std::vector<std::string>& cells) {
    out += "|";
    for (const auto& c : cells) out += " " + c + " |";
    out += "\n";
  };
  line(columns);
  out += "|";
  for (std::size_t i = 0; i < columns.size(); ++i) out += i == 0 ? "---|" : "---:|";
  out += "\n";
  for (const auto& row : rows) line(row);
  return out;
}

Table runs_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Runs";
  t.columns = {"scenario", "variant", "sampling", "progress [m]", "collision steps", "ok", "fallback",
               "stop", "emergency", "yaw rate RMS [rad/s]", "yaw-rate sign changes",
               "peak lat. acc. [m/s^2]", "comfort (all) [%]", "comfort without emergency (all) [%]",
               "plan median [ms]", "plan p95 [ms]", "plan max [ms]", "SL samples kept / total"};
  for (const RunMetrics& m : runs) {
    t.rows.push_back({m.scenario, m.variant, m.sampling, fixed(m.progress, 2),
                      std::to_string(m.collision_steps), std::to_string(m.status_ok),
                      std::to_string(m.status_fallback), std::to_string(m.status_stop),
                      std::to_string(m.status_emergency), fixed(m.smoothness.yaw_rate_rms, 4),
                      std::to_string(m.smoothness.yaw_rate_sign_changes),
                      fixed(m.smoothness.lat_acc_peak, 3), fixed(100.0 * m.comfort.all, 1),
                      fixed(100.0 * m.comfort_without_emergency.all, 1),
                      fixed(m.timing.plan_median, 3), fixed(m.timing.plan_p95, 3),
                      fixed(m.timing.plan_max, 3),
                      fixed(m.timing.samples_kept_mean, 1) + " / " +
                          fixed(m.timing.samples_total_mean, 1)});
  }
  return t;
}

Table clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max) {
  Table t;
  t.title = "Lateral clearance while passing";
  t.note = "Passing window: the steps where the longitudinal extents of ego and obstacle overlap. "
           "Lateral gap = |l_ego - l_obs| - (W_ego + W_obs)/2. Safe band [" + fixed(gap_min, 2) +
           ", " + fixed(gap_max, 2) + "] m.";
  t.columns = {"scenario", "variant", "sampling", "obstacle", "window [s]", "gap min [m]",
               "gap max [m]", "gap mean [m]", "in band [%]", "max lateral offset [m]",
               "min distance [m]", "collision steps"};
  for (const RunMetrics& m : runs) {
    for (const ClearanceMetrics& c : m.obstacles) {
      const std::string window = c.passing_steps > 0
                                     ? fixed(c.passing_start, 1) + "-" + fixed(c.passing_end, 1)
                                     : "not passed";
      t.rows.push_back({m.scenario, m.variant, m.sampling, c.id, window, fixed(c.gap_min, 3),
                        fixed(c.gap_max, 3), fixed(c.gap_mean, 3), percent(c.in_band_share),
                        fixed(c.max_lateral_offset, 3), fixed(c.min_distance, 3),
                        std::to_string(c.collision_steps)});
    }
  }
  return t;
}

Status write_table(const std::filesystem::path& dir, const std::string& name, const Table& table) {
  if (Status st = write_file_atomic(dir / (name + ".csv"), table.csv()); !st) return st;
  return write_file_atomic(dir / (name + ".md"), table.markdown());
}

}  // namespace apfplan
