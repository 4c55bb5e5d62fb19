#include "core/experiment/timing_study.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/common/interrupt.h"
#include "core/experiment/tables.h"

namespace apfplan {

namespace {

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0.0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double median_of(std::vector<double> v) { return quantile(std::move(v), 0.5); }

}  // namespace

double RepeatedTiming::median(double TimingRepeat::*field) const {
  return median_of(values(field));
}

std::vector<double> RepeatedTiming::values(double TimingRepeat::*field) const {
  std::vector<double> out;
  out.reserve(repeats.size());
  for (const TimingRepeat& r : repeats) out.push_back(r.*field);
  return out;
}

TimingRepeat replay_once(const ReplayJob& job, RepeatedTiming* counts) {
  Planner planner(*job.scenario, job.params, job.config);
  std::vector<double> plan, dp_path, dp_speed, dp_stages;
  std::vector<double> kept, total, st_kept, st_total;
  for (const PlanningInput& input : *job.inputs) {
    const PlanningResult r = planner.plan(input);
    plan.push_back(r.ms.total);
    dp_path.push_back(r.ms.dp_path);
    dp_speed.push_back(r.ms.dp_speed);
    dp_stages.push_back(r.ms.dp_path + r.ms.dp_speed);
    kept.push_back(r.samples_kept);
    total.push_back(r.samples_total);
    st_kept.push_back(r.st_samples_kept);
    st_total.push_back(r.st_samples_total);
  }
  if (counts) {
    counts->cycles = static_cast<int>(plan.size());
    counts->samples_kept_mean = mean_of(kept);
    counts->samples_total_mean = mean_of(total);
    counts->st_samples_kept_mean = mean_of(st_kept);
    counts->st_samples_total_mean = mean_of(st_total);
  }
  TimingRepeat out;
  out.plan_mean = mean_of(plan);
  out.plan_median = median_of(plan);
  out.plan_max = quantile(plan, 1.0);
  out.dp_path_median = median_of(dp_path);
  out.dp_speed_median = median_of(dp_speed);
  out.dp_stages_median = median_of(dp_stages);
  return out;
}

std::vector<RepeatedTiming> time_replays(const std::vector<ReplayJob>& jobs, int repeats) {
  std::vector<RepeatedTiming> out(jobs.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    out[j].scenario = jobs[j].scenario->name;
    out[j].guide = std::string(to_string(jobs[j].config.guide));
    out[j].sampling = std::string(to_string(jobs[j].config.sampling));
  }
  for (int k = 0; k < repeats; ++k) {
    // A repeat is kept only when every configuration has it, so that the pairs stay paired.
    std::vector<TimingRepeat> round;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (interrupted()) return out;
      round.push_back(replay_once(jobs[j], k == 0 ? &out[j] : nullptr));
    }
    for (std::size_t j = 0; j < jobs.size(); ++j) out[j].repeats.push_back(round[j]);
  }
  return out;
}

bool TimeRatio::measured() const {
  return enough() && std::isfinite(median) && std::abs(median - 1.0) > margin;
}

TimeRatio time_ratio(const std::vector<double>& slow, const std::vector<double>& fast,
                     double margin_floor) {
  TimeRatio r;
  if (slow.size() != fast.size() || slow.empty()) return r;
  std::vector<double> ratios;
  for (std::size_t k = 0; k < slow.size(); ++k) {
    if (!(fast[k] > 0.0) || !std::isfinite(slow[k])) return r;
    ratios.push_back(slow[k] / fast[k]);
  }
  r.repeats = static_cast<int>(ratios.size());
  r.median = median_of(ratios);
  double spread = 0.0;
  for (const double x : ratios) spread = std::max(spread, std::abs(x - r.median));
  r.margin = std::max(spread, margin_floor);
  return r;
}

std::vector<double> sum_by_repeat(const std::vector<std::vector<double>>& parts) {
  if (parts.empty()) return {};
  std::vector<double> out(parts.front().size(), 0.0);
  for (const auto& p : parts) {
    if (p.size() != out.size()) return {};
    for (std::size_t k = 0; k < p.size(); ++k) out[k] += p[k];
  }
  return out;
}

Params density_params(Params p) {
  p.sampling.ds = p.eval.density_sl_ds;
  p.sampling.dl = p.eval.density_sl_dl;
  p.st_sampling.dt = p.eval.density_st_dt;
  p.st_sampling.ds = p.eval.density_st_ds;
  return p;
}

std::string density_grid_text(const Params& p) {
  const auto num = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  return "SL " + num(p.eval.density_sl_ds) + " m x " + num(p.eval.density_sl_dl) + " m, ST " +
         num(p.eval.density_st_dt) + " s x " + num(p.eval.density_st_ds) + " m";
}

std::string format_ratio(const TimeRatio& ratio) {
  if (!std::isfinite(ratio.median)) return "-";
  return fixed(ratio.median, 2) + "x +/- " + fixed(ratio.margin, 2);
}

}  // namespace apfplan
