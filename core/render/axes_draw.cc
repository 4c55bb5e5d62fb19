// Axes drawing: the frame, grid, ticks and labels, every item in data coordinates (one
// function per kind of item), the band texts and the colour bar. The legend: axes_legend.cc.

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/render/axes.h"
#include "core/render/axes_internal.h"

namespace apfplan::render {
namespace {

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

std::vector<cv::Point2d> points_px(const AxesLayout& l, const std::vector<double>& xs,
                                   const std::vector<double>& ys) {
  std::vector<cv::Point2d> pts(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) pts[i] = l.to_px(xs[i], ys[i]);
  return pts;
}

bool finite_px(cv::Point2d p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

void Axes::draw_item(cv::Mat& image, const AxesLayout& l, double s, const Item& item) const {
  std::visit([&](const auto& v) { draw(image, l, s, v); }, item);
}

Color Axes::value_color(const AxesLayout& l, double v) const {
  const double u = normalize(color_scale_, l.vmin, l.vmax, v);
  return std::isnan(u) ? color_scale_.no_value : colormap(color_scale_.map, u);
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const Line& line) const {
  const LineStyle& st = line.style;
  const std::vector<cv::Point2d> pts = points_px(l, line.xs, line.ys);
  draw_polyline(image, pts, st.color, st.width_px * s, st.dash, clip_rect(l.plot));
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
    if (!finite_px(pts[i - 1]) || !finite_px(pts[i])) continue;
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
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const Scatter& sc) const {
  const MarkerStyle& st = sc.style;
  for (std::size_t i = 0; i < sc.xs.size(); ++i) {
    Color c = st.color;
    if (!sc.colors.empty()) c = sc.colors[i];
    if (!sc.values.empty()) c = value_color(l, sc.values[i]);
    const cv::Point2d p = l.to_px(sc.xs[i], sc.ys[i]);
    marker_in_plot(image, l.plot, p, st.marker, st.size_px * s, c, st.filled, st.edge_px * s);
    if (st.edge && st.filled) {
      marker_in_plot(image, l.plot, p, st.marker, st.size_px * s, *st.edge, false,
                     st.edge_px * s);
    }
  }
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const Band& band) const {
  const cv::Rect clip = clip_rect(l.plot);
  const double p0 = l.y.to_px(band.y0), p1 = l.y.to_px(band.y1);
  if (!std::isfinite(p0) || !std::isfinite(p1)) return;
  const double xa = l.plot.x, xb = l.plot.x + l.plot.width;
  fill_polygon(image, {{xa, p0}, {xb, p0}, {xb, p1}, {xa, p1}}, band.style.color,
               band.style.alpha, clip);
  if (band.style.edge) {
    for (const double p : {p0, p1}) {
      draw_polyline(image, {{xa, p}, {xb, p}}, *band.style.edge, band.style.edge_px * s,
                    band.style.edge_dash, clip);
    }
  }
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const Fill& fill) const {
  const cv::Rect clip = clip_rect(l.plot);
  // One polygon per run of finite points: lower edge forwards, upper edge back.
  const std::vector<cv::Point2d> lo = points_px(l, fill.xs, fill.lo),
                                 hi = points_px(l, fill.xs, fill.hi);
  std::size_t start = 0;
  for (std::size_t i = 0; i <= lo.size(); ++i) {
    if (i < lo.size() && finite_px(lo[i]) && finite_px(hi[i])) continue;
    if (i - start >= 2) {
      std::vector<cv::Point2d> poly(lo.begin() + long(start), lo.begin() + long(i));
      poly.insert(poly.end(), hi.rbegin() + long(hi.size() - i),
                  hi.rbegin() + long(hi.size() - start));
      fill_polygon(image, poly, fill.style.color, fill.style.alpha, clip);
    }
    start = i + 1;
  }
  if (fill.style.edge) {
    for (const auto* edge : {&lo, &hi}) {
      draw_polyline(image, *edge, *fill.style.edge, fill.style.edge_px * s, fill.style.edge_dash,
                    clip);
    }
  }
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const Box& b) const {
  const cv::Rect clip = clip_rect(l.plot);
  std::vector<cv::Point2d> poly;
  for (const auto& c : axes_internal::outline_of(b)) poly.push_back(l.to_px(c.x, c.y));
  fill_polygon(image, poly, b.style.color, b.style.alpha, clip);
  if (b.style.edge) {
    poly.push_back(poly.front());
    draw_polyline(image, poly, *b.style.edge, b.style.edge_px * s, b.style.edge_dash, clip);
  }
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const RefLine& r) const {
  const double p = r.horizontal ? l.y.to_px(r.value) : l.x.to_px(r.value);
  const std::vector<cv::Point2d> pts =
      r.horizontal
          ? std::vector<cv::Point2d>{{double(l.plot.x), p}, {double(l.plot.x + l.plot.width), p}}
          : std::vector<cv::Point2d>{{p, double(l.plot.y)}, {p, double(l.plot.y + l.plot.height)}};
  draw_polyline(image, pts, r.style.color, r.style.width_px * s, r.style.dash, clip_rect(l.plot));
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double s, const Text& t) const {
  const cv::Point2d p = l.to_px(t.x, t.y);
  if (inside(l.plot, p))
    draw_text(image, t.text, p, t.style.height_px * s, t.style.color, t.style.h, t.style.v);
}

void Axes::draw(cv::Mat& image, const AxesLayout& l, double /*scale*/, const Grid2D& g) const {
  std::vector<Color> cell(g.values.size());
  for (std::size_t i = 0; i < cell.size(); ++i) cell[i] = value_color(l, g.values[i]);
  // Nearest cell per pixel centre, so that the map stays exact on log axes too.
  const auto index = [](double v, double from, double to, int n) {
    const double u = (v - from) / (to - from);
    return u >= 0.0 && u < 1.0 ? static_cast<int>(u * n) : -1;
  };
  const cv::Rect area = l.plot & cv::Rect(0, 0, image.cols, image.rows);
  std::vector<int> column(static_cast<std::size_t>(area.width));
  for (int c = 0; c < area.width; ++c) {
    column[std::size_t(c)] = index(l.x.to_data(area.x + c + 0.5), g.x0, g.x1, g.nx);
  }
  for (int py = 0; py < area.height; ++py) {
    const int iy = index(l.y.to_data(area.y + py + 0.5), g.y0, g.y1, g.ny);
    if (iy < 0) continue;
    auto* row = image.ptr<cv::Vec3b>(area.y + py) + area.x;
    for (int c = 0; c < area.width; ++c) {
      const int ix = column[std::size_t(c)];
      if (ix < 0) continue;
      const Color& k = cell[std::size_t(iy) * std::size_t(g.nx) + std::size_t(ix)];
      row[c] = cv::Vec3b(k.b, k.g, k.r);
    }
  }
}

void Axes::draw_color_bar(cv::Mat& image, const AxesLayout& l, double s) const {
  using namespace axes_internal;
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
  using namespace axes_internal;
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
