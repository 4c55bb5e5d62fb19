// The ks2 ego (simulation.tracking ks2): CommonRoad's KS model of vehicle 2, inputs held over
// each step, tracking the plan. Checked against the model's own closed form, against the
// feasibility check that reads the run as CommonRoad's solution checker would, and against
// the ideal tracking of the same runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/eval/feasibility.h"
#include "core/eval/metrics.h"
#include "core/sim/ks_model.h"
#include "core/stress/random_scenario.h"
#include "integration_util.h"

namespace apfplan {
namespace {

using testing::clearance_of;
using testing::shipped;
using testing::simulate;

// Held steering: the rear axle runs on a circle of radius l_wb / tan(delta) about its centre
// of rotation, at constant speed, turning by v t / R.
TEST(Ks2Model, HeldSteeringDrivesTheRearAxleOnItsCircle) {
  const Ks2Limits lim = ks2_limits();
  const double delta = 0.1, v = 10.0, t = 2.0;
  const double radius = lim.wheelbase / std::tan(delta);
  const KsRearState end = ks_integrate({0.0, 0.0, delta, v, 0.0}, 0.0, 0.0, t, lim);
  const double turn = v * t / radius;
  EXPECT_NEAR(end.psi, turn, 1e-9);
  EXPECT_NEAR(end.x, radius * std::sin(turn), 1e-6);
  EXPECT_NEAR(end.y, radius * (1.0 - std::cos(turn)), 1e-6);
  EXPECT_DOUBLE_EQ(end.v, v);
  // A steering velocity beyond the limit is the model's own limit (f_steer).
  const KsRearState fast = ks_integrate({}, 5.0, 0.0, 0.5, lim);
  EXPECT_NEAR(fast.delta, lim.steering_rate_max * 0.5, 1e-12);
}

// The ks2 run of each paper scenario is KS2-feasible as CommonRoad checks it, passes what the
// ideal run passes without collision, and stays within 0.2 m of the ideal run's lateral
// position (the plan's curvature is the feed-forward; the feedback takes only the small rest).
TEST(Ks2Tracking, PaperScenariosAreFeasibleAndCloseToTheIdealRun) {
  for (const char* name : {"paper_static", "paper_dynamic"}) {
    Scenario s = shipped(name);
    const SimulationResult ideal = simulate(s, Guide::kApf);
    s.params.simulation.tracking = Tracking::kKs2;
    const SimulationResult ks = simulate(s, Guide::kApf);
    EXPECT_EQ(ks.collisions, 0) << name;
    const FeasibilityMetrics f = check_ks2_feasibility(ks.ego, s.params.simulation.dt, Tracking::kKs2);
    EXPECT_TRUE(f.feasible) << name << ": " << ks2_verdict(f);
    EXPECT_LE(f.max_steering_rate, ks2_limits().steering_rate_max) << name;
    // The same run read as ideal tracking (the path's heading as the orientation) is not
    // what the model drove: the check must tell the two apart.
    const FeasibilityMetrics as_ideal = check_ks2_feasibility(ks.ego, s.params.simulation.dt, Tracking::kIdeal);
    EXPECT_GT(as_ideal.max_position_error, f.max_position_error) << name;
    const RunMetrics m = compute_metrics(s, s.params, ks, "apf", "adaptive");
    for (const auto& c : m.obstacles) {
      if (c.passing_steps > 0) {
        EXPECT_GT(c.gap_min, 0.0) << name << " " << c.id;
      }
    }
    ASSERT_EQ(ks.ego.size(), ideal.ego.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < ks.ego.size(); ++k) {
      worst = std::max(worst, std::abs(ks.ego[k].l - ideal.ego[k].l));
    }
    EXPECT_LT(worst, 0.2) << name;
    EXPECT_NEAR(ks.ego.back().s, ideal.ego.back().s, 2.0) << name;
  }
  const Scenario s = shipped("paper_static");
  Scenario ks = s;
  ks.params.simulation.tracking = Tracking::kKs2;
  const RunMetrics m = compute_metrics(ks, ks.params, simulate(ks, Guide::kApf), "apf", "adaptive");
  EXPECT_TRUE(clearance_of(m, "obs_1").overtaken);
  EXPECT_TRUE(clearance_of(m, "obs_2").overtaken);
}

// Drawn at random: generated stress scenarios (curved and straight roads, vehicles, cyclists,
// pedestrians, barriers), every guide line, driven by the ks2 ego. Every run is feasible for
// CommonRoad's KS model of vehicle 2, whatever the plan asked: the steering rate, the
// acceleration and the friction circle are the vehicle's, not the plan's.
TEST(Ks2Tracking, RandomScenariosAreAlwaysFeasible) {
  int runs = 0;
  for (int index = 0; index < 6; ++index) {
    auto generated = stress::generate_scenario(23, index, 10.0);
    ASSERT_TRUE(generated.ok()) << generated.error().message;
    Scenario s = generated->scenario;
    s.params.simulation.tracking = Tracking::kKs2;
    for (const Guide g : {Guide::kTraditional, Guide::kDp, Guide::kRrt, Guide::kApf}) {
      const SimulationResult r = simulate(s, g);
      const FeasibilityMetrics f = check_ks2_feasibility(r.ego, s.params.simulation.dt, Tracking::kKs2);
      EXPECT_TRUE(f.feasible) << s.name << " guide " << static_cast<int>(g) << ": " << ks2_verdict(f);
      for (const EgoRecord& e : r.ego) {
        ASSERT_TRUE(std::isfinite(e.x) && std::isfinite(e.y) && std::isfinite(e.steer)) << s.name;
      }
      ++runs;
    }
  }
  EXPECT_EQ(runs, 24);
}

}  // namespace
}  // namespace apfplan
