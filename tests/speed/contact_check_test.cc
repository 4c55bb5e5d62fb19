// The cycle's contact check as a unit (core/speed/contact_check.h): the profile kept when it is
// clear, a comfortable stop when that is clear, an emergency stop when neither is, and the
// emergency latch.
#include "core/speed/contact_check.h"

#include <gtest/gtest.h>

#include "core/params/registry.h"
#include "speed_test_util.h"

namespace apfplan {
namespace {

using testing::car;
using testing::straight_path;

SpeedProfile cruise(double v) {
  SpeedProfile p;
  for (int k = 0; k <= 80; ++k) {
    p.t.push_back(0.1 * k);
    p.s.push_back(v * 0.1 * k);
    p.v.push_back(v);
    p.a.push_back(0.0);
  }
  return p;
}

struct Check {
  Params params = default_params();
  EgoSpec ego;
  RoadSpec road;
  std::vector<PredictedObstacle> obstacles;
  SpeedProfile profile = cruise(10.0);
  LateralPath path = straight_path(0.0, 200.0);

  ContactCheckOutput run(bool previous_emergency = false) {
    ego.length = 4.8;
    ego.width = 1.9;
    ContactCheckInput in;
    in.start = {0.0, 10.0, 0.0};
    in.s_max = std::numeric_limits<double>::infinity();
    in.previous_emergency = previous_emergency;
    in.obstacles = &obstacles;
    return check_contact(contact_check_spec(params, ego, &road), in, profile, path);
  }
};

TEST(ContactCheck, AClearProfileIsKept) {
  Check c;
  const ContactCheckOutput out = c.run();
  EXPECT_FALSE(out.emergency || out.contact_stop || out.stopped || out.held);
  EXPECT_DOUBLE_EQ(c.profile.v.back(), 10.0);
}

TEST(ContactCheck, ACarStandingWithinAComfortableStopIsAComfortableStop) {
  // At 10 m/s a stop at speed_qp.a_min (-4 m/s^2 after a jerk ramp) takes about 15 m: a car
  // standing 40 m ahead is clear of it, and the cruise runs into it.
  Check c;
  c.obstacles = {car("standing", 40.0, 0.0, 0.0)};
  const ContactCheckOutput out = c.run();
  EXPECT_TRUE(out.contact_stop);
  EXPECT_TRUE(out.stopped);
  EXPECT_FALSE(out.emergency);
  EXPECT_NEAR(c.profile.v.back(), 0.0, 1e-9);
  EXPECT_LT(c.profile.s.back(), 40.0 - 4.8);
}

TEST(ContactCheck, ACarTooNearForAComfortableStopIsAnEmergencyStop) {
  Check c;
  c.obstacles = {car("near", 14.0, 0.0, 0.0)};
  const ContactCheckOutput out = c.run();
  EXPECT_TRUE(out.emergency);
  EXPECT_TRUE(out.stopped);
  EXPECT_FALSE(out.contact_stop);
  // Harder than the comfortable stop: the profile's least acceleration is a_emergency's.
  double a_least = 0.0;
  for (const double a : c.profile.a) a_least = std::min(a_least, a);
  EXPECT_LT(a_least, c.params.speed_qp.a_min - 1e-6);
}

TEST(ContactCheck, AnEmergencyStopOnceBegunBrakesToAStandstill) {
  // No obstacle; the profile stops anyway: after an emergency cycle it is an emergency stop.
  Check c;
  c.profile =
      stop_profile({0.0, 10.0, 0.0}, c.params.speed_qp.a_min, c.params.speed_qp.jerk_max, 8.0, 0.1);
  EXPECT_FALSE(c.run(false).emergency);
  EXPECT_TRUE(c.run(true).emergency);
}

}  // namespace
}  // namespace apfplan
