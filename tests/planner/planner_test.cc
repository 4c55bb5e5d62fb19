// One planning cycle end to end, and the stitching between cycles.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "core/planner/planner.h"
#include "core/scenario/scenario.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

using testing::shipped;

// The planner's input with the ego at station s (lane centre, target speed) and every
// obstacle of the scenario at its t = 0 state.
PlanningInput input_at(const Scenario& sc, double s, double t = 0.0) {
  PlanningInput in;
  in.time = t;
  FrenetState f;
  f.s = s;
  f.s_dot = sc.ego.target_speed;
  in.ego = to_cartesian(sc.reference_line, f);
  for (const auto& o : sc.obstacles) {
    ObstacleState st;
    st.id = o.id;
    st.kind = o.kind;
    frenet_to_xy(sc.reference_line, o.s, o.l, st.x, st.y);
    st.heading = sc.reference_line.at(o.s).heading + o.heading;
    st.speed = o.start_time > 0 ? 0.0 : o.speed;
    st.length = o.length;
    st.width = o.width;
    st.mass = o.mass;
    in.obstacles.push_back(st);
  }
  return in;
}

TEST(Planner, EachGuidePlansACollisionFreePathInsideTheCorridorWhenObs1Is20mAhead) {
  const Scenario sc = shipped("paper_static");
  const PlanningInput in = input_at(sc, 70.0 - 20.0);
  std::vector<LateralPath> paths;
  for (const Guide g : kAllGuides) {
    Planner planner(sc, sc.params, PlannerConfig{g, SamplingMode::kAdaptive, true});
    const PlanningResult r = planner.plan(in);
    ASSERT_TRUE(r.debug);
    EXPECT_EQ(r.path_source, PathSource::kQp) << to_string(g);
    const LateralPath& p = r.debug->path;
    const Corridor& c = r.debug->corridor;
    ASSERT_EQ(p.s.size(), c.s.size()) << to_string(g);
    const PotentialField& field = *r.debug->field;
    for (std::size_t i = 1; i < p.s.size(); ++i) {
      EXPECT_GE(p.l[i], c.l_min[i] - 1e-6) << to_string(g) << " s=" << p.s[i];
      EXPECT_LE(p.l[i], c.l_max[i] + 1e-6) << to_string(g) << " s=" << p.s[i];
      EXPECT_FALSE(field.in_obstacle(p.s[i], p.l[i], 0.0)) << to_string(g) << " s=" << p.s[i];
    }
    // Past obs_1 on its left.
    EXPECT_GT(p.eval(70.0), 0.55 + 0.95 + 0.95) << to_string(g);
    paths.push_back(p);
  }
  // The four guide lines give four different paths.
  for (std::size_t a = 0; a < paths.size(); ++a) {
    for (std::size_t b = a + 1; b < paths.size(); ++b) {
      double diff = 0.0;
      for (std::size_t i = 0; i < std::min(paths[a].l.size(), paths[b].l.size()); ++i) {
        diff = std::max(diff, std::abs(paths[a].l[i] - paths[b].l[i]));
      }
      EXPECT_GT(diff, 0.05) << to_string(kAllGuides[a]) << " vs " << to_string(kAllGuides[b]);
    }
  }
}

TEST(Planner, AdaptiveSamplingKeepsFewerPointsThanUniformOnBothPaperScenarios) {
  for (const char* name : {"paper_static", "paper_dynamic"}) {
    const Scenario sc = shipped(name);
    const PlanningInput in = input_at(sc, 50.0);
    Planner adaptive(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, true});
    Planner uniform(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kUniform, true});
    const PlanningResult a = adaptive.plan(in), u = uniform.plan(in);
    EXPECT_EQ(a.samples_total, u.samples_total) << name;
    EXPECT_LT(a.samples_kept, u.samples_kept) << name;
    // U_dyn thins the ST grid only where something moves (the two grids lie along different
    // paths, so their counts are not compared).
    auto high_potential = [](const PlanningResult& r) {
      const auto& samples = r.debug->st_grid->samples();
      return std::count_if(samples.begin(), samples.end(), [](const StSample& p) {
        return p.state == SampleState::kHighPotential;
      });
    };
    ASSERT_TRUE(a.debug && a.debug->st_grid && u.debug && u.debug->st_grid);
    EXPECT_EQ(high_potential(u), 0) << name;
    if (std::string(name) == "paper_dynamic") {
      EXPECT_GT(high_potential(a), 0);
    } else {
      EXPECT_EQ(high_potential(a), 0);
    }
  }
}

TEST(Planner, TrajectoryHasNoNaNAndStartsAtTheStitchedState) {
  const Scenario sc = shipped("paper_dynamic");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult r = planner.plan(input_at(sc, 30.0));
  ASSERT_FALSE(r.trajectory.empty());
  for (const TrajectoryPoint& p : r.trajectory.points) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading) &&
                std::isfinite(p.v) && std::isfinite(p.a) && std::isfinite(p.kappa));
  }
  EXPECT_NEAR(r.trajectory.points.front().s, 30.0, 1e-6);
  EXPECT_NEAR(r.trajectory.points.front().v, sc.ego.target_speed, 1e-6);
}

TEST(Planner, EveryStageIsTimedApartAndTheStagesFitInTheCycle) {
  // Prediction has its own column (it was counted in sampling); the stages are disjoint parts
  // of the cycle, so their sum cannot exceed it. paper_dynamic has a moving obstacle to predict.
  const Scenario sc = shipped("paper_dynamic");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult r = planner.plan(input_at(sc, 30.0));
  const StageTimings& ms = r.ms;
  for (const double stage : {ms.predict, ms.sampling, ms.dp_path, ms.corridor, ms.guide, ms.qp_path,
                             ms.st_graph, ms.dp_speed, ms.qp_speed}) {
    EXPECT_GT(stage, 0.0);
  }
  EXPECT_LE(ms.predict + ms.sampling + ms.dp_path + ms.corridor + ms.guide + ms.qp_path +
                ms.st_graph + ms.dp_speed + ms.qp_speed,
            ms.total);
}

TEST(Planner, StitchedTrajectoriesAreContinuousAcrossCycles) {
  // The ego follows each plan exactly (ideal tracking); each new plan must start where the
  // last one is at that time, in position, speed and acceleration.
  const Scenario sc = shipped("paper_static");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  PlanningInput in = input_at(sc, 40.0);
  Trajectory last;
  for (int k = 0; k < 40; ++k) {
    in.time = 0.1 * k;
    const PlanningResult r = planner.plan(in);
    ASSERT_FALSE(r.trajectory.empty());
    if (!last.empty()) {
      EXPECT_FALSE(r.replanned) << "cycle " << k;
      const TrajectoryPoint a = last.at(in.time), b = r.trajectory.points.front();
      EXPECT_NEAR(a.x, b.x, 1e-6) << "cycle " << k;
      EXPECT_NEAR(a.y, b.y, 1e-6) << "cycle " << k;
      EXPECT_NEAR(a.v, b.v, 1e-6) << "cycle " << k;
      EXPECT_NEAR(a.a, b.a, 1e-6) << "cycle " << k;
    }
    last = r.trajectory;
    in.ego = last.at(in.time + 0.1).cartesian();
    in.previous = handover(r);
  }
}

TEST(Planner, TheStartComesFromThePreviousCycleGivenAsInputNotFromHiddenState) {
  // Without a previous cycle in its input the planner replans from the measured state, even
  // right after a cycle whose trajectory the ego is on (it keeps no trajectory of its own);
  // handed over, that cycle is what the start stitches to.
  const Scenario sc = shipped("paper_static");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  PlanningInput in = input_at(sc, 20.0);
  const PlanningResult first = planner.plan(in);
  EXPECT_TRUE(first.replanned);
  in.time = 0.1;
  in.ego = first.trajectory.at(0.1).cartesian();
  in.ego.y += 0.3;  // within planner.stitch_lateral: a stitched start stays on the trajectory
  const PlanningResult fresh = planner.plan(in);
  EXPECT_TRUE(fresh.replanned);
  EXPECT_NEAR(fresh.start.l, first.trajectory.at(0.1).l + 0.3, 1e-6);
  in.previous = handover(first);
  const PlanningResult stitched = planner.plan(in);
  EXPECT_FALSE(stitched.replanned);
  EXPECT_NEAR(stitched.start.l, first.trajectory.at(0.1).l, 1e-6);
}

TEST(Planner, ReplansFromTheMeasuredStateWhenTheEgoDriftsAway) {
  const Scenario sc = shipped("paper_static");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  PlanningInput in = input_at(sc, 20.0);
  const PlanningResult first = planner.plan(in);
  in.time = 0.1;
  in.ego = first.trajectory.at(0.1).cartesian();
  in.ego.y += 0.8;  // beyond planner.stitch_lateral (0.5 m)
  in.previous = handover(first);
  const PlanningResult second = planner.plan(in);
  EXPECT_TRUE(second.replanned);
  EXPECT_NEAR(second.start.l, first.trajectory.at(0.1).l + 0.8, 1e-6);
}

TEST(Planner, TheDpSpeedReachesTheAccelerationLimitForAnyTargetSpeed) {
  // The planner narrows the DP's row spacing so that V_ref is a whole number of rows per
  // column. Its accelerations are whole multiples of ds/dt^2, so a spacing widened even 2 %
  // (9.72 m/s: 19.44 rows of 0.25 m rounded to 19) puts a_max = 2 m/s^2 out of reach and
  // halves the DP's acceleration. From a slow start on a free road, the DP must accelerate
  // within one step of a_max, and never beyond it.
  for (const double target : {5.0, 7.3, 9.72, 12.1, 14.9}) {
    Scenario sc = shipped("paper_static");
    sc.obstacles.clear();
    sc.ego.target_speed = target;
    sc.params.speed_qp.v_max = std::max(sc.params.speed_qp.v_max, target);
    Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, true});
    PlanningInput in = input_at(sc, 20.0);
    FrenetState f;
    f.s = 20.0;
    f.s_dot = 1.0;
    in.ego = to_cartesian(sc.reference_line, f);
    const PlanningResult r = planner.plan(in);
    ASSERT_TRUE(r.debug && r.debug->dp_speed.ok) << target;
    const SpeedProfile& dp = r.debug->dp_speed.profile;
    const double dt = sc.params.st_sampling.dt;
    const double step = sc.params.st_sampling.ds / (dt * dt);  // the configured resolution
    double a_peak = -1e9;
    for (std::size_t k = 2; k < dp.s.size(); ++k) {
      a_peak = std::max(a_peak, (dp.s[k] - 2.0 * dp.s[k - 1] + dp.s[k - 2]) / (dt * dt));
    }
    // a_max is two configured steps; narrowing the rows (10-30 per column here) shortens a
    // step by under a tenth, so two steps stay within 0.2 m/s^2 of a_max. A widened spacing
    // leaves one step, about a_max / 2.
    EXPECT_GE(a_peak, sc.params.speed_qp.a_max - 0.5 * step) << "target " << target << " m/s";
    EXPECT_LE(a_peak, sc.params.speed_qp.a_max + 1e-6) << "target " << target << " m/s";
  }
}

TEST(Planner, AStoppedEgoWithACarClosingFromBehindInItsLaneStillFindsItsWayAhead) {
  // The time mapping places a car from behind that is faster than a stopped ego at the ego's
  // own stations ahead; planned for by the path stages, it shut the ego's lane and the ego
  // stood (no_path) until the car ran into it. The path stages leave such a follower out; the
  // speed stage keeps it (its region rises from below), and one behind in the other lane
  // stays in for both.
  Scenario sc = shipped("paper_static");
  sc.obstacles.clear();
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, true});
  PlanningInput in;
  FrenetState f;
  f.s = 60.0;
  in.ego = to_cartesian(sc.reference_line, f);  // standing in the right lane's centre
  const auto car = [&](const char* id, double s, double l) {
    ObstacleState o;
    o.id = id;
    frenet_to_xy(sc.reference_line, s, l, o.x, o.y);
    o.heading = sc.reference_line.at(s).heading;
    o.speed = 4.0;
    o.length = 4.8;
    o.width = 1.9;
    o.mass = 1500.0;
    return o;
  };
  in.obstacles.push_back(car("follower", 60.0 - 4.8 - 6.0, 0.2));
  in.obstacles.push_back(car("beside_behind", 60.0 - 4.8 - 6.0, sc.road.lane_width));
  const PlanningResult r = planner.plan(in);
  EXPECT_EQ(r.path_source, PathSource::kQp) << to_string(r.reason);
  EXPECT_NE(r.status, PlanStatus::kStop) << to_string(r.reason);
  EXPECT_GT(r.trajectory.points.back().s, 60.0 + 10.0);
  ASSERT_TRUE(r.debug && r.debug->field);
  const auto& seen = r.debug->field->obstacles();
  EXPECT_EQ(seen.size(), 1u);
  EXPECT_TRUE(!seen.empty() && seen.front().id == "beside_behind");
  EXPECT_EQ(r.debug->obstacles.size(), 2u);  // the speed stage's
}

TEST(Planner, CycleSeedsArePinnedAndDifferPerCycleAndRun) {
  // The RRT of cycle 5 of a run with seed 1 draws from this seed in every build and on every
  // machine (splitmix64 in fixed-width integers); changing cycle_seed changes every RRT run.
  EXPECT_EQ(cycle_seed(1, 5), 0xe65a4c6e30fb41fdull);
  EXPECT_NE(cycle_seed(1, 5), cycle_seed(1, 6));
  EXPECT_NE(cycle_seed(1, 5), cycle_seed(2, 5));
}

}  // namespace
}  // namespace apfplan
