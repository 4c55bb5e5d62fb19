#pragma once

// Pixel-space drawing on a BGR cv::Mat: clipped, anti-aliased, sub-pixel lines with dash
// patterns, markers, translucent polygons and aligned (also vertical) text. Axes maps data to
// pixels and draws through these; they know nothing of data units.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/render/color.h"

namespace apfplan::render {

/// Line patterns that stay apart in greyscale print.
enum class Dash { Solid, Dashed, Dotted, DashDot, LongDash, DashDotDot };

enum class Marker { None, Circle, Square, Triangle, Diamond, Cross, Plus };

/// Alternating on/off lengths [px] of a pattern for a line of width_px (patterns grow with the
/// line width so that dots stay round); empty for Solid.
std::vector<double> dash_pattern(Dash dash, double width_px);

/// Liang-Barsky: the part t in [t0, t1] of p + t (q - p) inside rect; false if none.
bool clip_segment(cv::Point2d p, cv::Point2d q, const cv::Rect2d& rect, double& t0, double& t1);

/// Sutherland-Hodgman: polygon cut to rect (convex clip region).
std::vector<cv::Point2d> clip_polygon(const std::vector<cv::Point2d>& polygon,
                                      const cv::Rect2d& rect);

/// A polyline clipped to `clip` [px]; a non-finite point ends one piece and starts the next.
/// The dash phase runs on along the whole path, also across parts outside the clip.
void draw_polyline(cv::Mat& image, const std::vector<cv::Point2d>& points, Color color,
                   double width_px, Dash dash, const cv::Rect& clip);

/// One marker centred at c, size_px across; hollow markers have an edge of edge_px.
void draw_marker(cv::Mat& image, cv::Point2d c, Marker marker, double size_px, Color color,
                 bool filled, double edge_px);

/// A polygon filled with colour at opacity alpha in [0, 1], clipped to `clip`.
void fill_polygon(cv::Mat& image, const std::vector<cv::Point2d>& polygon, Color color,
                  double alpha, const cv::Rect& clip);

enum class HAlign { Left, Center, Right };
enum class VAlign { Top, Center, Baseline };

/// Width and height [px] of ASCII text whose digits and capitals are height_px tall (Hershey
/// simplex; descenders not counted). Vertical text swaps the two.
cv::Size2d text_size(const std::string& text, double height_px, bool vertical = false);

/// Text placed by its box relative to anchor; vertical text reads bottom to top (y-axis
/// titles) and is aligned by its rotated box.
void draw_text(cv::Mat& image, const std::string& text, cv::Point2d anchor, double height_px,
               Color color, HAlign h, VAlign v, bool vertical = false);

}  // namespace apfplan::render
