#include "core/render/canvas.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace apfplan::render {
namespace {

// OpenCV draws at 1/16 px with shift = 4.
constexpr int kShift = 4;
constexpr double kSub = 16.0;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Point sub(cv::Point2d p, cv::Point offset = {}) {
  return {static_cast<int>(std::lround((p.x - offset.x) * kSub)),
          static_cast<int>(std::lround((p.y - offset.y) * kSub))};
}

bool finite(cv::Point2d p) { return std::isfinite(p.x) && std::isfinite(p.y); }

int thickness_of(double width_px) { return std::max(1, static_cast<int>(std::lround(width_px))); }

double font_scale(double height_px) {
  static const double kBase = cv::getTextSize("0", kFont, 1.0, 1, nullptr).height;
  return height_px / kBase;
}

int font_thickness(double height_px) {
  return std::max(1, static_cast<int>(std::lround(height_px / 16.0)));
}

}  // namespace

// clang-format off
std::vector<double> dash_pattern(Dash dash, double width_px) {
  // Visible on/off lengths in line widths; round caps add a width to every dash, so the drawn
  // "on" is one width shorter and the "off" one width longer.
  std::vector<double> visible;
  switch (dash) {
    case Dash::Solid: return {};
    case Dash::Dashed: visible = {5.0, 2.5}; break;
    case Dash::Dotted: visible = {1.0, 2.8}; break;
    case Dash::DashDot: visible = {5.0, 2.2, 1.0, 2.2}; break;
    case Dash::LongDash: visible = {10.0, 3.0}; break;
    case Dash::DashDotDot: visible = {5.0, 2.2, 1.0, 2.2, 1.0, 2.2}; break;
  }
  // Anti-aliasing spreads a dash by about a pixel more.
  const double w = std::max(width_px, 1.5);
  const double cap = width_px > 1.5 ? thickness_of(width_px) + 1.0 : 1.0;
  for (std::size_t i = 0; i < visible.size(); ++i) {
    visible[i] = i % 2 == 0 ? std::max(visible[i] * w - cap, 0.05) : visible[i] * w + cap;
  }
  return visible;
}
// clang-format on

bool clip_segment(cv::Point2d p, cv::Point2d q, const cv::Rect2d& rect, double& t0, double& t1) {
  const double dx = q.x - p.x, dy = q.y - p.y;
  const double pk[4] = {-dx, dx, -dy, dy};
  const double qk[4] = {p.x - rect.x, rect.x + rect.width - p.x, p.y - rect.y,
                        rect.y + rect.height - p.y};
  t0 = 0.0;
  t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (pk[i] == 0.0) {
      if (qk[i] < 0.0) return false;
      continue;
    }
    const double t = qk[i] / pk[i];
    if (pk[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
  }
  return t0 <= t1;
}

std::vector<cv::Point2d> clip_polygon(const std::vector<cv::Point2d>& polygon,
                                      const cv::Rect2d& rect) {
  // One pass per rect edge: inside(p) says which side, cut(a, b) where a-b crosses it.
  std::vector<cv::Point2d> out = polygon;
  for (int edge = 0; edge < 4 && !out.empty(); ++edge) {
    const bool vertical = edge < 2;
    const double limit = edge == 0   ? rect.x
                         : edge == 1 ? rect.x + rect.width
                         : edge == 2 ? rect.y
                                     : rect.y + rect.height;
    const double sign = edge % 2 == 0 ? 1.0 : -1.0;
    const auto inside = [&](cv::Point2d p) { return sign * ((vertical ? p.x : p.y) - limit) >= 0; };
    const auto cut = [&](cv::Point2d a, cv::Point2d b) {
      const double t = vertical ? (limit - a.x) / (b.x - a.x) : (limit - a.y) / (b.y - a.y);
      return a + t * (b - a);
    };
    std::vector<cv::Point2d> in;
    in.swap(out);
    for (std::size_t i = 0; i < in.size(); ++i) {
      const cv::Point2d a = in[i], b = in[(i + 1) % in.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) out.push_back(cut(a, b));
    }
  }
  return out;
}

void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, Color color,
                   double width_px, Dash dash, const cv::Rect& clip) {
  const cv::Rect roi_rect = clip & cv::Rect(0, 0, image.cols, image.rows);
  if (roi_rect.empty() || points.size() < 2) return;
  cv::Mat roi = image(roi_rect);
  const cv::Point offset = roi_rect.tl();
  const double pad = width_px + 2.0;
  const cv::Rect2d bounds(roi_rect.x - pad, roi_rect.y - pad, roi_rect.width + 2 * pad,
                          roi_rect.height + 2 * pad);
  const std::vector<double> pattern = dash_pattern(dash, width_px);
  double period = 0.0;
  for (const double d : pattern) period += d;
  const int thickness = thickness_of(width_px);
  const auto stroke = [&](cv::Point2d a, cv::Point2d b) {
    cv::line(roi, sub(a, offset), sub(b, offset), color.bgr(), thickness, cv::LINE_AA, kShift);
  };
  double travelled = 0.0;  // path length so far, modulo the period
  for (std::size_t i = 1; i < points.size(); ++i) {
    const cv::Point2d p = points[i - 1], q = points[i];
    if (!finite(p) || !finite(q)) continue;
    const double length = std::hypot(q.x - p.x, q.y - p.y);
    double t0 = 0.0, t1 = 0.0;
    if (length > 0.0 && clip_segment(p, q, bounds, t0, t1)) {
      const cv::Point2d dir = (q - p) / length;
      if (pattern.empty()) {
        stroke(p + t0 * length * dir, p + t1 * length * dir);
      } else {
        for (double s = t0 * length; s < t1 * length;) {
          double phase = std::fmod(travelled + s, period), end = 0.0;
          std::size_t j = 0;
          while (j + 1 < pattern.size() && phase >= end + pattern[j]) end += pattern[j++];
          const double next = std::min(s + std::max(end + pattern[j] - phase, 1e-6), t1 * length);
          if (j % 2 == 0) stroke(p + s * dir, p + next * dir);
          s = next;
        }
      }
    }
    if (period > 0.0 && std::isfinite(length)) travelled = std::fmod(travelled + length, period);
  }
}

void draw_marker(cv::Mat& image, cv::Point2d c, Marker marker, double size_px, Color color,
                 bool filled, double edge_px) {
  if (!finite(c) || marker == Marker::None) return;
  const double r = size_px / 2.0;
  const int edge = thickness_of(edge_px);
  const auto shape = [&](std::vector<cv::Point2d> unit) {
    std::vector<cv::Point> pts;
    for (const auto& u : unit) pts.push_back(sub(c + r * u));
    if (filled) {
      cv::fillPoly(image, std::vector<std::vector<cv::Point>>{pts}, color.bgr(), cv::LINE_AA,
                   kShift);
    } else {
      cv::polylines(image, pts, true, color.bgr(), edge, cv::LINE_AA, kShift);
    }
  };
  // Sizes chosen so that the shapes cover about the same area as the circle.
  switch (marker) {
    case Marker::None:
      return;
    case Marker::Circle:
      cv::circle(image, sub(c), static_cast<int>(std::lround(r * kSub)), color.bgr(),
                 filled ? cv::FILLED : edge, cv::LINE_AA, kShift);
      return;
    case Marker::Square:
      shape({{-0.89, -0.89}, {0.89, -0.89}, {0.89, 0.89}, {-0.89, 0.89}});
      return;
    case Marker::Triangle:
      shape({{0.0, -1.3}, {1.15, 0.7}, {-1.15, 0.7}});
      return;
    case Marker::Diamond:
      shape({{0.0, -1.25}, {1.0, 0.0}, {0.0, 1.25}, {-1.0, 0.0}});
      return;
    case Marker::Cross:
    case Marker::Plus: {
      const double a = marker == Marker::Cross ? r * 0.85 : r * 1.1;
      const int t = std::max(edge, thickness_of(size_px / 5.0));
      const cv::Point2d d1 = marker == Marker::Cross ? cv::Point2d(a, a) : cv::Point2d(a, 0);
      const cv::Point2d d2 = marker == Marker::Cross ? cv::Point2d(a, -a) : cv::Point2d(0, a);
      cv::line(image, sub(c - d1), sub(c + d1), color.bgr(), t, cv::LINE_AA, kShift);
      cv::line(image, sub(c - d2), sub(c + d2), color.bgr(), t, cv::LINE_AA, kShift);
      return;
    }
  }
}

void fill_polygon(cv::Mat& image, const std::vector<cv::Point2d>& polygon, Color color,
                  double alpha, const cv::Rect& clip) {
  for (const auto& p : polygon) {
    if (!finite(p)) return;
  }
  const cv::Rect area = clip & cv::Rect(0, 0, image.cols, image.rows);
  const std::vector<cv::Point2d> cut = clip_polygon(polygon, cv::Rect2d(area));
  if (cut.size() < 3 || alpha <= 0.0) return;
  std::vector<cv::Point> pts;
  for (const auto& p : cut) pts.push_back(sub(p));
  std::vector<cv::Point2f> corners(cut.begin(), cut.end());
  const cv::Rect box = cv::boundingRect(corners) & area;
  if (box.empty()) return;
  cv::Mat target = image(box);
  cv::Mat overlay = alpha >= 1.0 ? target : target.clone();
  for (auto& p : pts) p -= sub(cv::Point2d(box.tl()));
  cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{pts}, color.bgr(), cv::LINE_AA, kShift);
  if (alpha < 1.0) cv::addWeighted(overlay, alpha, target, 1.0 - alpha, 0.0, target);
}

cv::Size2d text_size(const std::string& text, double height_px, bool vertical) {
  int baseline = 0;
  const cv::Size s =
      cv::getTextSize(text, kFont, font_scale(height_px), font_thickness(height_px), &baseline);
  return vertical ? cv::Size2d(s.height, s.width) : cv::Size2d(s.width, s.height);
}

void draw_text(cv::Mat& image, const std::string& text, cv::Point2d anchor, double height_px,
               Color color, HAlign h, VAlign v, bool vertical) {
  if (text.empty() || !finite(anchor)) return;
  const double scale = font_scale(height_px);
  const int thick = font_thickness(height_px);
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, thick, &baseline);
  const double box_w = vertical ? s.height : s.width, box_h = vertical ? s.width : s.height;
  const double left = anchor.x - (h == HAlign::Left     ? 0.0
                                  : h == HAlign::Center ? box_w / 2
                                                        : box_w);
  const double top = anchor.y - (v == VAlign::Top ? 0.0 : v == VAlign::Center ? box_h / 2 : box_h);
  if (!vertical) {
    const cv::Point origin(static_cast<int>(std::lround(left)),
                           static_cast<int>(std::lround(top + s.height)));
    cv::putText(image, text, origin, kFont, scale, color.bgr(), thick, cv::LINE_AA);
    return;
  }
  // Vertical: draw into a coverage mask, turn it a quarter counter-clockwise (reading bottom
  // to top) and blend the colour through it.
  const int pad = thick + 2;
  cv::Mat mask = cv::Mat::zeros(s.height + baseline + 2 * pad, s.width + 2 * pad, CV_8UC1);
  cv::putText(mask, text, {pad, pad + s.height}, kFont, scale, cv::Scalar(255), thick, cv::LINE_AA);
  cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x0 = static_cast<int>(std::lround(left)) - pad;
  const int y0 = static_cast<int>(std::lround(top)) - pad;
  const cv::Vec3d ink(color.b, color.g, color.r);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const int iy = y0 + y, ix = x0 + x;
      const double a = mask.at<std::uint8_t>(y, x) / 255.0;
      if (a <= 0.0 || iy < 0 || ix < 0 || iy >= image.rows || ix >= image.cols) continue;
      auto& px = image.at<cv::Vec3b>(iy, ix);
      for (int c = 0; c < 3; ++c) {
        px[c] = cv::saturate_cast<std::uint8_t>(px[c] * (1.0 - a) + ink[c] * a);
      }
    }
  }
}

}  // namespace apfplan::render
