// Rendered output: PNG size and content, the colour bar's ends, heat-map cells, degenerate
// series, clipping, and that the dash patterns stay apart in greyscale. The demo figures are
// written to $TMPDIR/apfplan_render_demo for a look by eye.
#include "core/render/figure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/render/image_stats.h"

namespace apfplan::render {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::nan("");

std::filesystem::path demo_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "apfplan_render_demo";
  std::filesystem::create_directories(dir);
  return dir;
}

double colour_distance(const cv::Vec3b& bgr, Color c) {
  return std::max({std::abs(bgr[0] - c.b), std::abs(bgr[1] - c.g), std::abs(bgr[2] - c.r)});
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[std::size_t(i)] = a + (b - a) * i / (n - 1);
  return v;
}

void expect_not_blank(const cv::Mat& image) {
  const ImageStats stats = image_stats(image);
  EXPECT_GT(stats.distinct_colors, 100u);
  EXPECT_LT(stats.top_color_share, 0.98);
}

TEST(ImageStats, CountsColoursOfAKnownImage) {
  cv::Mat image(10, 20, CV_8UC3, cv::Scalar(255, 255, 255));
  image(cv::Rect(0, 0, 5, 10)).setTo(cv::Scalar(0, 0, 0));
  image.at<cv::Vec3b>(9, 19) = cv::Vec3b(1, 2, 3);
  const ImageStats s = image_stats(image);
  EXPECT_EQ(s.width, 20);
  EXPECT_EQ(s.height, 10);
  EXPECT_EQ(s.distinct_colors, 3u);
  EXPECT_DOUBLE_EQ(s.top_color_share, 149.0 / 200.0);
  EXPECT_EQ(image_stats(cv::Mat()).distinct_colors, 0u);
}

TEST(Text, TickLabelsAreReadableAtScaleOne) {
  EXPECT_GE(text_size("0123456789", 19.0).height, 18.0);
  EXPECT_NEAR(text_size("0", 38.0).height, 2 * text_size("0", 19.0).height, 2.0);
  const cv::Size2d v = text_size("lateral gap [m]", 21.0, true);
  EXPECT_GT(v.height, v.width);
}

TEST(Figure, SavedPngHasTheConfiguredSizeAndContent) {
  for (const auto& [w, h, scale] :
       {std::tuple{1600, 900, 1.0}, std::tuple{800, 450, 0.5}, std::tuple{2400, 1350, 1.5}}) {
    Figure fig({.width_px = w, .height_px = h, .scale = scale, .title = "Heading"});
    Axes& ax = fig.add_subplot(1, 1, 0, 0);
    const auto t = linspace(0.0, 10.0, 200);
    std::vector<double> y;
    for (double v : t) y.push_back(std::sin(v));
    ax.plot(t, y, "sin").x_label("t [s]").y_label("heading [deg]");
    const auto path = demo_dir() / ("size_" + std::to_string(w) + ".png");
    std::filesystem::remove(path);
    ASSERT_TRUE(fig.save_png(path).ok());
    const cv::Mat read = cv::imread(path.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(read.empty());
    EXPECT_EQ(read.cols, w);
    EXPECT_EQ(read.rows, h);
    expect_not_blank(read);
  }
}

TEST(Figure, SaveReportsInvalidInputAndBadPaths) {
  Figure fig;
  fig.add_subplot(1, 1, 0, 0).plot({1.0, 2.0, 3.0}, {1.0, 2.0}, "short");
  const auto path = demo_dir() / "invalid.png";
  std::filesystem::remove(path);
  const Status s = fig.save_png(path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("short"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
  Figure ok;
  ok.add_subplot(1, 1, 0, 0).plot({1.0, 2.0}, {1.0, 2.0});
  EXPECT_FALSE(ok.save_png("/proc/definitely/not/writable.png").ok());
  Figure tiny({.width_px = 4, .height_px = 4});
  EXPECT_FALSE(tiny.status().ok());
}

TEST(Figure, DegenerateSeriesRenderWithoutError) {
  Figure fig({.width_px = 1200, .height_px = 800});
  Axes& empty = fig.add_subplot(2, 3, 0, 0);
  empty.plot({}, {}, "empty").scatter({}, {}, MarkerStyle{}, "none");
  Axes& constant = fig.add_subplot(2, 3, 0, 1);
  constant.plot({0.0, 1.0, 2.0}, {4.0, 4.0, 4.0}, "constant");
  Axes& broken = fig.add_subplot(2, 3, 0, 2);
  broken.plot({0.0, 1.0, 2.0, 3.0, 4.0, 5.0}, {0.0, 1.0, kNan, 2.0, kInf, 1.0}, "nan and inf");
  broken.fill_between({0.0, 1.0, 2.0, 3.0}, {0.0, kNan, 0.0, 0.0}, {1.0, 1.0, 1.0, -kInf},
                      FillStyle{});
  Axes& single = fig.add_subplot(2, 3, 1, 0);
  single.plot({1.0}, {1.0}, "single").scatter({1.0}, {1.0}, MarkerStyle{});
  Axes& log = fig.add_subplot(2, 3, 1, 1);
  log.y_scale(Scale::Log).plot({0.0, 1.0, 2.0, 3.0}, {-1.0, 0.0, 10.0, 1000.0}, "log with <= 0");
  Axes& all_nan = fig.add_subplot(2, 3, 1, 2);
  all_nan.heat_map({2, 2, 0.0, 1.0, 0.0, 1.0, {kNan, kNan, kInf, -kInf}}).color_bar("U [-]");
  all_nan.plot({kNan, kNan}, {kInf, 1.0}, "no finite point");
  EXPECT_TRUE(fig.status().ok()) << fig.status().error().message;
  const cv::Mat image = fig.render();
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 800);
  EXPECT_TRUE(fig.save_png(demo_dir() / "degenerate.png").ok());
}

TEST(Figure, DrawingIsClippedToThePlotArea) {
  Figure fig({.width_px = 800, .height_px = 600});
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_limits(0.0, 1.0).y_limits(0.0, 1.0).legend(LegendLoc::Hidden);
  ax.plot({-1e12, 0.5, 1e12}, {-1e12, 0.5, -1e12}, "huge",
          {.width_px = 8.0, .marker = Marker::Square});
  ax.box({1.0, 0.5, 0.6, 0.6, 0.3}, {.color = colors::kVermillion, .alpha = 1.0});
  ax.band(-5.0, 0.2, {.alpha = 0.5});
  ax.scatter({1.0, 0.999}, {0.25, 0.75}, {.size_px = 40.0});
  const AxesLayout l = fig.layout().front();
  const cv::Mat image = fig.render();
  // Right of the plot (above the last x tick label) nothing may have been drawn.
  const cv::Rect right(l.plot.x + l.plot.width + 3, l.plot.y,
                       l.outer.x + l.outer.width - (l.plot.x + l.plot.width + 3),
                       l.plot.height / 2);
  ASSERT_GT(right.width, 5);
  const ImageStats outside = image_stats(image(right));
  EXPECT_EQ(outside.distinct_colors, 1u);
  EXPECT_EQ(image.at<cv::Vec3b>(right.y + 5, right.x + 5), cv::Vec3b(255, 255, 255));
}

TEST(Figure, ColourBarEndsShowTheMapEnds) {
  for (const bool log : {false, true}) {
    Figure fig({.width_px = 1000, .height_px = 700});
    Axes& ax = fig.add_subplot(1, 1, 0, 0);
    const int n = 50;
    std::vector<double> values;
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix)
        values.push_back(log ? std::pow(10.0, 3.0 * ix / (n - 1)) : ix);
    }
    values[std::size_t(n * n - 1)] = kNan;  // the top right cell
    ax.heat_map({n, n, 0.0, 1.0, 0.0, 1.0, values})
        .color_scale({.log = log})
        .color_bar("U_APF [-]");
    const AxesLayout l = fig.layout().front();
    ASSERT_TRUE(l.color_bar.has_value());
    EXPECT_DOUBLE_EQ(l.vmin, log ? 1.0 : 0.0);
    EXPECT_DOUBLE_EQ(l.vmax, log ? 1000.0 : n - 1.0);
    const cv::Mat image = fig.render();
    const cv::Rect bar = *l.color_bar;
    const int cx = bar.x + bar.width / 2;
    // viridis runs from #440154 to #fde725 (matplotlib's published end points).
    EXPECT_LE(colour_distance(image.at<cv::Vec3b>(bar.y + bar.height - 2, cx), {68, 1, 84}), 4.0);
    EXPECT_LE(colour_distance(image.at<cv::Vec3b>(bar.y + 2, cx), {253, 231, 37}), 4.0);
    EXPECT_LE(colour_distance(image.at<cv::Vec3b>(bar.y + bar.height / 2, cx),
                              colormap(ColorMap::Viridis, 0.5)),
              4.0);
    // The heat map: the left column has the minimum, the right column the maximum, and the
    // NaN cell the no-value colour.
    const cv::Point2d lo = l.to_px(0.5 / n, 0.5), hi = l.to_px(1.0 - 0.5 / n, 0.5);
    const cv::Point2d nan = l.to_px(1.0 - 0.5 / n, 1.0 - 0.5 / n);
    EXPECT_LE(colour_distance(image.at<cv::Vec3b>(int(lo.y), int(lo.x)), {68, 1, 84}), 4.0);
    EXPECT_LE(colour_distance(image.at<cv::Vec3b>(int(hi.y), int(hi.x)), {253, 231, 37}), 4.0);
    EXPECT_LE(colour_distance(image.at<cv::Vec3b>(int(nan.y), int(nan.x)), ColorScale{}.no_value),
              0.0);
  }
}

TEST(Canvas, DashStylesDifferInGreyscale) {
  // One horizontal line per style, seen in greyscale along its centre row: the ink coverage
  // (0 white .. 1 full ink, so anti-aliased edges count in part), the number of inked runs,
  // and the share of short runs (dots).
  const std::vector<Dash> dashes = {Dash::Solid,   Dash::Dashed,   Dash::Dotted,
                                    Dash::DashDot, Dash::LongDash, Dash::DashDotDot};
  struct Look {
    double coverage;
    int runs;
    double dots;
  };
  std::vector<Look> looks;
  const double ink = 0.299 * 213 + 0.587 * 94 + 0.114 * 0;  // vermillion in grey
  for (const Dash dash : dashes) {
    cv::Mat image(40, 640, CV_8UC3, cv::Scalar(255, 255, 255));
    draw_polyline(image, {{20.0, 20.0}, {620.0, 20.0}}, colors::kVermillion, 2.5, dash,
                  cv::Rect(0, 0, 640, 40));
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    double coverage = 0.0;
    std::vector<int> runs;
    bool previous = false;
    for (int x = 20; x <= 620; ++x) {
      const int g = grey.at<std::uint8_t>(20, x);
      coverage += std::clamp((255.0 - g) / (255.0 - ink), 0.0, 1.0) / 601.0;
      const bool dark = g < 0.5 * (255.0 + ink);
      if (dark && !previous) runs.push_back(0);
      if (dark) ++runs.back();
      previous = dark;
    }
    const int longest = runs.empty() ? 0 : *std::max_element(runs.begin(), runs.end());
    const auto dots =
        std::count_if(runs.begin(), runs.end(), [&](int r) { return r < 8 && r < longest; });
    looks.push_back({coverage, int(runs.size()), runs.empty() ? 0.0 : double(dots) / runs.size()});
  }
  EXPECT_GT(looks[0].coverage, 0.97);
  EXPECT_EQ(looks[0].runs, 1);
  for (std::size_t i = 1; i < dashes.size(); ++i) {
    EXPECT_LT(looks[i].coverage, 0.85) << i;
    EXPECT_GT(looks[i].runs, 10) << i;
  }
  EXPECT_LT(looks[2].coverage, 0.5);  // dotted is mostly gap
  for (std::size_t i = 1; i < dashes.size(); ++i) {
    for (std::size_t j = i + 1; j < dashes.size(); ++j) {
      const bool coverage_differs = std::abs(looks[i].coverage - looks[j].coverage) > 0.05;
      const bool rhythm_differs = std::abs(double(looks[i].runs) / looks[j].runs - 1.0) > 0.2 ||
                                  std::abs(looks[i].dots - looks[j].dots) > 0.1;
      EXPECT_TRUE(coverage_differs || rhythm_differs) << i << " vs " << j;
    }
  }
}

TEST(Figure, BoxesKeepTheirShapeInEqualAspect) {
  // A 10 m x 2 m footprint on a 100 m x 10 m road: the filled pixels span 5:1, and 1:5 when
  // the box is turned by 90 deg.
  for (const double heading : {0.0, std::numbers::pi / 2}) {
    Figure fig({.width_px = 1600, .height_px = 500});
    Axes& ax = fig.add_subplot(1, 1, 0, 0);
    ax.x_limits(0.0, 100.0).y_limits(-5.0, 5.0).equal_aspect().grid(false);
    ax.box({50.0, 0.0, 10.0, 2.0, heading}, {.color = colors::kBlue, .alpha = 1.0});
    const cv::Mat image = fig.render();
    cv::Mat mask;
    cv::inRange(image, cv::Scalar(178, 114, 0), cv::Scalar(178, 114, 0), mask);
    const cv::Rect filled = cv::boundingRect(mask);
    const AxesLayout l = fig.layout().front();
    const double per_m = l.to_px(1.0, 0.0).x - l.to_px(0.0, 0.0).x;
    const double along = 10.0 * per_m, across = 2.0 * per_m;
    EXPECT_NEAR(filled.width, heading == 0.0 ? along : across, 2.0);
    EXPECT_NEAR(filled.height, heading == 0.0 ? across : along, 2.0);
  }
}

// ---- demo figures ----

TEST(Demo, LinePlotWithBandAndLegend) {
  Figure fig({.title = "Lateral gap to the obstacle while passing"});
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("t [s]").y_label("lateral gap [m]").title("static scenario, four guide lines");
  ax.band(0.87, 1.25, {.color = colors::kBluishGreen, .alpha = 0.18}, "safe band", "0.87 m",
          "1.25 m");
  const auto t = linspace(0.0, 12.0, 400);
  const char* names[] = {"traditional", "DP", "RRT", "improved APF"};
  for (int v = 0; v < 4; ++v) {
    std::vector<double> gap;
    for (double s : t) {
      gap.push_back(0.6 + 0.2 * v + 0.8 * std::exp(-std::pow((s - 6.0) / 2.5, 2)) +
                    0.06 * std::sin(1.7 * s + v));
    }
    ax.plot(t, gap, names[v]);
  }
  ax.hline(0.87, {.color = colors::kGrey, .width_px = 1.5, .dash = Dash::Dashed});
  ax.text(6.0, 2.25, "passing window", {.h = HAlign::Center});
  const auto path = demo_dir() / "demo_lines.png";
  ASSERT_TRUE(fig.save_png(path).ok());
  expect_not_blank(cv::imread(path.string()));
}

void draw_road_scene(Axes& ax) {
  const auto x = linspace(0.0, 120.0, 241);
  const FillStyle car{.color = colors::kBlue, .alpha = 0.25, .edge = colors::kBlue, .edge_px = 2.0};
  std::vector<double> y;
  for (double v : x)
    y.push_back(1.75 * std::tanh((v - 40.0) / 8.0) - 1.75 * std::tanh((v - 80.0) / 8.0) - 1.75);
  ax.plot(x, std::vector<double>(x.size(), 3.5), "road edge",
          {.color = colors::kBlack, .width_px = 2.5});
  ax.plot(x, std::vector<double>(x.size(), -3.5), "", {.color = colors::kBlack, .width_px = 2.5});
  ax.plot(x, std::vector<double>(x.size(), 0.0), "lane line",
          {.color = colors::kGrey, .width_px = 1.5, .dash = Dash::LongDash});
  ax.box({60.0, -1.75, 4.8, 1.9, 0.0},
         {.color = colors::kVermillion, .alpha = 0.6, .edge = colors::kVermillion}, "obstacle");
  ax.plot(x, y, "ego path", {.color = colors::kBlue, .width_px = 2.5});
  for (std::size_t i = 0; i < x.size(); i += 20) {
    const double dy = i + 1 < x.size() ? (y[i + 1] - y[i]) / (x[i + 1] - x[i]) : 0.0;
    ax.box({x[i], y[i], 4.6, 1.85, std::atan(dy)}, car, i == 0 ? "ego footprint" : "");
  }
}

TEST(Demo, XyPlotWithFootprintsAndInset) {
  Figure fig({.title = "Ego footprints around a static obstacle"});
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("x [m]").y_label("y [m]").equal_aspect().legend(LegendLoc::LowerRight);
  draw_road_scene(ax);
  ax.box({55.0, 0.0, 30.0, 7.0, 0.0},
         {.alpha = 0.0, .edge = colors::kGrey, .edge_px = 1.5, .edge_dash = Dash::Dashed});
  Axes& inset = fig.add_inset(ax, {0.02, 0.01, 0.42, 0.41});
  draw_road_scene(inset);
  inset.x_limits(40.0, 70.0)
      .y_limits(-3.5, 3.5)
      .equal_aspect()
      .legend(LegendLoc::Hidden)
      .title("zoom");
  const auto path = demo_dir() / "demo_xy.png";
  ASSERT_TRUE(fig.save_png(path).ok());
  expect_not_blank(cv::imread(path.string()));
}

TEST(Demo, HeatMapWithColourBarAndSamples) {
  Figure fig({.title = "SL sampling field"});
  const int nx = 120, ny = 40;
  Grid2D grid{nx, ny, 0.0, 60.0, -4.0, 4.0, {}};
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const double s = 60.0 * (ix + 0.5) / nx, l = -4.0 + 8.0 * (iy + 0.5) / ny;
      const double d2 = std::pow((s - 30.0) / 4.0, 2) + std::pow((l + 1.75) / 1.0, 2);
      const double u = 0.05 + 5.0 * std::exp(-d2) + 0.3 * (std::exp(2.0 * (std::abs(l) - 4.0)));
      grid.values.push_back(std::abs(s - 30.0) < 2.4 && std::abs(l + 1.75) < 0.95 ? kInf : u);
    }
  }
  std::vector<double> ks, kl, kv, ds, dl;
  for (double s = 2.0; s < 60.0; s += 4.0) {
    for (double l = -3.5; l <= 3.6; l += 1.0) {
      const bool near = std::abs(s - 30.0) < 12.0;
      if (near || std::abs(l) < 2.0) {
        ks.push_back(s);
        kl.push_back(l);
        kv.push_back(0.05 +
                     5.0 * std::exp(-(std::pow((s - 30.0) / 4.0, 2) + std::pow(l + 1.75, 2))));
      } else {
        ds.push_back(s);
        dl.push_back(l);
      }
    }
  }
  for (const bool log : {false, true}) {
    Axes& ax = fig.add_subplot(1, 2, 0, log ? 1 : 0);
    ax.title(log ? "log colour scale" : "linear colour scale").x_label("s [m]").y_label("l [m]");
    ax.heat_map(grid)
        .color_scale({.log = log})
        .color_bar("U_APF [-]")
        .legend(LegendLoc::UpperRight);
    ax.scatter_values(ks, kl, kv, {.size_px = 11.0, .edge = colors::kBlack}, "kept");
    ax.scatter(ds, dl, {.marker = Marker::Cross, .size_px = 10.0, .color = colors::kGrey},
               "dropped");
  }
  const auto path = demo_dir() / "demo_heat.png";
  ASSERT_TRUE(fig.save_png(path).ok());
  expect_not_blank(cv::imread(path.string()));
}

TEST(Demo, GridOfPanelsAtHalfScale) {
  Figure fig({.width_px = 800, .height_px = 450, .scale = 0.5, .title = "Timing"});
  const auto cycle = linspace(1.0, 200.0, 200);
  Axes& a = fig.add_subplot(1, 2, 0, 0);
  Axes& b = fig.add_subplot(1, 2, 0, 1);
  for (int v = 0; v < 4; ++v) {
    std::vector<double> ms, heading;
    for (double c : cycle) {
      ms.push_back(std::pow(10.0, -1.0 + 0.7 * v + 0.3 * std::sin(0.1 * c + v)));
      heading.push_back(5.0 * std::sin(0.03 * c + 0.4 * v));
    }
    a.plot(cycle, ms, "guide " + std::to_string(v));
    b.plot(cycle, heading, "guide " + std::to_string(v));
  }
  a.y_scale(Scale::Log).x_label("cycle [-]").y_label("plan time [ms]");
  b.x_label("cycle [-]").y_label("heading [deg]").legend(LegendLoc::Hidden);
  const auto path = demo_dir() / "demo_grid_small.png";
  ASSERT_TRUE(fig.save_png(path).ok());
  expect_not_blank(cv::imread(path.string()));
}

}  // namespace
}  // namespace apfplan::render
