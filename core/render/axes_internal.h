#pragma once

// What the parts of Axes share: its sizes and small pixel helpers. axes.cc builds an Axes and
// lays it out, axes_draw.cc draws it, axes_legend.cc draws its legend. Internal to
// core/render, in render::axes_internal, apart from the file-local names of the other files
// of one unity build (the asan preset).

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/render/axes.h"
#include "core/render/canvas.h"

namespace apfplan::render::axes_internal {

// Sizes [px at scale 1]. Tick labels 19 px tall stay readable at 100 % in a 1600 x 900 figure.
inline constexpr double kTickFont = 19.0, kLabelFont = 21.0, kTitleFont = 23.0,
                        kLegendFont = 18.0;
inline constexpr double kBandFont = 17.0;
inline constexpr double kTickLen = 7.0, kMinorLen = 4.0, kGap = 6.0, kPad = 14.0;
inline constexpr double kBarGap = 18.0, kBarWidth = 22.0;
inline constexpr Color kGridColor{228, 228, 228};
inline constexpr Color kLegendEdge{170, 170, 170};

inline int px(double v) { return static_cast<int>(std::lround(v)); }
inline int thickness(double width_px) { return std::max(1, px(width_px)); }

inline double widest(const std::vector<std::string>& labels, double height_px) {
  double w = 0.0;
  for (const auto& label : labels) w = std::max(w, text_size(label, height_px).width);
  return w;
}

inline std::array<cv::Point2d, 4> corners(const OrientedBox& b) {
  const cv::Point2d u(std::cos(b.heading_rad), std::sin(b.heading_rad));
  const cv::Point2d n(-u.y, u.x);
  const cv::Point2d c(b.cx, b.cy), a = 0.5 * b.length * u, w = 0.5 * b.width * n;
  return {c + a + w, c - a + w, c - a - w, c + a - w};
}

/// The outline of a box item: its polygon, or the box's four corners.
template <class B>
std::vector<cv::Point2d> outline_of(const B& b) {
  if (!b.polygon.empty()) return b.polygon;
  const auto c = corners(b.box);
  return {c.begin(), c.end()};
}

}  // namespace apfplan::render::axes_internal
