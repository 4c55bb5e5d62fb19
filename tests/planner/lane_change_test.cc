// The gap check of a lane change and the lane kept from cycle to cycle (core/planner/lane_change.h),
// against hand-computed gaps on a three-lane road (edges -5.25, -1.75, 1.75, 5.25).
#include "core/planner/lane_change.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "core/solver/piecewise_jerk.h"
#include "core/solver/qp_solver.h"

namespace apfplan {
namespace {

const std::vector<double> kThreeLanes = {-5.25, -1.75, 1.75, 5.25};

PredictedObstacle gap_car(const char* id, double s, double l, double v) {
  PredictedObstacle o;
  o.id = id;
  o.kind = ObstacleKind::kVehicle;
  o.length = 4.0;
  o.width = 1.8;
  o.s = s;
  o.l = l;
  o.s_dot = v;
  o.dynamic = v > 0.0;
  return o;
}

GapSpec gap_spec() {
  GapSpec g;
  g.ego_length = 4.0;
  g.ego_width = 1.8;
  g.time_gap = 1.0;
  g.gap_min = 2.0;
  g.decel = 4.0;
  g.lateral_min = 0.8;
  return g;
}

TEST(LaneChange, RequiredGapIsIdmsDesiredGapPlusTheStopDifference) {
  // 2 + 20 * 1 + (400 - 100) / 8 = 59.5 m; a faster leader adds nothing.
  EXPECT_DOUBLE_EQ(required_gap(20.0, 10.0, gap_spec()), 59.5);
  EXPECT_DOUBLE_EQ(required_gap(10.0, 20.0, gap_spec()), 12.0);
  EXPECT_DOUBLE_EQ(required_gap(0.0, 0.0, gap_spec()), 2.0);
}

TEST(LaneChange, ACarAheadInTheLaneIsAcceptedFromTheRequiredGapOn) {
  // Ego at s 100, 15 m/s; the leader at 10 m/s needs 2 + 15 + (225 - 100) / 8 = 32.625 m
  // bumper to bumper, i.e. its centre at 100 + 4 + 32.625.
  const double at = 100.0 + 4.0 + 32.625;
  EXPECT_TRUE(check_gap({gap_car("a", at + 0.01, 3.5, 10.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  const GapCheck refused = check_gap({gap_car("a", at - 0.01, 3.5, 10.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec());
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.blocker, "a");
  EXPECT_NEAR(refused.ahead, 32.615, 1e-9);
}

TEST(LaneChange, ACarClosingFromBehindNeedsItsOwnStoppingGap) {
  // The follower at 25 m/s behind an ego at 15: 2 + 25 + (625 - 225) / 8 = 77 m.
  const double at = 100.0 - 4.0 - 77.0;
  EXPECT_TRUE(check_gap({gap_car("b", at - 0.01, 3.5, 25.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  EXPECT_FALSE(check_gap({gap_car("b", at + 0.01, 3.5, 25.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  // A slower car as far behind leaves enough.
  EXPECT_TRUE(check_gap({gap_car("b", at + 0.01, 3.5, 10.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
}

TEST(LaneChange, ACarBesideTheEgoRefusesAndOneTwoLanesOverOnlyWhenTooNear) {
  EXPECT_FALSE(check_gap({gap_car("c", 101.0, 3.5, 15.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  // Two lanes over (centre 7.0): the gap to an ego at 3.5 is 3.5 - 1.8 = 1.7 m >= 0.8.
  EXPECT_TRUE(check_gap({gap_car("d", 100.0, 7.0, 15.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  // Straddling the far lane line, overlapping the lane by 0.2 m < kLaneOverlap (centre
  // 5.25 - 0.2 + 0.9): a lateral gap of 5.95 - 3.5 - 1.8 = 0.65 m, below the margin of 0.8.
  EXPECT_FALSE(check_gap({gap_car("e", 100.0, 5.95, 15.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  EXPECT_TRUE(check_gap({gap_car("e", 100.0, 5.95 + 0.2, 15.0)}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
  // Pedestrians and cyclists are the speed planner's.
  PredictedObstacle walker = gap_car("f", 100.0, 3.5, 1.0);
  walker.kind = ObstacleKind::kPedestrian;
  EXPECT_TRUE(check_gap({walker}, 100.0, 15.0, 1.75, 5.25, gap_spec()).accepted);
}

// Whether a rest-to-rest lateral move of d fits within `length` at |l''| <= ddl_max and
// |l'''| <= dddl_max, as a second solver (Ipopt) finds it: the piecewise-jerk problem of the
// path QP, with l held at d over the last stations.
bool move_fits(double d, double ddl_max, double dddl_max, double length) {
  constexpr double kDelta = 0.1;
  constexpr int kHeld = 10;
  PiecewiseJerkSpec spec;
  spec.n = static_cast<int>(std::ceil(length / kDelta)) + kHeld + 1;
  spec.delta = kDelta;
  const auto n = static_cast<std::size_t>(spec.n);
  spec.x_lower.assign(n, -1e3);
  spec.x_upper.assign(n, 1e3);
  for (std::size_t i = n - kHeld - 1; i < n; ++i) spec.x_lower[i] = spec.x_upper[i] = d;
  spec.dx_lower.assign(n, -1e3);
  spec.dx_upper.assign(n, 1e3);
  spec.ddx_lower.assign(n, -ddl_max);
  spec.ddx_upper.assign(n, ddl_max);
  spec.dddx_max = dddl_max;
  spec.x_ref.assign(n, 0.0);
  spec.w_x_ref.assign(n, 0.0);
  spec.w_dddx = 1.0;
  SolverParams sp;
  sp.backend = QpBackend::kIpopt;
  sp.max_iterations = 3000;
  sp.tolerance = 1e-9;
  const auto solver = make_qp_solver(QpBackend::kIpopt, sp);
  return solver->solve(build_piecewise_jerk_qp(spec), nullptr).status == QpStatus::kOptimal;
}

TEST(LaneChange, ALateralMoveNeedsTheDistanceASecondSolverFinds) {
  // Without the l'' bound: the bang-bang (32 d / J)^(1/3).
  EXPECT_NEAR(lateral_move_distance(3.4, 1e9, 0.002), std::cbrt(32.0 * 3.4 / 0.002), 1e-9);
  EXPECT_NEAR(lateral_move_distance(-3.4, 1e9, 0.002), lateral_move_distance(3.4, 1e9, 0.002), 1e-12);
  // Where the bang-bang peak l'' = J D / 4 meets the bound, both forms agree.
  const double bb = std::cbrt(32.0 * 3.4 / 0.002);
  EXPECT_NEAR(lateral_move_distance(3.4, 0.002 * bb / 4.0 * (1.0 - 1e-12), 0.002), bb, 1e-6);
  // One US-101 lane at 16.7 m/s (l'' <= 2.5 / 16.7^2, l''' <= 0.002: the l'' bound binds),
  // the same with a loose l'' bound, and a short sharp move: each fits in 4 % more than the
  // distance and not in 4 % less, as Ipopt finds.
  for (const auto& [d, a, j] : {std::array<double, 3>{3.4, 2.5 / (16.7 * 16.7), 0.002},
                               std::array<double, 3>{3.4, 0.2, 0.002},
                               std::array<double, 3>{1.0, 0.004, 0.01}}) {
    const double length = lateral_move_distance(d, a, j);
    EXPECT_TRUE(move_fits(d, a, j, 1.04 * length)) << d << " " << a << " " << j << ": " << length;
    EXPECT_FALSE(move_fits(d, a, j, 0.96 * length)) << d << " " << a << " " << j << ": " << length;
  }
  EXPECT_GT(lateral_move_distance(3.4, 2.5 / (16.7 * 16.7), 0.002), bb);
}

TEST(LaneChange, LaneOfFindsTheLaneHoldingAnOffset) {
  EXPECT_EQ(lane_of(kThreeLanes, 0.0), 1);
  EXPECT_EQ(lane_of(kThreeLanes, -3.0), 0);
  EXPECT_EQ(lane_of(kThreeLanes, 5.0), 2);
  EXPECT_EQ(lane_of(kThreeLanes, 6.0), -1);
}

TEST(LaneChange, WithoutAGoalLaneTheReferenceLineIsKeptExactly) {
  LaneKeeper keeper;
  for (int i = 0; i < 3; ++i) {
    const LaneDecision d = keeper.update(kThreeLanes, 100.0 + i, 0.3, 15.0, {}, {}, gap_spec());
    EXPECT_EQ(d.l_ref, 0.0);
    EXPECT_FALSE(d.changing);
  }
  // A goal in the reference line's lane: nothing to change either.
  EXPECT_EQ(keeper.update(kThreeLanes, 110.0, 0.3, 15.0, {0.5}, {}, gap_spec()).l_ref, 0.0);
}

TEST(LaneChange, AChangeWaitsForTheGapThenGoesOneLaneAtATime) {
  LaneKeeper keeper;
  const std::vector<double> goal = {-3.5};  // the right lane
  // A car beside in the right lane: refused, the reference lane kept.
  LaneDecision d = keeper.update(kThreeLanes, 100.0, 0.0, 15.0, goal, {gap_car("x", 100.0, -3.5, 15.0)}, gap_spec());
  EXPECT_FALSE(d.started);
  EXPECT_EQ(d.l_ref, 0.0);
  // Gone: the change starts, J_ref pulls to the right lane's centre.
  d = keeper.update(kThreeLanes, 101.0, 0.0, 15.0, goal, {}, gap_spec());
  EXPECT_TRUE(d.started);
  EXPECT_TRUE(d.changing);
  EXPECT_DOUBLE_EQ(d.l_ref, -3.5);
  // Under way while the ego's footprint is not inside the new lane (half width 0.9 m); done
  // once it is.
  d = keeper.update(kThreeLanes, 102.0, -1.0, 15.0, goal, {}, gap_spec());
  EXPECT_TRUE(d.changing);
  EXPECT_FALSE(d.started);
  EXPECT_DOUBLE_EQ(d.leaving_l, 0.0);
  d = keeper.update(kThreeLanes, 103.0, -2.6, 15.0, goal, {}, gap_spec());
  EXPECT_TRUE(d.changing);
  d = keeper.update(kThreeLanes, 103.5, -2.7, 15.0, goal, {}, gap_spec());
  EXPECT_FALSE(d.changing);
  EXPECT_TRUE(std::isnan(d.leaving_l));
  EXPECT_DOUBLE_EQ(d.l_ref, -3.5);
  // In a goal lane: kept, whatever comes.
  d = keeper.update(kThreeLanes, 104.0, -3.4, 15.0, goal, {gap_car("y", 104.0, 0.0, 15.0)}, gap_spec());
  EXPECT_DOUBLE_EQ(d.l_ref, -3.5);
  EXPECT_FALSE(d.changing);
}

TEST(LaneChange, AChangeIsAbortedWhenACarClosesFromBehindBeforeTheEgoIsAcross) {
  LaneKeeper keeper;
  const std::vector<double> goal = {3.5};
  LaneDecision d = keeper.update(kThreeLanes, 100.0, 0.0, 15.0, goal, {gap_car("z", 10.0, 3.5, 25.0)}, gap_spec());
  ASSERT_TRUE(d.started);
  // The follower at 25 m/s is now 40 m behind the ego's rear: below half the time gap and
  // s0 plus the stop difference (1 + 12.5 + 50 = 63.5 m): back to the lane it left.
  d = keeper.update(kThreeLanes, 102.0, 0.8, 15.0, goal, {gap_car("z", 102.0 - 4.0 - 40.0, 3.5, 25.0)}, gap_spec());
  EXPECT_TRUE(d.aborted);
  EXPECT_FALSE(d.changing);
  EXPECT_EQ(d.l_ref, 0.0);
  // Once across the lane line it is finished, not aborted.
  LaneKeeper across;
  ASSERT_TRUE(across.update(kThreeLanes, 100.0, 0.0, 15.0, goal, {}, gap_spec()).started);
  d = across.update(kThreeLanes, 102.0, 2.0, 15.0, goal, {gap_car("z", 102.0 - 4.0 - 40.0, 3.5, 25.0)}, gap_spec());
  EXPECT_FALSE(d.aborted);
  EXPECT_DOUBLE_EQ(d.l_ref, 3.5);
}

}  // namespace
}  // namespace apfplan
