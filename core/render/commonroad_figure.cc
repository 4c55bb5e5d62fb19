#include "core/render/commonroad_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/render/paper_series.h"

namespace apfplan::render {

namespace {

constexpr Color kLanelet{236, 236, 236};
constexpr Color kRoute{86, 180, 233};
constexpr Color kBound{110, 110, 110};
constexpr Color kGoal{0, 158, 115};
constexpr Color kObstacle{70, 70, 70};

std::string fixed1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

FillStyle fill_style(Color color, double alpha, std::optional<Color> edge, double edge_px,
                     Dash dash = Dash::Solid) {
  FillStyle f;
  f.color = color;
  f.alpha = alpha;
  f.edge = edge;
  f.edge_px = edge_px;
  f.edge_dash = dash;
  return f;
}

LineStyle line_style(Color color, double width_px, Dash dash = Dash::Solid) {
  LineStyle s;
  s.color = color;
  s.width_px = width_px;
  s.dash = dash;
  return s;
}

// Steps at 0, every, 2 every, ... and the last one.
std::vector<std::size_t> footprint_steps(const std::vector<double>& t, double every) {
  std::vector<std::size_t> out;
  double next = t.empty() ? 0.0 : t.front();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] + 1e-9 >= next) {
      out.push_back(i);
      next += every;
    }
  }
  if (!t.empty() && (out.empty() || out.back() != t.size() - 1)) out.push_back(t.size() - 1);
  return out;
}

// The view: the ego trajectories and the obstacles' tracks, with a margin.
void set_view(Axes& ax, const std::vector<RunSeries>& runs, const RunSeries* traffic) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = x_hi;
  for (const RunSeries& r : runs) {
    paper::add_range(x_lo, x_hi, r.ego.x);
    paper::add_range(y_lo, y_hi, r.ego.y);
  }
  if (traffic != nullptr) {
    for (const ObstacleTrack& o : traffic->obstacles) {
      paper::add_range(x_lo, x_hi, o.x);
      paper::add_range(y_lo, y_hi, o.y);
    }
  }
  if (x_hi > x_lo && y_hi > y_lo) {
    const double pad = 8.0;
    ax.x_limits(x_lo - pad, x_hi + pad).y_limits(y_lo - pad, y_hi + pad);
  }
}

// Lanelets: every one outlined, the route's shaded; drawn whole (the axes clip them).
void draw_lanelets(Axes& ax, const std::vector<LaneletShape>& lanelets) {
  bool route_labelled = false, other_labelled = false;
  for (const LaneletShape& l : lanelets) {
    std::vector<double> xs, ys;
    for (const auto& p : l.left) {
      xs.push_back(p[0]);
      ys.push_back(p[1]);
    }
    for (auto it = l.right.rbegin(); it != l.right.rend(); ++it) {
      xs.push_back((*it)[0]);
      ys.push_back((*it)[1]);
    }
    std::string label;
    if (l.route && !route_labelled) {
      label = "route lanelets";
      route_labelled = true;
    } else if (!l.route && !other_labelled) {
      label = "other lanelets";
      other_labelled = true;
    }
    ax.polygon(xs, ys, fill_style(l.route ? kRoute : kLanelet, l.route ? 0.28 : 0.6, kBound, 1.2),
               label);
  }
}


// Recorded obstacles: footprints along time, light to dark, tracks dotted, ids at the end.
void draw_recorded_obstacles(Axes& ax, const std::vector<RunSeries>& runs, const RunSeries& traffic,
                             double footprint_every_s) {
  double t_end = 0.0;
  for (const RunSeries& r : runs) {
    if (!r.ego.t.empty()) t_end = std::max(t_end, r.ego.t.back());
  }
  const auto shade = [&](double t) { return t_end > 0.0 ? std::clamp(t / t_end, 0.0, 1.0) : 1.0; };
  bool obstacle_labelled = false;
  for (const ObstacleTrack& o : traffic.obstacles) {
    if (o.t.empty()) continue;
    ax.plot(o.x, o.y, "", line_style(kObstacle, 1.2, Dash::Dotted));
    for (const std::size_t i : footprint_steps(o.t, footprint_every_s)) {
      const double k = shade(o.t[i]);
      ax.box({o.x[i], o.y[i], o.length_m[i], o.width_m[i], o.heading_rad[i]},
             fill_style(kObstacle, 0.08 + 0.5 * k, kObstacle, 1.0),
             obstacle_labelled
                 ? ""
                 : "recorded obstacles every " + fixed1(footprint_every_s) + " s (darker = later)");
      obstacle_labelled = true;
    }
    TextStyle ts;
    ts.height_px = 13.0;
    ts.h = HAlign::Center;
    ts.v = VAlign::Baseline;
    ts.color = kObstacle;
    ax.text(o.x.back(), o.y.back() + 0.5 * o.width_m.back() + 0.6, o.id, ts);
  }
}

// The guides' ego trajectories; the improved APF ego's footprints at the same times.
void draw_ego(Axes& ax, const std::vector<RunSeries>& runs, const EgoSpec& ego,
              double footprint_every_s) {
  for (const RunSeries& r : runs) {
    const GuideLook look = guide_look(r.guide);
    ax.plot(r.ego.x, r.ego.y, look.label, look.line);
  }
  for (const RunSeries& r : runs) {
    if (r.guide != "apf" || r.ego.t.empty()) continue;
    bool labelled = false;
    for (const std::size_t i : footprint_steps(r.ego.t, footprint_every_s)) {
      ax.box({r.ego.x[i], r.ego.y[i], ego.length, ego.width, r.ego.heading_rad[i]},
             fill_style(colors::kWhite, 0.5, colors::kBlack, 1.6),
             labelled ? "" : "ego (improved APF) every " + fixed1(footprint_every_s) + " s");
      labelled = true;
    }
  }
}

}  // namespace

Figure commonroad_xy_figure(const std::string& scenario, const Scenario& sc,
                            const std::vector<RunSeries>& runs, const RenderOptions& options,
                            double footprint_every_s) {
  const CommonRoadSource& src = *sc.commonroad;
  Figure fig({.width_px = options.width, .height_px = options.height, .scale = options.scale,
              .title = "XY on the map: " + scenario + " (CommonRoad " + src.version + ")"});
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("x [m]").y_label("y [m]").legend(LegendLoc::Best).equal_aspect();
  const RunSeries* traffic = paper::obstacle_run(runs);
  set_view(ax, runs, traffic);
  draw_lanelets(ax, src.lanelets);
  if (sc.goal) draw_goal_areas(ax, *sc.goal, [](double x, double y) { return std::array<double, 2>{x, y}; });
  if (traffic != nullptr) draw_recorded_obstacles(ax, runs, *traffic, footprint_every_s);
  draw_ego(ax, runs, sc.ego, footprint_every_s);
  return fig;
}

void draw_goal_areas(Axes& ax, const GoalSpec& goal,
                     const std::function<std::array<double, 2>(double, double)>& to_plot) {
  const std::string label = "goal, t = " + fixed1(goal.t_from) + "-" + fixed1(goal.t_to) + " s";
  bool first = true;
  for (const GoalArea& a : goal.areas) {
    std::vector<double> xs, ys;
    const auto add = [&](double x, double y) {
      const std::array<double, 2> p = to_plot(x, y);
      xs.push_back(p[0]);
      ys.push_back(p[1]);
    };
    if (a.polygon.empty()) {
      for (int k = 0; k < 48; ++k) {
        add(a.cx + a.radius * std::cos(k * 2.0 * 3.141592653589793 / 48),
            a.cy + a.radius * std::sin(k * 2.0 * 3.141592653589793 / 48));
      }
    } else {
      for (const auto& p : a.polygon) add(p[0], p[1]);
    }
    ax.polygon(xs, ys, fill_style(kGoal, 0.0, kGoal, 3.0, Dash::Dashed), first ? label : "");
    first = false;
  }
}

}  // namespace apfplan::render
