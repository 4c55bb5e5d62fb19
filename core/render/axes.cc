#include "core/render/axes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/render/axes_internal.h"

namespace apfplan::render {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Ticks ticks_of(const AxisMap& a) {
  return a.scale == Scale::Log ? log_ticks(a.lo, a.hi) : linear_ticks(a.lo, a.hi);
}

}  // namespace

LineStyle cycle_style(std::size_t i) {
  constexpr std::array<Dash, 6> kDashes = {Dash::Solid,   Dash::Dashed,   Dash::Dotted,
                                           Dash::DashDot, Dash::LongDash, Dash::DashDotDot};
  constexpr std::array<Marker, 6> kMarkers = {Marker::Circle,  Marker::Square, Marker::Triangle,
                                              Marker::Diamond, Marker::Cross,  Marker::Plus};
  LineStyle style;
  style.color = palette()[i % palette().size()];
  style.dash = kDashes[i % kDashes.size()];
  style.marker = kMarkers[(i + i / kDashes.size()) % kMarkers.size()];
  style.marker_every_px = 120.0;
  return style;
}

double AxisMap::to_px(double v) const {
  if (!std::isfinite(v) || (scale == Scale::Log && v <= 0.0)) return kNan;
  const auto f = [this](double x) { return scale == Scale::Log ? std::log10(x) : x; };
  return px_lo + (f(v) - f(lo)) / (f(hi) - f(lo)) * (px_hi - px_lo);
}

double AxisMap::to_data(double p) const {
  const auto f = [this](double x) { return scale == Scale::Log ? std::log10(x) : x; };
  const double u = f(lo) + (p - px_lo) / (px_hi - px_lo) * (f(hi) - f(lo));
  return scale == Scale::Log ? std::pow(10.0, u) : u;
}

// ---- building ----

void Axes::fail(std::string message) {
  if (error_.empty()) error_ = "axes '" + title_ + "': " + std::move(message);
}

Axes& Axes::title(std::string text) {
  title_ = std::move(text);
  return *this;
}
Axes& Axes::x_label(std::string text) {
  x_label_ = std::move(text);
  return *this;
}
Axes& Axes::y_label(std::string text) {
  y_label_ = std::move(text);
  return *this;
}
Axes& Axes::x_scale(Scale scale) {
  x_scale_ = scale;
  return *this;
}
Axes& Axes::y_scale(Scale scale) {
  y_scale_ = scale;
  return *this;
}
Axes& Axes::equal_aspect(bool on) {
  equal_aspect_ = on;
  return *this;
}
Axes& Axes::grid(bool on) {
  grid_ = on;
  return *this;
}
Axes& Axes::legend(LegendLoc loc) {
  legend_ = loc;
  return *this;
}
Axes& Axes::margin(double fraction) {
  margin_ = std::max(0.0, fraction);
  return *this;
}
Axes& Axes::color_scale(ColorScale scale) {
  color_scale_ = scale;
  return *this;
}

Axes& Axes::color_bar(std::string label) {
  color_bar_ = true;
  color_bar_label_ = std::move(label);
  return *this;
}

Axes& Axes::x_limits(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo == hi) {
    fail("x limits " + std::to_string(lo) + ", " + std::to_string(hi) + ": want finite, distinct");
  } else {
    x_limits_ = Extent{lo, hi};
  }
  return *this;
}

Axes& Axes::y_limits(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo == hi) {
    fail("y limits " + std::to_string(lo) + ", " + std::to_string(hi) + ": want finite, distinct");
  } else {
    y_limits_ = Extent{lo, hi};
  }
  return *this;
}

Axes& Axes::plot(std::vector<double> xs, std::vector<double> ys, std::string label) {
  return plot(std::move(xs), std::move(ys), std::move(label), cycle_style(next_style_));
}

Axes& Axes::plot(std::vector<double> xs, std::vector<double> ys, std::string label,
                 LineStyle style) {
  ++next_style_;
  if (xs.size() != ys.size()) {
    fail("line '" + label + "': " + std::to_string(xs.size()) + " x values but " +
         std::to_string(ys.size()) + " y values");
    return *this;
  }
  items_.emplace_back(Line{std::move(xs), std::move(ys), style, std::move(label)});
  return *this;
}

Axes& Axes::scatter(std::vector<double> xs, std::vector<double> ys, MarkerStyle style,
                    std::string label) {
  return scatter(std::move(xs), std::move(ys), std::vector<Color>{}, style, std::move(label));
}

Axes& Axes::scatter(std::vector<double> xs, std::vector<double> ys, std::vector<Color> point_colors,
                    MarkerStyle style, std::string label) {
  if (xs.size() != ys.size() || (!point_colors.empty() && point_colors.size() != xs.size())) {
    fail("scatter '" + label + "': x, y and colour counts differ");
    return *this;
  }
  items_.emplace_back(
      Scatter{std::move(xs), std::move(ys), {}, std::move(point_colors), style, std::move(label)});
  return *this;
}

Axes& Axes::scatter_values(std::vector<double> xs, std::vector<double> ys,
                           std::vector<double> values, MarkerStyle style, std::string label) {
  if (xs.size() != ys.size() || values.size() != xs.size()) {
    fail("scatter '" + label + "': x, y and value counts differ");
    return *this;
  }
  items_.emplace_back(
      Scatter{std::move(xs), std::move(ys), std::move(values), {}, style, std::move(label)});
  return *this;
}

Axes& Axes::band(double y0, double y1, FillStyle style, std::string label, std::string y0_text,
                 std::string y1_text) {
  items_.emplace_back(
      Band{y0, y1, style, std::move(label), std::move(y0_text), std::move(y1_text)});
  return *this;
}

Axes& Axes::fill_between(std::vector<double> xs, std::vector<double> y_lo, std::vector<double> y_hi,
                         FillStyle style, std::string label) {
  if (xs.size() != y_lo.size() || xs.size() != y_hi.size()) {
    fail("fill '" + label + "': x, lower and upper counts differ");
    return *this;
  }
  items_.emplace_back(
      Fill{std::move(xs), std::move(y_lo), std::move(y_hi), style, std::move(label)});
  return *this;
}

Axes& Axes::polygon(std::vector<double> xs, std::vector<double> ys, FillStyle style,
                    std::string label) {
  if (xs.size() != ys.size() || xs.size() < 3) {
    fail("polygon: needs at least 3 points and as many x as y values");
    return *this;
  }
  std::vector<cv::Point2d> points;
  for (std::size_t i = 0; i < xs.size(); ++i) points.emplace_back(xs[i], ys[i]);
  items_.emplace_back(Box{OrientedBox{}, style, std::move(label), std::move(points)});
  return *this;
}

Axes& Axes::box(const OrientedBox& b, FillStyle style, std::string label) {
  items_.emplace_back(Box{b, style, std::move(label), {}});
  return *this;
}

Axes& Axes::hline(double y, LineStyle style, std::string label) {
  items_.emplace_back(RefLine{true, y, style, std::move(label)});
  return *this;
}

Axes& Axes::vline(double x, LineStyle style, std::string label) {
  items_.emplace_back(RefLine{false, x, style, std::move(label)});
  return *this;
}

Axes& Axes::text(double x, double y, std::string text, TextStyle style) {
  items_.emplace_back(Text{x, y, std::move(text), style});
  return *this;
}

Axes& Axes::heat_map(Grid2D grid) {
  if (grid.nx <= 0 || grid.ny <= 0 ||
      grid.values.size() != static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny)) {
    fail("heat map: " + std::to_string(grid.values.size()) + " values for " +
         std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + " cells");
    return *this;
  }
  if (!std::isfinite(grid.x0) || !std::isfinite(grid.x1) || !std::isfinite(grid.y0) ||
      !std::isfinite(grid.y1) || grid.x0 == grid.x1 || grid.y0 == grid.y1) {
    fail("heat map: extent must be finite and non-empty");
    return *this;
  }
  items_.emplace_back(std::move(grid));
  return *this;
}

Status Axes::status() const {
  if (!error_.empty()) return Error{error_};
  const auto bad_log = [](const std::optional<Extent>& e) {
    return e && (e->lo <= 0 || e->hi <= 0);
  };
  if (x_scale_ == Scale::Log && bad_log(x_limits_))
    return Error{"axes '" + title_ + "': log x limits must be > 0"};
  if (y_scale_ == Scale::Log && bad_log(y_limits_))
    return Error{"axes '" + title_ + "': log y limits must be > 0"};
  const auto& cs = color_scale_;
  if (cs.log && ((cs.vmin && *cs.vmin <= 0) || (cs.vmax && *cs.vmax <= 0))) {
    return Error{"axes '" + title_ + "': log colour limits must be > 0"};
  }
  return Status::Ok();
}

// ---- layout ----

std::optional<Axes::Extent> Axes::data_extent(bool x_axis, bool tight) const {
  using axes_internal::outline_of;
  const bool log = (x_axis ? x_scale_ : y_scale_) == Scale::Log;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto add = [&](double v) {
    if (!std::isfinite(v) || (log && v <= 0.0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  const auto add_all = [&](const std::vector<double>& vs) {
    for (double v : vs) add(v);
  };
  for (const Item& item : items_) {
    if (const auto* g = std::get_if<Grid2D>(&item)) {
      if (tight)
        for (double v : x_axis ? std::array{g->x0, g->x1} : std::array{g->y0, g->y1}) add(v);
      continue;
    }
    if (tight) continue;
    if (const auto* l = std::get_if<Line>(&item)) add_all(x_axis ? l->xs : l->ys);
    if (const auto* s = std::get_if<Scatter>(&item)) add_all(x_axis ? s->xs : s->ys);
    if (const auto* b = std::get_if<Band>(&item); b && !x_axis) add_all({b->y0, b->y1});
    if (const auto* f = std::get_if<Fill>(&item)) {
      if (x_axis)
        add_all(f->xs);
      else {
        add_all(f->lo);
        add_all(f->hi);
      }
    }
    if (const auto* b = std::get_if<Box>(&item)) {
      for (const auto& c : outline_of(*b)) add(x_axis ? c.x : c.y);
    }
    if (const auto* r = std::get_if<RefLine>(&item); r && r->horizontal != x_axis) add(r->value);
    if (const auto* t = std::get_if<Text>(&item)) add(x_axis ? t->x : t->y);
  }
  if (lo > hi) return std::nullopt;
  return Extent{lo, hi};
}

AxisMap Axes::resolve_axis(bool x_axis) const {
  AxisMap a;
  a.scale = x_axis ? x_scale_ : y_scale_;
  const auto& fixed = x_axis ? x_limits_ : y_limits_;
  if (fixed && (a.scale == Scale::Linear || (fixed->lo > 0 && fixed->hi > 0))) {
    a.lo = fixed->lo;
    a.hi = fixed->hi;
    return a;
  }
  const bool log = a.scale == Scale::Log;
  const auto f = [log](double v) { return log ? std::log10(v) : v; };
  const auto g = [log](double u) { return log ? std::pow(10.0, u) : u; };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  if (const auto e = data_extent(x_axis, false)) {
    lo = f(e->lo);
    hi = f(e->hi);
    const double span = hi - lo;
    const double pad = span > 1e-12 * std::max(1.0, std::abs(lo))
                           ? margin_ * span
                           : (log ? 0.3 : (lo == 0.0 ? 0.5 : 0.05 * std::abs(lo)));
    lo -= pad;
    hi += pad;
  }
  if (const auto e = data_extent(x_axis, true)) {
    lo = std::min(lo, f(e->lo));
    hi = std::max(hi, f(e->hi));
  }
  if (lo > hi) {
    lo = 0.0;
    hi = 1.0;
  }
  a.lo = g(lo);
  a.hi = g(hi);
  return a;
}

std::pair<double, double> Axes::value_range() const {
  const ColorScale& cs = color_scale_;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto add = [&](double v) {
    if (!std::isfinite(v) || (cs.log && v <= 0.0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (const Item& item : items_) {
    if (const auto* g = std::get_if<Grid2D>(&item))
      for (double v : g->values) add(v);
    if (const auto* s = std::get_if<Scatter>(&item))
      for (double v : s->values) add(v);
  }
  if (lo > hi) {
    lo = cs.log ? 1.0 : 0.0;
    hi = cs.log ? 10.0 : 1.0;
  }
  return {cs.vmin.value_or(lo), cs.vmax.value_or(hi)};
}

AxesLayout Axes::layout(const cv::Rect& outer, double s) const {
  using namespace axes_internal;
  AxesLayout l;
  l.outer = outer;
  std::tie(l.vmin, l.vmax) = value_range();
  const AxisMap x0 = resolve_axis(true), y0 = resolve_axis(false);
  AxisMap x = x0, y = y0;
  const double tick_h = kTickFont * s, label_h = kLabelFont * s, gap = kGap * s, pad = kPad * s;
  double left = 0.0, right = 0.0;
  const double legend_w = legend_ == LegendLoc::OutsideRight ? legend_size(s).width : 0.0;
  const double legend_room = legend_w > 0.0 ? legend_w + pad : 0.0;
  // Margins depend on the tick labels, which under equal aspect depend on the plot size:
  // three rounds settle it, the margins only ever growing.
  for (int round = 0; round < 3; ++round) {
    l.x_ticks = ticks_of(x);
    l.y_ticks = ticks_of(y);
    left = std::max(left, pad + (y_label_.empty() ? 0.0 : label_h + 2 * gap) +
                              widest(l.y_ticks.labels, tick_h) + kTickLen * s + gap);
    right = std::max(right, std::max(pad, 0.6 * widest(l.x_ticks.labels, tick_h)));
    if (color_bar_) {
      const Ticks bar = color_scale_.log ? log_ticks(l.vmin, l.vmax) : linear_ticks(l.vmin, l.vmax);
      right =
          std::max(right, (kBarGap + kBarWidth + kTickLen) * s + gap + widest(bar.labels, tick_h) +
                              (color_bar_label_.empty() ? 0.0 : 2 * gap + label_h + pad) + pad);
    }
    const double bottom =
        (kTickLen + kGap) * s + tick_h + (x_label_.empty() ? 0.0 : 2 * gap + label_h) + pad;
    const double top = title_.empty() ? pad + tick_h / 2 : pad + kTitleFont * s + 2 * gap;
    l.plot = cv::Rect(outer.x + px(left), outer.y + px(top),
                      std::max(10, outer.width - px(left + right + legend_room)),
                      std::max(10, outer.height - px(top + bottom)));
    if (equal_aspect_ && x.scale == Scale::Linear && y.scale == Scale::Linear) {
      // Widen the axis with more pixels per unit until both have the fewer.
      const double ux = l.plot.width / std::abs(x0.hi - x0.lo);
      const double uy = l.plot.height / std::abs(y0.hi - y0.lo);
      AxisMap& widen = ux > uy ? x : y;
      const AxisMap& base = ux > uy ? x0 : y0;
      const double factor = ux > uy ? ux / uy : uy / ux;
      const double mid = 0.5 * (base.lo + base.hi), half = 0.5 * (base.hi - base.lo) * factor;
      x = x0;
      y = y0;
      widen.lo = mid - half;
      widen.hi = mid + half;
    }
  }
  l.x_ticks = ticks_of(x);
  l.y_ticks = ticks_of(y);
  x.px_lo = l.plot.x;
  x.px_hi = l.plot.x + l.plot.width;
  y.px_lo = l.plot.y + l.plot.height;
  y.px_hi = l.plot.y;
  l.x = x;
  l.y = y;
  if (color_bar_) {
    l.color_bar = cv::Rect(l.plot.x + l.plot.width + px(kBarGap * s), l.plot.y, px(kBarWidth * s),
                           l.plot.height);
  }
  return l;
}

}  // namespace apfplan::render
