#include "core/speed/st_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTimeEps = 1e-9;  // [s] a time within this of a graph step is that step
constexpr int kBisections = 30;    // st.path_step (0.1 m) / 2^30 ~ 1e-10 m

bool inside(const BoxFrame& box, double s, double l) {
  return point_box_distance(box, s, l) <= 0.0;
}

// The path station between s_out (not hit) and s_in (hit) where the path enters the box.
double refine_edge(const BoxFrame& box, const LateralPath& path, double s_out, double s_in) {
  std::size_t segment = 0;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (s_out + s_in);
    if (inside(box, mid, path.eval_near(mid, segment))) {
      s_in = mid;
    } else {
      s_out = mid;
    }
  }
  return s_in;
}

// The path sampled every `step` from s_start (the points the obstacles are tested against).
struct PathPoints {
  std::vector<double> s, l;
  double l_min = 0.0, l_max = 0.0;  // of l
  double step = 0.0;
  double last_index() const { return static_cast<double>(s.size() - 1); }
};

// One obstacle's box grown by one margin at the graph's times: its heading's cosine and sine
// and its half extents, the same at every time (a constant-velocity prediction keeps its
// heading), found once. Along a known track the heading changes: the box is turned at each
// time, and the half extents are the circumscribed circle's (the filters stay conservative).
struct GrownBox {
  GrownBox(const PredictedObstacle& obstacle, double margin)
      : ob(obstacle), inflate(margin), frame(obstacle.sl_box(0.0, margin)) {
    box_half_extents(frame, half_s, half_l);
    if (ob.track) half_s = half_l = 0.5 * std::hypot(frame.box.length, frame.box.width);
  }
  BoxFrame at(double t) const {
    if (ob.track) return BoxFrame(ob.sl_box(t, inflate));
    return BoxFrame(ob.sl_box(t, inflate), frame.cos_h, frame.sin_h);
  }
  const PredictedObstacle& ob;
  double inflate;
  BoxFrame frame;
  double half_s = 0.0, half_l = 0.0;
};

// The region of one (grown) box on the path: the hull of the centre stations at which the
// ego's centre line is inside it, widened by half the ego length; nothing when it misses.
std::optional<StInterval> path_region(const GrownBox& grown, double t, const PathPoints& pts,
                                      const LateralPath& path, double half_length) {
  const double half_s = grown.half_s, half_l = grown.half_l;
  // Cheap filters before the exact point tests: across (with 1 nm to spare for the rounding
  // of the point test below, which would reject every point) and along the path.
  constexpr double kSpare = 1e-9;  // [m]
  const double cy = grown.ob.l_at(t);
  if (cy - half_l > pts.l_max + kSpare || cy + half_l < pts.l_min - kSpare) return std::nullopt;
  // s_at(t) is the box's centre station, the same arithmetic: the test along the path before the
  // box is turned.
  const double s_start = pts.s.front(), s_end = pts.s.back();
  const double cx = grown.ob.s_at(t);
  if (!(cx + half_s >= s_start) || !(cx - half_s <= s_end)) return std::nullopt;
  const BoxFrame frame = grown.at(t);
  const OrientedBox& box = frame.box;
  const double lo_f = pts.step > 0.0 ? std::ceil((box.cx - half_s - s_start) / pts.step) : 0.0;
  const double hi_f =
      pts.step > 0.0 ? std::floor((box.cx + half_s - s_start) / pts.step) : pts.last_index();
  const auto i_lo = static_cast<std::size_t>(std::clamp(lo_f, 0.0, pts.last_index()));
  const auto i_hi = static_cast<std::size_t>(std::clamp(hi_f, 0.0, pts.last_index()));
  double first_hit = kInf, last_hit = -kInf;
  std::size_t first = 0, last = 0;
  // Across the road, the turned box's own extent (along a known track the filters above take the
  // circumscribed circle's), with 1 nm to spare for the rounding of the point test.
  double box_half_s = half_s, box_half_l = half_l;
  if (grown.ob.track) box_half_extents(frame, box_half_s, box_half_l);
  const double across = std::min(half_l, box_half_l + kSpare);
  for (std::size_t i = i_lo; i <= i_hi; ++i) {
    if (std::abs(pts.l[i] - box.cy) > across || !inside(frame, pts.s[i], pts.l[i])) continue;
    if (first_hit == kInf) {
      first = i;
      first_hit = pts.s[i];
    }
    last = i;
    last_hit = pts.s[i];
  }
  if (first_hit == kInf) return std::nullopt;
  if (first > 0) first_hit = refine_edge(frame, path, pts.s[first - 1], pts.s[first]);
  if (last + 1 < pts.s.size()) last_hit = refine_edge(frame, path, pts.s[last + 1], pts.s[last]);
  return StInterval{first_hit - half_length, last_hit + half_length};
}

// out[i] = min of q over [i - w, i + w] (clipped to q), by van Herk / Gil-Werman: O(n).
std::vector<double> sliding_min(const std::vector<double>& q, std::size_t w) {
  const std::size_t n = q.size(), span = 2 * w + 1;
  std::vector<double> padded(n + 2 * w, kInf);
  std::copy(q.begin(), q.end(), padded.begin() + static_cast<std::ptrdiff_t>(w));
  const std::size_t m = padded.size();
  std::vector<double> g(m), h(m);
  for (std::size_t i = 0; i < m; ++i) {
    g[i] = i % span == 0 ? padded[i] : std::min(g[i - 1], padded[i]);
  }
  for (std::size_t i = m; i-- > 0;) {
    h[i] = (i + 1) % span == 0 || i + 1 == m ? padded[i] : std::min(h[i + 1], padded[i]);
  }
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = std::min(h[i], g[i + 2 * w]);
  return out;
}

// The Eq. 4 caps of one pedestrian or cyclist (see PassingCap); empty when it caps nowhere.
PassingCap passing_cap(const PredictedObstacle& ob, const PathPoints& pts,
                       const StGraphSpec& spec, std::size_t count) {
  PassingCap cap;
  cap.ds = pts.step;
  cap.s0.assign(count, 0.0);
  cap.cap.resize(count);
  const double half_width = 0.5 * spec.ego_width;
  // Half the length of the centre-line segment whose stadium of radius W/2 covers the
  // footprint (all of the ego's length: the rectangle's corners are inside), rounded up to
  // whole path steps (at most one step longer: the cap errs on the safe side).
  const auto w = static_cast<std::size_t>(std::max(
      0.0, std::ceil(0.5 * spec.ego_length / std::max(pts.step, 1e-9) - 1e-9)));
  bool any = false;
  std::vector<double> q;
  for (std::size_t k = 0; k < count; ++k) {
    const BoxFrame body(ob.sl_box(spec.dt * static_cast<double>(k), 0.0));
    double half_s = 0.0, half_l = 0.0;
    box_half_extents(body, half_s, half_l);
    const double reach = half_s + half_width + spec.cap_gap_max;
    const double lo_f = std::ceil((body.box.cx - reach - pts.s.front()) / pts.step);
    const double hi_f = std::floor((body.box.cx + reach - pts.s.front()) / pts.step);
    if (hi_f < 0.0 || lo_f > pts.last_index()) continue;
    const auto i_lo = static_cast<std::size_t>(std::clamp(lo_f, 0.0, pts.last_index()));
    const auto i_hi = static_cast<std::size_t>(std::clamp(hi_f, 0.0, pts.last_index()));
    q.clear();
    double q_min = kInf;
    for (std::size_t i = i_lo; i <= i_hi; ++i) {
      q.push_back(point_box_distance(body, pts.s[i], pts.l[i]) - half_width);
      q_min = std::min(q_min, q.back());
    }
    if (!(q_min < spec.cap_gap_max)) continue;
    // Centre stations from w before i_lo to w after i_hi: the footprint there reaches q.
    const std::size_t c_lo = i_lo >= w ? i_lo - w : 0;
    const std::size_t c_hi = std::min(i_hi + w, pts.s.size() - 1);
    std::vector<double> padded(c_hi - c_lo + 1, kInf);
    std::copy(q.begin(), q.end(), padded.begin() + static_cast<std::ptrdiff_t>(i_lo - c_lo));
    const std::vector<double> gap = sliding_min(padded, w);
    cap.s0[k] = pts.s[c_lo];
    cap.cap[k].resize(gap.size());
    for (std::size_t i = 0; i < gap.size(); ++i) {
      cap.cap[k][i] = gap[i] < spec.cap_gap_max ? eq4_speed(std::max(gap[i], 0.0)) : kInf;
    }
    any = true;
  }
  if (!any) cap.cap.clear();
  return cap;
}

}  // namespace

double PassingCap::at(std::size_t k, double s) const {
  if (k >= cap.size() || cap[k].empty() || !(ds > 0.0)) return kInf;
  const double f = std::round((s - s0[k]) / ds);
  if (!(f >= 0.0) || f > static_cast<double>(cap[k].size() - 1)) return kInf;
  return cap[k][static_cast<std::size_t>(f)];
}

double StGraph::speed_cap(long k, double s) const {
  double least = kInf;
  for (const PassingCap& c : caps) {
    const long n = static_cast<long>(c.cap.size());
    if (n == 0) continue;
    least = std::min(least, c.at(static_cast<std::size_t>(std::clamp(k, 0L, n - 1)), s));
  }
  return least;
}

double StGraph::speed_cap_at(double t, double s) const {
  if (caps.empty() || !(dt > 0.0)) return kInf;
  return speed_cap(std::lround(t / dt), s);
}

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
  PathPoints pts;
  pts.step = length / segments;
  pts.s.resize(static_cast<std::size_t>(segments) + 1);
  pts.l.resize(pts.s.size());
  std::size_t segment = 0;
  for (std::size_t i = 0; i < pts.s.size(); ++i) {
    pts.s[i] = graph.s_start + pts.step * static_cast<double>(i);
    pts.l[i] = path.eval_near(pts.s[i], segment);
  }
  const auto [l_min, l_max] = std::minmax_element(pts.l.begin(), pts.l.end());
  pts.l_min = *l_min;
  pts.l_max = *l_max;
  const double half_length = 0.5 * spec.ego_length;
  const auto count = static_cast<std::size_t>(steps) + 1;

  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const PredictedObstacle& ob = obstacles[j];
    const bool vulnerable = is_vulnerable(ob.kind);
    const double margin = vulnerable ? std::max(spec.buffer, spec.vru_gap_min) : spec.buffer;
    const double inflate = 0.5 * spec.ego_width + margin;
    // A crossing pedestrian or cyclist also holds its conflict zone (its box grown by the
    // ordinary ego_width/2 + buffer: where the footprints would meet) for the time gap after
    // leaving it, the post-encroachment time; the prediction runs backwards for the times
    // before the cycle.
    const std::size_t back =
        vulnerable && ob.crossing && spec.crossing_time_gap > 0.0
            ? static_cast<std::size_t>(std::lround(spec.crossing_time_gap / spec.dt))
            : 0;
    const GrownBox conflict(ob, 0.5 * spec.ego_width + spec.buffer);
    std::vector<std::optional<StInterval>> zone(back > 0 ? count + back : 0);
    for (std::size_t r = 0; r < zone.size(); ++r) {
      const double t = spec.dt * (static_cast<double>(r) - static_cast<double>(back));
      zone[r] = path_region(conflict, t, pts, path, half_length);
    }
    const GrownBox grown(ob, inflate);
    StBoundary b;
    b.obstacle = static_cast<int>(j);
    b.id = ob.id;
    b.t.resize(count);
    b.s_lo.assign(count, 0.0);
    b.s_hi.assign(count, 0.0);
    b.occupied.assign(count, false);
    b.yield_only = vulnerable && ob.crossing && spec.yield_to_crossing;
    const auto merge = [&b](std::size_t k, const std::optional<StInterval>& iv) {
      if (!iv) return;
      b.s_lo[k] = b.occupied[k] ? std::min(b.s_lo[k], iv->lo) : iv->lo;
      b.s_hi[k] = b.occupied[k] ? std::max(b.s_hi[k], iv->hi) : iv->hi;
      b.occupied[k] = true;
    };
    for (std::size_t k = 0; k < count; ++k) {
      b.t[k] = spec.dt * static_cast<double>(k);
      merge(k, path_region(grown, b.t[k], pts, path, half_length));
      for (std::size_t r = k; r < k + back; ++r) merge(k, zone[r]);  // zone[k + back]: t[k]
    }
    if (!b.empty()) graph.boundaries.push_back(std::move(b));
    if (vulnerable && spec.cap_gap_max > 0.0) {
      PassingCap cap = passing_cap(ob, pts, spec, count);
      if (!cap.cap.empty()) {
        cap.obstacle = static_cast<int>(j);
        cap.id = ob.id;
        graph.caps.push_back(std::move(cap));
      }
    }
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
  std::size_t segment = 0;
  for (std::size_t r = 0; r < row_l.size(); ++r)
    row_l[r] = path.eval_near(grid.stations_[r], segment);
  grid.samples_.reserve(grid.times_.size() * grid.stations_.size());
  grid.kept_.resize(grid.times_.size());
  for (auto& kept : grid.kept_) {
    kept.clear();
    kept.reserve(grid.stations_.size());
  }
  // The field over (t, s) of the obstacles of this ST graph, those whose prediction touches the
  // path (reading: a car in the next lane that never comes onto the path thins no ST sample).
  std::vector<char> on_path(field.obstacles().size(), 0);
  for (std::size_t i = 0; i < on_path.size(); ++i) {
    const std::string& id = field.obstacles()[i].id;
    on_path[i] = std::any_of(graph.boundaries.begin(), graph.boundaries.end(),
                             [&](const StBoundary& b) { return b.id == id; });
  }
  std::vector<StInterval> regions;
  PotentialField::DynamicSlice slice;
  for (std::size_t c = 0; c < grid.times_.size(); ++c) {
    const double t = grid.times_[c];
    field.dynamic_slice(t, on_path, slice);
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
        p.u = field.u_dyn(p.s, row_l[r], slice);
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
