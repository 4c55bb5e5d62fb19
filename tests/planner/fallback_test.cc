// The planner's fallbacks (issue "Reliability"), each forced on purpose: a blocked road, QPs
// that cannot converge, a speed DP with no way forward, an obstacle that appears inside the
// safety margin. Whatever happens, the cycle returns a finite, kinematically bounded
// trajectory, and the status and sources (the ego.csv columns status, path_source,
// speed_source) say which fallback ran.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planner/planner.h"
#include "core/scenario/scenario.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

using testing::shipped;

ObstacleState obstacle_at(const Scenario& sc, const std::string& id, double s, double l,
                          double length, double width) {
  ObstacleState st;
  st.id = id;
  st.kind = ObstacleKind::kVehicle;
  frenet_to_xy(sc.reference_line, s, l, st.x, st.y);
  st.heading = sc.reference_line.at(s).heading;
  st.length = length;
  st.width = width;
  st.mass = 1500.0;
  return st;
}

// The ego at station s on its lane centre at speed v; the scenario's obstacles where they
// stand at t = 0 (all static in the scenarios used here).
PlanningInput cruising_at(const Scenario& sc, double s, double v) {
  PlanningInput in;
  FrenetState f;
  f.s = s;
  f.s_dot = v;
  in.ego = to_cartesian(sc.reference_line, f);
  for (const auto& o : sc.obstacles) {
    in.obstacles.push_back(obstacle_at(sc, o.id, o.s, o.l, o.length, o.width));
  }
  return in;
}

// Finite everywhere, time increasing, 0 <= v, positions that move by no more than v dt, and
// the acceleration within the speed planner's limits: exactly on a path along the reference
// line (stretch = 1), within `stretch` times them on an offset path (the speed planner limits
// s'' along the reference line; along a path with slope l' the Cartesian speed is
// s' sqrt(1 + l'^2), so its derivative differs by a few per cent).
void expect_kinematically_bounded(const Trajectory& traj, const Params& p, double stretch = 1.0,
                                  double a_min = 0.0) {
  if (a_min == 0.0) a_min = p.speed_qp.a_min;
  ASSERT_GE(traj.points.size(), 2u);
  for (std::size_t i = 0; i < traj.points.size(); ++i) {
    const TrajectoryPoint& q = traj.points[i];
    ASSERT_TRUE(std::isfinite(q.t) && std::isfinite(q.x) && std::isfinite(q.y) &&
                std::isfinite(q.heading) && std::isfinite(q.kappa) && std::isfinite(q.v) &&
                std::isfinite(q.a) && std::isfinite(q.s) && std::isfinite(q.l))
        << "point " << i;
    EXPECT_GE(q.v, -1e-6) << "point " << i;
    EXPECT_GE(q.a, stretch * a_min - 1e-3) << "point " << i;
    EXPECT_LE(q.a, stretch * p.speed_qp.a_max + 1e-3) << "point " << i;
    if (i > 0) {
      const TrajectoryPoint& r = traj.points[i - 1];
      const double dt = q.t - r.t;
      ASSERT_GT(dt, 0.0) << "point " << i;
      EXPECT_LE(std::hypot(q.x - r.x, q.y - r.y), std::max(q.v, r.v) * dt + 1e-3) << "point " << i;
    }
  }
}

double stop_station(const Trajectory& traj) {
  for (const TrajectoryPoint& q : traj.points) {
    if (q.v < 1e-3) return q.s;
  }
  return std::numeric_limits<double>::infinity();
}

TEST(Fallback, BlockedRoadWithNoPathGivesAStopWithinTheDecelerationLimit) {
  // Barriers across both lanes at s = 80 m (1 m long); the ego at s = 65 m at 5 m/s, its
  // front 12 m short of them. Every DP edge to the first station (20 m on) runs through the
  // barriers, so no path exists: the cycle brakes at the deceleration limit (after the
  // jerk-limited ramp, 5.5 m in all), along the reference line, and stops short of them.
  const Scenario sc = shipped("blocked_road");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult r = planner.plan(cruising_at(sc, 65.0, 5.0));
  EXPECT_EQ(r.status, PlanStatus::kStop);
  EXPECT_EQ(r.reason, PlanReason::kNoPath);
  EXPECT_EQ(r.path_source, PathSource::kNone);
  EXPECT_EQ(r.speed_source, SpeedSource::kStop);
  // Neither QP ran (no corridor, no DP speed on a path): not run, not a numerical error.
  EXPECT_EQ(r.path_qp_status, QpStatus::kNotRun);
  EXPECT_EQ(r.speed_qp_status, QpStatus::kNotRun);
  expect_kinematically_bounded(r.trajectory, sc.params);
  EXPECT_LT(r.trajectory.points.back().v, 1e-3);
  EXPECT_LT(stop_station(r.trajectory) + 0.5 * sc.ego.length, 80.0 - 0.5);
  for (const TrajectoryPoint& q : r.trajectory.points) EXPECT_NEAR(q.l, 0.0, 1e-9);
}

TEST(Fallback, QpsThatCannotConvergeFallBackToTheDpPathAndTheDpSpeed) {
  // One interior-point iteration cannot solve either QP: on the free road behind obs_2 the
  // cycle keeps the DP's path and speed profile and reports a fallback.
  const Scenario sc = shipped("paper_static");
  Params p = sc.params;
  p.solver.max_iterations = 1;
  Planner planner(sc, p, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult r = planner.plan(cruising_at(sc, 150.0, sc.ego.target_speed));
  EXPECT_EQ(r.status, PlanStatus::kFallback);
  EXPECT_EQ(r.reason, PlanReason::kQpIterationCap);
  EXPECT_EQ(r.path_source, PathSource::kDp);
  EXPECT_EQ(r.speed_source, SpeedSource::kDp);
  EXPECT_EQ(r.path_qp_status, QpStatus::kMaxIterations);
  EXPECT_EQ(r.speed_qp_status, QpStatus::kMaxIterations);
  expect_kinematically_bounded(r.trajectory, p);
  // The DP speed holds the target speed on the free road.
  EXPECT_NEAR(r.trajectory.points.back().v, sc.ego.target_speed, 0.5);
}

TEST(Fallback, NoComfortableProfileThroughAWallJustAheadGivesAnEmergencyStop) {
  // A wall across the road 4 m ahead of the ego's front at 9.72 m/s: no speed profile of the
  // DP keeps clear of it, and neither does the stop at a_min (16.7 m with its jerk ramp), so
  // the cycle brakes at vehicle.a_emergency and says emergency (the contact is predicted even
  // so: 6.9 m at -8 m/s^2 after the 40 m/s^3 ramp; it is as short as the vehicle allows).
  const Scenario sc = shipped("paper_static");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  PlanningInput in = cruising_at(sc, 40.0, sc.ego.target_speed);
  in.obstacles.push_back(
      obstacle_at(sc, "wall_r", 40.0 + 0.5 * sc.ego.length + 4.5, 0.0, 1.0, 3.5));
  in.obstacles.push_back(
      obstacle_at(sc, "wall_l", 40.0 + 0.5 * sc.ego.length + 4.5, 3.5, 1.0, 3.5));
  const PlanningResult r = planner.plan(in);
  EXPECT_EQ(r.status, PlanStatus::kEmergency);
  EXPECT_EQ(r.reason, PlanReason::kEmergency);
  EXPECT_EQ(r.speed_source, SpeedSource::kStop);
  expect_kinematically_bounded(r.trajectory, sc.params, 1.0, sc.params.vehicle.a_emergency);
  // It does brake harder than the comfortable limit allows.
  double a_least = 0.0;
  for (const TrajectoryPoint& q : r.trajectory.points) a_least = std::min(a_least, q.a);
  EXPECT_NEAR(a_least, sc.params.vehicle.a_emergency, 1e-6);
  // Braking from the first point on, down to a stop.
  EXPECT_LT(r.trajectory.points.back().v, 1e-3);
  EXPECT_LT(r.trajectory.points[5].v, r.trajectory.points.front().v);
}

TEST(Fallback, AnObstacleAppearingInsideTheSafetyMarginStillGivesABoundedTrajectory) {
  // A car appears beside the ego's front corner, 0.2 m off its side (inside every buffer):
  // whatever the stages make of it, the trajectory is finite and kinematically bounded.
  const Scenario sc = shipped("paper_static");
  for (const Guide guide : kAllGuides) {
    Planner planner(sc, sc.params, PlannerConfig{guide, SamplingMode::kAdaptive, false});
    PlanningInput in = cruising_at(sc, 40.0, sc.ego.target_speed);
    in.obstacles.push_back(
        obstacle_at(sc, "cut_in", 42.0, 0.5 * sc.ego.width + 0.2 + 0.95, 4.8, 1.9));
    const PlanningResult r = planner.plan(in);
    SCOPED_TRACE(std::string(to_string(guide)) + ": status " + std::string(to_string(r.status)));
    expect_kinematically_bounded(r.trajectory, sc.params, 1.05);
  }
}

// l of a trajectory at station s (linear between its points; it must cover s).
double lateral_at(const Trajectory& traj, double s) {
  const auto& pts = traj.points;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].s >= s) {
      const double f =
          pts[i].s > pts[i - 1].s ? (s - pts[i - 1].s) / (pts[i].s - pts[i - 1].s) : 1.0;
      return pts[i - 1].l + f * (pts[i].l - pts[i - 1].l);
    }
  }
  ADD_FAILURE() << "station " << s << " beyond the trajectory's end " << pts.back().s;
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(Fallback, NoPathAfterAPathStopsAlongTheLastPath) {
  // Cycle 1 at s = 50 m swerves left to pass obs_1 (s = 70 m). Cycle 2, 0.1 s later on that
  // trajectory, finds walls across the band 16.5 m ahead of the ego's front: no path. Its stop
  // keeps to the lateral path of cycle 1 (straightening out instead would drive into what
  // the last path went around) and still brakes within the limits.
  const Scenario sc = shipped("paper_static");
  Planner planner(sc, sc.params, PlannerConfig{Guide::kApf, SamplingMode::kAdaptive, false});
  const PlanningResult first = planner.plan(cruising_at(sc, 50.0, sc.ego.target_speed));
  ASSERT_EQ(first.path_source, PathSource::kQp);
  PlanningInput in = cruising_at(sc, 50.0, sc.ego.target_speed);
  in.time = 0.1;
  in.ego = to_cartesian(sc.reference_line, first.trajectory.at(0.1).frenet());
  const double wall_s = first.trajectory.at(0.1).s + 0.5 * sc.ego.length + 17.0;
  in.obstacles.push_back(obstacle_at(sc, "wall_r", wall_s, 0.0, 1.0, 3.5));
  in.obstacles.push_back(obstacle_at(sc, "wall_l", wall_s, 3.5, 1.0, 3.5));
  in.previous = handover(first);
  const PlanningResult r = planner.plan(in);
  EXPECT_EQ(r.status, PlanStatus::kStop);
  EXPECT_EQ(r.path_source, PathSource::kNone);
  EXPECT_EQ(r.speed_source, SpeedSource::kStop);
  // A swerving path: the Cartesian acceleration adds s'^2 l' l'' / sqrt(1 + l'^2) to the
  // along-road one (see above), up to 17 % with the band line's full-weight walls; the speed
  // planner's own quantity, s'' along the reference line, keeps the limit itself.
  expect_kinematically_bounded(r.trajectory, sc.params, 1.2);
  const auto& pts = r.trajectory.points;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double dt0 = pts[i].t - pts[i - 1].t, dt1 = pts[i + 1].t - pts[i].t;
    const double s_ddot = 2.0 * ((pts[i + 1].s - pts[i].s) / dt1 - (pts[i].s - pts[i - 1].s) / dt0) / (dt0 + dt1);
    if (pts[i + 1].v > 1e-3) {
      EXPECT_GE(s_ddot, sc.params.speed_qp.a_min - 0.05) << "point " << i;
    }
  }
  EXPECT_LT(r.trajectory.points.back().v, 1e-3);
  for (const TrajectoryPoint& q : r.trajectory.points) {
    EXPECT_NEAR(q.l, lateral_at(first.trajectory, q.s), 0.02) << "s = " << q.s;
  }
  // The last path does swerve over the stopping distance (a held lateral offset would not).
  EXPECT_GT(r.trajectory.points.back().l - r.trajectory.points.front().l, 0.1);
  EXPECT_LT(stop_station(r.trajectory) + 0.5 * sc.ego.length, wall_s - 0.5);
}

}  // namespace
}  // namespace apfplan
