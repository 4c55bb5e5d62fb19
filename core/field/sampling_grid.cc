#include "core/field/sampling_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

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

namespace {

bool any_kept(std::span<const SlSample> samples) {
  return std::any_of(samples.begin(), samples.end(),
                     [](const SlSample& p) { return p.state == SampleState::kKept; });
}

// The rules that thin a station's points but never close what the DP needs (adaptive only).
void open_station(const std::vector<double>& laterals, const std::vector<double>& edges,
                  SamplingMode mode, std::span<SlSample> station) {
  if (mode != SamplingMode::kAdaptive) return;
  if (any_kept(station)) {
    // Reading 53 (ours, issue 26): the threshold thins a lane but never closes it. Where every
    // free point of a lane is above u_max while another lane has points below it (dense
    // traffic: the cars around the ego raise U_dyn over its own lane), the lane keeps its
    // lowest point above u_max, so the DP may stay in it instead of being sent across the
    // lanes that do. Points inside the margin stay dropped (Eq. 4's band borrows the next lane).
    std::size_t j = 0;
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
      while (j < laterals.size() && laterals[j] < edges[e]) ++j;
      std::size_t end = j;
      while (end < laterals.size() && laterals[end] < edges[e + 1]) ++end;
      const std::span<SlSample> lane = station.subspan(j, end - j);
      if (!any_kept(lane)) {
        SlSample* lowest = nullptr;
        for (SlSample& p : lane) {
          if (p.state == SampleState::kHighPotential && (lowest == nullptr || p.u < lowest->u)) {
            lowest = &p;
          }
        }
        if (lowest != nullptr) lowest->state = SampleState::kKept;
      }
      j = end;
    }
    return;
  }
  // Reading (ours): the threshold (and the margin) thin a station but never close it. Where
  // every free point of a station is above u_max or inside the margin (the passage beside an
  // obstacle, which the paper's field scores high exactly because it is near the obstacle), the
  // station keeps its free points, as uniform sampling would; otherwise the DP could not pass
  // it at all.
  for (SlSample& p : station) {
    if (p.state == SampleState::kHighPotential || p.state == SampleState::kInsideMargin) {
      p.state = SampleState::kKept;
    }
  }
}

}  // namespace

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
  const bool margin = spec.mode == SamplingMode::kAdaptive && spec.margin > 0.0;
  PotentialField::StationSlice slice;  // the obstacles near each station, found once for it
  for (std::size_t i = 0; i < grid.stations_.size(); ++i) {
    const double s = grid.stations_[i];
    const double t = spec.time.at(s);
    field.station_slice(s, t, margin ? spec.margin : 0.0, slice);
    for (std::size_t j = 0; j < grid.laterals_.size(); ++j) {
      SlSample p;
      p.s = s;
      p.l = grid.laterals_[j];
      p.t = t;
      if (!field.in_band(p.l)) {
        p.state = SampleState::kOutsideBand;
        p.u = field.u_b(p.l);
      } else if (field.in_obstacle(p.l, slice)) {
        p.state = SampleState::kInObstacle;
        p.u = std::numeric_limits<double>::infinity();
      } else {
        p.u = field.u_apf(p.l, slice);
        if (spec.mode == SamplingMode::kAdaptive && !(p.u <= spec.u_max)) {
          p.state = SampleState::kHighPotential;
        } else if (margin && field.in_obstacle(p.l, slice, spec.margin)) {
          p.state = SampleState::kInsideMargin;
        }
      }
      grid.samples_.push_back(p);
    }
    const std::size_t first = i * grid.laterals_.size();
    open_station(grid.laterals_, field.lane_edges(), spec.mode,
                 std::span<SlSample>(grid.samples_).subspan(first, grid.laterals_.size()));
    for (std::size_t q = 0; q < grid.laterals_.size(); ++q) {
      if (grid.samples_[first + q].state != SampleState::kKept) continue;
      grid.kept_[i].push_back(static_cast<int>(q));
      ++grid.kept_count_;
    }
  }
  return grid;
}

}  // namespace apfplan
