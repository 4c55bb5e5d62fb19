#include "core/render/paper_series.h"

#include <algorithm>
#include <cmath>

namespace apfplan::render::paper {

void add_range(double& lo, double& hi, const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
}

const ObstacleTrack* find_track(const RunSeries& run, const std::string& id) {
  for (const ObstacleTrack& o : run.obstacles) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

const RunSeries* obstacle_run(const std::vector<RunSeries>& runs) {
  const RunSeries* best = nullptr;
  for (const RunSeries& r : runs) {
    if (r.obstacles.empty()) continue;
    if (r.guide == "apf") return &r;
    if (best == nullptr) best = &r;
  }
  return best;
}

const RunSeries* reference_run(const std::vector<RunSeries>& runs) {
  if (const RunSeries* r = obstacle_run(runs)) return r;
  return runs.empty() ? nullptr : &runs.front();
}

}  // namespace apfplan::render::paper
