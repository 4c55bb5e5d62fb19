// Prediction (core/field/prediction.h): obstacles into the Frenet frame, against closed forms
// on a straight road and on a circle, the stations kept, and the followers a retry leaves out.
#include "core/field/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace apfplan {
namespace {

ReferenceLine prediction_line(double length, double curvature) {
  auto line = ReferenceLine::build({}, {RoadSegmentSpec{length, curvature, curvature}});
  EXPECT_TRUE(line.ok());
  return std::move(line).value();
}

PredictionSpec prediction_spec() {
  PredictionSpec p;
  p.behind = 20.0;
  p.ahead = 100.0;
  p.horizon = 8.0;
  p.moving_speed = 0.1;
  p.crossing_speed = 0.5;
  return p;
}

ObstacleState state_at(const ReferenceLine& line, double s, double l, double heading_to_road,
                       double speed, double accel = 0.0) {
  ObstacleState o;
  o.id = "o";
  o.length = 4.8;
  o.width = 1.9;
  o.mass = 1500.0;
  frenet_to_xy(line, s, l, o.x, o.y);
  o.heading = line.at(s).heading + heading_to_road;
  o.speed = speed;
  o.accel = accel;
  return o;
}

TEST(Prediction, OnAStraightRoadTheFrenetStateIsTheCartesianOne) {
  const ReferenceLine line = prediction_line(300.0, 0.0);
  const auto out =
      predict_obstacles({state_at(line, 60.0, 2.0, 0.3, 10.0, 1.0)}, line, 50.0, prediction_spec());
  ASSERT_EQ(out.size(), 1u);
  const PredictedObstacle& p = out[0];
  EXPECT_NEAR(p.s, 60.0, 1e-9);
  EXPECT_NEAR(p.l, 2.0, 1e-9);
  EXPECT_NEAR(p.heading, 0.3, 1e-9);
  EXPECT_NEAR(p.s_dot, 10.0 * std::cos(0.3), 1e-9);
  EXPECT_NEAR(p.l_dot, 10.0 * std::sin(0.3), 1e-9);
  EXPECT_NEAR(p.s_ddot, std::cos(0.3), 1e-9);
  EXPECT_TRUE(p.dynamic);
  EXPECT_TRUE(p.crossing);  // |l_dot| = 2.96 m/s > 0.5
}

TEST(Prediction, OnACircleAlongTheLaneSdotIsVOverOneMinusKappaL) {
  // Radius 100 m, a car 3 m left of the line driving along it: its path is the circle of
  // radius 97 m, so s_dot = v R / (R - l) = v / (1 - kappa l).
  const double kappa = 0.01, l = 3.0, v = 12.0;
  const ReferenceLine line = prediction_line(300.0, kappa);
  const auto out =
      predict_obstacles({state_at(line, 80.0, l, 0.0, v)}, line, 50.0, prediction_spec());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].s_dot, v / (1.0 - kappa * l), 1e-6);
  EXPECT_NEAR(out[0].l_dot, 0.0, 1e-6);
  EXPECT_FALSE(out[0].crossing);
}

TEST(Prediction, KeepsWhatCanReachTheStationsWithinTheHorizonAndClassifiesStandingOnes) {
  const ReferenceLine line = prediction_line(400.0, 0.0);
  // Ego at 100 m: kept [80, 200] m, widened by speed x 8 s.
  const auto out =
      predict_obstacles({state_at(line, 75.0, 0.0, 0.0, 0.0),  // behind, standing: out
                         state_at(line, 75.0, 0.0, 0.0, 1.0),  // 8 m reach: in
                         state_at(line, 210.0, 0.0, std::numbers::pi, 0.0),  // ahead, standing: out
                         state_at(line, 205.0, 0.0, 0.0, 0.05),              // 0.4 m reach: out
                         state_at(line, 150.0, 0.0, 0.0, 0.05)},             // in, standing
                        line, 100.0, prediction_spec());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].s, 75.0, 1e-9);
  EXPECT_TRUE(out[0].dynamic);
  EXPECT_NEAR(out[1].s, 150.0, 1e-9);
  EXPECT_FALSE(out[1].dynamic);  // 0.05 m/s is below moving_speed
}

TEST(Prediction, WithoutFollowersLeavesOutOnlyMovingCarsBehindInTheEgosLane) {
  const ReferenceLine line = prediction_line(300.0, 0.0);
  std::vector<ObstacleState> obstacles = {
      state_at(line, 80.0, 0.2, 0.0, 12.0),  // behind in the ego's lane, moving: left out
      state_at(line, 82.0, 0.0, 0.0, 0.0),   // behind, standing: kept
      state_at(line, 80.0, 3.5, 0.0, 12.0),  // behind in the next lane: kept
      state_at(line, 120.0, 0.0, 0.0, 5.0),  // ahead: kept
      state_at(line, 85.0, 0.0, std::numbers::pi / 2, 1.4)};  // crossing behind: kept
  obstacles[0].id = "follower";
  const auto predicted = predict_obstacles(obstacles, line, 100.0, prediction_spec());
  ASSERT_EQ(predicted.size(), 5u);
  FrenetState ego;
  ego.s = 100.0;
  const auto lean = without_followers(predicted, ego, 4.8, {-1.75, 1.75, 5.25});
  ASSERT_EQ(lean.size(), 4u);
  for (const PredictedObstacle& o : lean) EXPECT_NE(o.id, "follower");
}

}  // namespace
}  // namespace apfplan
