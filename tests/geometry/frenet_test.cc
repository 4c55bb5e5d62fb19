// Frenet <-> Cartesian round trips and projections on lines whose geometry is known in
// closed form: a straight line, a circle (curvature 1/R, l = R - distance to the centre) and
// a clothoid (curvature linear in s, heading quadratic).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/geometry/frenet.h"
#include "core/geometry/reference_line.h"

namespace apfplan {
namespace {

constexpr double kPi = std::numbers::pi;

ReferenceLine make_line(std::vector<RoadSegmentSpec> segments, Pose2 origin = {}) {
  auto line = ReferenceLine::build(origin, segments);
  EXPECT_TRUE(line.ok());
  return std::move(line).value();
}

void expect_round_trip(const ReferenceLine& line, double s, double l, double dheading,
                       double v, double a, double kappa) {
  // Build a Cartesian state at (s, l) with the given heading offset to the road, convert to
  // Frenet and back, and compare.
  double x = 0, y = 0;
  frenet_to_xy(line, s, l, x, y);
  const RefPoint r = line.at(s);
  CartesianState c{x, y, normalize_angle(r.heading + dheading), v, a, kappa};
  const FrenetState f = to_frenet(line, c);
  EXPECT_NEAR(f.s, s, 1e-9) << "s=" << s << " l=" << l;
  EXPECT_NEAR(f.l, l, 1e-9) << "s=" << s << " l=" << l;
  const CartesianState back = to_cartesian(line, f);
  EXPECT_NEAR(back.x, c.x, 1e-9);
  EXPECT_NEAR(back.y, c.y, 1e-9);
  EXPECT_NEAR(normalize_angle(back.heading - c.heading), 0.0, 1e-9);
  EXPECT_NEAR(back.v, c.v, 1e-9);
  EXPECT_NEAR(back.a, c.a, 1e-9);
  EXPECT_NEAR(back.kappa, c.kappa, 1e-9);
}

TEST(ReferenceLine, StraightLineIsExact) {
  const auto line = make_line({{100.0, 0.0, 0.0}}, {10.0, -5.0, 0.3});
  const RefPoint p = line.at(40.0);
  EXPECT_NEAR(p.x, 10.0 + 40.0 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(p.y, -5.0 + 40.0 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(p.heading, 0.3, 1e-15);
  EXPECT_EQ(p.kappa, 0.0);
}

TEST(ReferenceLine, CircleHasCurvatureOneOverRadius) {
  const double R = 50.0;
  const auto line = make_line({{R * kPi, 1.0 / R, 1.0 / R}});
  // Centre of the left-turning circle from the origin heading east: (0, R).
  for (double s = 0.0; s <= R * kPi; s += 7.3) {
    const RefPoint p = line.at(s);
    EXPECT_NEAR(std::hypot(p.x, p.y - R), R, 1e-9);
    EXPECT_NEAR(p.kappa, 1.0 / R, 1e-15);
    EXPECT_NEAR(p.heading, s / R, 1e-12);
  }
  // l = R - distance to the centre for points off the line.
  for (const double l : {-3.0, -0.5, 0.7, 4.0}) {
    for (double s = 3.0; s < R * kPi - 3.0; s += 11.0) {
      double x = 0, y = 0;
      frenet_to_xy(line, s, l, x, y);
      EXPECT_NEAR(R - std::hypot(x, y - R), l, 1e-9);
      double s2 = 0, l2 = 0;
      xy_to_frenet(line, x, y, s2, l2);
      EXPECT_NEAR(s2, s, 1e-9);
      EXPECT_NEAR(l2, l, 1e-9);
    }
  }
}

TEST(ReferenceLine, ClothoidHeadingAndCurvatureFollowTheirLaws) {
  const double k0 = 0.0, k1 = 0.02, L = 80.0;
  const auto line = make_line({{L, k0, k1}});
  for (double s = 0.0; s <= L; s += 5.0) {
    const RefPoint p = line.at(s);
    EXPECT_NEAR(p.kappa, k0 + (k1 - k0) * s / L, 1e-15);
    EXPECT_NEAR(p.heading, k0 * s + 0.5 * (k1 - k0) / L * s * s, 1e-12);
    EXPECT_NEAR(p.dkappa, (k1 - k0) / L, 1e-15);
  }
  // Position from an independent fine trapezoid integration of (cos, sin) of the heading.
  double x = 0, y = 0;
  const int steps = 200000;
  const double h = L / steps;
  for (int i = 0; i < steps; ++i) {
    const double u0 = i * h, u1 = u0 + h;
    const double t0 = 0.5 * (k1 - k0) / L * u0 * u0, t1 = 0.5 * (k1 - k0) / L * u1 * u1;
    x += 0.5 * h * (std::cos(t0) + std::cos(t1));
    y += 0.5 * h * (std::sin(t0) + std::sin(t1));
  }
  const RefPoint end = line.at(L);
  EXPECT_NEAR(end.x, x, 1e-7);
  EXPECT_NEAR(end.y, y, 1e-7);
}

TEST(ReferenceLine, SegmentsJoinContinuously) {
  const auto line = make_line({{30.0, 0.0, 0.0}, {40.0, 0.0, 0.03}, {25.0, 0.03, 0.03},
                               {40.0, 0.03, -0.02}, {30.0, -0.02, -0.02}});
  for (const double join : {30.0, 70.0, 95.0, 135.0}) {
    const RefPoint a = line.at(join - 1e-9), b = line.at(join + 1e-9);
    EXPECT_NEAR(a.x, b.x, 1e-8);
    EXPECT_NEAR(a.y, b.y, 1e-8);
    EXPECT_NEAR(a.heading, b.heading, 1e-8);
  }
  EXPECT_DOUBLE_EQ(line.length(), 165.0);
  EXPECT_DOUBLE_EQ(line.max_abs_curvature(), 0.03);
}

TEST(Frenet, RoundTripOnStraightLine) {
  const auto line = make_line({{200.0, 0.0, 0.0}}, {3.0, 4.0, -0.7});
  for (const double l : {-3.5, -1.0, 0.0, 0.4, 2.9}) {
    for (const double dh : {-kPi / 6, -0.2, 0.0, 0.3, kPi / 6}) {
      expect_round_trip(line, 57.3, l, dh, 9.72, 0.8, 0.01);
      expect_round_trip(line, 150.0, l, dh, 3.0, -2.0, -0.05);
    }
  }
}

TEST(Frenet, RoundTripOnCircle) {
  const double R = 60.0;
  const auto line = make_line({{R * kPi / 2, 1.0 / R, 1.0 / R}});
  for (const double l : {-3.5, -1.0, 0.6, 2.0, 5.0}) {
    for (const double dh : {-kPi / 6, -0.1, 0.0, 0.25, kPi / 6}) {
      expect_round_trip(line, 20.0, l, dh, 9.72, 0.5, 0.02);
      expect_round_trip(line, 71.0, l, dh, 12.0, -1.5, -0.01);
    }
  }
}

TEST(Frenet, RoundTripOnClothoid) {
  const auto line = make_line({{120.0, -0.01, 0.025}});
  for (const double l : {-3.0, -0.5, 0.5, 4.0}) {
    for (const double dh : {-kPi / 6, 0.0, 0.2, kPi / 6}) {
      expect_round_trip(line, 33.3, l, dh, 9.72, 1.0, 0.0);
      expect_round_trip(line, 99.0, l, dh, 7.0, -0.5, 0.03);
    }
  }
}

TEST(Frenet, SpeedDecomposesAlongAndAcrossTheRoad) {
  // On a straight line, s_dot = v cos(dtheta) and l_dot = v sin(dtheta).
  const auto line = make_line({{100.0, 0.0, 0.0}});
  const CartesianState c{20.0, 1.0, 0.3, 10.0, 0.0, 0.0};
  const FrenetState f = to_frenet(line, c);
  EXPECT_NEAR(f.s_dot, 10.0 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(f.l_dot(), 10.0 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(f.dl, std::tan(0.3), 1e-12);
}

TEST(Projection, PicksTheRightStationNearSegmentJoins) {
  // Straight, then a left arc, then a clothoid back to straight: project points placed just
  // before and after each join, on both sides of the line.
  const auto line = make_line({{50.0, 0.0, 0.0}, {30.0, 0.04, 0.04}, {30.0, 0.04, 0.0},
                               {50.0, 0.0, 0.0}});
  for (const double join : {50.0, 80.0, 110.0}) {
    for (const double ds : {-0.3, -0.01, 0.0, 0.01, 0.3}) {
      for (const double l : {-3.0, 0.0, 2.0, 5.0}) {
        double x = 0, y = 0, s = 0, l2 = 0;
        frenet_to_xy(line, join + ds, l, x, y);
        xy_to_frenet(line, x, y, s, l2);
        EXPECT_NEAR(s, join + ds, 1e-9) << "join " << join << " ds " << ds << " l " << l;
        EXPECT_NEAR(l2, l, 1e-9);
      }
    }
  }
}

TEST(Projection, WorksAtAndBeyondTheEnds) {
  const auto line = make_line({{40.0, 0.02, 0.02}});
  for (const double s : {-5.0, -0.5, 0.0, 40.0, 41.0, 50.0}) {
    double x = 0, y = 0, s2 = 0, l2 = 0;
    frenet_to_xy(line, s, 1.5, x, y);
    xy_to_frenet(line, x, y, s2, l2);
    EXPECT_NEAR(s2, s, 1e-9);
    EXPECT_NEAR(l2, 1.5, 1e-9);
  }
}

TEST(ReferenceLine, RejectsEmptyAndNonPositiveSegments) {
  EXPECT_FALSE(ReferenceLine::build({}, {}).ok());
  EXPECT_FALSE(ReferenceLine::build({}, {{0.0, 0.0, 0.0}}).ok());
  EXPECT_FALSE(ReferenceLine::build({}, {{-3.0, 0.0, 0.0}}).ok());
}

}  // namespace
}  // namespace apfplan
