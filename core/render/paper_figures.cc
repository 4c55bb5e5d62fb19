#include "core/render/paper_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <system_error>

#include "core/render/commonroad_figure.h"

namespace apfplan::render {
namespace {

namespace fs = std::filesystem;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::size_t kMaxZooms = 4;

constexpr Color kObstacleFill{105, 105, 105};
constexpr Color kMovingFill{86, 180, 233};
constexpr Color kMovingEdge{0, 80, 130};
constexpr Color kLaneLine{130, 130, 130};

FigureOptions figure_options(const RenderOptions& o, std::string title) {
  return {.width_px = o.width, .height_px = o.height, .scale = o.scale, .title = std::move(title)};
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// c mixed with white: keep = 1 is c, keep = 0 is white (fading without alpha on outlines).
Color fade(Color c, double keep) {
  const auto mix = [keep](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(255.0 - keep * (255.0 - v)));
  };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

LineStyle solid(Color color, double width_px) {
  LineStyle s;
  s.color = color;
  s.width_px = width_px;
  return s;
}

LineStyle dashed(Color color, double width_px, Dash dash = Dash::Dashed) {
  LineStyle s = solid(color, width_px);
  s.dash = dash;
  return s;
}

FillStyle fill(Color color, double alpha, std::optional<Color> edge, double edge_px = 1.5) {
  FillStyle f;
  f.color = color;
  f.alpha = alpha;
  f.edge = edge;
  f.edge_px = edge_px;
  return f;
}

MarkerStyle marker(Marker m, double size_px, Color color, bool filled = true,
                   std::optional<Color> edge = std::nullopt) {
  MarkerStyle s;
  s.marker = m;
  s.size_px = size_px;
  s.color = color;
  s.filled = filled;
  s.edge = edge;
  return s;
}

TextStyle text_style(double height_px, HAlign h = HAlign::Center, VAlign v = VAlign::Center,
                     Color color = colors::kBlack) {
  TextStyle t;
  t.height_px = height_px;
  t.h = h;
  t.v = v;
  t.color = color;
  return t;
}

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNan;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNan;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * double(v.size() - 1)))];
}

void add_range(double& lo, double& hi, const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
}

std::string sampling_name(bool uniform) { return uniform ? "uniform" : "adaptive"; }

// ---------------------------------------------------------------------------------------------
// XY

void draw_road(Axes& ax, const RoadLines& road) {
  for (std::size_t i = 0; i < road.edge_x.size(); ++i) {
    ax.plot(road.edge_x[i], road.edge_y[i], "", solid(colors::kBlack, 2.0));
  }
  for (std::size_t i = 0; i < road.lane_x.size(); ++i) {
    ax.plot(road.lane_x[i], road.lane_y[i], "", dashed(kLaneLine, 1.5));
  }
}

OrientedBox obstacle_box(const ObstacleTrack& o, std::size_t i) {
  return {o.x[i], o.y[i], o.length_m[i], o.width_m[i], o.heading_rad[i]};
}

OrientedBox ego_box(const EgoSeries& e, std::size_t i, double length_m, double width_m) {
  return {e.x[i], e.y[i], length_m, width_m, e.heading_rad[i]};
}

// Every column as long as t, and not empty: rows can be indexed without checks.
bool drawable(const ObstacleTrack& o) {
  const std::size_t n = o.t.size();
  for (const auto* v : {&o.x, &o.y, &o.heading_rad, &o.speed_mps, &o.length_m, &o.width_m, &o.s,
                        &o.l, &o.overlap, &o.lateral_gap_m, &o.distance_m}) {
    if (v->size() != n) return false;
  }
  return n > 0;
}

bool drawable(const EgoSeries& e) {
  const std::size_t n = e.t.size();
  return e.x.size() == n && e.y.size() == n && e.heading_rad.size() == n && e.s.size() == n;
}

const ObstacleTrack* find_track(const RunSeries& run, const std::string& id) {
  for (const ObstacleTrack& o : run.obstacles) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

// The run whose obstacles and timing the XY figure shows: improved APF if it has obstacle
// rows, else the first that has.
const RunSeries* reference_run(const std::vector<RunSeries>& runs) {
  const RunSeries* best = nullptr;
  for (const RunSeries& r : runs) {
    if (r.obstacles.empty()) continue;
    if (r.variant == "apf") return &r;
    if (best == nullptr) best = &r;
  }
  return best != nullptr ? best : (runs.empty() ? nullptr : &runs.front());
}

// Step of the smallest lateral gap on the passing window, or of the least distance when the
// run never overlaps the obstacle.
std::size_t closest_step(const ObstacleTrack& o, bool& overlapped) {
  std::size_t best = 0;
  double best_gap = std::numeric_limits<double>::infinity();
  overlapped = false;
  for (std::size_t i = 0; i < o.t.size(); ++i) {
    if (o.overlap[i] == 1.0 && std::isfinite(o.lateral_gap_m[i]) && o.lateral_gap_m[i] < best_gap) {
      best_gap = o.lateral_gap_m[i];
      best = i;
      overlapped = true;
    }
  }
  if (overlapped) return best;
  for (std::size_t i = 0; i < o.t.size(); ++i) {
    if (o.distance_m[i] < o.distance_m[best]) best = i;
  }
  return best;
}

struct Zoom {
  const ObstacleTrack* track = nullptr;
  bool moving = false;
  std::size_t step = 0;  ///< obstacle row (= ego row of the reference run) the panel centres on
  double key_s = 0.0;
};

std::vector<Zoom> zoom_targets(const RunSeries& ref, const std::vector<RunSeries>& runs,
                               double ego_length_m) {
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
  for (const RunSeries& r : runs) add_range(s_lo, s_hi, r.ego.s);
  std::vector<Zoom> zooms;
  for (const ObstacleTrack& o : ref.obstacles) {
    if (!drawable(o)) continue;
    bool overlapped = false;
    const std::size_t step = closest_step(o, overlapped);
    if (!o.moving()) {
      if (o.s[0] < s_lo - 5.0 || o.s[0] > s_hi + 20.0) continue;
      zooms.push_back({&o, false, step, o.s[0]});
      continue;
    }
    const std::size_t last = o.t.size() - 1;
    const bool overtaken =
        overlapped && !ref.ego.s.empty() &&
        ref.ego.s.back() - 0.5 * ego_length_m > o.s[last] + 0.5 * o.length_m[last];
    if (overtaken) zooms.push_back({&o, true, step, o.s[step]});
  }
  std::sort(zooms.begin(), zooms.end(),
            [](const Zoom& a, const Zoom& b) { return a.key_s < b.key_s; });
  if (zooms.size() > kMaxZooms) zooms.resize(kMaxZooms);
  return zooms;
}

void draw_trajectories(Axes& ax, const std::vector<RunSeries>& runs) {
  for (const RunSeries& r : runs) {
    const VariantLook look = variant_look(r.variant);
    ax.plot(r.ego.x, r.ego.y, look.label, look.line);
  }
}

// The road edges' points nearest to p: where "across the road" is, near p.
struct Across {
  bool ok = false;
  cv::Point2d lo, hi;  ///< on the l_lb and the l_ub edge
};

Across across(const RoadLines& road, cv::Point2d p) {
  Across a;
  if (road.edge_x.size() < 2) return a;
  const auto nearest = [&](std::size_t e) {
    cv::Point2d best(kNan, kNan);
    double d_best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < road.edge_x[e].size(); ++i) {
      const cv::Point2d q(road.edge_x[e][i], road.edge_y[e][i]);
      if (const double d = cv::norm(q - p); d < d_best) {
        d_best = d;
        best = q;
      }
    }
    return best;
  };
  a.lo = nearest(0);
  a.hi = nearest(1);
  a.ok = std::isfinite(a.lo.x) && std::isfinite(a.hi.x) && cv::norm(a.hi - a.lo) > 1e-6;
  return a;
}

// An obstacle's name in a zoom: inside its footprint when that is wide enough for the text,
// else on the side away from the ego.
void label_obstacle(Axes& ax, const ObstacleTrack& o, std::size_t i, double ego_y) {
  if (o.width_m[i] >= 1.2 && o.length_m[i] >= 2.5) {
    ax.text(o.x[i], o.y[i], o.id, text_style(16.0));
    return;
  }
  const bool below = ego_y > o.y[i];
  const double r = 0.5 * std::hypot(o.length_m[i], o.width_m[i]) + 0.3;
  ax.text(o.x[i], o.y[i] + (below ? -r : r), o.id,
          text_style(16.0, HAlign::Center, below ? VAlign::Top : VAlign::Baseline));
}

void draw_zoom(Axes& ax, const Zoom& z, const RunSeries& ref, const std::vector<RunSeries>& runs,
               const RoadLines& road, double ego_length_m, double ego_width_m) {
  const ObstacleTrack& o = *z.track;
  const cv::Point2d c(o.x[z.step], o.y[z.step]);
  // The whole road width across the obstacle, and a few metres before and after it.
  const double hx = std::max(0.5 * o.length_m[z.step] + 6.0, 8.0);
  double cy = c.y, hy = 4.5;
  if (const Across a = across(road, c); a.ok) {
    cy = 0.5 * (a.lo.y + a.hi.y);
    hy = std::max(0.5 * std::abs(a.hi.y - a.lo.y) + 0.8, 2.0);
  }
  ax.x_limits(c.x - hx, c.x + hx).y_limits(cy - hy, cy + hy).equal_aspect();
  ax.x_label("x [m]").y_label("y [m]").legend(LegendLoc::Hidden);
  draw_road(ax, road);
  const double ego_y = z.step < ref.ego.y.size() ? ref.ego.y[z.step] : c.y;
  if (!z.moving) {
    ax.box(obstacle_box(o, z.step), fill(kObstacleFill, 0.5, colors::kBlack));
    ax.title(o.id + ": least gap");
    // Each variant's footprint where its gap to the obstacle is least: the gap itself.
    for (const RunSeries& r : runs) {
      const ObstacleTrack* track = find_track(r, o.id);
      if (track == nullptr || track->t.size() != r.ego.t.size() || !drawable(r.ego)) continue;
      bool overlapped = false;
      const std::size_t i = closest_step(*track, overlapped);
      if (!overlapped) continue;
      const VariantLook look = variant_look(r.variant);
      FillStyle f = fill(look.line.color, 0.0, look.line.color, 1.8);
      f.edge_dash = look.line.dash;
      ax.box(ego_box(r.ego, i, ego_length_m, ego_width_m), f);
    }
    label_obstacle(ax, o, z.step, ego_y);
  } else {
    // Obstacle and reference ego 1 s before, at and 1 s after the least gap, older fainter.
    const double t0 = o.t[z.step];
    const double offsets[] = {-1.0, 0.0, 1.0};
    const double keep[] = {0.3, 0.6, 1.0};
    const VariantLook look = variant_look(ref.variant);
    std::size_t first = 0, last = 0;
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = o.index_at(t0 + offsets[k]);
      if (k == 0) first = i;
      last = i;
      ax.box(obstacle_box(o, i), fill(kMovingFill, 0.25 + 0.25 * k, fade(kMovingEdge, keep[k])));
      if (i < ref.ego.t.size() && drawable(ref.ego)) {
        ax.box(ego_box(ref.ego, i, ego_length_m, ego_width_m),
               fill(look.line.color, 0.0, fade(look.line.color, keep[k]), 1.8));
      }
    }
    ax.title(o.id + " at " + fixed(o.t[first], 1) + "-" + fixed(o.t[last], 1) + " s");
    label_obstacle(ax, o, z.step, ego_y);
  }
  draw_trajectories(ax, runs);
}

// ---------------------------------------------------------------------------------------------
// SL / ST helpers

Grid2D field_grid(const FieldGrid& f) {
  Grid2D g;
  g.nx = static_cast<int>(f.s.size());
  g.ny = static_cast<int>(f.l.size());
  const double ds = (f.s.back() - f.s.front()) / (g.nx - 1);
  const double dl = (f.l.back() - f.l.front()) / (g.ny - 1);
  // Nodes become cell centres.
  g.x0 = f.s.front() - 0.5 * ds;
  g.x1 = f.s.back() + 0.5 * ds;
  g.y0 = f.l.front() - 0.5 * dl;
  g.y1 = f.l.back() + 0.5 * dl;
  g.values = f.u;
  return g;
}

void draw_lanes_sl(Axes& ax, double l_lb, double l_ub, const std::vector<double>& lane_lines,
                   Color lane = kLaneLine) {
  if (l_ub > l_lb) {
    ax.hline(l_lb, solid(colors::kBlack, 2.0));
    ax.hline(l_ub, solid(colors::kBlack, 2.0));
  }
  for (double l : lane_lines) ax.hline(l, dashed(lane, 1.5));
}

// Footprints at the cycle's time, named just above (moving ones with their speed). The legend
// entry, when wanted, is added by the caller.
void draw_obstacles_sl(Axes& ax, const CycleLayers& c, FillStyle style) {
  for (const CycleObstacle& o : c.obstacles) {
    ax.box({o.s, o.l, o.length_m, o.width_m, o.heading_rad}, style);
  }
  for (const CycleObstacle& o : c.obstacles) {
    const double v = std::hypot(o.s_dot_mps, o.l_dot_mps);
    // Half the footprint's extent across the road, whatever its heading.
    const double half_l = 0.5 * (std::abs(std::sin(o.heading_rad)) * o.length_m +
                                 std::abs(std::cos(o.heading_rad)) * o.width_m);
    ax.text(o.s, o.l + half_l + 0.12, o.dynamic ? o.id + ", " + fixed(v, 1) + " m/s" : o.id,
            text_style(15.0, HAlign::Center, VAlign::Baseline));
  }
}

// Dropped samples by reason, the same in every figure: high potential (on the bright end of
// the field's colours) in red, the others in black (they lie in no-value or obstacle areas).
MarkerStyle dropped_style(const std::string& state, double size_px) {
  MarkerStyle m;
  m.filled = false;
  m.size_px = size_px;
  m.edge_px = size_px >= 8.0 ? 2.0 : 1.6;
  if (state == "high_potential") {
    m.marker = Marker::Cross;
    m.color = colors::kVermillion;
  } else if (state == "in_obstacle") {
    m.marker = Marker::Cross;
    m.color = colors::kBlack;
  } else if (state == "outside_band") {
    m.marker = Marker::Plus;
    m.color = colors::kBlack;
  } else {
    m.marker = Marker::Plus;
    m.color = colors::kReddishPurple;
  }
  return m;
}

struct Subset {
  std::vector<double> x, y;
};

Subset subset(const SampleSet& set, std::string_view state) {
  Subset out;
  for (std::size_t i = 0; i < set.x.size() && i < set.state.size(); ++i) {
    if (set.state[i] != state) continue;
    out.x.push_back(set.x[i]);
    out.y.push_back(set.y[i]);
  }
  return out;
}

// States other than "kept" in either set, sorted: both panels of a figure list the same ones.
std::vector<std::string> dropped_states(const SampleSet& a, const SampleSet& b = {}) {
  std::vector<std::string> out;
  for (const SampleSet* set : {&a, &b}) {
    for (const std::string& s : set->state) {
      if (s != "kept" && std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string readable(std::string state) {
  std::replace(state.begin(), state.end(), '_', ' ');
  return state;
}

void draw_st_regions(Axes& ax, const std::vector<StRegion>& regions) {
  bool first = true;
  for (const StRegion& r : regions) {
    if (r.t.empty()) continue;
    // A gap in time (the region vanishes and comes back) breaks the polygon.
    std::vector<double> t, lo, hi;
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      if (i > 0 && r.t[i] - r.t[i - 1] > 0.15 + 1.5 * (r.t.size() > 1 ? r.t[1] - r.t[0] : 0.0)) {
        t.push_back(kNan);
        lo.push_back(kNan);
        hi.push_back(kNan);
      }
      t.push_back(r.t[i]);
      lo.push_back(r.s_lo[i]);
      hi.push_back(r.s_hi[i]);
    }
    ax.fill_between(t, lo, hi, fill(kObstacleFill, 0.45, colors::kBlack),
                    first ? "obstacle ST region" : "");
    first = false;
  }
}

// Names at the middle of each region; after the samples, so that they stay on top.
void label_st_regions(Axes& ax, const std::vector<StRegion>& regions) {
  for (const StRegion& r : regions) {
    if (r.t.empty()) continue;
    const std::size_t mid = r.t.size() / 2;
    ax.text(r.t[mid], 0.5 * (r.s_lo[mid] + r.s_hi[mid]), r.id, text_style(16.0));
  }
}

void draw_speed_profiles_st(Axes& ax, const CycleLayers& c) {
  if (!c.dp_speed.empty()) {
    LineStyle dp = dashed(colors::kBlack, 2.5);
    dp.marker = Marker::Square;
    dp.marker_px = 8.0;
    ax.plot(c.dp_speed.t, c.dp_speed.s, "DP speed profile", dp);
  }
  if (!c.qp_speed.empty()) {
    ax.plot(c.qp_speed.t, c.qp_speed.s, "QP speed profile", solid(colors::kVermillion, 3.0));
  }
}

}  // namespace

// =============================================================================================

VariantLook variant_look(std::string_view variant) {
  LineStyle s;
  s.width_px = 2.5;
  s.marker_px = 11.0;
  s.marker_every_px = 120.0;
  std::string label(variant);
  if (variant == "traditional") {
    s.color = colors::kBlue;
    s.dash = Dash::Dashed;
    s.marker = Marker::Square;
  } else if (variant == "dp") {
    label = "DP";
    s.color = colors::kOrange;
    s.dash = Dash::DashDot;
    s.marker = Marker::Triangle;
  } else if (variant == "rrt") {
    label = "RRT";
    s.color = colors::kReddishPurple;
    s.dash = Dash::Dotted;
    s.marker = Marker::Diamond;
    s.width_px = 3.0;  // dots of a thin line fade out
  } else if (variant == "apf") {
    label = "improved APF";
    s.color = colors::kVermillion;
    s.dash = Dash::Solid;
    s.marker = Marker::Circle;
    s.width_px = 3.0;
  } else {
    s.color = colors::kGrey;
    s.dash = Dash::LongDash;
    s.marker = Marker::Plus;
  }
  return {label, s};
}

Figure xy_figure(const std::string& scenario, const RoadLines& road, double ego_length_m,
                 double ego_width_m, const std::vector<RunSeries>& runs,
                 const RenderOptions& options) {
  Figure fig(figure_options(options, "XY trajectories, adaptive sampling (" + scenario + ")"));
  const RunSeries* ref = reference_run(runs);
  const std::vector<Zoom> zooms =
      ref != nullptr ? zoom_targets(*ref, runs, ego_length_m) : std::vector<Zoom>{};
  // Overview on top, the zooms in one row below it; the one legend right of the overview.
  constexpr int kRows = 100, kOverviewRows = 40;
  Axes& over = zooms.empty() ? fig.add_subplot(1, 1, 0, 0)
                             : fig.add_subplot(kRows, 1, 0, 0, kOverviewRows, 1);
  over.title(zooms.empty() ? "" : "overview (equal scale); zooms below")
      .x_label("x [m]")
      .y_label("y [m]")
      .legend(LegendLoc::OutsideRight);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = x_hi;
  for (const auto& xs : road.edge_x) add_range(x_lo, x_hi, xs);
  for (const auto& ys : road.edge_y) add_range(y_lo, y_hi, ys);
  for (const RunSeries& r : runs) {
    add_range(x_lo, x_hi, r.ego.x);
    add_range(y_lo, y_hi, r.ego.y);
  }
  if (x_hi > x_lo && y_hi > y_lo) {
    over.x_limits(x_lo - 2.0, x_hi + 2.0).y_limits(y_lo - 1.0, y_hi + 1.0);
  }
  over.equal_aspect();
  draw_road(over, road);
  bool any_static = false, any_moving = false;
  cv::Point2d anchor(kNan, kNan);  // where the legend-only entries sit (zero-size, invisible)
  if (ref != nullptr) {
    for (const ObstacleTrack& o : ref->obstacles) {
      if (!drawable(o)) continue;
      bool overlapped = false;
      const std::size_t i = closest_step(o, overlapped);
      std::string label = o.id;
      if (o.moving()) {
        over.plot(o.x, o.y, "", dashed(kMovingEdge, 1.5, Dash::Dotted));
        over.box(obstacle_box(o, i), fill(kMovingFill, 0.6, kMovingEdge));
        label += " @ " + fixed(o.t[i], 1) + " s";
        any_moving = true;
      } else {
        over.box(obstacle_box(o, i), fill(kObstacleFill, 0.6, colors::kBlack));
        any_static = true;
      }
      const cv::Point2d p(o.x[i], o.y[i]);
      anchor = p;
      // Names above the road's l_ub edge, clear of the trajectories.
      cv::Point2d at(p.x, p.y + 0.5 * o.width_m[i] + 1.2);
      if (const Across a = across(road, p); a.ok)
        at = a.hi + (a.hi - a.lo) * (1.0 / cv::norm(a.hi - a.lo));
      over.text(at.x, at.y, label, text_style(15.0, HAlign::Center, VAlign::Baseline));
    }
  }
  draw_trajectories(over, runs);
  if (std::isfinite(anchor.x)) {
    const OrientedBox none{anchor.x, anchor.y, 0.0, 0.0, 0.0};
    if (any_static) over.box(none, fill(kObstacleFill, 0.6, colors::kBlack), "static obstacle");
    if (any_moving) {
      over.box(none, fill(kMovingFill, 0.6, kMovingEdge), "moving obstacle (track dotted)");
    }
    if (!zooms.empty()) {
      over.box(none, fill(colors::kWhite, 0.0, colors::kBlack, 1.8),
               any_moving ? "ego footprint (zooms)" : "ego at least gap (zooms)");
    }
  }
  for (std::size_t k = 0; k < zooms.size(); ++k) {
    Axes& ax = fig.add_subplot(kRows, static_cast<int>(zooms.size()), kOverviewRows,
                               static_cast<int>(k), kRows - kOverviewRows, 1);
    draw_zoom(ax, zooms[k], *ref, runs, road, ego_length_m, ego_width_m);
  }
  return fig;
}

Figure heading_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                      const RenderOptions& options) {
  Figure fig(figure_options(options, "Heading relative to the road (" + scenario + ")"));
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("t [s]").y_label("heading relative to the road [deg]");
  ax.hline(0.0, solid(kLaneLine, 1.0));
  for (const RunSeries& r : runs) {
    std::vector<double> deg = r.ego.heading_rel_rad;
    for (double& v : deg) v *= kRadToDeg;
    const VariantLook look = variant_look(r.variant);
    ax.plot(r.ego.t, deg, look.label, look.line);
  }
  return fig;
}

std::vector<std::string> passed_obstacles(const std::vector<RunSeries>& runs) {
  std::vector<std::string> ids;
  for (const RunSeries& r : runs) {
    for (const ObstacleTrack& o : r.obstacles) {
      const bool passed =
          std::any_of(o.overlap.begin(), o.overlap.end(), [](double v) { return v == 1.0; });
      if (passed && std::find(ids.begin(), ids.end(), o.id) == ids.end()) ids.push_back(o.id);
    }
  }
  // File order of the first run that has the obstacles.
  const RunSeries* ref = reference_run(runs);
  if (ref != nullptr) {
    std::vector<std::string> ordered;
    for (const ObstacleTrack& o : ref->obstacles) {
      if (std::find(ids.begin(), ids.end(), o.id) != ids.end()) ordered.push_back(o.id);
    }
    for (const std::string& id : ids) {
      if (std::find(ordered.begin(), ordered.end(), id) == ordered.end()) ordered.push_back(id);
    }
    ids = std::move(ordered);
  }
  return ids;
}

Figure gap_figure(const std::string& scenario, const std::string& obstacle_id,
                  const std::vector<RunSeries>& runs, double gap_min_m, double gap_max_m,
                  const RenderOptions& options) {
  Figure fig(figure_options(
      options, "Lateral gap to " + obstacle_id + " on its passing window (" + scenario + ")"));
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("t [s]").y_label("lateral gap [m]");
  ax.band(gap_min_m, gap_max_m, fill(colors::kBluishGreen, 0.18, colors::kBluishGreen, 1.5),
          "safe band", fixed(gap_min_m, 2) + " m", fixed(gap_max_m, 2) + " m");
  ax.legend(LegendLoc::UpperLeft);  // the band's limits are written at the right
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  double g_lo = gap_min_m, g_hi = gap_max_m;
  for (const RunSeries& r : runs) {
    const ObstacleTrack* o = find_track(r, obstacle_id);
    if (o == nullptr || o->overlap.size() != o->t.size() ||
        o->lateral_gap_m.size() != o->t.size()) {
      continue;
    }
    std::vector<double> t(o->t.size(), kNan), gap(o->t.size(), kNan), window;
    for (std::size_t i = 0; i < o->t.size(); ++i) {
      if (o->overlap[i] != 1.0) continue;
      t[i] = o->t[i];
      gap[i] = o->lateral_gap_m[i];
      window.push_back(gap[i]);
    }
    if (window.empty()) continue;
    add_range(t_lo, t_hi, t);
    add_range(g_lo, g_hi, window);
    double sum = 0.0, least = std::numeric_limits<double>::infinity();
    for (double g : window) {
      sum += g;
      least = std::min(least, g);
    }
    VariantLook look = variant_look(r.variant);
    look.line.marker_every_px = 0.0;  // passing windows are short: a marker on every step
    look.line.marker_px = 9.0;
    ax.plot(t, gap,
            look.label + " (mean " + fixed(sum / double(window.size()), 2) + " m, min " +
                fixed(least, 2) + " m)",
            look.line);
  }
  if (t_hi >= t_lo) ax.x_limits(t_lo - 0.3, t_hi + 0.3);
  // Head room above the data for the legend, so that it covers neither data nor band.
  const double span = std::max(g_hi - g_lo, 0.1);
  ax.y_limits(g_lo - 0.08 * span, g_hi + 0.55 * span);
  return fig;
}

std::vector<std::string> paired_variants(const std::vector<RunSeries>& runs) {
  std::vector<std::string> out;
  for (const RunSeries& a : runs) {
    if (a.uniform) continue;
    for (const RunSeries& b : runs) {
      if (b.uniform && b.variant == a.variant) {
        out.push_back(a.variant);
        break;
      }
    }
  }
  return out;
}

Figure plan_time_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                        const RenderOptions& options) {
  Figure fig(figure_options(
      options, "Plan time per cycle (points) and its 1 s running mean (" + scenario + ")"));
  const std::vector<std::string> variants = paired_variants(runs);
  const int n = static_cast<int>(variants.size());
  const int cols = n <= 1 ? 1 : 2, rows = (n + cols - 1) / cols;
  double lo = std::numeric_limits<double>::infinity();
  for (const RunSeries& r : runs) {
    for (double v : r.ego.plan_ms) {
      if (v > 0.0) lo = std::min(lo, v);
    }
  }
  // A log axis shows both the few-ms cycles and the limit; the decade above the limit holds
  // the legend.
  const double y_lo = std::isfinite(lo) ? std::pow(10.0, std::floor(std::log10(lo * 0.8))) : 0.1;
  for (int k = 0; k < n; ++k) {
    Axes& ax = fig.add_subplot(rows, cols, k / cols, k % cols);
    const VariantLook look = variant_look(variants[std::size_t(k)]);
    ax.title(look.label).x_label("t [s]").y_label("plan time [ms]");
    ax.y_scale(Scale::Log).y_limits(y_lo, 10.0 * kRealTimeLimitMs).legend(LegendLoc::UpperRight);
    ax.hline(kRealTimeLimitMs, dashed(colors::kBlack, 2.0, Dash::DashDot),
             fixed(kRealTimeLimitMs, 0) + " ms real-time limit");
    for (const bool uniform : {true, false}) {
      for (const RunSeries& r : runs) {
        if (r.variant != variants[std::size_t(k)] || r.uniform != uniform) continue;
        const Color color = uniform ? Color{90, 90, 90} : look.line.color;
        MarkerStyle m =
            uniform ? marker(Marker::Plus, 7.0, color, false) : marker(Marker::Circle, 5.0, color);
        m.edge_px = 1.4;
        ax.scatter(r.ego.t, r.ego.plan_ms, m,
                   sampling_name(uniform) + " (median " + fixed(median(r.ego.plan_ms), 1) + " ms)");
        // Running mean over 1 s (11 cycles at 0.1 s): the level under the alternation of short
        // and long cycles (a running median would jump between the two).
        std::vector<double> level(r.ego.plan_ms.size(), kNan);
        for (std::size_t i = 0; i < level.size(); ++i) {
          const std::size_t from = i >= 5 ? i - 5 : 0, to = std::min(level.size(), i + 6);
          double sum = 0.0;
          int count = 0;
          for (std::size_t j = from; j < to; ++j) {
            if (!std::isfinite(r.ego.plan_ms[j])) continue;
            sum += r.ego.plan_ms[j];
            ++count;
          }
          if (count > 0) level[i] = sum / count;
        }
        LineStyle line = uniform ? dashed(color, 2.5) : solid(color, 3.0);
        ax.plot(r.ego.t, level, "", line);
      }
    }
  }
  return fig;
}

Figure longitudinal_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                           const RenderOptions& options) {
  Figure fig(figure_options(options, "Longitudinal position (" + scenario + ")"));
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  // s(t) runs from the lower left to the upper right: the inset takes the empty upper left,
  // the legend the empty lower right.
  ax.x_label("t [s]").y_label("s [m]").legend(LegendLoc::LowerRight);
  double t_end = -std::numeric_limits<double>::infinity();
  for (const RunSeries& r : runs) {
    const VariantLook look = variant_look(r.variant);
    ax.plot(r.ego.t, r.ego.s, look.label, look.line);
  }
  for (const RunSeries& r : runs) {
    for (double t : r.ego.t) {
      if (std::isfinite(t)) t_end = std::max(t_end, t);
    }
  }
  if (!std::isfinite(t_end)) return fig;
  // The last second, where the variants' progress differs by a few metres.
  const double t_from = t_end - 1.0;
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
  Axes& inset = fig.add_inset(ax, {0.02, 0.02, 0.46, 0.5});
  inset.title("zoom: last 1 s").x_label("t [s]").y_label("s [m]").legend(LegendLoc::Hidden);
  for (const RunSeries& r : runs) {
    std::vector<double> t, s;
    for (std::size_t i = 0; i < r.ego.t.size(); ++i) {
      if (r.ego.t[i] < t_from - 1e-9) continue;
      t.push_back(r.ego.t[i]);
      s.push_back(r.ego.s[i]);
    }
    add_range(s_lo, s_hi, s);
    VariantLook look = variant_look(r.variant);
    look.line.marker_every_px = 60.0;
    inset.plot(t, s, "", look.line);
  }
  inset.x_limits(t_from, t_end);
  if (s_hi > s_lo) {
    const double pad = 0.06 * (s_hi - s_lo);
    inset.y_limits(s_lo - pad, s_hi + pad);
  }
  return fig;
}

Figure speed_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                    std::optional<double> target_speed_mps, const RenderOptions& options) {
  Figure fig(figure_options(options, "Speed (" + scenario + ")"));
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("t [s]").y_label("speed [m/s]");
  if (target_speed_mps) {
    ax.hline(*target_speed_mps, dashed(kLaneLine, 1.5),
             "V_ref " + fixed(*target_speed_mps, 2) + " m/s");
  }
  for (const RunSeries& r : runs) {
    const VariantLook look = variant_look(r.variant);
    ax.plot(r.ego.t, r.ego.speed_mps, look.label, look.line);
  }
  return fig;
}

Figure sl_sampling_figure(const std::string& scenario, const CycleLayers& uniform,
                          const CycleLayers& adaptive, const RenderOptions& options) {
  Figure fig(figure_options(options, "SL samples on U_APF at t = " + fixed(adaptive.time_s, 1) +
                                         " s, " + variant_look(adaptive.variant).label + " (" +
                                         scenario + ")"));
  // One colour scale for both panels: log, from the least finite value to the 90th percentile.
  // U_rep and U_b grow without bound towards obstacles and edges; a few cells there would
  // otherwise take the whole range and leave the rest of the field one colour.
  std::vector<double> finite;
  for (const CycleLayers* c : {&uniform, &adaptive}) {
    for (double u : c->field.u) {
      if (std::isfinite(u) && u > 0.0) finite.push_back(u);
    }
  }
  ColorScale cs;
  cs.log = true;
  cs.map = ColorMap::Viridis;
  cs.no_value = {200, 200, 200};
  if (!finite.empty()) {
    cs.vmin = *std::min_element(finite.begin(), finite.end());
    cs.vmax = std::max(*cs.vmin * 10.0, quantile(finite, 0.9));
  }
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
  for (const CycleLayers* c : {&uniform, &adaptive}) {
    if (!c->field.empty()) add_range(s_lo, s_hi, {c->field.s.front(), c->field.s.back()});
    add_range(s_lo, s_hi, c->samples.x);
  }
  const std::vector<std::string> dropped = dropped_states(uniform.samples, adaptive.samples);
  int row = 0;
  for (const CycleLayers* c : {&uniform, &adaptive}) {
    Axes& ax = fig.add_subplot(2, 1, row++, 0);
    ax.title(sampling_name(c->uniform) + " sampling: kept " +
             std::to_string(c->samples.count("kept")) + " of " +
             std::to_string(c->samples.x.size()) + " SL samples");
    // Both panels carry the same legend, so that their plots line up.
    ax.x_label("s [m]").y_label("l [m]").legend(LegendLoc::OutsideRight);
    ax.color_scale(cs);
    if (!c->field.empty()) ax.heat_map(field_grid(c->field)).color_bar("U_APF [-], log");
    ax.y_limits(c->l_lb - 0.35, c->l_ub + 0.35);
    if (s_hi > s_lo) ax.x_limits(s_lo - 1.0, s_hi + 1.0);
    draw_lanes_sl(ax, c->l_lb, c->l_ub, c->lane_lines, colors::kWhite);
    const FillStyle obstacle = fill(colors::kWhite, 0.55, colors::kBlack, 2.0);
    draw_obstacles_sl(ax, *c, obstacle);
    const Subset kept = subset(c->samples, "kept");
    ax.scatter(kept.x, kept.y, marker(Marker::Circle, 6.5, colors::kWhite, true, colors::kBlack),
               "kept sample");
    for (const std::string& state : dropped) {
      const Subset d = subset(c->samples, state);
      ax.scatter(d.x, d.y, dropped_style(state, 8.0), "dropped: " + readable(state));
    }
    ax.scatter({c->start_s}, {c->start_l},
               marker(Marker::Diamond, 16.0, colors::kVermillion, true, colors::kWhite),
               "ego start");
    // Legend-only entries: empty boxes at the ego start.
    const OrientedBox none{c->start_s, c->start_l, 0.0, 0.0, 0.0};
    ax.box(none, obstacle, "obstacle");
    ax.box(none, fill(cs.no_value, 1.0, colors::kGrey), "U = inf (no value)");
  }
  return fig;
}

Figure st_sampling_figure(const std::string& scenario, const CycleLayers& uniform,
                          const CycleLayers& adaptive, const RenderOptions& options) {
  Figure fig(figure_options(options, "ST samples at t = " + fixed(adaptive.time_s, 1) + " s, " +
                                         variant_look(adaptive.variant).label + " (" + scenario +
                                         ")"));
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo, t_lo = s_lo, t_hi = s_hi;
  for (const CycleLayers* c : {&uniform, &adaptive}) {
    add_range(t_lo, t_hi, c->st_samples.x);
    add_range(s_lo, s_hi, c->st_samples.y);
    add_range(t_lo, t_hi, c->qp_speed.t);
    add_range(s_lo, s_hi, c->qp_speed.s);
  }
  const std::vector<std::string> dropped = dropped_states(uniform.st_samples, adaptive.st_samples);
  int col = 0;
  for (const CycleLayers* c : {&uniform, &adaptive}) {
    Axes& ax = fig.add_subplot(1, 2, 0, col++);
    ax.title(sampling_name(c->uniform) + ": kept " + std::to_string(c->st_samples.count("kept")) +
             " of " + std::to_string(c->st_samples.x.size()));
    // Below the ego's s(t) lie the slower, less telling samples; obstacles and the high
    // potential ahead of them lie above it.
    ax.x_label("t [s]").y_label("s [m]").legend(LegendLoc::LowerRight);
    if (s_hi > s_lo && t_hi > t_lo) {
      ax.x_limits(t_lo - 0.15, t_hi + 0.15).y_limits(s_lo - 2.0, s_hi + 2.0);
    }
    draw_st_regions(ax, c->st_regions);
    const Subset kept = subset(c->st_samples, "kept");
    ax.scatter(kept.x, kept.y, marker(Marker::Circle, 3.5, Color{150, 150, 150}), "kept sample");
    for (const std::string& state : dropped) {
      const Subset d = subset(c->st_samples, state);
      ax.scatter(d.x, d.y, dropped_style(state, 7.0), "dropped: " + readable(state));
    }
    label_st_regions(ax, c->st_regions);
    draw_speed_profiles_st(ax, *c);
  }
  return fig;
}

Figure cycle_figure(const std::string& scenario, const CycleLayers& c,
                    const RenderOptions& options) {
  const VariantLook look = variant_look(c.variant);
  Figure fig(figure_options(options, "Cycle at t = " + fixed(c.time_s, 1) + " s: " + look.label +
                                         ", " + sampling_name(c.uniform) + " sampling, " +
                                         (c.status.empty() ? "?" : c.status) + " (" + scenario +
                                         ")"));
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("s [m]").y_label("l [m]").legend(LegendLoc::OutsideRight);
  if (c.l_ub > c.l_lb) ax.y_limits(c.l_lb - 0.6, c.l_ub + 0.6);
  draw_lanes_sl(ax, c.l_lb, c.l_ub, c.lane_lines);
  if (!c.corridor_s.empty()) {
    ax.fill_between(c.corridor_s, c.corridor_l_min, c.corridor_l_max,
                    fill(colors::kSkyBlue, 0.25, colors::kSkyBlue, 1.5), "corridor [l_min, l_max]");
  }
  const Subset kept = subset(c.samples, "kept");
  ax.scatter(kept.x, kept.y, marker(Marker::Circle, 5.0, Color{120, 120, 120}), "kept sample");
  std::vector<double> dx, dy;
  for (const std::string& state : dropped_states(c.samples)) {
    const Subset d = subset(c.samples, state);
    dx.insert(dx.end(), d.x.begin(), d.x.end());
    dy.insert(dy.end(), d.y.begin(), d.y.end());
  }
  MarkerStyle drop = marker(Marker::Cross, 6.0, Color{175, 175, 175}, false);
  drop.edge_px = 1.2;
  ax.scatter(dx, dy, drop, "dropped sample");
  const FillStyle obstacle = fill(kObstacleFill, 0.45, colors::kBlack);
  draw_obstacles_sl(ax, c, obstacle);
  ax.box({c.start_s, c.start_l, 0.0, 0.0, 0.0}, obstacle,
         "obstacle at t = " + fixed(c.time_s, 1) + " s");
  ax.box({c.start_s, c.start_l, c.ego_length_m, c.ego_width_m, 0.0},
         fill(colors::kVermillion, 0.2, colors::kVermillion, 2.0), "ego at the start");
  if (!c.dp_path.empty()) ax.plot(c.dp_path.s, c.dp_path.l, "DP path", dashed(colors::kBlack, 2.2));
  if (!c.rrt_path.empty()) {
    LineStyle rrt = dashed(colors::kBlue, 2.0, Dash::Dotted);
    rrt.marker = Marker::Diamond;
    rrt.marker_px = 9.0;
    ax.plot(c.rrt_path.s, c.rrt_path.l, "RRT tree path", rrt);
  }
  if (!c.guide.empty()) {
    ax.plot(c.guide.s, c.guide.l, "guide line (" + look.label + ")",
            dashed(colors::kBluishGreen, 2.5, Dash::DashDot));
  }
  if (!c.path.empty()) ax.plot(c.path.s, c.path.l, "QP path", solid(look.line.color, 3.5));
  return fig;
}

Figure speed_st_figure(const std::string& scenario, const CycleLayers& c,
                       std::optional<double> target_speed_mps, const RenderOptions& options) {
  Figure fig(figure_options(options, "Speed planning at t = " + fixed(c.time_s, 1) + " s, " +
                                         variant_look(c.variant).label + " (" + scenario + ")"));
  Axes& st = fig.add_subplot(1, 2, 0, 0);
  st.title("ST graph, " + sampling_name(c.uniform) + " sampling")
      .x_label("t [s]")
      .y_label("s [m]")
      .legend(LegendLoc::Best);
  draw_st_regions(st, c.st_regions);
  label_st_regions(st, c.st_regions);
  draw_speed_profiles_st(st, c);
  Axes& vt = fig.add_subplot(1, 2, 0, 1);
  vt.title("speed profile").x_label("t [s]").y_label("v [m/s]").legend(LegendLoc::Best);
  if (target_speed_mps) {
    vt.hline(*target_speed_mps, dashed(kLaneLine, 1.5),
             "V_ref " + fixed(*target_speed_mps, 2) + " m/s");
  }
  if (!c.dp_speed.empty()) {
    LineStyle dp = dashed(colors::kBlack, 2.5);
    dp.marker = Marker::Square;
    dp.marker_px = 8.0;
    vt.plot(c.dp_speed.t, c.dp_speed.v, "DP speed profile", dp);
  }
  if (!c.qp_speed.empty()) {
    vt.plot(c.qp_speed.t, c.qp_speed.v, "QP speed profile", solid(colors::kVermillion, 3.0));
  }
  return fig;
}

// =============================================================================================

namespace {

/// Writes the figures render_run decides on, honouring `only`, and keeps the report.
class FigureWriter {
 public:
  FigureWriter(fs::path dir, std::string only, RenderReport& report)
      : dir_(std::move(dir)), only_(std::move(only)), report_(report) {}

  bool wanted(const std::string& name) const {
    return only_.empty() || name.find(only_) != std::string::npos;
  }
  void skip(const std::string& name, const std::string& why) {
    if (wanted(name)) report_.skipped.push_back(name + ": " + why);
  }
  /// missing: why the figure cannot be drawn, empty when it can; build() makes it.
  template <class Build>
  Status add(const std::string& name, const std::string& missing, Build&& build) {
    if (!wanted(name)) return Status::Ok();
    if (!missing.empty()) {
      skip(name, missing);
      return Status::Ok();
    }
    const Figure figure = build();
    if (const Status st = figure.status(); !st.ok()) {
      skip(name, st.error().message);
      return Status::Ok();
    }
    const fs::path path = dir_ / name;
    if (Status st = figure.save_png(path); !st.ok()) return st;
    report_.written.push_back(path.string());
    return Status::Ok();
  }

 private:
  fs::path dir_;
  std::string only_;
  RenderReport& report_;
};

Status render_scenario(const ScenarioRuns& sr, const fs::path& run_dir,
                       const RenderOptions& options, FigureWriter& out) {
  const std::string& name = sr.name;
  std::vector<RunSeries> adaptive;
  for (const RunSeries& r : sr.runs) {
    if (!r.uniform) adaptive.push_back(r);
  }
  const std::string no_adaptive = adaptive.empty() ? "no adaptive-sampling run" : "";
  const std::string no_scenario = sr.scenario ? "" : sr.scenario_error;
  const std::string need_both = !no_adaptive.empty() ? no_adaptive : no_scenario;
  const bool any_obstacles = std::any_of(adaptive.begin(), adaptive.end(),
                                         [](const RunSeries& r) { return !r.obstacles.empty(); });

  Status st = out.add("xy_" + name + ".png", need_both, [&] {
    if (sr.scenario->commonroad) return commonroad_xy_figure(name, *sr.scenario, adaptive, options);
    double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
    for (const RunSeries& r : adaptive) add_range(s_lo, s_hi, r.ego.s);
    const RoadLines road = road_lines(*sr.scenario, s_lo - 10.0, s_hi + 10.0);
    return xy_figure(name, road, sr.scenario->ego.length, sr.scenario->ego.width, adaptive,
                     options);
  });
  if (!st) return st;
  st = out.add("heading_" + name + ".png", need_both,
               [&] { return heading_figure(name, adaptive, options); });
  if (!st) return st;
  if (!any_obstacles || !sr.scenario) {
    out.skip("gap_" + name + "_*.png",
             !sr.scenario ? sr.scenario_error : "no obstacles.csv in the adaptive runs");
  } else {
    const std::vector<std::string> passed = passed_obstacles(adaptive);
    if (passed.empty()) out.skip("gap_" + name + "_*.png", "no variant passes an obstacle");
    for (const std::string& id : passed) {
      st = out.add("gap_" + name + "_" + id + ".png", "", [&] {
        return gap_figure(name, id, adaptive, sr.scenario->params.safety.gap_min,
                          sr.scenario->params.safety.gap_max, options);
      });
      if (!st) return st;
    }
  }
  st = out.add(
      "plan_time_" + name + ".png",
      paired_variants(sr.runs).empty() ? "no variant has both an adaptive and a uniform run" : "",
      [&] { return plan_time_figure(name, sr.runs, options); });
  if (!st) return st;
  st = out.add("longitudinal_" + name + ".png", no_adaptive,
               [&] { return longitudinal_figure(name, adaptive, options); });
  if (!st) return st;
  const std::optional<double> v_ref =
      sr.scenario ? std::optional<double>(sr.scenario->ego.target_speed) : std::nullopt;
  st = out.add("speed_" + name + ".png", no_adaptive,
               [&] { return speed_figure(name, adaptive, v_ref, options); });
  if (!st) return st;

  // ---- cycle layers
  const fs::path cycles = run_dir / "cycles" / name;
  const auto missing_cycle = [&](const std::string& folder) {
    return sr.cycle(folder) ? std::string() : "no " + (cycles / folder / "cycle.json").string();
  };
  const std::string no_pair =
      !missing_cycle("apf-uniform").empty() ? missing_cycle("apf-uniform") : missing_cycle("apf");
  st = out.add("sl_sampling_" + name + ".png", no_pair, [&] {
    return sl_sampling_figure(name, *sr.cycle("apf-uniform"), *sr.cycle("apf"), options);
  });
  if (!st) return st;
  st = out.add("st_sampling_" + name + ".png", no_pair, [&] {
    return st_sampling_figure(name, *sr.cycle("apf-uniform"), *sr.cycle("apf"), options);
  });
  if (!st) return st;
  if (sr.cycles.empty()) out.skip("cycle_" + name + "_*.png", "no " + cycles.string());
  for (const CycleLayers& c : sr.cycles) {
    st = out.add("cycle_" + name + "_" + c.folder + ".png", "",
                 [&] { return cycle_figure(name, c, options); });
    if (!st) return st;
  }
  // The improved APF cycle, else the first adaptive one, else any.
  const CycleLayers* speed_cycle = sr.cycle("apf");
  for (const CycleLayers& c : sr.cycles) {
    if (speed_cycle == nullptr && !c.uniform) speed_cycle = &c;
  }
  if (speed_cycle == nullptr && !sr.cycles.empty()) speed_cycle = &sr.cycles.front();
  return out.add("speed_st_" + name + ".png", speed_cycle ? "" : "no " + cycles.string(),
                 [&] { return speed_st_figure(name, *speed_cycle, v_ref, options); });
}

}  // namespace

Status check_options(const RenderOptions& options) {
  if (options.width < 16 || options.height < 16 || options.width > 20000 ||
      options.height > 20000) {
    return Error{"figure size " + std::to_string(options.width) + " x " +
                 std::to_string(options.height) + " px, expected 16..20000 each"};
  }
  if (!(options.scale > 0.05 && options.scale < 20.0)) {
    return Error{"figure scale " + fixed(options.scale, 3) + ", expected 0.05..20"};
  }
  return Status::Ok();
}

Result<RenderReport> render_run(const fs::path& run_dir, const RenderOptions& options,
                                const std::string& only) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) return Error{run_dir.string() + ": not a folder"};
  if (Status st = check_options(options); !st) return st.error();
  const std::vector<ScenarioRuns> scenarios = read_run_dir(run_dir);
  if (scenarios.empty()) {
    return Error{run_dir.string() +
                 ": no scenario folders (expected RUN_DIR/<scenario>/<variant>/ego.csv)"};
  }
  RenderReport report;
  FigureWriter out(run_dir / "figures", only, report);
  for (const ScenarioRuns& sr : scenarios) {
    if (Status st = render_scenario(sr, run_dir, options, out); !st) return st.error();
  }
  return report;
}

}  // namespace apfplan::render
