// The APF guide point beside a passed obstacle (core/path/band_guide.h): properties that must
// hold for any mass, speed and attraction (issue 14, "What must be shown").
#include "core/path/band_guide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/params/registry.h"

namespace apfplan {
namespace {

BandPotential defaults_at(double speed_mps) {
  const Params params = default_params();
  BandPotential p;
  p.k_att = params.apf.k_att;
  p.k_band = params.apf.k_band;
  p.eta_band = params.apf.eta_band;
  p.d0 = params.apf.d0;
  p.band = safe_band(speed_mps, params.safety.gap_max, params.safety.band_min_width);
  p.ego_half_width = 0.95;
  return p;
}

std::vector<double> range(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo + (hi - lo) * i / (n - 1));
  return v;
}

// An obstacle whose left edge is at l = 0.6 passed on its left, with a corridor wide enough
// for any band.
TEST(BandGuide, GapInsideTheBandRisingWithMassAndSteadyInTheAttraction) {
  const BandWall base{+1, 0.6, 1.0};
  std::vector<double> masses;
  for (double k = 0.05; k <= 15.0 * 1.0001; k *= 1.25) masses.push_back(k);
  masses.push_back(15.0);
  for (const double v : range(5.0, 15.0, 11)) {
    const BandPotential p = defaults_at(v);
    const double e = eq4_margin(v);
    double last_gap = -1.0;
    for (const double k_mi : masses) {
      BandWall w = base;
      w.k_mi = k_mi;
      double gap_lo = 1e9, gap_hi = -1e9;
      for (const double l_att : range(-2.0, 6.0, 33)) {
        const BandPoint b = band_guide_point(p, &w, nullptr, l_att, -10.0, 10.0);
        ASSERT_TRUE(b.in_band);
        const double gap = band_gap(w, b.l, p.ego_half_width);
        EXPECT_GT(gap, e) << "v " << v << " k_Mi " << k_mi << " l_att " << l_att;
        EXPECT_LT(gap, 1.25) << "v " << v << " k_Mi " << k_mi << " l_att " << l_att;
        gap_lo = std::min(gap_lo, gap);
        gap_hi = std::max(gap_hi, gap);
      }
      EXPECT_LE(gap_hi - gap_lo, 0.02) << "v " << v << " k_Mi " << k_mi;
      // With l_att on the obstacle's far side of the band (the lane centre being left behind).
      const BandPoint mid = band_guide_point(p, &w, nullptr, 0.0, -10.0, 10.0);
      const double gap = band_gap(w, mid.l, p.ego_half_width);
      EXPECT_GT(gap, last_gap) << "v " << v << " k_Mi " << k_mi;
      last_gap = gap;
    }
  }
}

TEST(BandGuide, TheMinimumIsAStationaryPointOfThePotential) {
  // Against a second method: a fine scan of U itself, written out here from the header's
  // formula.
  const BandPotential p = defaults_at(10.0);
  for (const double k_mi : {0.05, 0.3, 1.6, 6.0, 15.0}) {
    for (const int side : {+1, -1}) {
      const BandWall w{side, side * 1.2, k_mi};
      auto u = [&](double l) {
        const double gap = band_gap(w, l, p.ego_half_width);
        const double delta = gap - p.band.lo, rest = p.band.hi - gap;
        if (delta <= 0.0 || rest <= 0.0) return std::numeric_limits<double>::infinity();
        const double e = std::max(0.0, k_mi / delta - 1.0 / p.d0);
        return 0.5 * p.k_att * (l - 3.0 * side) * (l - 3.0 * side) + 0.5 * p.k_band * e * e +
               0.5 * p.eta_band / (rest * rest);
      };
      double best_l = 0.0, best_u = std::numeric_limits<double>::infinity();
      for (double l = -6.0; l <= 6.0; l += 1e-5) {
        if (u(l) < best_u) {
          best_u = u(l);
          best_l = l;
        }
      }
      const BandPoint b = band_guide_point(p, w.side > 0 ? &w : nullptr, w.side < 0 ? &w : nullptr,
                                           3.0 * side, -10.0, 10.0);
      EXPECT_NEAR(b.l, best_l, 2e-5) << "k_Mi " << k_mi << " side " << side;
    }
  }
}

TEST(BandGuide, ACorridorBoundInsideTheBandHoldsTheLine) {
  const BandPotential p = defaults_at(10.0);
  const BandWall w{+1, 0.0, 1.0};
  const BandPoint free = band_guide_point(p, &w, nullptr, 0.0, -10.0, 10.0);
  ASSERT_TRUE(free.in_band);
  // A corridor that ends inside the band, below the free minimum: the line sits on it.
  const double l_max = free.l - 0.05;
  const BandPoint held = band_guide_point(p, &w, nullptr, 0.0, -10.0, l_max);
  EXPECT_TRUE(held.in_band);
  EXPECT_DOUBLE_EQ(held.l, l_max);
}

TEST(BandGuide, WhereTheBandDoesNotFitTheCorridorPointNearestItsMiddle) {
  const BandPotential p = defaults_at(10.0);
  const BandWall w{+1, -0.65, 0.05};  // a cyclist at the right edge of a one-lane road
  const BandPoint b = band_guide_point(p, &w, nullptr, 0.0, -0.8, 0.8);
  EXPECT_FALSE(b.in_band);
  EXPECT_DOUBLE_EQ(b.l, 0.8);
  const BandWall left{-1, 2.0, 1.0};
  // Two obstacles 1.2 m apart, closer than the ego: halfway between them.
  const BandWall right{+1, 0.8, 1.0};
  const BandPoint both = band_guide_point(p, &right, &left, 0.0, -10.0, 10.0);
  EXPECT_FALSE(both.in_band);
  EXPECT_DOUBLE_EQ(both.l, 1.4);
}

TEST(BandGuide, ObstaclesOnBothSidesWithOverlappingBands) {
  const BandPotential p = defaults_at(8.0);
  // Room for the band on both sides at once: 1.9 + 2 x (e + 0.15) between the obstacles.
  const double e = p.band.lo;
  const double width = 1.9 + 2.0 * (e + 0.15);
  const BandWall right{+1, 0.0, 1.0}, left{-1, width, 1.0};
  const BandPoint b = band_guide_point(p, &right, &left, 0.0, -10.0, 10.0);
  ASSERT_TRUE(b.in_band);
  EXPECT_TRUE(p.band.contains(band_gap(right, b.l, 0.95)));
  EXPECT_TRUE(p.band.contains(band_gap(left, b.l, 0.95)));
  // Equal masses and the attraction at the middle: the middle.
  const BandPoint centred = band_guide_point(p, &right, &left, 0.5 * width, -10.0, 10.0);
  EXPECT_NEAR(centred.l, 0.5 * width, 1e-9);
}

TEST(BandGuide, TheBandNeverClosesAtHighSpeed) {
  const Params params = default_params();
  for (const double v : range(0.0, 60.0, 61)) {
    const SafeBand band = safe_band(v, params.safety.gap_max, params.safety.band_min_width);
    EXPECT_GE(band.hi - band.lo, params.safety.band_min_width - 1e-12) << v;
    EXPECT_DOUBLE_EQ(band.lo, eq4_margin(v));
  }
}

}  // namespace
}  // namespace apfplan
