// Cycle statuses that tell the truth (issue 15): each non-ok cycle names its reason, a relaxed
// region bound or an unsolved RRT is a fallback, a QP that did not run says so, and a predicted
// contact that no comfortable profile avoids is an emergency.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/geometry/box.h"
#include "core/planner/planner.h"
#include "core/scenario/scenario.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

using testing::shipped;

// The ego at station s on the lane centre at speed v, with the given obstacles only.
PlanningInput ego_at(const Scenario& sc, double s, double v, std::vector<ObstacleState> obstacles) {
  PlanningInput in;
  FrenetState f;
  f.s = s;
  f.s_dot = v;
  in.ego = to_cartesian(sc.reference_line, f);
  in.obstacles = std::move(obstacles);
  return in;
}

// A pedestrian (0.6 x 0.6 m) at (s, l) walking across the road (+l) at `speed`.
ObstacleState walker(const Scenario& sc, double s, double l, double speed) {
  ObstacleState o;
  o.id = "walker";
  o.kind = ObstacleKind::kPedestrian;
  frenet_to_xy(sc.reference_line, s, l, o.x, o.y);
  o.heading = sc.reference_line.at(s).heading + 0.5 * std::numbers::pi;
  o.speed = speed;
  o.length = 0.6;
  o.width = 0.6;
  o.mass = 70.0;
  return o;
}

TEST(PlanStatus, AFreeRoadIsOkWithNoReason) {
  const Scenario sc = shipped("paper_static");
  for (const Guide g : kAllGuides) {
    Planner planner(sc, sc.params, PlannerConfig{g, SamplingMode::kAdaptive, false});
    const PlanningResult r = planner.plan(ego_at(sc, 150.0, sc.ego.target_speed, {}));
    EXPECT_EQ(r.status, PlanStatus::kOk) << to_string(g);
    EXPECT_EQ(r.reason, PlanReason::kNone) << to_string(g);
    EXPECT_EQ(r.path_qp_status, QpStatus::kOptimal) << to_string(g);
    EXPECT_EQ(r.speed_qp_status, QpStatus::kOptimal) << to_string(g);
  }
}

TEST(PlanStatus, ACurveTooNearToSlowForIsAFallbackThatSaysTheSpeedLimitIsExceeded) {
  // curved_static's arc (kappa = 1/150 m from s = 60 m) with speed_qp.lat_acc_max = 0.5 m/s^2:
  // its limit is sqrt(0.5 * 150) = 8.66 m/s. From 15 m/s, 10 m before the arc, no braking
  // within a_min = -4 m/s^2 gets below sqrt(15^2 - 2 * 4 * 10) = 12.0 m/s there: the speed QP
  // can only raise its bound to the hardest stop, and the cycle must not call that ok. 60 m
  // before the arc it slows in time: ok.
  Scenario sc = shipped("curved_static");
  sc.params.speed_qp.lat_acc_max = 0.5;
  for (const double s0 : {50.0, 0.0}) {
    SCOPED_TRACE(s0);
    Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
    const PlanningResult r = planner.plan(ego_at(sc, s0, 15.0, {}));
    EXPECT_EQ(r.speed_source, SpeedSource::kQp);
    EXPECT_EQ(r.speed_qp_status, QpStatus::kOptimal);
    if (s0 > 0.0) {
      EXPECT_EQ(r.status, PlanStatus::kFallback);
      EXPECT_EQ(r.reason, PlanReason::kSpeedLimitExceeded);
    } else {
      EXPECT_EQ(r.status, PlanStatus::kOk);
      EXPECT_EQ(r.reason, PlanReason::kNone);
    }
  }
}

TEST(PlanStatus, ARelaxedYieldBoundIsAFallbackWithItsReason) {
  // A pedestrian crossing slowly (0.6 m/s) in the middle of the lane, its near edge 1.0 m
  // beyond where the hardest comfortable stop from 9.72 m/s (16.67 m) puts the ego's front.
  // Its ST region, grown by the least gap (0.74 m) and half the ego width, begins 0.69 m
  // before that edge: no comfortable profile stays below it, so the speed QP moves the yield
  // bound up to the stop. The stop itself keeps more than the least gap from the pedestrian:
  // no contact, no emergency; the cycle is a fallback that says why. (0.5 m beyond, the stop
  // would come nearer than the least gap, which the contact check counts as touching: an
  // emergency; see the end.)
  const Scenario sc = shipped("paper_static");
  const double s0 = 150.0, stop = 16.67;
  const double near_edge = s0 + 0.5 * sc.ego.length + stop + 1.0;
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult r =
      planner.plan(ego_at(sc, s0, sc.ego.target_speed, {walker(sc, near_edge + 0.3, 0.0, 0.6)}));
  EXPECT_EQ(r.status, PlanStatus::kFallback);
  EXPECT_EQ(r.reason, PlanReason::kYieldBoundsRelaxed);
  EXPECT_EQ(r.speed_source, SpeedSource::kQp);
  EXPECT_EQ(r.speed_qp_status, QpStatus::kOptimal);
  // It brakes hard, and its footprint never meets the pedestrian's as predicted (walking on
  // across at 0.6 m/s; the straight road's Frenet frame is the plane's).
  double v_least = sc.ego.target_speed;
  for (const TrajectoryPoint& q : r.trajectory.points) {
    v_least = std::min(v_least, q.v);
    const double t = q.t - r.trajectory.points.front().t;
    const OrientedBox ego{q.s, q.l, q.heading, sc.ego.length, sc.ego.width};
    const OrientedBox ped{near_edge + 0.3, 0.6 * t, 0.5 * std::numbers::pi, 0.6, 0.6};
    EXPECT_FALSE(boxes_intersect(ego, ped)) << "t = " << t;
  }
  EXPECT_LT(v_least, 3.0);
  // Half a metre nearer, the comfortable stop ends 0.5 m from it, below the least gap.
  Planner nearer(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult e = nearer.plan(
      ego_at(sc, s0, sc.ego.target_speed, {walker(sc, near_edge - 0.5 + 0.3, 0.0, 0.6)}));
  EXPECT_EQ(e.status, PlanStatus::kEmergency);
  EXPECT_EQ(e.reason, PlanReason::kEmergency);
}

TEST(PlanStatus, AnRrtThatDoesNotReachItsGoalIsAFallbackWithItsReason) {
  // Ten RRT iterations of at most 6 m cannot reach a goal 80 m ahead: the guide line is the
  // tree's path to its node nearest the goal, held at its last l. With the default 3,000 the
  // same free road is ok.
  const Scenario sc = shipped("paper_static");
  Params few = sc.params;
  few.rrt.max_iterations = 10;
  Planner planner(sc, few, PlannerConfig{Guide::kRrt, SamplingMode::kAdaptive, true});
  const PlanningResult r = planner.plan(ego_at(sc, 150.0, sc.ego.target_speed, {}));
  ASSERT_TRUE(r.debug);
  EXPECT_FALSE(r.debug->guide.rrt_solved);
  EXPECT_EQ(r.status, PlanStatus::kFallback);
  EXPECT_EQ(r.reason, PlanReason::kRrtUnsolved);
  EXPECT_EQ(r.path_source, PathSource::kQp);  // the QP still ran, on the partial guide line
  Planner full(sc, sc.params, PlannerConfig{Guide::kRrt, SamplingMode::kAdaptive, true});
  const PlanningResult ok = full.plan(ego_at(sc, 150.0, sc.ego.target_speed, {}));
  EXPECT_TRUE(ok.debug->guide.rrt_solved);
  EXPECT_EQ(ok.status, PlanStatus::kOk);
  EXPECT_EQ(ok.reason, PlanReason::kNone);
}

TEST(PlanStatus, ADpSpeedWithNoAnswerLeavesTheSpeedQpNotRun) {
  // Walls across both lanes 3 m ahead of the ego's front: a path exists to them, no DP speed
  // node keeps 0.5 m from them, so the speed QP never runs; whatever the stop reaches, the
  // status names the worst of it.
  const Scenario sc = shipped("paper_static");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  std::vector<ObstacleState> walls;
  for (const double l : {0.0, 3.5}) {
    ObstacleState w;
    w.id = l == 0.0 ? "wall_r" : "wall_l";
    w.kind = ObstacleKind::kBarrier;
    frenet_to_xy(sc.reference_line, 150.0 + 0.5 * sc.ego.length + 3.5, l, w.x, w.y);
    w.heading = sc.reference_line.at(150.0).heading;
    w.length = 1.0;
    w.width = 3.5;
    w.mass = 1000.0;
    walls.push_back(w);
  }
  const PlanningResult r = planner.plan(ego_at(sc, 150.0, sc.ego.target_speed, walls));
  EXPECT_EQ(r.speed_qp_status, QpStatus::kNotRun);
  EXPECT_EQ(r.speed_source, SpeedSource::kStop);
  EXPECT_TRUE(r.status == PlanStatus::kStop || r.status == PlanStatus::kEmergency);
  EXPECT_TRUE(r.reason == PlanReason::kNoPath || r.reason == PlanReason::kNoSpeedProfile ||
              r.reason == PlanReason::kEmergency)
      << to_string(r.reason);
}

TEST(PlanReasonText, EveryReasonHasItsOwnWordAndNoneIsLast) {
  std::vector<std::string> words;
  for (const PlanReason r : kAllPlanReasons) {
    const std::string w(to_string(r));
    EXPECT_NE(w, "?");
    EXPECT_EQ(w.find_first_of(" ,\"\n"), std::string::npos) << w;  // one CSV word
    for (const auto& seen : words) EXPECT_NE(seen, w);
    words.push_back(w);
  }
  EXPECT_EQ(words.back(), "none");
  EXPECT_EQ(to_string(PlanStatus::kEmergency), "emergency");
  EXPECT_EQ(to_string(QpStatus::kNotRun), "not_run");
  EXPECT_EQ(qp_reason(QpStatus::kNotRun), PlanReason::kNone);
  EXPECT_EQ(qp_reason(QpStatus::kInfeasible), PlanReason::kQpInfeasible);
}

}  // namespace
}  // namespace apfplan
