// The brake test of generated starts (core/stress/brake_test.h): a standing car closer than
// the ego's reaction distance plus its stopping distance is an inevitable collision, one
// beyond it is not, a car closing in from behind is never the ego's fault, and every
// scenario the stress generator hands out passes the test.
#include "core/stress/brake_test.h"

#include <gtest/gtest.h>

#include "core/stress/random_scenario.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan::stress {
namespace {

using apfplan::testing::shipped;

// The ego at 20 m/s on the free road of paper_static with one car standing `gap` m ahead of
// its front, in its lane.
Scenario standing_car_ahead(double gap) {
  Scenario sc = shipped("paper_static");
  sc.obstacles.clear();
  sc.ego.speed = 20.0;
  sc.ego.l = 0.0;
  ObstacleSpec car;
  car.id = "car";
  car.length = 4.5;
  car.width = 1.8;
  car.mass = 1500.0;
  car.s = sc.ego.s + 0.5 * sc.ego.length + gap + 0.5 * car.length;
  sc.obstacles.push_back(car);
  return sc;
}

// Reaction (1 s at 20 m/s), the jerk ramp into a_emergency (about half its time at full
// speed) and the stop at a_emergency: 20 + 2 + 25 = 47 m.
double brake_distance(const Scenario& sc) {
  const double v = sc.ego.speed, a = -sc.params.vehicle.a_emergency;
  const double ramp = a / sc.params.vehicle.jerk_emergency;
  return v * (1.0 + 0.5 * ramp) + v * v / (2.0 * a);
}

TEST(BrakeTest, AStandingCarWithinTheReactionAndStoppingDistanceIsInevitable) {
  const double d = brake_distance(standing_car_ahead(0.0));
  const auto near = brake_test_failure(standing_car_ahead(d - 2.5));
  ASSERT_TRUE(near.has_value());
  EXPECT_NE(near->find("car static"), std::string::npos) << *near;
  EXPECT_FALSE(brake_test_failure(standing_car_ahead(d + 1.5)).has_value());
  // A shorter reaction clears the nearer car too.
  EXPECT_FALSE(brake_test_failure(standing_car_ahead(d - 2.5), 0.5).has_value());
}

TEST(BrakeTest, ACarClosingFromBehindIsNotTheEgosFault) {
  Scenario sc = standing_car_ahead(500.0);
  ObstacleSpec fast;
  fast.id = "fast";
  fast.length = 4.5;
  fast.width = 1.8;
  fast.mass = 1500.0;
  fast.s = sc.ego.s - 15.0;
  fast.speed = 30.0;
  fast.motion = MotionKind::kLaneFollow;
  sc.obstacles.push_back(fast);
  EXPECT_FALSE(brake_test_failure(sc).has_value());
}

TEST(BrakeTest, EveryGeneratedStressScenarioPassesItAndSomeDrawsAreRedrawn) {
  int inevitable = 0;
  for (int index = 0; index < 150; ++index) {
    auto generated = generate_scenario(1, index, 20.0);
    ASSERT_TRUE(generated.ok()) << generated.error().message;
    const auto failure = brake_test_failure(generated->scenario);
    EXPECT_FALSE(failure.has_value()) << generated->name << ": " << *failure;
    inevitable += generated->inevitable;
    EXPECT_LE(generated->inevitable, generated->attempt);
  }
  EXPECT_GT(inevitable, 0);
}

}  // namespace
}  // namespace apfplan::stress
