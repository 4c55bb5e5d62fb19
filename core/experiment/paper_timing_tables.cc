// The paper's timing tables (paper_tables.h): adaptive against uniform sampling from the timed
// replays of the runs, and the sampling-density experiment.

#include <algorithm>
#include <cmath>

#include "core/experiment/paper_evidence.h"
#include "core/experiment/paper_tables.h"

namespace apfplan {

namespace {

using namespace paper_evidence;

double reduction(double adaptive, double uniform) {
  return uniform > 0.0 ? (uniform - adaptive) / uniform : kNaN;
}

// Uniform / adaptive ratio of one statistic of two timed configurations (no repeats: NaN).
TimeRatio pair_ratio(const RepeatedTiming* adaptive, const RepeatedTiming* uniform,
                     double TimingRepeat::*field, double margin_floor) {
  if (!adaptive || !uniform) return {};
  return time_ratio(uniform->values(field), adaptive->values(field), margin_floor);
}

double median_or_nan(const RepeatedTiming* t, double TimingRepeat::*field) {
  return t ? t->median(field) : kNaN;
}

std::string measured_text(const TimeRatio& r) {
  if (!r.enough()) return r.repeats == 0 ? "-" : "too few repeats";
  if (!r.measured()) return "no difference measured";
  return r.median > 1.0 ? "adaptive faster" : "adaptive slower";
}

std::string kept_text(double kept, double total) {
  return fixed(kept, 1) + " / " + fixed(total, 0);
}

std::vector<std::string> density_scenarios(const std::vector<RepeatedTiming>& density) {
  std::vector<std::string> out;
  for (const RepeatedTiming& t : density) {
    if (std::find(out.begin(), out.end(), t.scenario) == out.end()) out.push_back(t.scenario);
  }
  return out;
}

}  // namespace

Table paper_timing_table(const std::vector<RunMetrics>& runs,
                         const std::vector<RepeatedTiming>& timing, double margin_floor) {
  int repeats = 0;
  for (const RepeatedTiming& t : timing)
    repeats = std::max(repeats, static_cast<int>(t.repeats.size()));
  Table t;
  t.title = "Adaptive vs uniform sampling (the paper's computation-time comparison)";
  t.note =
      "Samples: SL grid points kept (mean per cycle) of the grid's total, from the runs. "
      "Times: every run's planning inputs replayed through a fresh planner on one thread, " +
      std::to_string(repeats) +
      " times, interleaved; per replay the median, mean and max over its cycles, then the "
      "median over the replays. Ratio = uniform / adaptive of the cycles' medians: the "
      "median of the replays' ratios +/- the larger of their spread (the largest distance "
      "of a replay's ratio from that median) and eval.time_margin_min = " +
      fixed(margin_floor, 2) + "; a ratio within its margin of 1 is 'no difference measured'.";
  t.columns = {"scenario",
               "guide",
               "SL kept adaptive",
               "SL kept uniform",
               "kept reduction [%]",
               "plan median adaptive [ms]",
               "plan median uniform [ms]",
               "plan uniform/adaptive [x]",
               "plan mean adaptive [ms]",
               "plan mean uniform [ms]",
               "DP path median adaptive [ms]",
               "DP path median uniform [ms]",
               "DP path uniform/adaptive [x]",
               "plan max adaptive [ms]",
               "plan max uniform [ms]",
               "plan time (timed)"};
  for (const std::string& scenario : scenarios_of(runs)) {
    for (const std::string& v : kGuides) {
      const RunMetrics* a = find_run(runs, scenario, v, "adaptive");
      const RunMetrics* u = find_run(runs, scenario, v, "uniform");
      if (!a || !u) continue;
      const RepeatedTiming* ta = find_timing(timing, scenario, v, "adaptive");
      const RepeatedTiming* tu = find_timing(timing, scenario, v, "uniform");
      const TimeRatio plan = pair_ratio(ta, tu, &TimingRepeat::plan_median, margin_floor);
      const TimeRatio dp = pair_ratio(ta, tu, &TimingRepeat::dp_path_median, margin_floor);
      auto ms = [&](const RepeatedTiming* r, double TimingRepeat::*field, int decimals) {
        return fixed(median_or_nan(r, field), decimals);
      };
      t.rows.push_back(
          {scenario, guide_title(v),
           kept_text(a->timing.samples_kept_mean, a->timing.samples_total_mean),
           kept_text(u->timing.samples_kept_mean, u->timing.samples_total_mean),
           percent(reduction(a->timing.samples_kept_mean, u->timing.samples_kept_mean)),
           ms(ta, &TimingRepeat::plan_median, 3), ms(tu, &TimingRepeat::plan_median, 3),
           format_ratio(plan), ms(ta, &TimingRepeat::plan_mean, 3),
           ms(tu, &TimingRepeat::plan_mean, 3), ms(ta, &TimingRepeat::dp_path_median, 3),
           ms(tu, &TimingRepeat::dp_path_median, 3), format_ratio(dp),
           ms(ta, &TimingRepeat::plan_max, 2), ms(tu, &TimingRepeat::plan_max, 2),
           measured_text(plan)});
    }
  }
  return t;
}

Table paper_sampling_density_table(const std::vector<RepeatedTiming>& density,
                                   const std::string& grid, double margin_floor) {
  int repeats = 0;
  for (const RepeatedTiming& t : density)
    repeats = std::max(repeats, static_cast<int>(t.repeats.size()));
  Table t;
  t.title = "Sampling density: the paper's time claim on a grid where sampling matters";
  t.note =
      "The planning inputs of the closed-loop improved-APF run (adaptive sampling, "
      "calibrated grid) re-planned on a dense grid (" +
      grid + ") with adaptive and with uniform sampling, in one process on one thread, " +
      std::to_string(repeats) +
      " times, interleaved. Times per cycle: the median over a replay's cycles, then the "
      "median over the replays; DP stages = DP path + DP speed. Ratio = uniform / adaptive, "
      "the median of the replays' ratios +/- the larger of their spread and "
      "eval.time_margin_min = " +
      fixed(margin_floor, 2) +
      ". Paper: conventional sampling 365.7 ms mean, adaptive "
      "every cycle < 100 ms, a ratio of at least " +
      fixed(kPaperTimeRatio, 2) +
      "x. "
      "The behaviour runs keep their calibrated grid; this experiment is about time only.";
  t.columns = {"scenario",
               "cycles",
               "SL kept adaptive",
               "SL kept uniform",
               "ST kept adaptive",
               "ST kept uniform",
               "DP path adaptive [ms]",
               "DP path uniform [ms]",
               "DP path uniform/adaptive [x]",
               "DP speed uniform/adaptive [x]",
               "DP stages uniform/adaptive [x]",
               "cycle adaptive [ms]",
               "cycle uniform [ms]",
               "cycle uniform/adaptive [x]",
               "paper uniform/adaptive [x]"};
  std::vector<std::string> scenarios = density_scenarios(density);
  std::vector<std::vector<std::string>> groups;
  for (const std::string& s : scenarios) groups.push_back({s});
  if (scenarios.size() > 1) groups.push_back(scenarios);
  for (const auto& group : groups) {
    const DensityPair p = density_pair(density, group);
    if (!p.complete) continue;
    std::string kept_a = "-", kept_u = "-", st_a = "-", st_u = "-", cycles = "-";
    if (group.size() == 1) {
      const RepeatedTiming* a = find_timing(density, group[0], "apf", "adaptive");
      const RepeatedTiming* u = find_timing(density, group[0], "apf", "uniform");
      kept_a = kept_text(a->samples_kept_mean, a->samples_total_mean);
      kept_u = kept_text(u->samples_kept_mean, u->samples_total_mean);
      st_a = kept_text(a->st_samples_kept_mean, a->st_samples_total_mean);
      st_u = kept_text(u->st_samples_kept_mean, u->st_samples_total_mean);
      cycles = std::to_string(a->cycles);
    }
    auto ratio = [&](const std::vector<double>& slow, const std::vector<double>& fast) {
      return format_ratio(time_ratio(slow, fast, margin_floor));
    };
    t.rows.push_back({group.size() == 1 ? group[0] : "both (sum)", cycles, kept_a, kept_u, st_a,
                      st_u, fixed(median_value(p.dp_path_a), 3),
                      fixed(median_value(p.dp_path_u), 3), ratio(p.dp_path_u, p.dp_path_a),
                      ratio(p.dp_speed_u, p.dp_speed_a), ratio(p.dp_u, p.dp_a),
                      fixed(median_value(p.plan_a), 3), fixed(median_value(p.plan_u), 3),
                      ratio(p.plan_u, p.plan_a), ">= " + fixed(kPaperTimeRatio, 2)});
  }
  return t;
}

}  // namespace apfplan
