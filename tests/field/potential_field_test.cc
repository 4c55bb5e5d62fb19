// The improved APF against the paper's formulas (PAPER.md Eqs. 6-10) and the properties a
// potential field must have.
#include "core/field/potential_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "core/field/known_track.h"
#include "core/geometry/reference_line.h"
#include "core/params/registry.h"
#include "tests/common/predicted_car.h"

namespace apfplan {
namespace {

constexpr double kPi = std::numbers::pi;

PredictedObstacle car(double s, double l, double s_dot = 0.0, double l_dot = 0.0) {
  return testing::car("car", s, l, s_dot, l_dot);
}

PotentialField field_with(std::vector<PredictedObstacle> obstacles, double l_lb = -1.75,
                          double l_ub = 5.25, double ego_speed = 9.72) {
  return PotentialField(default_params().apf, l_lb, l_ub, FieldEgo{ego_speed, 0.0, 1.9},
                        std::move(obstacles));
}

TEST(PotentialField, EquivalentMassFollowsEq6InKilometresPerHour) {
  EXPECT_NEAR(PotentialField::equivalent_mass(1500.0, 0.0), 1500.0 * 0.3345, 1e-9);
  const double v = 100.0 / 3.6;  // 100 km/h
  EXPECT_NEAR(PotentialField::equivalent_mass(1500.0, v),
              1500.0 * (1.566e-14 * std::pow(100.0, 6.687) + 0.3345), 1e-6);
  // Grows with the relative speed.
  EXPECT_GT(PotentialField::equivalent_mass(1500.0, 30.0), PotentialField::equivalent_mass(1500.0, 10.0));
}

TEST(PotentialField, DistanceFactorIsThePapersPiecewiseForm) {
  const auto f = field_with({});
  const double m_d = default_params().apf.m_d;
  for (const double alpha : {0.1, 0.5, 1.0, 1.5}) {
    EXPECT_DOUBLE_EQ(f.distance_factor(alpha), std::sin(alpha) + m_d) << alpha;
  }
  for (const double alpha : {0.0, kPi / 2, 2.0, 3.0, kPi}) {
    EXPECT_DOUBLE_EQ(f.distance_factor(alpha), 1.0 + m_d) << alpha;
  }
}

TEST(PotentialField, RepulsionIsZeroBeyondD0AndDecreasingInside) {
  const auto f = field_with({car(100.0, 0.0)});
  const double d0 = default_params().apf.d0;
  // Behind the obstacle along its axis (alpha = 0 region, k_d constant there by the paper's
  // form) the distance to the grown footprint is 100 - 2.4 - 0.95 - s.
  const double edge = 100.0 - 2.4 - 0.95;
  EXPECT_EQ(f.u_rep(edge - d0 - 0.01, 0.0), 0.0);
  EXPECT_EQ(f.u_rep(edge - d0 - 20.0, 0.0), 0.0);
  double previous = 0.0;
  for (double d = d0; d > 0.05; d -= 0.25) {
    const double u = f.u_rep(edge - d, 0.0);
    EXPECT_GE(u, previous) << "d = " << d;
    previous = u;
  }
  EXPECT_GT(previous, 0.0);
  // Beside it (alpha = pi/2) the same: decreasing with the lateral distance.
  previous = std::numeric_limits<double>::infinity();
  for (double l = 1.0 + 0.95 + 0.01; l < 5.0; l += 0.1) {
    const double u = f.u_rep(100.0, l);
    EXPECT_LE(u, previous);
    previous = u;
  }
  // Inside the grown footprint it is infinite.
  EXPECT_EQ(f.u_rep(100.0, 0.5), std::numeric_limits<double>::infinity());
}

TEST(PotentialField, RepulsionMatchesEq7Beside) {
  // Straight beside the obstacle alpha = pi/2, k_d = 1 + m_d, and with the car's mass equal
  // to the reference car's, k_Mi = (M_i / M_ref) (1 + m_d).
  const Params p = default_params();
  const auto f = field_with({car(100.0, 0.0)}, -1.75, 5.25, 0.0);
  const double d = 1.0;
  const double l = 0.95 + 0.95 + d;
  const double k = PotentialField::equivalent_mass(1500.0, 0.0) / p.apf.m_ref * (1.0 + p.apf.m_d);
  const double expected = 0.5 * p.apf.k_rep * std::pow(k / d - 1.0 / p.apf.d0, 2);
  EXPECT_NEAR(f.u_rep(100.0, l), expected, 1e-9);
}

TEST(PotentialField, BoundaryIsInfiniteOutsideTheShrunkBandAndSymmetric) {
  const auto f = field_with({}, -3.5, 3.5);
  EXPECT_EQ(f.u_b(-3.5 + 0.95), std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.u_b(3.5 - 0.95), std::numeric_limits<double>::infinity());
  EXPECT_EQ(f.u_b(-10.0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(f.u_b(-3.5 + 0.96)));
  for (const double l : {0.0, 0.3, 1.0, 2.0, 2.5}) {
    EXPECT_DOUBLE_EQ(f.u_b(l), f.u_b(-l)) << l;
  }
  // Eq. 9 at the centre: eta / 3.5^2.
  EXPECT_NEAR(f.u_b(0.0), 0.5 * 2.0 * 5.0 / (3.5 * 3.5), 1e-12);
  EXPECT_LT(f.u_b(0.0), f.u_b(1.0));
}

TEST(PotentialField, VelocityTermActsOnlyWhenClosingIn) {
  // A car moving at 5 m/s towards -s (oncoming), ego at 10 m/s: the relative velocity points
  // along +s. Points behind the obstacle (it lies ahead of them, cos(beta) > 0) get the
  // velocity term; points past it (cos(beta) < 0) get only the distance term.
  Params p = default_params();
  p.apf.k_a = 0.0;
  PredictedObstacle ob = car(100.0, 0.0, -5.0, 0.0);
  const PotentialField with_v(p.apf, -1.75, 5.25, FieldEgo{10.0, 0.0, 1.9}, {ob});
  p.apf.k_v = 0.0;
  const PotentialField without_v(p.apf, -1.75, 5.25, FieldEgo{10.0, 0.0, 1.9}, {ob});
  const double rel = 15.0;
  const double k_v = default_params().apf.k_v;
  // Straight ahead of the point: beta = 0, the term is k_v v^2.
  EXPECT_NEAR(with_v.u_dyn(80.0, 0.0, 0.0) - without_v.u_dyn(80.0, 0.0, 0.0), k_v * rel * rel, 1e-9);
  // At 60 degrees: cos(beta) = 0.5.
  const double s60 = 100.0 - 3.0, l60 = -3.0 * std::tan(kPi / 3);
  EXPECT_NEAR(with_v.u_dyn(s60, l60, 0.0) - without_v.u_dyn(s60, l60, 0.0),
              k_v * rel * rel * (3.0 / std::hypot(3.0, l60)), 1e-9);
  // Past it: nothing added.
  EXPECT_DOUBLE_EQ(with_v.u_dyn(120.0, 0.0, 0.0), without_v.u_dyn(120.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(with_v.u_dyn(100.0, 4.0, 0.0), without_v.u_dyn(100.0, 4.0, 0.0));  // beta = 90 deg
}

TEST(PotentialField, DynamicObstacleMovesWithItsPrediction) {
  const auto f = field_with({car(50.0, 3.5, 4.0, 0.0)});
  // At t = 5 s the car is at s = 70: the field there equals the field at s = 50 at t = 0.
  EXPECT_NEAR(f.u_dyn(60.0, 1.0, 5.0), f.u_dyn(40.0, 1.0, 0.0), 1e-12);
  EXPECT_EQ(f.u_rep(40.0, 1.0), 0.0);  // moving obstacles do not add to U_rep
  EXPECT_TRUE(f.in_obstacle(70.0, 3.5, 5.0));
  EXPECT_FALSE(f.in_obstacle(70.0, 3.5, 0.0));
}

TEST(PotentialField, ForceIsMinusTheGradient) {
  // Compare with central differences of U_APF where k_d does not change (alpha >= pi/2, so
  // k_d = 1 + m_d): Eq. 8 holds k_Mi fixed, as the paper does.
  const auto f = field_with({car(100.0, 0.0)});
  const double h = 1e-6;
  for (const auto& [s, l] : std::vector<std::pair<double, double>>{{100.0, 3.2}, {101.0, 3.0}, {103.0, 3.6}}) {
    const Vec2 F = f.force(s, l, 0.0);
    const double dl = (f.u_apf(s, l + h, 0.0) - f.u_apf(s, l - h, 0.0)) / (2 * h);
    EXPECT_NEAR(F.y, -dl, 1e-5 * std::max(1.0, std::abs(dl))) << s << "," << l;
  }
  // Behind, on the axis, the force pushes back along -s.
  const Vec2 F = f.force(80.0, 0.0, 0.0);
  EXPECT_LT(F.x, 0.0);
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

TEST(PotentialField, LaneBoundaryFieldHasAWellInEachLaneAndAWallOnLaneLines) {
  // apf.boundary = lanes (default): Eq. 9 measured to the edges of the point's lane.
  const std::vector<double> edges = {-1.75, 1.75, 5.25};
  const Params lanes = default_params();
  EXPECT_EQ(lanes.apf.boundary, BoundaryField::kLanes);
  const PotentialField f(lanes.apf, -1.75, 5.25, FieldEgo{9.72, 0.0, 1.9}, {}, edges);
  EXPECT_EQ(f.u_b(1.75), std::numeric_limits<double>::infinity());
  for (const double centre : {0.0, 3.5}) {
    // Eq. 9 at a lane centre: eta / (lane_width / 2)^2.
    EXPECT_NEAR(f.u_b(centre), 5.0 / (1.75 * 1.75), 1e-12);
    for (const double d : {0.25, 0.5, 0.75}) {
      EXPECT_DOUBLE_EQ(f.u_b(centre + d), f.u_b(centre - d));  // symmetric in the lane
      EXPECT_GT(f.u_b(centre + d), f.u_b(centre));              // the centre is the minimum
    }
    EXPECT_NEAR(f.force(10.0, centre, 0.0).y, 0.0, 1e-12);
  }
  // The road edges still make it infinite outside the band shrunk by half the ego width.
  EXPECT_EQ(f.u_b(-1.75 + 0.9), std::numeric_limits<double>::infinity());
  // apf.boundary = road: the formula with the road edges, whatever the lanes.
  Params road = default_params();
  road.apf.boundary = BoundaryField::kRoad;
  const PotentialField g(road.apf, -1.75, 5.25, FieldEgo{9.72, 0.0, 1.9}, {}, edges);
  EXPECT_NEAR(g.u_b(0.0), 0.5 * (5.0 / (5.25 * 5.25) + 5.0 / (1.75 * 1.75)), 1e-12);
  EXPECT_TRUE(std::isfinite(g.u_b(1.75)));
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

TEST(PotentialField, RepulsionAheadAndOffTheAxisUsesSinAlphaPlusMd) {
  // A point behind the obstacle and off its line: alpha = atan2(2.5, 20) in (0, pi/2), so
  // k_d = sin(alpha) + m_d (Eq. 7), with the distance to the footprint grown by half the width.
  const Params p = default_params();
  PredictedObstacle ob = car(100.0, 0.0);
  const PotentialField f(p.apf, -1.75, 5.25, FieldEgo{0.0, 0.0, 1.9}, {ob});
  const double s = 80.0, l = 2.5;
  const double k = PotentialField::equivalent_mass(1500.0, 0.0) / p.apf.m_ref *
                   f.distance_factor(std::atan2(2.5, 20.0));
  const double d = point_box_distance(ob.sl_box(0.0, 0.95), s, l);
  EXPECT_NEAR(f.u_rep(s, l), 0.5 * p.apf.k_rep * std::pow(k / d - 1.0 / p.apf.d0, 2), 1e-12);
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

TEST(PotentialField, ADynamicSliceSumsWhatUDynSumsBitForBit) {
  // Random moving and standing cars, a random subset of them, at random times and points: the
  // slice of one time gives u_dyn's number exactly (the ST sampling grid relies on it).
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> along(0.0, 80.0), across(-1.5, 5.0), speed(-3.0, 15.0);
  std::vector<PredictedObstacle> cars;
  for (int i = 0; i < 30; ++i) {
    cars.push_back(car(along(rng), across(rng), i % 5 == 0 ? 0.0 : speed(rng), 0.1 * (i % 3 - 1)));
    cars.back().dynamic = i % 5 != 0;
  }
  const auto f = field_with(cars);
  std::vector<char> only(cars.size());
  for (std::size_t i = 0; i < only.size(); ++i) only[i] = static_cast<char>(rng() % 2);
  PotentialField::DynamicSlice slice;
  int nonzero = 0;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.4 * k;
    for (const std::vector<char>& subset : {only, std::vector<char>{}}) {
      f.dynamic_slice(t, subset, slice);
      for (int j = 0; j < 200; ++j) {
        const double s = along(rng), l = across(rng);
        const double want = subset.empty() ? f.u_dyn(s, l, t) : f.u_dyn(s, l, t, subset);
        const double got = f.u_dyn(s, l, slice);
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got));
        } else {
          EXPECT_EQ(got, want) << "t " << t << " s " << s << " l " << l;
        }
        nonzero += want > 0.0;
      }
    }
  }
  EXPECT_GT(nonzero, 1000);  // the points do meet the fields
}

// 30 random cars on a straight road: every fifth standing, the others moving, every seventh
// (from the fourth) crossing when `crossing`; a third of the moving ones along known tracks that
// weave and brake (beyond the track's end on at its last velocity), their clocks offset (the
// tracks keep the states projected, not the line).
std::vector<PredictedObstacle> random_tracked_cars(std::mt19937& rng, bool crossing) {
  const auto line = ReferenceLine::build({}, {RoadSegmentSpec{400.0, 0.0, 0.0}});
  EXPECT_TRUE(line.ok());
  std::uniform_real_distribution<double> along(0.0, 80.0), across(-1.5, 5.0), speed(-3.0, 15.0);
  std::vector<PredictedObstacle> cars;
  for (int i = 0; i < 30; ++i) {
    cars.push_back(car(along(rng), across(rng), i % 5 == 0 ? 0.0 : speed(rng), 0.0));
    cars.back().dynamic = i % 5 != 0;
    cars.back().crossing = crossing && i % 7 == 3;
    cars.back().l_dot = cars.back().crossing ? 1.5 : 0.0;
    if (i % 3 == 1 && cars.back().dynamic) {
      std::vector<TrajectoryState> states;
      const double x0 = cars.back().s, y0 = cars.back().l, v0 = std::abs(speed(rng));
      for (int k = 0; k <= 40; ++k) {
        const double t = 0.1 * k, v = std::max(0.0, v0 - 2.0 * t);
        states.push_back({t, x0 + v0 * t - std::min(t, v0 / 2.0) * (v0 - v) / 2.0,
                          y0 + 0.8 * std::sin(t), 0.0, v});
      }
      cars.back().track = std::make_shared<const FrenetTrack>(states, line.value());
      cars.back().track_time = 0.1 * (i % 4);
    }
  }
  return cars;
}

TEST(PotentialField, AStationSliceAnswersAsTheFieldDoesBitForBit) {
  // Random moving, standing and crossing cars, some along known tracks (random_tracked_cars), at
  // random stations, times and laterals: the slice of one station and time gives u_apf's and
  // u_obstacles' numbers and in_obstacle's answer (with and without a margin) exactly (the SL
  // sampling grid relies on it).
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> along(0.0, 80.0), across(-1.5, 5.0);
  const std::vector<PredictedObstacle> cars = random_tracked_cars(rng, true);
  const auto f = field_with(cars);
  PotentialField::StationSlice slice;
  int nonzero = 0, inside = 0, inside_margin = 0;
  constexpr double kMargin = 0.6;
  for (int k = 0; k < 200; ++k) {
    const double s = along(rng), t = 0.04 * (k % 100);
    f.station_slice(s, t, kMargin, slice);
    for (int j = 0; j < 50; ++j) {
      const double l = across(rng);
      const double want = f.u_apf(s, l, t);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(f.u_apf(l, slice)));
      } else {
        EXPECT_EQ(f.u_apf(l, slice), want) << "t " << t << " s " << s << " l " << l;
      }
      const double want_ob = f.u_obstacles(s, l, t);
      if (!std::isnan(want_ob)) {
        EXPECT_EQ(f.u_obstacles(l, slice), want_ob);
      }
      EXPECT_EQ(f.in_obstacle(l, slice), f.in_obstacle(s, l, t));
      EXPECT_EQ(f.in_obstacle(l, slice, kMargin), f.in_obstacle(s, l, t, kMargin));
      nonzero += want_ob > 0.0;
      inside += f.in_obstacle(s, l, t);
      inside_margin += f.in_obstacle(s, l, t, kMargin) && !f.in_obstacle(s, l, t);
    }
  }
  // The points do meet the fields, the footprints and the margins.
  EXPECT_GT(nonzero, 1000);
  EXPECT_GT(inside, 50);
  EXPECT_GT(inside_margin, 50);
}

TEST(PotentialField, AnObstacleWindowAnswersAsInObstacleBitForBit) {
  // Random moving, standing and crossing cars, some along known tracks (random_tracked_cars):
  // at random points of times in the window, with and without an extra, the window's answer is
  // in_obstacle's.
  std::mt19937 rng(20261226);
  std::uniform_real_distribution<double> along(0.0, 80.0), across(-1.5, 5.0);
  const std::vector<PredictedObstacle> cars = random_tracked_cars(rng, true);
  const auto f = field_with(cars);
  constexpr double kTMax = 6.0, kExtra = 0.4;
  const PotentialField::ObstacleWindow window(f, kTMax, kExtra);
  std::uniform_real_distribution<double> when(0.0, kTMax);
  int hits = 0, extra_hits = 0;
  for (int k = 0; k < 20000; ++k) {
    const double s = along(rng) + 10.0 * when(rng), l = across(rng), t = when(rng);
    EXPECT_EQ(window.in_obstacle(s, l, t), f.in_obstacle(s, l, t)) << s << " " << l << " " << t;
    EXPECT_EQ(window.in_obstacle(s, l, t, kExtra), f.in_obstacle(s, l, t, kExtra));
    hits += f.in_obstacle(s, l, t);
    extra_hits += f.in_obstacle(s, l, t, kExtra) && !f.in_obstacle(s, l, t);
  }
  EXPECT_GT(hits, 500);  // the points do meet the footprints, and the extra
  EXPECT_GT(extra_hits, 100);
  // Outside the window (a later time, a wider extra) it answers as in_obstacle too.
  for (int k = 0; k < 2000; ++k) {
    const double s = along(rng) + 10.0 * when(rng), l = across(rng), t = kTMax + when(rng);
    EXPECT_EQ(window.in_obstacle(s, l, t), f.in_obstacle(s, l, t));
    EXPECT_EQ(window.in_obstacle(s, l, 0.5 * t, 2.0 * kExtra),
              f.in_obstacle(s, l, 0.5 * t, 2.0 * kExtra));
  }
}

TEST(PotentialField, AFieldWindowSumsWhatUObstaclesSumsBitForBit) {
  // Random moving and standing cars, some along known tracks (random_tracked_cars): at random
  // points of times in the window, and outside it, the window's u_obstacles is the field's.
  std::mt19937 rng(20261227);
  std::uniform_real_distribution<double> along(0.0, 80.0), across(-1.5, 5.0);
  const std::vector<PredictedObstacle> cars = random_tracked_cars(rng, false);
  const auto f = field_with(cars);
  constexpr double kTMax = 6.0;
  const PotentialField::FieldWindow window(f, kTMax);
  std::uniform_real_distribution<double> when(0.0, kTMax);
  int nonzero = 0;
  for (int k = 0; k < 20000; ++k) {
    const double s = along(rng) + 10.0 * when(rng), l = across(rng);
    const double t = k % 10 == 0 ? kTMax + when(rng) : when(rng);
    const double want = f.u_obstacles(s, l, t), got = window.u_obstacles(s, l, t);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got));
    } else {
      EXPECT_EQ(got, want) << s << " " << l << " " << t;
    }
    nonzero += want > 0.0;
  }
  EXPECT_GT(nonzero, 2000);  // the points do meet the fields
}

}  // namespace
}  // namespace apfplan
