// Tick choice on awkward ranges, checked against the definition of a "nice" axis: a step of
// 1, 2, 2.5 or 5 x 10^k, 3 to 10 ticks inside the range, evenly spaced, and labels that read
// back as the tick value with no float noise.
#include "core/render/ticks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace apfplan::render {
namespace {

bool nice_step(double step) {
  const double k = std::floor(std::log10(step));
  const double m = step / std::pow(10.0, k);
  for (const double nice : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (std::abs(m - nice) < 1e-6 * nice) return true;
  }
  return false;
}

void expect_clean_label(const std::string& label, double value, double step) {
  EXPECT_FALSE(label.empty());
  EXPECT_LE(label.size(), 8u) << label;
  // Float noise shows as long runs of 0 or 9 in the fraction ("0.30000000000000004").
  const std::string fraction = label.substr(std::min(label.find('.'), label.size()));
  EXPECT_EQ(fraction.find("0000"), std::string::npos) << label;
  EXPECT_EQ(fraction.find("9999"), std::string::npos) << label;
  EXPECT_NE(label, "-0");
  EXPECT_FALSE(label.rfind("-0", 0) == 0 && std::strtod(label.c_str(), nullptr) == 0.0) << label;
  char* end = nullptr;
  const double parsed = std::strtod(label.c_str(), &end);
  EXPECT_EQ(*end, '\0') << label;
  EXPECT_NEAR(parsed, value, 1e-6 * step) << label;
}

void expect_nice_linear(double lo, double hi) {
  SCOPED_TRACE("range " + std::to_string(lo) + " .. " + std::to_string(hi));
  const Ticks t = linear_ticks(lo, hi);
  ASSERT_GE(t.values.size(), 3u);
  ASSERT_LE(t.values.size(), 10u);
  ASSERT_EQ(t.labels.size(), t.values.size());
  const double a = std::min(lo, hi), b = std::max(lo, hi), step = t.values[1] - t.values[0];
  EXPECT_TRUE(nice_step(step)) << step;
  for (std::size_t i = 0; i < t.values.size(); ++i) {
    EXPECT_GE(t.values[i], a - 1e-9 * (b - a));
    EXPECT_LE(t.values[i], b + 1e-9 * (b - a));
    if (i > 0) {
      EXPECT_NEAR(t.values[i] - t.values[i - 1], step, 1e-9 * step);
      EXPECT_NE(t.labels[i], t.labels[i - 1]);
    }
    expect_clean_label(t.labels[i], t.values[i], step);
  }
}

TEST(Ticks, AwkwardLinearRangesAreNice) {
  expect_nice_linear(0.0, 0.87);
  expect_nice_linear(-3.7, 3.7);
  expect_nice_linear(0.0, 1e-4);
  expect_nice_linear(249.15, 249.16);
  expect_nice_linear(-0.3, 0.3);
  expect_nice_linear(0.0, 1.0);
  expect_nice_linear(-1234567.0, 8765432.0);
  expect_nice_linear(0.1, 0.3);
  expect_nice_linear(1e-9, 3e-9);
  for (double hi = 0.013; hi < 1e6; hi *= 1.37) expect_nice_linear(-0.2 * hi, hi);
}

TEST(Ticks, KnownRangesGiveTheExpectedLabels) {
  EXPECT_EQ(linear_ticks(0.0, 0.87).labels,
            (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8"}));
  EXPECT_EQ(linear_ticks(-3.7, 3.7).labels,
            (std::vector<std::string>{"-3", "-2", "-1", "0", "1", "2", "3"}));
  EXPECT_EQ(linear_ticks(0.0, 1e-4).labels,
            (std::vector<std::string>{"0", "2e-5", "4e-5", "6e-5", "8e-5", "1e-4"}));
  // The 2 x 10^-3 grid needs three decimals on every label, also on 249.150.
  EXPECT_EQ(
      linear_ticks(249.15, 249.16).labels,
      (std::vector<std::string>{"249.150", "249.152", "249.154", "249.156", "249.158", "249.160"}));
  EXPECT_EQ(linear_ticks(0.0, 10.0).labels.front(), "0");
}

TEST(Ticks, ReversedRangeGivesTheSameTicks) {
  EXPECT_EQ(linear_ticks(3.7, -3.7).values, linear_ticks(-3.7, 3.7).values);
  EXPECT_EQ(log_ticks(1e3, 1e-3).values, log_ticks(1e-3, 1e3).values);
}

TEST(Ticks, ConstantAndNonFiniteRanges) {
  const Ticks constant = linear_ticks(2.5, 2.5);
  ASSERT_EQ(constant.values.size(), 1u);
  EXPECT_EQ(constant.values[0], 2.5);
  EXPECT_EQ(constant.labels[0], "2.5");
  EXPECT_TRUE(linear_ticks(0.0, std::nan("")).values.empty());
  EXPECT_TRUE(linear_ticks(-INFINITY, 1.0).values.empty());
  EXPECT_TRUE(log_ticks(-1.0, 10.0).values.empty());
}

TEST(Ticks, LogDecades) {
  const Ticks t = log_ticks(1e-3, 1e3);
  EXPECT_EQ(t.labels, (std::vector<std::string>{"0.001", "0.01", "0.1", "1", "10", "100", "1000"}));
  for (std::size_t i = 1; i < t.values.size(); ++i) {
    EXPECT_NEAR(std::log10(t.values[i]) - std::log10(t.values[i - 1]), 1.0, 1e-12);
  }
  EXPECT_EQ(t.minor.size(), 6u * 8u);  // 2..9 in each of the six decades
  for (const double m : t.minor) {
    EXPECT_GT(m, 1e-3);
    EXPECT_LT(m, 1e3);
  }
}

TEST(Ticks, LogRangesOfFewAndManyDecades) {
  EXPECT_EQ(log_ticks(1.5, 30.0).labels, (std::vector<std::string>{"2", "5", "10", "20"}));
  EXPECT_EQ(log_ticks(0.05, 1.0).labels,
            (std::vector<std::string>{"0.05", "0.1", "0.2", "0.5", "1"}));
  const Ticks wide = log_ticks(1e-12, 1e12);
  EXPECT_GE(wide.values.size(), 3u);
  EXPECT_LE(wide.values.size(), 10u);
  for (std::size_t i = 1; i < wide.values.size(); ++i) {
    EXPECT_NEAR(std::log10(wide.values[i] / wide.values[i - 1]), 4.0, 1e-9);
  }
  EXPECT_EQ(wide.labels.front(), "1e-12");
  // Less than a decade: linear ticks between the ends.
  const Ticks narrow = log_ticks(2.0, 3.0);
  EXPECT_GE(narrow.values.size(), 3u);
  EXPECT_GE(narrow.values.front(), 2.0);
  EXPECT_LE(narrow.values.back(), 3.0);
}

TEST(Ticks, FormatRemovesNoiseAndNegativeZero) {
  EXPECT_EQ(format_tick(0.1 + 0.2, 0.1), "0.3");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0");
  EXPECT_EQ(format_tick(-0.0, 1.0), "0");
  EXPECT_EQ(format_tick(2.5e-5, 2.5e-5), "2.5e-5");
  EXPECT_EQ(format_tick(2e5, 5e4), "2e5");
  EXPECT_EQ(format_tick(250000.0, 5e4), "2.5e5");
  EXPECT_EQ(format_tick(-7.5, 2.5), "-7.5");
  EXPECT_EQ(format_tick(12.0, 2.0), "12");
}

}  // namespace
}  // namespace apfplan::render
