// The experimental designs: ranges against their closed forms, the generator against the value
// the C++ standard fixes for mt19937_64, the Latin hypercube against its defining property.
#include "core/sweep/sweep_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

namespace apfplan::sweep {
namespace {

TEST(Linspace, LinearValuesAreTheClosedFormWithExactEnds) {
  const auto v = linspace(30.0, 60.0, 3, ValueScale::kLinear);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], 30.0);
  EXPECT_EQ(v[1], 45.0);
  EXPECT_EQ(v[2], 60.0);
  const auto w = linspace(0.1, 0.7, 7, ValueScale::kLinear);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(w[static_cast<std::size_t>(k)], 0.1 + 0.1 * k, 1e-15);
  EXPECT_EQ(w.front(), 0.1);
  EXPECT_EQ(w.back(), 0.7);
}

TEST(Linspace, LogValuesAreGeometric) {
  const auto v = linspace(1.0, 1000.0, 4, ValueScale::kLog);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0], 1.0);
  EXPECT_NEAR(v[1], 10.0, 1e-12);
  EXPECT_NEAR(v[2], 100.0, 1e-10);
  EXPECT_EQ(v[3], 1000.0);
}

TEST(MapUnit, StaysInsideTheInterval) {
  EXPECT_EQ(map_unit(0.0, 2.0, 8.0, ValueScale::kLinear), 2.0);
  EXPECT_EQ(map_unit(1.0, 2.0, 8.0, ValueScale::kLinear), 8.0);
  EXPECT_NEAR(map_unit(0.5, 2.0, 8.0, ValueScale::kLog), 4.0, 1e-14);  // sqrt(2 * 8)
  for (double u = 0.0; u <= 1.0; u += 1.0 / 64) {
    const double v = map_unit(u, 0.3, 7.0, ValueScale::kLog);
    EXPECT_GE(v, 0.3);
    EXPECT_LE(v, 7.0);
  }
}

TEST(RoundSignificant, KeepsTenDigits) {
  EXPECT_EQ(round_significant(0.5000000000000001, 10), 0.5);
  EXPECT_DOUBLE_EQ(round_significant(39.998957137494514, 10), 39.99895714);
  EXPECT_DOUBLE_EQ(round_significant(-0.00012345678901234, 10), -0.0001234567890);
  EXPECT_EQ(round_significant(0.0, 10), 0.0);
}

TEST(DesignRng, IsTheStandardMersenneTwister) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489).
  DesignRng rng(5489u);
  double u = 0.0;
  for (int i = 0; i < 10000; ++i) u = rng.unit();
  const std::uint64_t expected = 9981545732273789042ull;
  EXPECT_EQ(u, static_cast<double>(expected >> 11) * 0x1.0p-53);
}

TEST(DesignRng, BelowCoversItsRange) {
  DesignRng rng(7);
  std::set<std::size_t> seen;
  for (int i = 0; i < 2000; ++i) {
    const std::size_t k = rng.below(5);
    ASSERT_LT(k, 5u);
    seen.insert(k);
  }
  EXPECT_EQ(seen.size(), 5u);
}

TEST(UnitDesign, LatinHypercubeHasOnePointPerStratumInEveryDimension) {
  for (const std::size_t n : {1u, 2u, 7u, 50u}) {
    const std::size_t dims = 4;
    const auto x = unit_design(DrawMethod::kLatinHypercube, n, dims, 20261214);
    ASSERT_EQ(x.size(), n * dims);
    for (std::size_t j = 0; j < dims; ++j) {
      std::set<std::size_t> strata;
      for (std::size_t k = 0; k < n; ++k) {
        const double v = x[k * dims + j];
        ASSERT_GE(v, 0.0);
        ASSERT_LE(v, 1.0);
        strata.insert(std::min(static_cast<std::size_t>(std::floor(v * static_cast<double>(n))), n - 1));
      }
      EXPECT_EQ(strata.size(), n) << "dimension " << j;
    }
  }
}

TEST(UnitDesign, LatinHypercubeDimensionsArePermutedIndependently) {
  const std::size_t n = 40;
  const auto x = unit_design(DrawMethod::kLatinHypercube, n, 2, 3);
  std::size_t same = 0;
  for (std::size_t k = 0; k < n; ++k) {
    same += static_cast<std::size_t>(std::floor(x[2 * k] * n)) ==
            static_cast<std::size_t>(std::floor(x[2 * k + 1] * n));
  }
  EXPECT_LT(same, n / 2);  // the same stratum in both would be a diagonal design
}

TEST(UnitDesign, UniformDrawsFillTheCube) {
  const std::size_t n = 20000;
  const auto x = unit_design(DrawMethod::kUniform, n, 2, 11);
  double mean = 0.0;
  for (const double v : x) {
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    mean += v;
  }
  mean /= static_cast<double>(x.size());
  EXPECT_NEAR(mean, 0.5, 0.01);  // the standard error is 0.002
}

TEST(UnitDesign, SameSeedSameDesignOtherSeedOtherDesign) {
  for (const DrawMethod m : {DrawMethod::kUniform, DrawMethod::kLatinHypercube}) {
    EXPECT_EQ(unit_design(m, 10, 3, 5), unit_design(m, 10, 3, 5));
    EXPECT_NE(unit_design(m, 10, 3, 5), unit_design(m, 10, 3, 6));
  }
}

}  // namespace
}  // namespace apfplan::sweep
