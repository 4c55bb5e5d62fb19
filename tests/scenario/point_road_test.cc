// A road given by points (core/scenario/point_road.h): the smoothed reference line against
// geometry known in closed form (a straight line, a circle of known curvature, an S-curve of
// two arcs), Frenet round trips on it, and the line's own consistency (heading = direction of
// motion, curvature = d heading / ds, dkappa = d kappa / ds).
#include "core/scenario/point_road.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/geometry/frenet.h"
#include "core/scenario/scenario.h"

namespace apfplan {
namespace {

constexpr double kPi = std::numbers::pi;
using Points = std::vector<std::array<double, 2>>;

ReferenceLine smooth(const Points& points) {
  auto line = smooth_reference_points(points);
  EXPECT_TRUE(line.ok()) << (line ? "" : line.error().message);
  return std::move(line).value();
}

Points circle_points(double radius, double angle, double spacing) {
  Points p;
  const int n = static_cast<int>(std::ceil(radius * angle / spacing));
  for (int i = 0; i <= n; ++i) {
    const double a = angle * i / n;
    p.push_back({radius * std::sin(a), radius - radius * std::cos(a)});  // centre (0, R), turning left
  }
  return p;
}

// Two arcs of radius R, the first turning left, the second right, joined with one tangent.
Points s_curve_points(double radius, double angle, double spacing) {
  Points p = circle_points(radius, angle, spacing);
  const double jx = radius * std::sin(angle), jy = radius - radius * std::cos(angle);
  const int n = static_cast<int>(std::ceil(radius * angle / spacing));
  for (int i = 1; i <= n; ++i) {
    const double a = angle * i / n;
    // Mirror image of the first arc, continued from the joint with the same tangent.
    p.push_back({2 * jx - radius * std::sin(angle - a), 2 * jy - (radius - radius * std::cos(angle - a))});
  }
  return p;
}

void expect_round_trips(const ReferenceLine& line, double reach) {
  for (double s = 1.0; s < line.length() - 1.0; s += 3.7) {
    for (double l : {-reach, -0.5 * reach, 0.0, 0.3 * reach, reach}) {
      double x = 0, y = 0, s2 = 0, l2 = 0;
      frenet_to_xy(line, s, l, x, y);
      xy_to_frenet(line, x, y, s2, l2);
      ASSERT_NEAR(s2, s, 1e-6) << "s=" << s << " l=" << l;
      ASSERT_NEAR(l2, l, 1e-6) << "s=" << s << " l=" << l;
      const RefPoint r = line.at(s);
      CartesianState c{x, y, r.heading + 0.1, 12.0, 0.5, 0.01};
      const CartesianState back = to_cartesian(line, to_frenet(line, c));
      ASSERT_NEAR(back.x, c.x, 1e-6);
      ASSERT_NEAR(back.y, c.y, 1e-6);
      ASSERT_NEAR(normalize_angle(back.heading - c.heading), 0.0, 1e-9);
      ASSERT_NEAR(back.v, c.v, 1e-9);
    }
  }
}

// Heading is the direction of motion, kappa its derivative, dkappa kappa's (finite
// differences of the line's own positions and values).
void expect_consistent(const ReferenceLine& line) {
  const double h = 1e-3;
  for (double s = 0.7; s < line.length() - 0.7; s += 1.3) {
    const RefPoint a = line.at(s - h), b = line.at(s + h), p = line.at(s);
    EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), 2 * h, 1e-8) << "arc length at s=" << s;
    EXPECT_NEAR(normalize_angle(std::atan2(b.y - a.y, b.x - a.x) - p.heading), 0.0, 1e-6);
    EXPECT_NEAR((b.heading - a.heading) / (2 * h), p.kappa, 1e-5) << "s=" << s;
  }
}

TEST(PointRoad, StraightLineIsStraight) {
  Points p;
  for (int i = 0; i <= 20; ++i) p.push_back({3.0 + 7.0 * i * std::cos(0.4), -2.0 + 7.0 * i * std::sin(0.4)});
  const ReferenceLine line = smooth(p);
  EXPECT_NEAR(line.length(), 140.0, 1e-6);
  EXPECT_LT(line.max_abs_curvature(), 1e-6);
  for (double s = 0.0; s <= line.length(); s += 5.0) {
    const RefPoint r = line.at(s);
    EXPECT_NEAR(r.x, 3.0 + s * std::cos(0.4), 1e-6);
    EXPECT_NEAR(r.y, -2.0 + s * std::sin(0.4), 1e-6);
    EXPECT_NEAR(r.heading, 0.4, 1e-8);
  }
  expect_round_trips(line, 7.0);
  expect_consistent(line);
}

TEST(PointRoad, CircleHasItsCurvature) {
  const double R = 80.0;
  const Points p = circle_points(R, 0.5 * kPi, 4.0);  // points 4 m apart, 126 m of arc
  const ReferenceLine line = smooth(p);
  EXPECT_LT(max_distance_to_polyline(line, p), 0.05);
  // The polyline's chords cut inside the circle by R (1 - cos(theta / 2)) = 0.025 m.
  EXPECT_NEAR(line.length(), R * 0.5 * kPi, 0.05);
  for (double s = 5.0; s < line.length() - 5.0; s += 2.5) {
    const RefPoint r = line.at(s);
    EXPECT_NEAR(std::hypot(r.x, r.y - R), R, 0.05) << "s=" << s;
    EXPECT_NEAR(r.kappa, 1.0 / R, 0.1 / R) << "s=" << s;
    EXPECT_NEAR(r.heading, s / R, 2e-3) << "s=" << s;
  }
  expect_round_trips(line, 7.0);
  expect_consistent(line);
}

TEST(PointRoad, SCurveChangesSign) {
  const double R = 60.0;
  const Points p = s_curve_points(R, 0.6, 2.0);
  const ReferenceLine line = smooth(p);
  EXPECT_LT(max_distance_to_polyline(line, p), 0.05);
  const double half = R * 0.6;
  EXPECT_NEAR(line.length(), 2.0 * half, 0.05);
  EXPECT_NEAR(line.at(0.5 * half).kappa, 1.0 / R, 0.1 / R);
  EXPECT_NEAR(line.at(1.5 * half).kappa, -1.0 / R, 0.1 / R);
  // The points' curvature jumps from 1/R to -1/R at the joint; the C2 line turns it over a
  // few metres, so its heading there falls a little short of the arcs' 0.6 rad.
  EXPECT_NEAR(line.at(half).heading, 0.6, 0.03);
  // The curvature passes through zero near the joint, continuously.
  double last = line.at(0.0).kappa;
  for (double s = 0.05; s <= line.length(); s += 0.05) {
    const double k = line.at(s).kappa;
    EXPECT_LT(std::abs(k - last), 2e-3) << "curvature jumps at s=" << s;
    last = k;
  }
  expect_round_trips(line, 7.0);
  expect_consistent(line);
}

// A map's centre line: a straight line digitised every 2 m with a wiggle of 5 cm every 8 m
// (NGSIM US-101's lanelets carry about that) and a few centimetres of deterministic jitter.
Points noisy_straight_points() {
  Points p;
  for (int i = 0; i <= 100; ++i) {
    const double x = 2.0 * i;
    const double jitter = 0.02 * std::sin(12.9898 * i) * std::cos(78.233 * i);
    p.push_back({x, 0.05 * std::sin(2.0 * kPi * x / 16.0) + jitter});
  }
  return p;
}

TEST(PointRoad, TheToleranceDecidesWhetherTheLineFollowsAMapsNoise) {
  const Points p = noisy_straight_points();
  // Held within the default 0.02 m the line follows the wiggle: its curvature swings as a
  // 0.03 m sine of wavelength 16 m bends, 0.03 (2 pi / 16)^2 = 0.0046 1/m or more.
  const ReferenceLine tight = smooth(p);
  double tight_interior = 0.0;
  for (double s = 10.0; s <= tight.length() - 10.0; s += 0.25) {
    tight_interior = std::max(tight_interior, std::abs(tight.at(s).kappa));
  }
  EXPECT_GT(tight_interior, 0.004);
  EXPECT_LT(max_distance_to_polyline(tight, p), std::sqrt(2.0) * kPointRoadMaxDeviation + 1e-3);
  // Within a map's tolerance it is the straight road: the speed limit of Eq. 27 at
  // speed_qp.lat_acc_max = 2.5 m/s^2 is then above sqrt(2.5 / 0.0025) = 31.6 m/s. Not in the
  // first metres: the start state is a parabola fitted to the first 5 m of points, noise and
  // all (0.005 1/m here).
  auto loose = smooth_reference_points(p, kMapReferenceTolerance);
  ASSERT_TRUE(loose.ok()) << loose.error().message;
  double interior = 0.0;
  for (double s = 10.0; s <= loose->length() - 10.0; s += 0.25) {
    interior = std::max(interior, std::abs(loose->at(s).kappa));
  }
  EXPECT_LT(interior, 0.0025);
  EXPECT_LT(loose->max_abs_curvature(), 0.006);
  EXPECT_LT(max_distance_to_polyline(*loose, p), std::sqrt(2.0) * kMapReferenceTolerance + 1e-3);
  EXPECT_NEAR(loose->length(), 200.0, 0.05);
  expect_round_trips(*loose, 7.0);
  expect_consistent(*loose);
}

TEST(PointRoad, RejectsTooFewAndRepeatedPoints) {
  EXPECT_FALSE(smooth_reference_points({{0.0, 0.0}}).ok());
  EXPECT_FALSE(smooth_reference_points({{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}}).ok());
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

nlohmann::json point_doc(const Points& points, nlohmann::json road_extra = nlohmann::json::object()) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : points) pts.push_back({p[0], p[1]});
  nlohmann::json road = {{"reference_points", pts}, {"lanes_left", 1}, {"lanes_right", 0}};
  if (!road_extra.contains("lane_edges")) road["lane_width"] = 3.5;
  road.update(road_extra);
  return {{"schema", "apfplan.scenario/1"},
          {"name", "points"},
          {"road", road},
          {"ego", {{"s", 5.0}, {"l", 0.0}, {"speed", 8.0}, {"length", 4.5}, {"width", 1.8},
                   {"mass", 1500.0}, {"target_speed", 8.0}}}};
}

Scenario load_doc(const nlohmann::json& doc) {
  auto s = parse_scenario(doc.dump(), "t.json");
  EXPECT_TRUE(s.ok()) << (s ? "" : s.error().message);
  return std::move(s).value();
}

TEST(PointRoadLoader, StraightCircleAndSCurveLoadAsTheirLines) {
  Points straight;
  for (int i = 0; i <= 10; ++i) straight.push_back({10.0 * i, 5.0});
  const Scenario a = load_doc(point_doc(straight));
  EXPECT_NEAR(a.reference_line.length(), 100.0, 1e-6);
  EXPECT_LT(a.reference_line.max_abs_curvature(), 1e-6);
  EXPECT_EQ(a.road.lane_lines(), std::vector<double>({1.75}));
  double x = 0, y = 0;
  frenet_to_xy(a.reference_line, a.ego.s, a.ego.l, x, y);
  EXPECT_NEAR(x, 5.0, 1e-6);
  EXPECT_NEAR(y, 5.0, 1e-6);

  const double R = 60.0;
  const Scenario b = load_doc(point_doc(circle_points(R, 1.0, 3.0)));
  EXPECT_NEAR(b.reference_line.at(30.0).kappa, 1.0 / R, 0.1 / R);
  EXPECT_NEAR(b.reference_line.length(), R, 0.05);
  expect_round_trips(b.reference_line, 5.25);

  const Scenario c = load_doc(point_doc(s_curve_points(R, 0.6, 2.0)));
  EXPECT_GT(c.reference_line.at(0.25 * R * 0.6).kappa, 0.0);
  EXPECT_LT(c.reference_line.at(1.75 * R * 0.6).kappa, 0.0);
  expect_round_trips(c.reference_line, 5.25);
}

TEST(PointRoadLoader, LaneEdgesVaryAlongTheRoad) {
  Points straight;
  for (int i = 0; i <= 10; ++i) straight.push_back({10.0 * i, 0.0});
  nlohmann::json edges = nlohmann::json::array();
  edges.push_back({{"s", 0.0}, {"l", {-1.5, 1.5, 4.5}}});
  edges.push_back({{"s", 100.0}, {"l", {-2.0, 2.0, 6.0}}});
  const Scenario sc = load_doc(point_doc(straight, {{"lane_edges", edges}}));
  ASSERT_TRUE(sc.road.varying_width());
  EXPECT_DOUBLE_EQ(sc.road.lane_width, 3.0);  // the narrowest lane anywhere
  EXPECT_DOUBLE_EQ(sc.road.l_lb(), -2.0);
  EXPECT_DOUBLE_EQ(sc.road.l_ub(), 6.0);
  const std::vector<double> mid = sc.road.edges_at(50.0);
  EXPECT_NEAR(mid[0], -1.75, 1e-12);
  EXPECT_NEAR(mid[1], 1.75, 1e-12);
  EXPECT_NEAR(mid[2], 5.25, 1e-12);
  // The planner's band over [20, 60]: road edges at their narrowest, the lane line at its mean.
  const std::vector<double> band = sc.road.edges_over(20.0, 60.0);
  EXPECT_NEAR(band[0], -1.5 - 0.5 * 0.2, 1e-9);   // the right edge at s = 20
  EXPECT_NEAR(band[2], 4.5 + 1.5 * 0.2, 1e-9);    // the left edge at s = 20
  EXPECT_NEAR(band[1], 1.5 + 0.5 * 0.4, 1e-9);    // the lane line's mean, at s = 40
  // A constant-width road gives the one band everywhere, exactly the formula's.
  const Scenario plain = load_doc(point_doc(straight));
  EXPECT_EQ(plain.road.edges_over(0.0, 80.0), std::vector<double>({-1.75, 1.75, 5.25}));
}

TEST(PointRoadLoader, ReferenceToleranceIsTheFilesOwn) {
  const Points p = noisy_straight_points();
  const Scenario tight = load_doc(point_doc(p));
  EXPECT_DOUBLE_EQ(tight.road.reference_tolerance, kPointRoadMaxDeviation);
  const Scenario loose = load_doc(point_doc(p, {{"reference_tolerance", kMapReferenceTolerance}}));
  EXPECT_DOUBLE_EQ(loose.road.reference_tolerance, kMapReferenceTolerance);
  EXPECT_LT(loose.reference_line.max_abs_curvature(), tight.reference_line.max_abs_curvature());
  const auto out_of_range =
      parse_scenario(point_doc(p, {{"reference_tolerance", 0.0}}).dump(), "t.json");
  ASSERT_FALSE(out_of_range.ok());
  EXPECT_EQ(out_of_range.error().message.rfind("t.json: /road/reference_tolerance", 0), 0u)
      << out_of_range.error().message;
}

TEST(PointRoadLoader, BandTooWideForTheCurvatureIsRefused) {
  const auto s = parse_scenario(point_doc(circle_points(6.0, 1.0, 1.0)).dump(), "t.json");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("curvature too high for the band"), std::string::npos) << s.error().message;
  EXPECT_EQ(s.error().message.rfind("t.json: /road/reference_points/", 0), 0u) << s.error().message;
}

}  // namespace
}  // namespace apfplan
