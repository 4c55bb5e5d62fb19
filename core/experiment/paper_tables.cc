#include "core/experiment/paper_tables.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/experiment/paper_evidence.h"

namespace apfplan {

namespace {

using namespace paper_evidence;

}  // namespace

std::string guide_title(const std::string& guide) {
  if (guide == "apf") return "improved APF";
  if (guide == "dp") return "DP";
  if (guide == "rrt") return "RRT";
  return guide;
}

Table paper_clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max) {
  Table t;
  t.title = "Lateral clearance while passing (paper Table 2 analogue, adaptive sampling)";
  t.note = "Passing window: steps where the longitudinal extents of ego and obstacle overlap. " +
           lateral_gap_note(gap_min, gap_max) +
           " Max lateral offset: largest |l| of the ego in the window.";
  t.columns = {"scenario",
               "obstacle",
               "guide",
               "gap range [m]",
               "gap mean [m]",
               "in band [%]",
               "max lateral offset [m]",
               "min distance [m]",
               "collision steps"};
  for (const std::string& scenario : scenarios_of(runs)) {
    const RunMetrics* first = find_run(runs, scenario, "apf", "adaptive");
    if (!first) continue;
    for (const ClearanceMetrics& ref : first->obstacles) {
      for (const std::string& v : kGuides) {
        const ClearanceMetrics* c = find_obstacle(find_run(runs, scenario, v, "adaptive"), ref.id);
        if (!c) continue;
        t.rows.push_back({scenario, ref.id, guide_title(v), range(c, 3), fixed(c->gap_mean, 3),
                          percent(c->in_band_share), fixed(c->max_lateral_offset, 2),
                          fixed(c->min_distance, 2), std::to_string(c->collision_steps)});
      }
    }
  }
  return t;
}

Table paper_smoothness_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Heading smoothness and comfort (adaptive sampling)";
  t.note =
      "Yaw rate from the heading of consecutive steps; sign changes counted beyond the "
      "eval.yaw_rate_deadband. Comfort: share of steps within nuPlan's limits "
      "(a_lon in [-4.05, 2.40] m/s^2, |a_lat| <= 4.89 m/s^2, |yaw rate| <= 0.95 rad/s, "
      "|yaw acc| <= 1.93 rad/s^2, |jerk_lon| <= 4.13 m/s^3, |jerk| <= 8.37 m/s^3).";
  t.columns = {"scenario",
               "guide",
               "yaw rate RMS [rad/s]",
               "yaw rate max [rad/s]",
               "yaw-rate sign changes",
               "heading range [rad]",
               "peak lat. acc. [m/s^2]",
               "lat. jerk RMS [m/s^3]",
               "max curvature [1/m]",
               "comfort, all limits [%]"};
  for (const std::string& scenario : scenarios_of(runs)) {
    for (const std::string& v : kGuides) {
      const RunMetrics* m = find_run(runs, scenario, v, "adaptive");
      if (!m) continue;
      const auto& s = m->smoothness;
      t.rows.push_back({scenario, guide_title(v), fixed(s.yaw_rate_rms, 4),
                        fixed(s.yaw_rate_max, 4), std::to_string(s.yaw_rate_sign_changes),
                        fixed(s.heading_range, 3), fixed(s.lat_acc_peak, 3),
                        fixed(s.lat_jerk_rms, 3), fixed(s.curvature_max, 4),
                        percent(m->comfort.all)});
    }
  }
  return t;
}
Table paper_gains_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Mean-gap gain of improved APF over each baseline (adaptive sampling)";
  t.note =
      "Gain = (mean_apf - mean_base) / mean_base of the mean lateral gap over the passing "
      "window; 'all' averages the per-obstacle means over the obstacles both passed.";
  t.columns = {"scenario", "obstacle", "mean gap APF [m]", "vs traditional", "vs DP", "vs RRT"};
  for (const std::string& scenario : scenarios_of(runs)) {
    const RunMetrics* apf = find_run(runs, scenario, "apf", "adaptive");
    if (!apf) continue;
    for (const ClearanceMetrics& c : apf->obstacles) {
      if (c.passing_steps == 0) continue;
      std::vector<std::string> row = {scenario, c.id, fixed(c.gap_mean, 3)};
      for (const char* base : {"traditional", "dp", "rrt"}) {
        const ClearanceMetrics* b = find_obstacle(find_run(runs, scenario, base, "adaptive"), c.id);
        row.push_back(b && b->passing_steps > 0
                          ? signed_percent((c.gap_mean - b->gap_mean) / b->gap_mean)
                          : "-");
      }
      t.rows.push_back(row);
    }
    std::vector<std::string> row = {scenario, "all", "-"};
    for (const char* base : {"traditional", "dp", "rrt"}) {
      const RunMetrics* b = find_run(runs, scenario, base, "adaptive");
      if (!b) {
        row.push_back("-");
        continue;
      }
      const double ma = pooled_mean_gap(*apf, *b, true), mb = pooled_mean_gap(*apf, *b, false);
      row.push_back(signed_percent((ma - mb) / mb));
    }
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace apfplan
