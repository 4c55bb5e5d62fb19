// The figures of the ego's trajectory (paper_figures.h): XY with zooms at the obstacles
// (Fig. 8), heading (Fig. 7), s(t) (Fig. 14) and v(t).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/render/paper_figures.h"
#include "core/render/paper_series.h"
#include "core/render/paper_style.h"

namespace apfplan::render::paper {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::size_t kMaxZooms = 4;

constexpr Color kMovingFill{86, 180, 233};
constexpr Color kMovingEdge{0, 80, 130};

/// c mixed with white: keep = 1 is c, keep = 0 is white (fading without alpha on outlines).
Color fade(Color c, double keep) {
  const auto mix = [keep](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(255.0 - keep * (255.0 - v)));
  };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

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
    const GuideLook look = guide_look(r.guide);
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
    // Each guide's footprint where its gap to the obstacle is least: the gap itself.
    for (const RunSeries& r : runs) {
      const ObstacleTrack* track = find_track(r, o.id);
      if (track == nullptr || track->t.size() != r.ego.t.size() || !drawable(r.ego)) continue;
      bool overlapped = false;
      const std::size_t i = closest_step(*track, overlapped);
      if (!overlapped) continue;
      const GuideLook look = guide_look(r.guide);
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
    const GuideLook look = guide_look(ref.guide);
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

}  // namespace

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
    const GuideLook look = guide_look(r.guide);
    ax.plot(r.ego.t, deg, look.label, look.line);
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
    const GuideLook look = guide_look(r.guide);
    ax.plot(r.ego.t, r.ego.s, look.label, look.line);
  }
  for (const RunSeries& r : runs) {
    for (double t : r.ego.t) {
      if (std::isfinite(t)) t_end = std::max(t_end, t);
    }
  }
  if (!std::isfinite(t_end)) return fig;
  // The last second, where the guides' progress differs by a few metres.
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
    GuideLook look = guide_look(r.guide);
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
    const GuideLook look = guide_look(r.guide);
    ax.plot(r.ego.t, r.ego.speed_mps, look.label, look.line);
  }
  return fig;
}

}  // namespace apfplan::render::paper
