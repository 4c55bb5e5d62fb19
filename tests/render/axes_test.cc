// Data-to-pixel mapping of Axes at the corners and the centre of the plot area (linear, log,
// reversed, equal aspect), auto limits, and the recording of invalid input.
#include "core/render/axes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace apfplan::render {
namespace {

const cv::Rect kCell(0, 0, 800, 600);

void expect_point(cv::Point2d got, double x, double y) {
  EXPECT_NEAR(got.x, x, 1e-9);
  EXPECT_NEAR(got.y, y, 1e-9);
}

TEST(AxesMapping, LinearCornersAndCentre) {
  Axes ax;
  ax.x_limits(0.0, 10.0).y_limits(-5.0, 5.0).x_label("t [s]").y_label("l [m]");
  const AxesLayout l = ax.layout(kCell, 1.0);
  const cv::Rect& p = l.plot;
  ASSERT_GT(p.width, 400);
  ASSERT_GT(p.height, 300);
  EXPECT_TRUE((p & kCell) == p);
  expect_point(l.to_px(0.0, -5.0), p.x, p.y + p.height);  // lower left
  expect_point(l.to_px(10.0, 5.0), p.x + p.width, p.y);   // upper right
  expect_point(l.to_px(0.0, 5.0), p.x, p.y);
  expect_point(l.to_px(5.0, 0.0), p.x + 0.5 * p.width, p.y + 0.5 * p.height);
  EXPECT_NEAR(l.x.to_data(l.x.to_px(7.3)), 7.3, 1e-12);
  EXPECT_NEAR(l.y.to_data(l.y.to_px(-1.1)), -1.1, 1e-12);
  for (double v : l.x_ticks.values) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 10.0);
  }
}

TEST(AxesMapping, LogAxis) {
  Axes ax;
  ax.x_scale(Scale::Log).x_limits(1e-3, 1e3).y_scale(Scale::Log).y_limits(1.0, 100.0);
  const AxesLayout l = ax.layout(kCell, 1.0);
  const cv::Rect& p = l.plot;
  expect_point(l.to_px(1e-3, 1.0), p.x, p.y + p.height);
  expect_point(l.to_px(1e3, 100.0), p.x + p.width, p.y);
  expect_point(l.to_px(1.0, 10.0), p.x + 0.5 * p.width, p.y + 0.5 * p.height);
  EXPECT_NEAR(l.x.to_px(10.0), p.x + 4.0 / 6.0 * p.width, 1e-9);
  EXPECT_TRUE(std::isnan(l.x.to_px(0.0)));
  EXPECT_TRUE(std::isnan(l.x.to_px(-1.0)));
  EXPECT_NEAR(l.x.to_data(l.x.to_px(0.02)), 0.02, 1e-12);
}

TEST(AxesMapping, ReversedLimitsFlipTheAxis) {
  Axes ax;
  ax.x_limits(10.0, 0.0).y_limits(0.0, 1.0);
  const AxesLayout l = ax.layout(kCell, 1.0);
  EXPECT_NEAR(l.x.to_px(10.0), l.plot.x, 1e-9);
  EXPECT_NEAR(l.x.to_px(0.0), l.plot.x + l.plot.width, 1e-9);
  EXPECT_GE(l.x_ticks.values.size(), 3u);
}

TEST(AxesMapping, EqualAspectKeepsTheDataAndEqualScales) {
  for (const auto& [xr, yr] : {std::pair{100.0, 10.0}, std::pair{2.0, 50.0}}) {
    Axes ax;
    ax.x_limits(0.0, xr).y_limits(-yr / 2, yr / 2).equal_aspect();
    const AxesLayout l = ax.layout(kCell, 1.0);
    const cv::Point2d o = l.to_px(0.0, 0.0);
    const double per_x = l.to_px(1.0, 0.0).x - o.x, per_y = o.y - l.to_px(0.0, 1.0).y;
    EXPECT_NEAR(per_x, per_y, 1e-9 * per_x);
    // The requested range stays visible, and one of the two axes is filled exactly.
    EXPECT_LE(std::min(l.x.lo, l.x.hi), 0.0 + 1e-9);
    EXPECT_GE(std::max(l.x.lo, l.x.hi), xr - 1e-9);
    EXPECT_LE(l.y.lo, -yr / 2 + 1e-9);
    EXPECT_GE(l.y.hi, yr / 2 - 1e-9);
    const bool x_exact = std::abs(l.x.lo) < 1e-9 && std::abs(l.x.hi - xr) < 1e-9;
    const bool y_exact = std::abs(l.y.lo + yr / 2) < 1e-9 && std::abs(l.y.hi - yr / 2) < 1e-9;
    EXPECT_TRUE(x_exact || y_exact);
  }
}

TEST(AxesLimits, AutoLimitsContainTheDataWithAMargin) {
  Axes ax;
  ax.plot({0.0, 5.0, 10.0}, {1.0, -2.0, 3.0}, "a");
  const AxesLayout l = ax.layout(kCell, 1.0);
  EXPECT_LT(l.x.lo, 0.0);
  EXPECT_GT(l.x.hi, 10.0);
  EXPECT_LT(l.x.hi, 11.0);
  EXPECT_LT(l.y.lo, -2.0);
  EXPECT_GT(l.y.hi, 3.0);
}

TEST(AxesLimits, ConstantSeriesGetsAnOpenRangeWithNiceTicks) {
  for (const double c : {0.0, 3.0, -249.15, 1e-6}) {
    Axes ax;
    ax.plot({0.0, 1.0, 2.0}, {c, c, c}, "constant");
    const AxesLayout l = ax.layout(kCell, 1.0);
    EXPECT_LT(l.y.lo, c);
    EXPECT_GT(l.y.hi, c);
    EXPECT_GE(l.y_ticks.values.size(), 3u) << c;
    EXPECT_LE(l.y_ticks.values.size(), 10u) << c;
  }
}

TEST(AxesLimits, HeatMapExtentIsTight) {
  Axes ax;
  ax.heat_map({2, 2, -1.0, 4.0, 0.0, 3.0, {1.0, 2.0, 3.0, 4.0}});
  ax.scatter({0.0, 1.0}, {1.0, 2.0}, MarkerStyle{});
  const AxesLayout l = ax.layout(kCell, 1.0);
  EXPECT_DOUBLE_EQ(l.x.lo, -1.0);
  EXPECT_DOUBLE_EQ(l.x.hi, 4.0);
  EXPECT_DOUBLE_EQ(l.y.lo, 0.0);
  EXPECT_DOUBLE_EQ(l.y.hi, 3.0);
  EXPECT_DOUBLE_EQ(l.vmin, 1.0);
  EXPECT_DOUBLE_EQ(l.vmax, 4.0);
}

TEST(AxesStatus, InvalidInputIsReported) {
  {
    Axes ax;
    ax.title("gap").plot({1.0, 2.0}, {1.0}, "apf");
    const Status s = ax.status();
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("apf"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("gap"), std::string::npos) << s.error().message;
  }
  {
    Axes ax;
    ax.heat_map({3, 2, 0.0, 1.0, 0.0, 1.0, {1.0, 2.0}});
    EXPECT_FALSE(ax.status().ok());
  }
  {
    Axes ax;
    ax.y_scale(Scale::Log).y_limits(0.0, 10.0);
    EXPECT_FALSE(ax.status().ok());
  }
  {
    Axes ax;
    ax.x_limits(1.0, 1.0);
    EXPECT_FALSE(ax.status().ok());
  }
  Axes fine;
  fine.plot({1.0}, {2.0}, "single");
  EXPECT_TRUE(fine.status().ok());
}

TEST(AxesStyle, CycleStylesDifferInDashAndMarker) {
  for (std::size_t i = 0; i < 8; ++i) {
    for (std::size_t j = i + 1; j < 8; ++j) {
      const LineStyle a = cycle_style(i), b = cycle_style(j);
      EXPECT_FALSE(a.color == b.color);
      EXPECT_TRUE(a.dash != b.dash || a.marker != b.marker) << i << " " << j;
    }
  }
}

}  // namespace
}  // namespace apfplan::render
