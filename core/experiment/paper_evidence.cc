#include "core/experiment/paper_evidence.h"

#include <algorithm>
#include <cmath>

#include "core/experiment/tables.h"

namespace apfplan::paper_evidence {

const std::vector<std::string> kGuides = {"traditional", "dp", "rrt", "apf"};

const RunMetrics* find_run(const std::vector<RunMetrics>& runs, const std::string& scenario,
                           const std::string& guide, const std::string& sampling) {
  for (const RunMetrics& m : runs) {
    if (m.scenario == scenario && m.guide == guide && m.sampling == sampling) return &m;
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

std::string range(const ClearanceMetrics* c, int decimals) {
  if (!c || c->passing_steps == 0) return "not passed";
  return fixed(c->gap_min, decimals) + "-" + fixed(c->gap_max, decimals);
}

std::string signed_percent(double share) {
  if (!std::isfinite(share)) return "-";
  return (share >= 0 ? "+" : "") + fixed(100.0 * share, 2) + " %";
}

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

const RepeatedTiming* find_timing(const std::vector<RepeatedTiming>& timing,
                                  const std::string& scenario, const std::string& guide,
                                  const std::string& sampling) {
  for (const RepeatedTiming& t : timing) {
    if (t.scenario == scenario && t.guide == guide && t.sampling == sampling) return &t;
  }
  return nullptr;
}

DensityPair density_pair(const std::vector<RepeatedTiming>& density,
                         const std::vector<std::string>& scenarios) {
  DensityPair p;
  const std::pair<std::vector<double> DensityPair::*, double TimingRepeat::*> adaptive[] = {
      {&DensityPair::dp_path_a, &TimingRepeat::dp_path_median},
      {&DensityPair::dp_speed_a, &TimingRepeat::dp_speed_median},
      {&DensityPair::dp_a, &TimingRepeat::dp_stages_median},
      {&DensityPair::plan_a, &TimingRepeat::plan_median}};
  const std::pair<std::vector<double> DensityPair::*, double TimingRepeat::*> uniform[] = {
      {&DensityPair::dp_path_u, &TimingRepeat::dp_path_median},
      {&DensityPair::dp_speed_u, &TimingRepeat::dp_speed_median},
      {&DensityPair::dp_u, &TimingRepeat::dp_stages_median},
      {&DensityPair::plan_u, &TimingRepeat::plan_median}};
  for (const auto& [mode, fields] :
       {std::pair{"adaptive", &adaptive}, std::pair{"uniform", &uniform}}) {
    for (const auto& [member, field] : *fields) {
      std::vector<std::vector<double>> parts;
      for (const std::string& s : scenarios) {
        const RepeatedTiming* t = find_timing(density, s, "apf", mode);
        if (!t) return p;
        parts.push_back(t->values(field));
      }
      p.*member = sum_by_repeat(parts);
    }
  }
  p.complete = !scenarios.empty();
  return p;
}

double median_value(std::vector<double> v) { return quantile(std::move(v), 0.5); }

}  // namespace apfplan::paper_evidence
