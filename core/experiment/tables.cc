#include "core/experiment/tables.h"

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
  t.columns = {"scenario",
               "guide",
               "sampling",
               "progress [m]",
               "collision steps",
               "ok",
               "fallback",
               "stop",
               "emergency",
               "yaw rate RMS [rad/s]",
               "yaw-rate sign changes",
               "peak lat. acc. [m/s^2]",
               "comfort (all) [%]",
               "comfort without emergency (all) [%]",
               "plan median [ms]",
               "plan p95 [ms]",
               "plan max [ms]",
               "SL samples kept / total"};
  for (const RunMetrics& m : runs) {
    t.rows.push_back(
        {m.scenario, m.guide, m.sampling, fixed(m.progress, 2), std::to_string(m.collision_steps),
         std::to_string(m.status_ok), std::to_string(m.status_fallback),
         std::to_string(m.status_stop), std::to_string(m.status_emergency),
         fixed(m.smoothness.yaw_rate_rms, 4), std::to_string(m.smoothness.yaw_rate_sign_changes),
         fixed(m.smoothness.lat_acc_peak, 3), fixed(100.0 * m.comfort.all, 1),
         fixed(100.0 * m.comfort_without_emergency.all, 1), fixed(m.timing.plan_median, 3),
         fixed(m.timing.plan_p95, 3), fixed(m.timing.plan_max, 3),
         fixed(m.timing.samples_kept_mean, 1) + " / " + fixed(m.timing.samples_total_mean, 1)});
  }
  return t;
}

std::string lateral_gap_note(double gap_min, double gap_max) {
  return "Lateral gap = |l_ego - l_obs| - (W_ego + W_obs)/2. Safe band [" + fixed(gap_min, 2) +
         ", " + fixed(gap_max, 2) + "] m.";
}

Table clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max) {
  Table t;
  t.title = "Lateral clearance while passing";
  t.note =
      "Passing window: the steps where the longitudinal extents of ego and obstacle overlap. " +
      lateral_gap_note(gap_min, gap_max);
  t.columns = {
      "scenario",         "guide",          "sampling",     "obstacle",    "window [s]",
      "gap min [m]",      "gap max [m]",    "gap mean [m]", "in band [%]", "max lateral offset [m]",
      "min distance [m]", "collision steps"};
  for (const RunMetrics& m : runs) {
    for (const ClearanceMetrics& c : m.obstacles) {
      const std::string window = c.passing_steps > 0
                                     ? fixed(c.passing_start, 1) + "-" + fixed(c.passing_end, 1)
                                     : "not passed";
      t.rows.push_back({m.scenario, m.guide, m.sampling, c.id, window, fixed(c.gap_min, 3),
                        fixed(c.gap_max, 3), fixed(c.gap_mean, 3), percent(c.in_band_share),
                        fixed(c.max_lateral_offset, 3), fixed(c.min_distance, 3),
                        std::to_string(c.collision_steps)});
    }
  }
  return t;
}

Table safety_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Safety";
  t.note =
      "nuPlan-style. Collision event: consecutive steps with the footprints touching one "
      "obstacle, classified at its first contact: at fault when the obstacle stands, when the "
      "ego's front hits it, or when it meets the ego's side while the ego is not inside one "
      "lane; never at fault when the ego stands or is hit from behind. TTC: least time at "
      "which ego and an obstacle ahead, projected at constant velocity, would touch (- : "
      "never within eval.ttc_horizon; 0 at an at-fault contact). Drivable area: steps with "
      "the ego's footprint inside the road. Speed limit: steps at or below speed_qp.v_max.";
  t.columns = {"scenario",
               "guide",
               "sampling",
               "collision events",
               "at-fault collisions",
               "at-fault static",
               "at-fault obstacles",
               "TTC min [s]",
               "TTC min at [s]",
               "drivable area [%]",
               "max excursion [m]",
               "speed limit [m/s]",
               "within limit [%]",
               "max excess [m/s]"};
  for (const RunMetrics& m : runs) {
    const SafetyMetrics& s = m.safety;
    std::string ids;
    for (const std::string& id : s.at_fault_obstacles) ids += (ids.empty() ? "" : " ") + id;
    t.rows.push_back({m.scenario, m.guide, m.sampling, std::to_string(s.collision_events),
                      std::to_string(s.at_fault_collisions),
                      std::to_string(s.at_fault_static_collisions), ids.empty() ? "-" : ids,
                      fixed(s.ttc_min, 1), fixed(s.ttc_min_t, 1), percent(s.drivable_area_share),
                      fixed(s.drivable_excursion_max, 3), fixed(s.speed_limit, 2),
                      percent(s.speed_limit_share), fixed(s.speed_excess_max, 3)});
  }
  return t;
}

Table collisions_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Collision events";
  t.note =
      "Class: static (the obstacle stands), or the ego's side it came in through (front, "
      "side, rear). In lane: the ego's footprint inside one lane at the first contact.";
  t.columns = {"scenario",
               "guide",
               "sampling",
               "obstacle",
               "kind",
               "first contact [s]",
               "last contact [s]",
               "steps",
               "class",
               "at fault",
               "ego stopped",
               "ego in lane",
               "ego speed [m/s]",
               "obstacle speed [m/s]"};
  for (const RunMetrics& m : runs) {
    for (const CollisionEvent& c : m.safety.collisions) {
      t.rows.push_back({m.scenario, m.guide, m.sampling, c.obstacle, std::string(to_string(c.kind)),
                        fixed(c.t_start, 1), fixed(c.t_end, 1), std::to_string(c.steps),
                        std::string(to_string(c.contact)), c.at_fault ? "yes" : "no",
                        c.ego_stopped ? "yes" : "no", c.ego_in_lane ? "yes" : "no",
                        fixed(c.ego_speed, 2), fixed(c.obstacle_speed, 2)});
    }
  }
  return t;
}

Status write_table(const std::filesystem::path& dir, const std::string& name, const Table& table) {
  if (Status st = write_file_atomic(dir / (name + ".csv"), table.csv()); !st) return st;
  return write_file_atomic(dir / (name + ".md"), table.markdown());
}

}  // namespace apfplan
