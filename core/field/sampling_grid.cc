#include "core/field/sampling_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

std::string_view to_string(SamplingMode mode) {
  return mode == SamplingMode::kUniform ? "uniform" : "adaptive";
}

std::string_view to_string(SampleState state) {
  switch (state) {
    case SampleState::kKept:
      return "kept";
    case SampleState::kOutsideBand:
      return "outside_band";
    case SampleState::kInObstacle:
      return "in_obstacle";
    case SampleState::kHighPotential:
      return "high_potential";
    case SampleState::kInsideMargin:
      return "inside_margin";
  }
  return "?";
}

double TimeMapping::at(double s) const {
  return std::clamp((s - s0) / std::max(speed, min_speed), 0.0, t_max);
}

SamplingGrid SamplingGrid::build(const PotentialField& field, const SlGridSpec& spec) {
  SamplingGrid grid;
  grid.spec_ = spec;
  const int num_stations = std::max(1, static_cast<int>(std::lround(spec.horizon / spec.ds)));
  for (int k = 1; k <= num_stations; ++k) grid.stations_.push_back(spec.s0 + k * spec.ds);
  // Tiny tolerances keep a band edge that is a multiple of dl on the grid.
  const int k_lo = static_cast<int>(std::ceil(field.l_lb() / spec.dl - 1e-9));
  const int k_hi = static_cast<int>(std::floor(field.l_ub() / spec.dl + 1e-9));
  for (int k = k_lo; k <= k_hi; ++k) grid.laterals_.push_back(k * spec.dl);

  grid.samples_.reserve(grid.stations_.size() * grid.laterals_.size());
  grid.kept_.resize(grid.stations_.size());
  for (std::size_t i = 0; i < grid.stations_.size(); ++i) {
    const double s = grid.stations_[i];
    const double t = spec.time.at(s);
    for (std::size_t j = 0; j < grid.laterals_.size(); ++j) {
      SlSample p;
      p.s = s;
      p.l = grid.laterals_[j];
      p.t = t;
      if (!field.in_band(p.l)) {
        p.state = SampleState::kOutsideBand;
        p.u = field.u_b(p.l);
      } else if (field.in_obstacle(s, p.l, t)) {
        p.state = SampleState::kInObstacle;
        p.u = std::numeric_limits<double>::infinity();
      } else {
        p.u = field.u_apf(s, p.l, t);
        if (spec.mode == SamplingMode::kAdaptive && !(p.u <= spec.u_max)) {
          p.state = SampleState::kHighPotential;
        } else if (spec.mode == SamplingMode::kAdaptive && spec.margin > 0.0 &&
                   field.in_obstacle(s, p.l, t, spec.margin)) {
          p.state = SampleState::kInsideMargin;
        }
      }
      if (p.state == SampleState::kKept) {
        grid.kept_[i].push_back(static_cast<int>(j));
        ++grid.kept_count_;
      }
      grid.samples_.push_back(p);
    }
    // Reading (ours): the threshold (and the margin) thin a station but never close it. Where
    // every free point of a station is above u_max or inside the margin (the passage beside an obstacle, which the paper's
    // field scores high exactly because it is near the obstacle), the station keeps its free
    // points, as uniform sampling would; otherwise the DP could not pass it at all.
    if (spec.mode == SamplingMode::kAdaptive && grid.kept_[i].empty()) {
      const std::size_t first = i * grid.laterals_.size();
      for (std::size_t j = 0; j < grid.laterals_.size(); ++j) {
        SlSample& p = grid.samples_[first + j];
        if (p.state != SampleState::kHighPotential && p.state != SampleState::kInsideMargin) continue;
        p.state = SampleState::kKept;
        grid.kept_[i].push_back(static_cast<int>(j));
        ++grid.kept_count_;
      }
    }
  }
  return grid;
}

}  // namespace apfplan
