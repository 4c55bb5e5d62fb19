#include "core/speed/st_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTimeEps = 1e-9;  // [s] a time within this of a graph step is that step
constexpr int kBisections = 30;    // st.path_step (0.1 m) / 2^30 ~ 1e-10 m

bool inside(const OrientedBox& box, double s, double l) {
  return point_box_distance(box, s, l) <= 0.0;
}

// The path station between s_out (not hit) and s_in (hit) where the path enters the box.
double refine_edge(const OrientedBox& box, const LateralPath& path, double s_out, double s_in) {
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (s_out + s_in);
    if (inside(box, mid, path.eval(mid))) {
      s_in = mid;
    } else {
      s_out = mid;
    }
  }
  return s_in;
}

}  // namespace

bool StBoundary::empty() const {
  return std::none_of(occupied.begin(), occupied.end(), [](bool o) { return o; });
}

std::optional<StInterval> StBoundary::interval_at(double tt) const {
  const std::size_t n = t.size();
  if (n == 0 || occupied.size() != n || s_lo.size() != n || s_hi.size() != n) return std::nullopt;
  if (!(tt >= t.front() - kTimeEps) || !(tt <= t.back() + kTimeEps)) return std::nullopt;
  const auto at = [&](std::size_t k) -> std::optional<StInterval> {
    if (!occupied[k]) return std::nullopt;
    return StInterval{s_lo[k], s_hi[k]};
  };
  if (n == 1) return at(0);
  const double step = (t.back() - t.front()) / static_cast<double>(n - 1);
  if (!(step > 0.0)) return at(0);
  const double f = (tt - t.front()) / step;
  const auto k0 = static_cast<std::size_t>(
      std::clamp(std::floor(f + kTimeEps / step), 0.0, static_cast<double>(n - 1)));
  const double frac = f - static_cast<double>(k0);
  if (k0 + 1 >= n || frac <= kTimeEps / step) return at(k0);
  const auto a = at(k0), b = at(k0 + 1);
  if (a && b) {
    return StInterval{a->lo + frac * (b->lo - a->lo), a->hi + frac * (b->hi - a->hi)};
  }
  return a ? a : b;
}

StGraph build_st_graph(const std::vector<PredictedObstacle>& obstacles, const LateralPath& path,
                       const StGraphSpec& spec) {
  StGraph graph;
  graph.horizon = spec.horizon;
  graph.dt = spec.dt;
  if (path.empty() || path.l.size() != path.s.size()) return graph;
  graph.s_start = path.s.front();
  graph.s_end = std::max(path.s.back(), path.s.front());
  if (!(spec.dt > 0.0) || !(spec.horizon >= 0.0) || !std::isfinite(spec.horizon)) return graph;

  const int steps = static_cast<int>(std::lround(spec.horizon / spec.dt));
  const double length = graph.s_end - graph.s_start;
  const int segments = std::max(1, static_cast<int>(std::ceil(length / spec.path_step)));
  const double step = length / segments;
  std::vector<double> ps(static_cast<std::size_t>(segments) + 1), pl(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps[i] = graph.s_start + step * static_cast<double>(i);
    pl[i] = path.eval(ps[i]);
  }
  const double inflate = 0.5 * spec.ego_width + spec.buffer;
  const double half_length = 0.5 * spec.ego_length;
  const auto last_index = static_cast<double>(segments);

  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const PredictedObstacle& ob = obstacles[j];
    StBoundary b;
    b.obstacle = static_cast<int>(j);
    b.id = ob.id;
    const auto count = static_cast<std::size_t>(steps) + 1;
    b.t.resize(count);
    b.s_lo.assign(count, 0.0);
    b.s_hi.assign(count, 0.0);
    b.occupied.assign(count, false);
    for (std::size_t k = 0; k < count; ++k) {
      const double t = spec.dt * static_cast<double>(k);
      b.t[k] = t;
      const OrientedBox box = ob.sl_box(t, inflate);
      double half_s = 0.0, half_l = 0.0;
      box_half_extents(box, half_s, half_l);
      // Cheap longitudinal filter before the exact point tests.
      if (!(box.cx + half_s >= graph.s_start) || !(box.cx - half_s <= graph.s_end)) continue;
      const double lo_f = step > 0.0 ? std::ceil((box.cx - half_s - graph.s_start) / step) : 0.0;
      const double hi_f =
          step > 0.0 ? std::floor((box.cx + half_s - graph.s_start) / step) : last_index;
      const auto i_lo = static_cast<std::size_t>(std::clamp(lo_f, 0.0, last_index));
      const auto i_hi = static_cast<std::size_t>(std::clamp(hi_f, 0.0, last_index));
      double first_hit = kInf, last_hit = -kInf;
      std::size_t first = 0, last = 0;
      for (std::size_t i = i_lo; i <= i_hi; ++i) {
        if (std::abs(pl[i] - box.cy) > half_l || !inside(box, ps[i], pl[i])) continue;
        if (first_hit == kInf) {
          first = i;
          first_hit = ps[i];
        }
        last = i;
        last_hit = ps[i];
      }
      if (first_hit == kInf) continue;
      if (first > 0) first_hit = refine_edge(box, path, ps[first - 1], ps[first]);
      if (last + 1 < ps.size()) last_hit = refine_edge(box, path, ps[last + 1], ps[last]);
      b.s_lo[k] = first_hit - half_length;
      b.s_hi[k] = last_hit + half_length;
      b.occupied[k] = true;
    }
    if (!b.empty()) graph.boundaries.push_back(std::move(b));
  }
  return graph;
}

StSamplingGrid StSamplingGrid::build(const StGraph& graph, const PotentialField& field,
                                     const LateralPath& path, const StSamplingParams& params,
                                     SamplingMode mode) {
  return build(graph, field, path, params, mode, StSamplingGrid{});
}

StSamplingGrid StSamplingGrid::build(const StGraph& graph, const PotentialField& field,
                                     const LateralPath& path, const StSamplingParams& params,
                                     SamplingMode mode, StSamplingGrid reuse) {
  StSamplingGrid grid = std::move(reuse);
  grid.times_.clear();
  grid.stations_.clear();
  grid.samples_.clear();
  grid.kept_count_ = 0;
  if (params.dt > 0.0 && graph.horizon > 0.0 && std::isfinite(graph.horizon)) {
    const int columns = static_cast<int>(std::floor(graph.horizon / params.dt + 1e-9));
    for (int c = 1; c <= columns; ++c) grid.times_.push_back(params.dt * c);
  }
  const double length = std::max(0.0, graph.s_end - graph.s_start);
  const int rows = params.ds > 0.0 ? static_cast<int>(std::floor(length / params.ds + 1e-9)) : 0;
  for (int r = 0; r <= rows; ++r) grid.stations_.push_back(graph.s_start + params.ds * r);

  std::vector<double> row_l(grid.stations_.size());
  for (std::size_t r = 0; r < row_l.size(); ++r) row_l[r] = path.eval(grid.stations_[r]);
  grid.samples_.reserve(grid.times_.size() * grid.stations_.size());
  grid.kept_.resize(grid.times_.size());
  for (auto& kept : grid.kept_) {
    kept.clear();
    kept.reserve(grid.stations_.size());
  }
  std::vector<StInterval> regions;
  for (std::size_t c = 0; c < grid.times_.size(); ++c) {
    const double t = grid.times_[c];
    regions.clear();
    for (const StBoundary& b : graph.boundaries) {
      if (const auto iv = b.interval_at(t)) regions.push_back(*iv);
    }
    for (std::size_t r = 0; r < grid.stations_.size(); ++r) {
      StSample p;
      p.t = t;
      p.s = grid.stations_[r];
      const bool in_region = std::any_of(regions.begin(), regions.end(), [&](const StInterval& iv) {
        return p.s >= iv.lo && p.s <= iv.hi;
      });
      if (in_region) {
        p.state = SampleState::kInObstacle;
        p.u = kInf;
      } else {
        p.u = field.u_dyn(p.s, row_l[r], t);
        if (mode == SamplingMode::kAdaptive && !(p.u <= params.u_max)) {
          p.state = SampleState::kHighPotential;
        }
      }
      if (p.state == SampleState::kKept) {
        grid.kept_[c].push_back(static_cast<int>(r));
        ++grid.kept_count_;
      }
      grid.samples_.push_back(p);
    }
  }
  return grid;
}

}  // namespace apfplan
