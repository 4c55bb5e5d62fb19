// The legend of an Axes: its entries (the items with a label, in the order added), its size,
// where it goes and how each entry's swatch is drawn.

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/render/axes.h"
#include "core/render/axes_internal.h"

namespace apfplan::render {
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

// Sizes of the legend box [px] at figure scale s.
struct LegendSizes {
  double font, row_h, pad, swatch;
};

LegendSizes legend_sizes(double s) {
  const double font = axes_internal::kLegendFont * s;
  return {font, 1.75 * font, axes_internal::kPad * s, 48.0 * s};
}

}  // namespace

std::vector<const Axes::Item*> Axes::legend_entries() const {
  std::vector<const Item*> entries;
  for (const Item& item : items_) {
    const std::string* label = legend_label(item);
    if (label != nullptr && !label->empty()) entries.push_back(&item);
  }
  return entries;
}

cv::Size2d Axes::legend_size(double s) const {
  const std::vector<const Item*> entries = legend_entries();
  if (entries.empty()) return {0.0, 0.0};
  const LegendSizes z = legend_sizes(s);
  double text_w = 0.0;
  for (const Item* item : entries) {
    text_w = std::max(text_w, text_size(*legend_label(*item), z.font).width);
  }
  return {2 * z.pad + z.swatch + axes_internal::kGap * s + text_w,
          2 * z.pad + z.row_h * double(entries.size())};
}

std::size_t Axes::least_covered(const AxesLayout& l, double s,
                                const std::array<cv::Point2d, 4>& corner, cv::Size2d size) const {
  const double w = size.width, h = size.height;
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
      for (const auto& c : axes_internal::outline_of(*e)) count(l.to_px(c.x, c.y));
  }
  return static_cast<std::size_t>(std::min_element(cover.begin(), cover.end()) - cover.begin());
}

cv::Point2d Axes::legend_origin(const AxesLayout& l, double s, cv::Size2d size) const {
  const double w = size.width, h = size.height;
  if (legend_ == LegendLoc::OutsideRight) {
    // layout() reserved w + pad at the right of the cell (beyond any colour bar).
    return {l.outer.x + l.outer.width - axes_internal::kPad * s - w, double(l.plot.y)};
  }
  const double inset = axes_internal::kPad * s;
  // A legend larger than the plot keeps to its upper left corner.
  const double left = l.plot.x + inset, right = std::max(left, l.plot.x + l.plot.width - inset - w);
  const double top = l.plot.y + inset, bottom = std::max(top, l.plot.y + l.plot.height - inset - h);
  const std::array<cv::Point2d, 4> corner = {
      cv::Point2d{right, top}, {left, top}, {left, bottom}, {right, bottom}};
  const std::size_t pick =
      legend_ == LegendLoc::Best
          ? least_covered(l, s, corner, size)
          : static_cast<std::size_t>(legend_) - static_cast<std::size_t>(LegendLoc::UpperRight);
  return corner[pick];
}

void Axes::draw_legend_swatch(cv::Mat& image, const Item& item, double x0, double x1, double yc,
                              double s) const {
  const cv::Rect whole(0, 0, image.cols, image.rows);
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
    const double hh = 0.32 * legend_sizes(s).row_h;
    std::vector<cv::Point2d> sw = {{x0, yc - hh}, {x1, yc - hh}, {x1, yc + hh}, {x0, yc + hh}};
    fill_polygon(image, sw, f.color, f.alpha, whole);
    if (f.edge) {
      sw.push_back(sw.front());
      draw_polyline(image, sw, *f.edge, f.edge_px * s, f.edge_dash, whole);
    }
  }
}

void Axes::draw_legend(cv::Mat& image, const AxesLayout& l, double s) const {
  using namespace axes_internal;
  const std::vector<const Item*> entries = legend_entries();
  if (entries.empty() || legend_ == LegendLoc::Hidden) return;
  const LegendSizes z = legend_sizes(s);
  const cv::Size2d size = legend_size(s);
  const double w = size.width, h = size.height;
  const cv::Point2d o = legend_origin(l, s, size);
  const cv::Rect whole(0, 0, image.cols, image.rows);
  fill_polygon(image, {o, o + cv::Point2d(w, 0), o + cv::Point2d(w, h), o + cv::Point2d(0, h)},
               colors::kWhite, 0.88, whole);
  cv::rectangle(image, cv::Rect(px(o.x), px(o.y), px(w), px(h)), kLegendEdge.bgr(), thickness(s));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Item& item = *entries[i];
    const double yc = o.y + z.pad + (double(i) + 0.5) * z.row_h, x0 = o.x + z.pad,
                 x1 = x0 + z.swatch;
    draw_legend_swatch(image, item, x0, x1, yc, s);
    draw_text(image, *legend_label(item), {x1 + kGap * s, yc}, z.font, colors::kBlack,
              HAlign::Left, VAlign::Center);
  }
}

}  // namespace apfplan::render
