// The sampling figures of one cycle (paper_figures.h): SL samples on U_APF (Fig. 5 a-d), ST
// samples (Fig. 5 e/f) and all of a cycle's layers in the SL plane.

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/frenet.h"
#include "core/render/commonroad_figure.h"
#include "core/render/paper_figures.h"
#include "core/render/paper_series.h"
#include "core/render/paper_style.h"
#include "core/render/st_layers.h"

namespace apfplan::render::paper {
namespace {

double quantile(std::vector<double> v, double q) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNan;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * double(v.size() - 1)))];
}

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

}  // namespace

Figure sl_sampling_figure(const std::string& scenario, const CycleLayers& uniform,
                          const CycleLayers& adaptive, const RenderOptions& options) {
  Figure fig(figure_options(options, "SL samples on U_APF at t = " + fixed(adaptive.time_s, 1) +
                                         " s, " + guide_look(adaptive.guide).label + " (" +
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
                                         guide_look(adaptive.guide).label + " (" + scenario + ")"));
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
    draw_speed_profiles(ax, *c, &SpeedSeries::s);
  }
  return fig;
}

Figure cycle_figure(const std::string& scenario, const CycleLayers& c,
                    const RenderOptions& options, const Scenario* sc) {
  const GuideLook look = guide_look(c.guide);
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
  if (!c.guide_line.empty()) {
    ax.plot(c.guide_line.s, c.guide_line.l, "guide line (" + look.label + ")",
            dashed(colors::kBluishGreen, 2.5, Dash::DashDot));
  }
  if (!c.path.empty()) ax.plot(c.path.s, c.path.l, "QP path", solid(look.line.color, 3.5));
  if (sc != nullptr && sc->goal) {
    draw_goal_areas(ax, *sc->goal, [sc](double x, double y) {
      std::array<double, 2> sl{};
      xy_to_frenet(sc->reference_line, x, y, sl[0], sl[1]);
      return sl;
    });
  }
  return fig;
}

}  // namespace apfplan::render::paper
