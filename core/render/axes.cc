#include "core/render/axes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace apfplan::render {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Sizes [px at scale 1]. Tick labels 19 px tall stay readable at 100 % in a 1600 x 900 figure.
constexpr double kTickFont = 19.0, kLabelFont = 21.0, kTitleFont = 23.0, kLegendFont = 18.0;
constexpr double kBandFont = 17.0;
constexpr double kTickLen = 7.0, kMinorLen = 4.0, kGap = 6.0, kPad = 14.0;
constexpr double kBarGap = 18.0, kBarWidth = 22.0;
constexpr Color kGridColor{228, 228, 228};
constexpr Color kLegendEdge{170, 170, 170};

int px(double v) { return static_cast<int>(std::lround(v)); }
int thickness(double width_px) { return std::max(1, px(width_px)); }

double widest(const std::vector<std::string>& labels, double height_px) {
  double w = 0.0;
  for (const auto& label : labels) w = std::max(w, text_size(label, height_px).width);
  return w;
}

Ticks ticks_of(const AxisMap& a) {
  return a.scale == Scale::Log ? log_ticks(a.lo, a.hi) : linear_ticks(a.lo, a.hi);
}

// Plot rect as used for clipping: the frame line itself included.
cv::Rect clip_rect(const cv::Rect& plot) {
  return {plot.x, plot.y, plot.width + 1, plot.height + 1};
}

bool inside(const cv::Rect& plot, cv::Point2d p) {
  return p.x >= plot.x && p.x <= plot.x + plot.width && p.y >= plot.y &&
         p.y <= plot.y + plot.height;
}

// Every n-th label so that neighbours keep a gap: n from the label extent and the tick spacing.
int label_stride(const std::vector<double>& px_positions, double extent_px, double gap_px) {
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < px_positions.size(); ++i) {
    spacing = std::min(spacing, std::abs(px_positions[i] - px_positions[i - 1]));
  }
  if (!std::isfinite(spacing) || spacing <= 0.0) return 1;
  return std::max(1, static_cast<int>(std::ceil((extent_px + gap_px) / spacing)));
}

void marker_in_plot(cv::Mat& image, const cv::Rect& plot, cv::Point2d c, Marker m, double size,
                    Color color, bool filled, double edge) {
  if (!inside(plot, c)) return;
  const cv::Rect roi_rect = clip_rect(plot) & cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat roi = image(roi_rect);
  draw_marker(roi, c - cv::Point2d(roi_rect.tl()), m, size, color, filled, edge);
}

std::array<cv::Point2d, 4> corners(const OrientedBox& b);

template <class B>
std::vector<cv::Point2d> outline_of(const B& b) {
  if (!b.polygon.empty()) return b.polygon;
  const auto c = corners(b.box);
  return {c.begin(), c.end()};
}

std::array<cv::Point2d, 4> corners(const OrientedBox& b) {
  const cv::Point2d u(std::cos(b.heading_rad), std::sin(b.heading_rad));
  const cv::Point2d n(-u.y, u.x);
  const cv::Point2d c(b.cx, b.cy), a = 0.5 * b.length * u, w = 0.5 * b.width * n;
  return {c + a + w, c - a + w, c - a - w, c + a - w};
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

// ---- drawing ----

void Axes::draw_item(cv::Mat& image, const AxesLayout& l, double s, const Item& item) const {
  const cv::Rect clip = clip_rect(l.plot);
  const auto map_all = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    std::vector<cv::Point2d> pts(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) pts[i] = l.to_px(xs[i], ys[i]);
    return pts;
  };
  const auto finite = [](cv::Point2d p) { return std::isfinite(p.x) && std::isfinite(p.y); };

  if (const auto* line = std::get_if<Line>(&item)) {
    const LineStyle& st = line->style;
    const std::vector<cv::Point2d> pts = map_all(line->xs, line->ys);
    draw_polyline(image, pts, st.color, st.width_px * s, st.dash, clip);
    if (st.marker == Marker::None) return;
    const auto mark = [&](cv::Point2d p) {
      marker_in_plot(image, l.plot, p, st.marker, st.marker_px * s, st.color, st.marker_filled,
                     st.width_px * s * 0.8);
    };
    const double every = st.marker_every_px * s;
    if (every <= 0.0) {
      for (const auto& p : pts) mark(p);
      return;
    }
    // Markers at every/2, 3 every/2, ... along the path; only the visible part is walked.
    double travelled = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      if (!finite(pts[i - 1]) || !finite(pts[i])) continue;
      const double length = cv::norm(pts[i] - pts[i - 1]);
      double t0 = 0.0, t1 = 0.0;
      if (length > 0.0 && clip_segment(pts[i - 1], pts[i], cv::Rect2d(l.plot), t0, t1)) {
        const double first = std::ceil((travelled + t0 * length) / every - 0.5);
        for (double k = first; (k + 0.5) * every <= travelled + t1 * length; k += 1.0) {
          mark(pts[i - 1] + ((k + 0.5) * every - travelled) / length * (pts[i] - pts[i - 1]));
        }
      }
      travelled += length;
    }
  } else if (const auto* sc = std::get_if<Scatter>(&item)) {
    const MarkerStyle& st = sc->style;
    for (std::size_t i = 0; i < sc->xs.size(); ++i) {
      Color c = st.color;
      if (!sc->colors.empty()) c = sc->colors[i];
      if (!sc->values.empty()) {
        const double u = normalize(color_scale_, l.vmin, l.vmax, sc->values[i]);
        c = std::isnan(u) ? color_scale_.no_value : colormap(color_scale_.map, u);
      }
      const cv::Point2d p = l.to_px(sc->xs[i], sc->ys[i]);
      marker_in_plot(image, l.plot, p, st.marker, st.size_px * s, c, st.filled, st.edge_px * s);
      if (st.edge && st.filled) {
        marker_in_plot(image, l.plot, p, st.marker, st.size_px * s, *st.edge, false,
                       st.edge_px * s);
      }
    }
  } else if (const auto* band = std::get_if<Band>(&item)) {
    const double p0 = l.y.to_px(band->y0), p1 = l.y.to_px(band->y1);
    if (!std::isfinite(p0) || !std::isfinite(p1)) return;
    const double xa = l.plot.x, xb = l.plot.x + l.plot.width;
    fill_polygon(image, {{xa, p0}, {xb, p0}, {xb, p1}, {xa, p1}}, band->style.color,
                 band->style.alpha, clip);
    if (band->style.edge) {
      for (const double p : {p0, p1}) {
        draw_polyline(image, {{xa, p}, {xb, p}}, *band->style.edge, band->style.edge_px * s,
                      band->style.edge_dash, clip);
      }
    }
  } else if (const auto* fill = std::get_if<Fill>(&item)) {
    // One polygon per run of finite points: lower edge forwards, upper edge back.
    const std::vector<cv::Point2d> lo = map_all(fill->xs, fill->lo),
                                   hi = map_all(fill->xs, fill->hi);
    std::size_t start = 0;
    for (std::size_t i = 0; i <= lo.size(); ++i) {
      if (i < lo.size() && finite(lo[i]) && finite(hi[i])) continue;
      if (i - start >= 2) {
        std::vector<cv::Point2d> poly(lo.begin() + long(start), lo.begin() + long(i));
        poly.insert(poly.end(), hi.rbegin() + long(hi.size() - i),
                    hi.rbegin() + long(hi.size() - start));
        fill_polygon(image, poly, fill->style.color, fill->style.alpha, clip);
      }
      start = i + 1;
    }
    if (fill->style.edge) {
      for (const auto* edge : {&lo, &hi}) {
        draw_polyline(image, *edge, *fill->style.edge, fill->style.edge_px * s,
                      fill->style.edge_dash, clip);
      }
    }
  } else if (const auto* b = std::get_if<Box>(&item)) {
    std::vector<cv::Point2d> poly;
    for (const auto& c : outline_of(*b)) poly.push_back(l.to_px(c.x, c.y));
    fill_polygon(image, poly, b->style.color, b->style.alpha, clip);
    if (b->style.edge) {
      poly.push_back(poly.front());
      draw_polyline(image, poly, *b->style.edge, b->style.edge_px * s, b->style.edge_dash, clip);
    }
  } else if (const auto* r = std::get_if<RefLine>(&item)) {
    const double p = r->horizontal ? l.y.to_px(r->value) : l.x.to_px(r->value);
    const std::vector<cv::Point2d> pts =
        r->horizontal
            ? std::vector<cv::Point2d>{{double(l.plot.x), p}, {double(l.plot.x + l.plot.width), p}}
            : std::vector<cv::Point2d>{{p, double(l.plot.y)},
                                       {p, double(l.plot.y + l.plot.height)}};
    draw_polyline(image, pts, r->style.color, r->style.width_px * s, r->style.dash, clip);
  } else if (const auto* t = std::get_if<Text>(&item)) {
    const cv::Point2d p = l.to_px(t->x, t->y);
    if (inside(l.plot, p))
      draw_text(image, t->text, p, t->style.height_px * s, t->style.color, t->style.h, t->style.v);
  } else if (const auto* g = std::get_if<Grid2D>(&item)) {
    std::vector<Color> cell(g->values.size());
    for (std::size_t i = 0; i < cell.size(); ++i) {
      const double u = normalize(color_scale_, l.vmin, l.vmax, g->values[i]);
      cell[i] = std::isnan(u) ? color_scale_.no_value : colormap(color_scale_.map, u);
    }
    // Nearest cell per pixel centre, so that the map stays exact on log axes too.
    const auto index = [](double v, double from, double to, int n) {
      const double u = (v - from) / (to - from);
      return u >= 0.0 && u < 1.0 ? static_cast<int>(u * n) : -1;
    };
    const cv::Rect area = l.plot & cv::Rect(0, 0, image.cols, image.rows);
    std::vector<int> column(static_cast<std::size_t>(area.width));
    for (int c = 0; c < area.width; ++c) {
      column[std::size_t(c)] = index(l.x.to_data(area.x + c + 0.5), g->x0, g->x1, g->nx);
    }
    for (int py = 0; py < area.height; ++py) {
      const int iy = index(l.y.to_data(area.y + py + 0.5), g->y0, g->y1, g->ny);
      if (iy < 0) continue;
      auto* row = image.ptr<cv::Vec3b>(area.y + py) + area.x;
      for (int c = 0; c < area.width; ++c) {
        const int ix = column[std::size_t(c)];
        if (ix < 0) continue;
        const Color& k = cell[std::size_t(iy) * std::size_t(g->nx) + std::size_t(ix)];
        row[c] = cv::Vec3b(k.b, k.g, k.r);
      }
    }
  }
}

namespace {

const std::string* legend_label(const auto& item) {
  return std::visit(
      [](const auto& v) -> const std::string* {
        if constexpr (requires { v.label; }) {
          return &v.label;
        } else {
          return nullptr;
        }
      },
      item);
}

}  // namespace

cv::Size2d Axes::legend_size(double s) const {
  const double font = kLegendFont * s, row_h = 1.75 * font, pad = kPad * s, swatch = 48.0 * s;
  double text_w = 0.0;
  int rows = 0;
  for (const Item& item : items_) {
    const std::string* label = legend_label(item);
    if (label == nullptr || label->empty()) continue;
    ++rows;
    text_w = std::max(text_w, text_size(*label, font).width);
  }
  if (rows == 0) return {0.0, 0.0};
  return {2 * pad + swatch + kGap * s + text_w, 2 * pad + row_h * rows};
}

void Axes::draw_legend(cv::Mat& image, const AxesLayout& l, double s) const {
  std::vector<const Item*> entries;
  const auto label_of = [](const Item& item) -> const std::string* {
    if (const auto* a = std::get_if<Line>(&item)) return &a->label;
    if (const auto* b = std::get_if<Scatter>(&item)) return &b->label;
    if (const auto* c = std::get_if<Band>(&item)) return &c->label;
    if (const auto* d = std::get_if<Fill>(&item)) return &d->label;
    if (const auto* e = std::get_if<Box>(&item)) return &e->label;
    if (const auto* f = std::get_if<RefLine>(&item)) return &f->label;
    return nullptr;
  };
  double text_w = 0.0;
  const double font = kLegendFont * s, row_h = 1.75 * font, pad = kPad * s, swatch = 48.0 * s;
  for (const Item& item : items_) {
    const std::string* label = label_of(item);
    if (label == nullptr || label->empty()) continue;
    entries.push_back(&item);
    text_w = std::max(text_w, text_size(*label, font).width);
  }
  if (entries.empty() || legend_ == LegendLoc::Hidden) return;
  const double w = 2 * pad + swatch + kGap * s + text_w,
               h = 2 * pad + row_h * double(entries.size());
  const double inset = kPad * s;
  // A legend larger than the plot keeps to its upper left corner.
  const double left = l.plot.x + inset, right = std::max(left, l.plot.x + l.plot.width - inset - w);
  const double top = l.plot.y + inset, bottom = std::max(top, l.plot.y + l.plot.height - inset - h);
  const std::array<cv::Point2d, 4> corner = {
      cv::Point2d{right, top}, {left, top}, {left, bottom}, {right, bottom}};
  std::size_t pick = 0;
  cv::Point2d outside;
  if (legend_ == LegendLoc::OutsideRight) {
    // layout() reserved w + pad at the right of the cell (beyond any colour bar).
    outside = {l.outer.x + l.outer.width - kPad * s - w, double(l.plot.y)};
  } else if (legend_ == LegendLoc::Best) {
    // Least covered data: count drawn points (and points every ~8 px along lines) under each
    // candidate box; ties go to the upper right.
    std::array<double, 4> cover{};
    const auto count = [&](cv::Point2d p) {
      for (std::size_t k = 0; k < 4; ++k) {
        if (p.x >= corner[k].x && p.x <= corner[k].x + w && p.y >= corner[k].y &&
            p.y <= corner[k].y + h)
          cover[k] += 1.0;
      }
    };
    const auto count_path = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const cv::Point2d p = l.to_px(xs[i], ys[i]);
        count(p);
        if (i == 0) continue;
        const cv::Point2d q = l.to_px(xs[i - 1], ys[i - 1]);
        const int steps = std::min(64, static_cast<int>(cv::norm(p - q) / (8.0 * s)));
        for (int k = 1; k < steps; ++k) count(q + (p - q) * (double(k) / steps));
      }
    };
    for (const Item& item : items_) {
      if (const auto* a = std::get_if<Line>(&item)) count_path(a->xs, a->ys);
      if (const auto* b = std::get_if<Scatter>(&item))
        for (std::size_t i = 0; i < b->xs.size(); ++i) count(l.to_px(b->xs[i], b->ys[i]));
      if (const auto* d = std::get_if<Fill>(&item)) {
        count_path(d->xs, d->lo);
        count_path(d->xs, d->hi);
      }
      if (const auto* e = std::get_if<Box>(&item))
        for (const auto& c : outline_of(*e)) count(l.to_px(c.x, c.y));
    }
    pick = static_cast<std::size_t>(std::min_element(cover.begin(), cover.end()) - cover.begin());
  } else {
    pick = static_cast<std::size_t>(legend_) - static_cast<std::size_t>(LegendLoc::UpperRight);
  }
  const cv::Point2d o = legend_ == LegendLoc::OutsideRight ? outside : corner[pick];
  const cv::Rect whole(0, 0, image.cols, image.rows);
  fill_polygon(image, {o, o + cv::Point2d(w, 0), o + cv::Point2d(w, h), o + cv::Point2d(0, h)},
               colors::kWhite, 0.88, whole);
  cv::rectangle(image, cv::Rect(px(o.x), px(o.y), px(w), px(h)), kLegendEdge.bgr(), thickness(s));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Item& item = *entries[i];
    const double yc = o.y + pad + (double(i) + 0.5) * row_h, x0 = o.x + pad, x1 = x0 + swatch;
    const cv::Point2d mid(0.5 * (x0 + x1), yc);
    if (const auto* a = std::get_if<Line>(&item)) {
      draw_polyline(image, {{x0, yc}, {x1, yc}}, a->style.color, a->style.width_px * s,
                    a->style.dash, whole);
      draw_marker(image, mid, a->style.marker, a->style.marker_px * s, a->style.color,
                  a->style.marker_filled, a->style.width_px * s * 0.8);
    } else if (const auto* r = std::get_if<RefLine>(&item)) {
      draw_polyline(image, {{x0, yc}, {x1, yc}}, r->style.color, r->style.width_px * s,
                    r->style.dash, whole);
    } else if (const auto* b = std::get_if<Scatter>(&item)) {
      const Color c = !b->colors.empty()   ? b->colors.front()
                      : !b->values.empty() ? colormap(color_scale_.map, 0.5)
                                           : b->style.color;
      draw_marker(image, mid, b->style.marker, b->style.size_px * s, c, b->style.filled,
                  b->style.edge_px * s);
      if (b->style.edge && b->style.filled) {
        draw_marker(image, mid, b->style.marker, b->style.size_px * s, *b->style.edge, false,
                    b->style.edge_px * s);
      }
    } else {
      const FillStyle& f = std::holds_alternative<Band>(item)   ? std::get<Band>(item).style
                           : std::holds_alternative<Fill>(item) ? std::get<Fill>(item).style
                                                                : std::get<Box>(item).style;
      const double hh = 0.32 * row_h;
      std::vector<cv::Point2d> sw = {{x0, yc - hh}, {x1, yc - hh}, {x1, yc + hh}, {x0, yc + hh}};
      fill_polygon(image, sw, f.color, f.alpha, whole);
      if (f.edge) {
        sw.push_back(sw.front());
        draw_polyline(image, sw, *f.edge, f.edge_px * s, f.edge_dash, whole);
      }
    }
    draw_text(image, *label_of(item), {x1 + kGap * s, yc}, font, colors::kBlack, HAlign::Left,
              VAlign::Center);
  }
}

void Axes::draw_color_bar(cv::Mat& image, const AxesLayout& l, double s) const {
  if (!l.color_bar) return;
  const cv::Rect bar = *l.color_bar & cv::Rect(0, 0, image.cols, image.rows);
  if (bar.empty()) return;
  for (int r = 0; r < bar.height; ++r) {
    const Color c = colormap(color_scale_.map, 1.0 - (r + 0.5) / bar.height);
    cv::line(image, {bar.x, bar.y + r}, {bar.x + bar.width - 1, bar.y + r}, c.bgr());
  }
  cv::rectangle(image,
                {l.color_bar->x, l.color_bar->y, l.color_bar->width + 1, l.color_bar->height + 1},
                colors::kBlack.bgr(), thickness(s));
  const Ticks ticks = color_scale_.log ? log_ticks(l.vmin, l.vmax) : linear_ticks(l.vmin, l.vmax);
  const double right = l.color_bar->x + l.color_bar->width,
               bottom = l.color_bar->y + l.color_bar->height;
  for (std::size_t i = 0; i < ticks.values.size(); ++i) {
    const double y =
        bottom - normalize(color_scale_, l.vmin, l.vmax, ticks.values[i]) * l.color_bar->height;
    cv::line(image, {px(right), px(y)}, {px(right + kTickLen * s), px(y)}, colors::kBlack.bgr(),
             thickness(s));
    draw_text(image, ticks.labels[i], {right + (kTickLen + kGap) * s, y}, kTickFont * s,
              colors::kBlack, HAlign::Left, VAlign::Center);
  }
  const double label_x =
      right + (kTickLen + 2 * kGap) * s + widest(ticks.labels, kTickFont * s) + kGap * s;
  draw_text(image, color_bar_label_, {label_x, l.color_bar->y + 0.5 * l.color_bar->height},
            kLabelFont * s, colors::kBlack, HAlign::Left, VAlign::Center, true);
}

void Axes::render(cv::Mat& image, const AxesLayout& l, double s) const {
  const cv::Rect whole(0, 0, image.cols, image.rows);
  cv::rectangle(image, l.outer & whole, colors::kWhite.bgr(), cv::FILLED);
  const Color ink = colors::kBlack;
  const int line_w = thickness(s);
  const double bottom = l.plot.y + l.plot.height, left = l.plot.x;
  std::vector<double> xs, ys;
  for (double v : l.x_ticks.values) xs.push_back(l.x.to_px(v));
  for (double v : l.y_ticks.values) ys.push_back(l.y.to_px(v));
  if (grid_) {
    for (double x : xs)
      cv::line(image, {px(x), l.plot.y}, {px(x), px(bottom)}, kGridColor.bgr(), line_w);
    for (double y : ys)
      cv::line(image, {l.plot.x, px(y)}, {l.plot.x + l.plot.width, px(y)}, kGridColor.bgr(),
               line_w);
  }
  for (const Item& item : items_) draw_item(image, l, s, item);
  for (const Item& item : items_) {
    // Band texts go over everything drawn in data coordinates, outside the band (so that a
    // narrow band keeps both apart) and on a pale backing.
    const auto* band = std::get_if<Band>(&item);
    if (band == nullptr) continue;
    const double p0 = l.y.to_px(band->y0), p1 = l.y.to_px(band->y1);
    for (const auto& [p, text] : {std::pair{p0, &band->y0_text}, std::pair{p1, &band->y1_text}}) {
      if (text->empty() || !(p >= l.plot.y && p <= l.plot.y + l.plot.height)) continue;
      const bool below = p == std::max(p0, p1);
      const cv::Size2d size = text_size(*text, kBandFont * s);
      const double x1 = l.plot.x + l.plot.width - kPad * s, x0 = x1 - size.width;
      const double y0 = below ? p + kGap * s : p - kGap * s - size.height, m = 0.3 * kGap * s;
      fill_polygon(image,
                   {{x0 - m, y0 - m},
                    {x1 + m, y0 - m},
                    {x1 + m, y0 + size.height + m},
                    {x0 - m, y0 + size.height + m}},
                   colors::kWhite, 0.75, clip_rect(l.plot));
      draw_text(image, *text, {x1, y0}, kBandFont * s, band->style.edge.value_or(band->style.color),
                HAlign::Right, VAlign::Top);
    }
  }
  cv::rectangle(image, clip_rect(l.plot), ink.bgr(), line_w);

  const double tick_h = kTickFont * s, tick_len = kTickLen * s, gap = kGap * s;
  for (double x : l.x_ticks.minor) {
    const double p = l.x.to_px(x);
    cv::line(image, {px(p), px(bottom)}, {px(p), px(bottom + kMinorLen * s)}, ink.bgr(), line_w);
  }
  for (double y : l.y_ticks.minor) {
    const double p = l.y.to_px(y);
    cv::line(image, {px(left - kMinorLen * s), px(p)}, {px(left), px(p)}, ink.bgr(), line_w);
  }
  const int x_stride = label_stride(xs, widest(l.x_ticks.labels, tick_h), 2 * gap);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    cv::line(image, {px(xs[i]), px(bottom)}, {px(xs[i]), px(bottom + tick_len)}, ink.bgr(), line_w);
    if (i % std::size_t(x_stride) == 0) {
      draw_text(image, l.x_ticks.labels[i], {xs[i], bottom + tick_len + gap}, tick_h, ink,
                HAlign::Center, VAlign::Top);
    }
  }
  const int y_stride = label_stride(ys, tick_h, gap);
  for (std::size_t i = 0; i < ys.size(); ++i) {
    cv::line(image, {px(left - tick_len), px(ys[i])}, {px(left), px(ys[i])}, ink.bgr(), line_w);
    if (i % std::size_t(y_stride) == 0) {
      draw_text(image, l.y_ticks.labels[i], {left - tick_len - gap, ys[i]}, tick_h, ink,
                HAlign::Right, VAlign::Center);
    }
  }
  const double mid_x = l.plot.x + 0.5 * l.plot.width, mid_y = l.plot.y + 0.5 * l.plot.height;
  draw_text(image, x_label_, {mid_x, bottom + tick_len + 3 * gap + tick_h}, kLabelFont * s, ink,
            HAlign::Center, VAlign::Top);
  draw_text(image, y_label_, {l.outer.x + kPad * s, mid_y}, kLabelFont * s, ink, HAlign::Left,
            VAlign::Center, true);
  draw_text(image, title_, {mid_x, l.plot.y - 2 * gap}, kTitleFont * s, ink, HAlign::Center,
            VAlign::Baseline);
  draw_legend(image, l, s);
  draw_color_bar(image, l, s);
}

}  // namespace apfplan::render
