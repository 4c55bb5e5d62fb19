#include "core/eval/paper_tables.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

namespace {

const std::vector<std::string> kVariants = {"traditional", "dp", "rrt", "apf"};

const RunMetrics* find_run(const std::vector<RunMetrics>& runs, const std::string& scenario,
                           const std::string& variant, const std::string& sampling) {
  for (const RunMetrics& m : runs) {
    if (m.scenario == scenario && m.variant == variant && m.sampling == sampling) return &m;
  }
  return nullptr;
}

const ClearanceMetrics* find_obstacle(const RunMetrics* m, const std::string& id) {
  if (!m) return nullptr;
  for (const ClearanceMetrics& c : m->obstacles) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

std::vector<std::string> scenarios_of(const std::vector<RunMetrics>& runs) {
  std::vector<std::string> out;
  for (const RunMetrics& m : runs) {
    if (std::find(out.begin(), out.end(), m.scenario) == out.end()) out.push_back(m.scenario);
  }
  return out;
}

std::string range(const ClearanceMetrics* c, int decimals = 2) {
  if (!c || c->passing_steps == 0) return "not passed";
  return fixed(c->gap_min, decimals) + "-" + fixed(c->gap_max, decimals);
}

double reduction(double adaptive, double uniform) {
  return uniform > 0.0 ? (uniform - adaptive) / uniform : kNaN;
}

std::string signed_percent(double share) {
  if (!std::isfinite(share)) return "-";
  return (share >= 0 ? "+" : "") + fixed(100.0 * share, 2) + " %";
}

// Mean gap over the obstacles both runs passed, each obstacle weighted equally.
double pooled_mean_gap(const RunMetrics& a, const RunMetrics& b, bool first) {
  double sum = 0.0;
  int n = 0;
  for (const ClearanceMetrics& ca : a.obstacles) {
    const ClearanceMetrics* cb = find_obstacle(&b, ca.id);
    if (ca.passing_steps == 0 || !cb || cb->passing_steps == 0) continue;
    sum += first ? ca.gap_mean : cb->gap_mean;
    ++n;
  }
  return n ? sum / n : kNaN;
}

}  // namespace

std::string variant_title(const std::string& variant) {
  if (variant == "apf") return "improved APF";
  if (variant == "dp") return "DP";
  if (variant == "rrt") return "RRT";
  return variant;
}

Table paper_clearance_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max) {
  Table t;
  t.title = "Lateral clearance while passing (paper Table 2 analogue, adaptive sampling)";
  t.note = "Passing window: steps where the longitudinal extents of ego and obstacle overlap. "
           "Lateral gap = |l_ego - l_obs| - (W_ego + W_obs)/2. Safe band [" + fixed(gap_min, 2) +
           ", " + fixed(gap_max, 2) + "] m. Max lateral offset: largest |l| of the ego in the window.";
  t.columns = {"scenario", "obstacle", "variant", "gap range [m]", "gap mean [m]", "in band [%]",
               "max lateral offset [m]", "min distance [m]", "collision steps"};
  for (const std::string& scenario : scenarios_of(runs)) {
    const RunMetrics* first = find_run(runs, scenario, "apf", "adaptive");
    if (!first) continue;
    for (const ClearanceMetrics& ref : first->obstacles) {
      for (const std::string& v : kVariants) {
        const ClearanceMetrics* c = find_obstacle(find_run(runs, scenario, v, "adaptive"), ref.id);
        if (!c) continue;
        t.rows.push_back({scenario, ref.id, variant_title(v), range(c, 3), fixed(c->gap_mean, 3),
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
  t.note = "Yaw rate from the heading of consecutive steps; sign changes counted beyond the "
           "eval.yaw_rate_deadband. Comfort: share of steps within nuPlan's limits "
           "(a_lon in [-4.05, 2.40] m/s^2, |a_lat| <= 4.89 m/s^2, |yaw rate| <= 0.95 rad/s, "
           "|yaw acc| <= 1.93 rad/s^2, |jerk_lon| <= 4.13 m/s^3, |jerk| <= 8.37 m/s^3).";
  t.columns = {"scenario", "variant", "yaw rate RMS [rad/s]", "yaw rate max [rad/s]",
               "yaw-rate sign changes", "heading range [rad]", "peak lat. acc. [m/s^2]",
               "lat. jerk RMS [m/s^3]", "max curvature [1/m]", "comfort, all limits [%]"};
  for (const std::string& scenario : scenarios_of(runs)) {
    for (const std::string& v : kVariants) {
      const RunMetrics* m = find_run(runs, scenario, v, "adaptive");
      if (!m) continue;
      const auto& s = m->smoothness;
      t.rows.push_back({scenario, variant_title(v), fixed(s.yaw_rate_rms, 4), fixed(s.yaw_rate_max, 4),
                        std::to_string(s.yaw_rate_sign_changes), fixed(s.heading_range, 3),
                        fixed(s.lat_acc_peak, 3), fixed(s.lat_jerk_rms, 3), fixed(s.curvature_max, 4),
                        percent(m->comfort.all)});
    }
  }
  return t;
}

Table paper_timing_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Adaptive vs uniform sampling (the paper's computation-time comparison)";
  t.note = "Per planning cycle, over the 201 cycles of a run. Samples: SL grid points kept "
           "(mean per cycle) of the grid's total. Reduction = (uniform - adaptive) / uniform.";
  t.columns = {"scenario", "variant", "SL kept adaptive", "SL kept uniform", "kept reduction [%]",
               "plan median adaptive [ms]", "plan median uniform [ms]", "plan mean reduction [%]",
               "DP path mean adaptive [ms]", "DP path mean uniform [ms]", "DP path reduction [%]",
               "plan max adaptive [ms]", "plan max uniform [ms]"};
  for (const std::string& scenario : scenarios_of(runs)) {
    for (const std::string& v : kVariants) {
      const RunMetrics* a = find_run(runs, scenario, v, "adaptive");
      const RunMetrics* u = find_run(runs, scenario, v, "uniform");
      if (!a || !u) continue;
      const double dp_a = a->timing.stage_mean.count("dp_path") ? a->timing.stage_mean.at("dp_path") : kNaN;
      const double dp_u = u->timing.stage_mean.count("dp_path") ? u->timing.stage_mean.at("dp_path") : kNaN;
      t.rows.push_back(
          {scenario, variant_title(v),
           fixed(a->timing.samples_kept_mean, 1) + " / " + fixed(a->timing.samples_total_mean, 0),
           fixed(u->timing.samples_kept_mean, 1) + " / " + fixed(u->timing.samples_total_mean, 0),
           percent(reduction(a->timing.samples_kept_mean, u->timing.samples_kept_mean)),
           fixed(a->timing.plan_median, 3), fixed(u->timing.plan_median, 3),
           percent(reduction(a->timing.plan_mean, u->timing.plan_mean)), fixed(dp_a, 3), fixed(dp_u, 3),
           percent(reduction(dp_a, dp_u)), fixed(a->timing.plan_max, 2), fixed(u->timing.plan_max, 2)});
    }
  }
  return t;
}

Table paper_gains_table(const std::vector<RunMetrics>& runs) {
  Table t;
  t.title = "Mean-gap gain of improved APF over each baseline (adaptive sampling)";
  t.note = "Gain = (mean_apf - mean_base) / mean_base of the mean lateral gap over the passing "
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
        row.push_back(b && b->passing_steps > 0 ? signed_percent((c.gap_mean - b->gap_mean) / b->gap_mean) : "-");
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

namespace {

struct Comparison {
  std::string result, paper, ours;
  bool agrees;
  std::string reason;  // shown when !agrees
};

double max_over(const std::vector<RunMetrics>& runs, const std::string& scenario,
                const std::vector<std::string>& variants, const std::string& id,
                double ClearanceMetrics::*field) {
  double out = -std::numeric_limits<double>::infinity();
  for (const auto& v : variants) {
    const ClearanceMetrics* c = find_obstacle(find_run(runs, scenario, v, "adaptive"), id);
    if (c && c->passing_steps > 0) out = std::max(out, c->*field);
  }
  return out;
}

double min_over(const std::vector<RunMetrics>& runs, const std::string& scenario,
                const std::vector<std::string>& variants, const std::string& id,
                double ClearanceMetrics::*field) {
  double out = std::numeric_limits<double>::infinity();
  for (const auto& v : variants) {
    const ClearanceMetrics* c = find_obstacle(find_run(runs, scenario, v, "adaptive"), id);
    if (c && c->passing_steps > 0) out = std::min(out, c->*field);
  }
  return out;
}

}  // namespace

Table paper_vs_ours_table(const std::vector<RunMetrics>& runs, double gap_min, double gap_max) {
  const std::string st = "paper_static", dy = "paper_dynamic";
  const std::vector<std::string> others = {"traditional", "dp", "rrt"};
  auto run = [&](const std::string& s, const std::string& v, const std::string& m = "adaptive") {
    return find_run(runs, s, v, m);
  };
  auto obs = [&](const std::string& s, const std::string& v, const std::string& id) {
    return find_obstacle(run(s, v), id);
  };
  auto in_band = [&](const ClearanceMetrics* c) {
    return c && c->passing_steps > 0 && c->gap_min >= gap_min && c->gap_max <= gap_max;
  };
  const std::string lost =
      "the paper's Tables 1 and 3 (sizes, positions, speeds) are lost; ours are in the scenario files";
  std::vector<Comparison> rows;

  // ---- static scenario
  for (const auto& [id, paper_apf, paper_other] :
       {std::tuple{std::string("obs_1"), 3.48, 3.40}, std::tuple{std::string("obs_2"), 3.62, 3.50}}) {
    const ClearanceMetrics* a = obs(st, "apf", id);
    const double others_max = max_over(runs, st, others, id, &ClearanceMetrics::max_lateral_offset);
    const bool larger = a && a->passing_steps > 0 && a->max_lateral_offset > others_max;
    rows.push_back({"static: max lateral offset passing " + id + ", improved APF (others)",
                    fixed(paper_apf, 2) + " m (others < " + fixed(paper_other, 2) + " m)",
                    (a ? fixed(a->max_lateral_offset, 2) : "-") + " m (others <= " + fixed(others_max, 2) + " m)",
                    larger, "the offset follows from our lane width (3.5 m) and obstacle positions; " + lost});
  }
  {
    const ClearanceMetrics* a = obs(st, "apf", "obs_1");
    rows.push_back({"static: lateral gap to obs_1, improved APF", "0.89-1.06 m (inside 0.87-1.25)",
                    range(a) + " m" + (in_band(a) ? " (inside the band)" : " (not entirely inside)"),
                    in_band(a), "the gap is set by the field constants (apf.k_rep, apf.k_att) and our obstacle positions"});
  }
  {
    const double trad_max = max_over(runs, st, {"traditional"}, "obs_1", &ClearanceMetrics::gap_max);
    const double dp_max = max_over(runs, st, {"dp"}, "obs_1", &ClearanceMetrics::gap_max);
    const bool below = trad_max < gap_min && dp_max < gap_min;
    rows.push_back({"static: lateral gap to obs_1, traditional / DP", "entirely below 0.87 m",
                    "max " + fixed(trad_max, 2) + " m / " + fixed(dp_max, 2) + " m" +
                        (below ? " (entirely below)" : ""),
                    below, "the corridor midline and the DP path keep what our corridor buffer and DP weights allow"});
  }
  {
    const ClearanceMetrics* r = obs(st, "rrt", "obs_1");
    rows.push_back({"static: lateral gap to obs_1, RRT", "0.75-0.93 m", range(r) + " m",
                    r && r->passing_steps > 0 && r->gap_min < gap_min,
                    "RRT is random; ours is seeded (simulation.seed) and its tree path is clamped into the corridor"});
  }
  {
    const ClearanceMetrics* a = obs(st, "apf", "obs_2");
    const double lo = min_over(runs, st, others, "obs_2", &ClearanceMetrics::gap_min);
    const double hi = max_over(runs, st, others, "obs_2", &ClearanceMetrics::gap_max);
    rows.push_back({"static: lateral gap to obs_2, improved APF / others", "0.88-0.91 m / 0.45-0.74 m",
                    range(a) + " m / " + fixed(lo, 2) + "-" + fixed(hi, 2) + " m",
                    in_band(a) && hi < gap_min, lost});
  }
  {
    std::string ours;
    int best_changes = 1 << 30;
    std::string smoothest;
    double trad_rms = 0.0, max_other = 0.0;
    for (const auto& v : kVariants) {
      const RunMetrics* m = run(st, v);
      if (!m) continue;
      ours += (ours.empty() ? "" : "; ") + variant_title(v) + " RMS " + fixed(m->smoothness.yaw_rate_rms, 3) +
              " rad/s, " + std::to_string(m->smoothness.yaw_rate_sign_changes) + " sign changes";
      if (m->smoothness.yaw_rate_sign_changes < best_changes) {
        best_changes = m->smoothness.yaw_rate_sign_changes;
        smoothest = v;
      }
      if (v == "traditional") trad_rms = m->smoothness.yaw_rate_rms;
      else max_other = std::max(max_other, m->smoothness.yaw_rate_rms);
    }
    rows.push_back({"static: heading", "improved APF smooth; traditional largest swings; DP and RRT oscillate",
                    ours, smoothest == "apf" && trad_rms >= max_other,
                    "the yaw-rate RMS also grows with how far a variant moves out: a wider berth costs heading change"});
  }
  // ---- dynamic scenario
  {
    const ClearanceMetrics* p3 = obs(dy, "apf", "obs_3");
    const ClearanceMetrics* p5 = obs(dy, "apf", "obs_5");
    const ClearanceMetrics* p6 = obs(dy, "apf", "obs_6");
    const RunMetrics* a = run(dy, "apf");
    const double target = a ? a->target_speed : kNaN;
    auto slowed = [&](const ClearanceMetrics* c) {
      return c && std::isfinite(c->ego_speed_min_near) && c->ego_speed_min_near < 0.9 * target;
    };
    const std::string ours = std::string("min speed near obs_3 ") + (p3 ? fixed(p3->ego_speed_min_near, 2) : "-") +
                             " m/s, near obs_5 " + (p5 ? fixed(p5->ego_speed_min_near, 2) : "-") +
                             " m/s; obs_6 " + (p6 && p6->overtaken ? "overtaken" : "not overtaken") +
                             "; collisions " + (a ? std::to_string(a->collision_steps) : "-");
    rows.push_back({"dynamic: behaviour (improved APF)", "slows for obs_3, slows for obs_4/obs_5, overtakes obs_6",
                    ours, slowed(p3) && slowed(p5) && p6 && p6->overtaken && a && a->collision_steps == 0,
                    "our obs_4 comes from behind in the left lane and passes the ego, which keeps its lane; " + lost});
  }
  {
    const ClearanceMetrics* a = obs(dy, "apf", "obs_6");
    const double lo = min_over(runs, dy, others, "obs_6", &ClearanceMetrics::gap_min);
    const double hi = max_over(runs, dy, others, "obs_6", &ClearanceMetrics::gap_max);
    rows.push_back({"dynamic: lateral gap to obs_6, improved APF / others", "0.88-0.95 m / 0.52-0.92 m",
                    range(a) + " m / " + fixed(lo, 2) + "-" + fixed(hi, 2) + " m", in_band(a), lost});
  }
  {
    std::string ours;
    bool all_positive = true;
    const RunMetrics* a = run(dy, "apf");
    for (const auto& base : others) {
      const RunMetrics* b = run(dy, base);
      if (!a || !b) continue;
      const double ma = pooled_mean_gap(*a, *b, true), mb = pooled_mean_gap(*a, *b, false);
      const double g = (ma - mb) / mb;
      all_positive = all_positive && g > 0.0;
      ours += (ours.empty() ? "" : ", ") + signed_percent(g);
    }
    rows.push_back({"dynamic: mean lateral gap gain of improved APF over traditional, DP, RRT",
                    "+53.78 %, +41.86 %, +18.06 % (conclusion: +58.69 % over traditional)", ours,
                    all_positive, "the gains depend on the baselines' gaps, i.e. on our corridor buffer and weights; " + lost});
  }
  {
    double adaptive_max = 0.0, uniform_mean = 0.0;
    int n = 0;
    for (const auto& s : {st, dy}) {
      if (const RunMetrics* a = run(s, "apf")) adaptive_max = std::max(adaptive_max, a->timing.plan_max);
      if (const RunMetrics* u = run(s, "apf", "uniform")) {
        uniform_mean += u->timing.plan_mean;
        ++n;
      }
    }
    rows.push_back({"planning time per cycle, APF adaptive / conventional sampling", "every cycle < 100 ms / mean 365.7 ms",
                    "max " + fixed(adaptive_max, 2) + " ms / mean " + fixed(n ? uniform_mean / n : kNaN, 2) + " ms",
                    adaptive_max < 100.0,
                    "ours is C++ on a sparse interior-point QP; the paper ran MATLAB/Simulink co-simulation"});
  }
  {
    double red = kNaN;
    const RunMetrics* a = run(st, "apf");
    const RunMetrics* u = run(st, "apf", "uniform");
    if (a && u) red = reduction(a->timing.plan_mean, u->timing.plan_mean);
    const RunMetrics* trad = run(st, "traditional");
    const double progress_gain = a && trad ? (a->progress - trad->progress) / trad->progress : kNaN;
    rows.push_back({"computation time reduction claimed", "23.89 % (derived in the text from 249.15 m vs 201.42 m of progress)",
                    "plan time (static, APF): " + (std::isfinite(red) && red < 0.0 ? percent(-red) + " more" : percent(red) + " less") +
                        " with adaptive sampling; progress APF vs traditional: " +
                        signed_percent(progress_gain),
                    std::isfinite(red) && red > 0.0,
                    "we measure the time itself; the paper derives it from distances, which measure progress, not time"});
  }

  Table t;
  t.title = "The paper's numbers beside ours";
  t.note = "Paper: PAPER.md \"Experiments\" (Gao et al. 2026, Section 4). Ours: this reproduction. "
           "'agrees' means the paper's statement holds for our numbers.";
  t.columns = {"result", "paper", "ours", "agrees", "why they differ"};
  for (const Comparison& c : rows) {
    t.rows.push_back({c.result, c.paper, c.ours, c.agrees ? "yes" : "no", c.agrees ? "" : c.reason});
  }
  return t;
}

}  // namespace apfplan
