#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/common/result.h"
#include "core/render/canvas.h"
#include "core/render/color.h"
#include "core/render/ticks.h"

namespace apfplan::render {

enum class Scale { Linear, Log };
/// OutsideRight: right of the plot (and of its colour bar), top-aligned with it; the plot
/// narrows to make room.
enum class LegendLoc { Best, UpperRight, UpperLeft, LowerLeft, LowerRight, Hidden, OutsideRight };

// All sizes below are pixels at figure scale 1; the figure multiplies them by its scale.

struct LineStyle {
  Color color = colors::kBlue;
  double width_px = 2.5;
  Dash dash = Dash::Solid;
  Marker marker = Marker::None;
  double marker_px = 11.0;
  bool marker_filled = true;
  /// Distance between markers along the drawn line (0: a marker on every point), so that
  /// dense time series still show their marker in greyscale print.
  double marker_every_px = 0.0;
};

struct MarkerStyle {
  Marker marker = Marker::Circle;
  double size_px = 9.0;
  Color color = colors::kBlue;
  bool filled = true;
  double edge_px = 1.5;         ///< outline of hollow markers and of `edge`
  std::optional<Color> edge{};  ///< outline of filled markers (over a heat map)
};

struct FillStyle {
  Color color = colors::kBlue;
  double alpha = 0.25;          ///< opacity of the fill, 0 for outline only
  std::optional<Color> edge{};  ///< outline colour, none for no outline
  double edge_px = 1.5;
  Dash edge_dash = Dash::Solid;
};

struct TextStyle {
  Color color = colors::kBlack;
  double height_px = 17.0;
  HAlign h = HAlign::Left;
  VAlign v = VAlign::Baseline;
};

/// Entry i of the default cycle: palette colour i, with dash and marker also changing so that
/// any two of the first eight differ in greyscale (markers every 120 px).
LineStyle cycle_style(std::size_t i);

/// A rectangle in data units turned by heading about its centre, length along the heading
/// (a vehicle footprint).
struct OrientedBox {
  double cx = 0.0, cy = 0.0, length = 0.0, width = 0.0, heading_rad = 0.0;
};

/// nx x ny cells over [x0, x1] x [y0, y1]; the cell (ix, iy) has values[iy * nx + ix] and
/// iy = 0 lies at y0. NaN/inf cells are drawn in the colour scale's no-value colour.
struct Grid2D {
  int nx = 0, ny = 0;
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
  std::vector<double> values{};
};

/// Data <-> pixel along one axis: lo maps to px_lo and hi to px_hi (for y, px_lo is the
/// bottom of the plot); a log axis maps log10 of the value.
struct AxisMap {
  double lo = 0.0, hi = 1.0;
  double px_lo = 0.0, px_hi = 1.0;
  Scale scale = Scale::Linear;
  /// NaN for a value that has no place (non-finite; <= 0 on a log axis).
  double to_px(double v) const;
  double to_data(double px) const;
};

/// Where an Axes is drawn in the image, resolved from the data and the cell size.
struct AxesLayout {
  cv::Rect outer;                     ///< the cell, labels included
  cv::Rect plot;                      ///< the framed plot area
  std::optional<cv::Rect> color_bar;  ///< the colour strip, when there is one
  AxisMap x, y;
  Ticks x_ticks, y_ticks;
  double vmin = 0.0, vmax = 1.0;  ///< resolved colour-scale limits
  cv::Point2d to_px(double xv, double yv) const { return {x.to_px(xv), y.to_px(yv)}; }
};

/// One plot panel: limits, ticks, axis titles, grid, legend, optional colour bar, and the
/// things drawn in data coordinates (clipped to the plot area, in the order added; NaN/inf
/// points break lines). Adders return *this for chaining. Invalid input (mismatched lengths,
/// a bad grid, log limits <= 0) is recorded and reported by status() and Figure::save_png.
class Axes {
 public:
  Axes& title(std::string text);
  Axes& x_label(std::string text);  ///< with units: "t [s]"
  Axes& y_label(std::string text);
  Axes& x_limits(double lo, double hi);  ///< lo > hi reverses the axis
  Axes& y_limits(double lo, double hi);
  Axes& x_scale(Scale scale);
  Axes& y_scale(Scale scale);
  /// Same pixels per unit on both axes (metres in XY plots); the wider range is kept and the
  /// other widened about its centre. Linear axes only.
  Axes& equal_aspect(bool on = true);
  Axes& grid(bool on);
  Axes& legend(LegendLoc loc);
  /// Fraction of the data range added on each side of auto limits (default 0.04).
  Axes& margin(double fraction);

  /// A line in the next default cycle style.
  Axes& plot(std::vector<double> xs, std::vector<double> ys, std::string label = "");
  Axes& plot(std::vector<double> xs, std::vector<double> ys, std::string label, LineStyle style);
  Axes& scatter(std::vector<double> xs, std::vector<double> ys, MarkerStyle style,
                std::string label = "");
  /// Scatter with a colour per point.
  Axes& scatter(std::vector<double> xs, std::vector<double> ys, std::vector<Color> point_colors,
                MarkerStyle style, std::string label = "");
  /// Scatter coloured by value through the axes' colour scale (shared with heat maps).
  Axes& scatter_values(std::vector<double> xs, std::vector<double> ys, std::vector<double> values,
                       MarkerStyle style, std::string label = "");
  /// A horizontal band y0..y1 across the plot, with optional texts at its lower and upper
  /// edge ("0.87 m"), drawn outside the band at the right.
  Axes& band(double y0, double y1, FillStyle style, std::string label = "",
             std::string y0_text = "", std::string y1_text = "");
  /// The region between y_lo(x) and y_hi(x).
  Axes& fill_between(std::vector<double> xs, std::vector<double> y_lo, std::vector<double> y_hi,
                     FillStyle style, std::string label = "");
  Axes& box(const OrientedBox& box, FillStyle style, std::string label = "");
  /// A closed polygon in data units (at least 3 points), filled and outlined like a box.
  Axes& polygon(std::vector<double> xs, std::vector<double> ys, FillStyle style,
                std::string label = "");
  Axes& hline(double y, LineStyle style, std::string label = "");
  Axes& vline(double x, LineStyle style, std::string label = "");
  Axes& text(double x, double y, std::string text, TextStyle style = {});
  Axes& heat_map(Grid2D grid);
  Axes& color_scale(ColorScale scale);
  /// A colour bar right of the plot for the colour scale, with its own ticks and title.
  Axes& color_bar(std::string label);

  /// Ok, or the first invalid input.
  Status status() const;
  /// Resolves limits, ticks and margins for the cell `outer` at the given figure scale.
  AxesLayout layout(const cv::Rect& outer, double scale) const;
  void render(cv::Mat& image, const AxesLayout& layout, double scale) const;

 private:
  struct Line {
    std::vector<double> xs, ys;
    LineStyle style;
    std::string label;
  };
  struct Scatter {
    std::vector<double> xs, ys, values;
    std::vector<Color> colors;
    MarkerStyle style;
    std::string label;
  };
  struct Band {
    double y0, y1;
    FillStyle style;
    std::string label, y0_text, y1_text;
  };
  struct Fill {
    std::vector<double> xs, lo, hi;
    FillStyle style;
    std::string label;
  };
  struct Box {
    OrientedBox box;
    FillStyle style;
    std::string label;
    std::vector<cv::Point2d> polygon;  ///< drawn instead of the box when not empty
  };
  struct RefLine {
    bool horizontal;
    double value;
    LineStyle style;
    std::string label;
  };
  struct Text {
    double x, y;
    std::string text;
    TextStyle style;
  };
  using Item = std::variant<Line, Scatter, Band, Fill, Box, RefLine, Text, Grid2D>;
  struct Extent {
    double lo, hi;
  };

  void fail(std::string message);
  std::optional<Extent> data_extent(bool x_axis, bool tight) const;
  AxisMap resolve_axis(bool x_axis) const;
  std::pair<double, double> value_range() const;
  // Drawing (axes_draw.cc): draw_item calls the draw of the item's kind.
  void draw_item(cv::Mat& image, const AxesLayout& l, double scale, const Item& item) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Line& line) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Scatter& scatter) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Band& band) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Fill& fill) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Box& box) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const RefLine& line) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Text& text) const;
  void draw(cv::Mat& image, const AxesLayout& l, double scale, const Grid2D& grid) const;
  /// v's colour on the colour scale, its no-value colour where v has none.
  Color value_color(const AxesLayout& l, double v) const;
  void draw_color_bar(cv::Mat& image, const AxesLayout& l, double scale) const;

  // The legend (axes_legend.cc).
  /// The items with a label, in the order added.
  std::vector<const Item*> legend_entries() const;
  /// Width and height [px] of the legend box, 0 x 0 when it has no entry.
  cv::Size2d legend_size(double scale) const;
  /// Top left corner of the legend box for legend_ (not Hidden).
  cv::Point2d legend_origin(const AxesLayout& l, double scale, cv::Size2d size) const;
  /// Which of the four corners in the plot covers the fewest drawn points (LegendLoc::Best).
  std::size_t least_covered(const AxesLayout& l, double scale,
                            const std::array<cv::Point2d, 4>& corner, cv::Size2d size) const;
  /// An entry's line, marker or fill swatch from x0 to x1 at height yc [px].
  void draw_legend_swatch(cv::Mat& image, const Item& item, double x0, double x1, double yc,
                          double scale) const;
  void draw_legend(cv::Mat& image, const AxesLayout& l, double scale) const;

  std::string title_, x_label_, y_label_, color_bar_label_;
  std::optional<Extent> x_limits_, y_limits_;
  Scale x_scale_ = Scale::Linear, y_scale_ = Scale::Linear;
  bool equal_aspect_ = false, grid_ = true, color_bar_ = false;
  LegendLoc legend_ = LegendLoc::Best;
  double margin_ = 0.04;
  ColorScale color_scale_;
  std::vector<Item> items_;
  std::size_t next_style_ = 0;
  std::string error_;
};

}  // namespace apfplan::render
