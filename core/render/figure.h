#pragma once

// A small headless plotting layer on OpenCV core/imgproc/imgcodecs: Figure -> Axes -> lines,
// markers, bands, boxes, heat maps, colour bars, legends; one deterministic PNG per figure.
//
// Why it is written here rather than taken from a library: no Debian-packaged C++ plotting
// library works headless with only OpenCV core/imgproc/imgcodecs. matplot++ is not in
// Debian 12 and wants gnuplot at run time; OpenCV's plot module lives in opencv_contrib, which
// is not installed. A few hundred lines on imgproc give exactly the figures the paper needs,
// pixel-identical output from run to run, and no extra dependency.
//
// Conventions: text is ASCII (Hershey fonts; write "m/s^2", "deg"); sizes are pixels at
// scale 1 and the figure's scale multiplies all of them (fonts, lines, markers, margins);
// colours come from the Okabe-Ito palette and the default cycle varies dash and marker too,
// so figures survive greyscale printing.
//
//   Figure fig({.title = "Lateral gap"});
//   Axes& ax = fig.add_subplot(1, 1, 0, 0);
//   ax.x_label("t [s]").y_label("lateral gap [m]");
//   ax.band(0.87, 1.25, {.color = colors::kBluishGreen}, "safe band", "0.87 m", "1.25 m");
//   ax.plot(t, gap_apf, "improved APF");
//   Status written = fig.save_png("results/figures/gap.png");

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/render/axes.h"

namespace apfplan::render {

struct FigureOptions {
  int width_px = 1600;
  int height_px = 900;
  double scale = 1.0;  ///< DPI-like factor on fonts, line widths, markers and margins
  std::string title{};
};

/// A rectangle in fractions [0, 1] of its container, origin at the top left.
struct FracRect {
  double x = 0.0, y = 0.0, w = 1.0, h = 1.0;
};

/// One PNG: a title and axes, drawn in the order they were added (later ones on top).
class Figure {
 public:
  explicit Figure(FigureOptions options = {});

  /// Axes in cell (row, col) of a rows x cols grid below the title, spanning row_span x
  /// col_span cells.
  Axes& add_subplot(int rows, int cols, int row, int col, int row_span = 1, int col_span = 1);
  /// Axes at a fractional rectangle of the whole figure (labels included).
  Axes& add_axes(FracRect rect);
  /// Axes at a fractional rectangle of parent's plot area (an inset or zoom panel; labels
  /// included). parent must belong to this figure and be added before.
  Axes& add_inset(const Axes& parent, FracRect rect);

  /// Layouts of all axes, in the order added.
  std::vector<AxesLayout> layout() const;
  /// The figure as an 8-bit BGR image of width_px x height_px.
  cv::Mat render() const;
  /// Ok, or the first invalid input recorded by any axes or the options.
  Status status() const;
  /// PNG-encodes render() and writes it whole or not at all (temporary file + rename).
  Status save_png(const std::filesystem::path& path) const;

  const FigureOptions& options() const { return options_; }

 private:
  struct Placed {
    std::unique_ptr<Axes> axes;
    FracRect rect;
    int parent = -1;  ///< axes whose plot area rect is relative to; -1 figure, -2 grid area
  };
  cv::Rect content() const;
  FigureOptions options_;
  std::vector<Placed> axes_;
  std::string error_;
};

}  // namespace apfplan::render
