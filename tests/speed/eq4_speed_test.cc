// Eq. 4 read for speed (issue 15): the least lateral gap e(v) and its inverse, the regions of
// pedestrians and cyclists on the ST graph (least gap, post-encroachment time gap), the speed
// caps beside them, and the DP speed and speed QP keeping those caps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/field/safety_margin.h"
#include "speed_test_util.h"

namespace apfplan {
namespace {

using testing::car;
using testing::kEgoLength;
using testing::kEgoWidth;
using testing::pedestrian;
using testing::straight_path;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A pedestrian (0.6 x 0.6 m) standing still at (s, l).
PredictedObstacle standing(const std::string& id, double s, double l) {
  PredictedObstacle ob = pedestrian(id, s, l, 0.0);
  ob.dynamic = false;
  return ob;
}

StGraphSpec vru_spec(double gap_min, double time_gap, double cap_gap_max) {
  StGraphSpec spec = testing::default_graph_spec();
  spec.vru_gap_min = gap_min;
  spec.crossing_time_gap = time_gap;
  spec.cap_gap_max = cap_gap_max;
  return spec;
}

TEST(Eq4, GapAndSpeedAreThePapersFormulaBothWays) {
  EXPECT_NEAR(eq4_margin(35.0 / 3.6), 0.915, 1e-12);  // PAPER.md: 0.915 m at 35 km/h
  EXPECT_NEAR(eq4_margin(40.0 / 3.6), 0.94, 1e-12);
  EXPECT_NEAR(eq4_margin(0.0), 0.74, 1e-12);
  EXPECT_NEAR(eq4_speed(0.94), 40.0 / 3.6, 1e-12);
  EXPECT_NEAR(eq4_speed(0.74), 0.0, 1e-12);
  EXPECT_EQ(eq4_speed(0.5), 0.0);  // no speed makes a gap below e(0) the least one
  for (double v = 0.0; v <= 30.0; v += 0.37) EXPECT_NEAR(eq4_speed(eq4_margin(v)), v, 1e-9);
}

TEST(Eq4StGraph, APedestriansRegionGrowsByTheLeastGapACarsDoesNot) {
  // On the straight path l = 0, a pedestrian standing at s = 30 on it: the ego centre line is
  // inside its box grown by W/2 + max(buffer, gap_min) for |s - 30| <= 0.3 + 0.95 + 0.74, and
  // the region adds half the ego length (2.4 m) on both sides.
  const LateralPath path = straight_path();
  const StGraph grown = build_st_graph({standing("p", 30.0, 0.0)}, path, vru_spec(0.74, 0.0, 0.0));
  ASSERT_EQ(grown.boundaries.size(), 1u);
  const double reach = 0.3 + 0.5 * kEgoWidth + 0.74 + 0.5 * kEgoLength;
  EXPECT_NEAR(grown.boundaries[0].s_lo[0], 30.0 - reach, 1e-6);
  EXPECT_NEAR(grown.boundaries[0].s_hi[0], 30.0 + reach, 1e-6);
  // Without the least gap: the test buffer (0.3 m) as for any obstacle.
  const StGraph plain = build_st_graph({standing("p", 30.0, 0.0)}, path, vru_spec(0.0, 0.0, 0.0));
  const double plain_reach = 0.3 + 0.5 * kEgoWidth + testing::kTestBuffer + 0.5 * kEgoLength;
  EXPECT_NEAR(plain.boundaries[0].s_lo[0], 30.0 - plain_reach, 1e-6);
  // A car is not grown by it.
  const StGraph with_car = build_st_graph({car("c", 30.0, 0.0, 0.0)}, path, vru_spec(0.74, 1.0, 1.0));
  EXPECT_NEAR(with_car.boundaries[0].s_lo[0], 30.0 - 2.4 - 0.5 * kEgoWidth - testing::kTestBuffer - 2.4,
              1e-6);
  EXPECT_TRUE(with_car.caps.empty());
}

// The first and last graph times at which a boundary is occupied.
std::pair<double, double> occupied_span(const StBoundary& b) {
  double first = kInf, last = -kInf;
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    if (!b.occupied[k]) continue;
    first = std::min(first, b.t[k]);
    last = std::max(last, b.t[k]);
  }
  return {first, last};
}

TEST(Eq4StGraph, ACrossingPedestrianHoldsTheConflictZoneForTheTimeGapAfterLeavingIt) {
  // Crossing at 1 m/s from l = -3 at s = 30: its box (0.6 m) grown by W/2 + buffer = 1.25 m
  // covers l = 0 while |l_ped| <= 1.55, t in [1.45, 4.55]: graph steps 1.5 .. 4.5. With a
  // 1 s time gap the region lasts to 5.5 s. Margin 0 so the least gap does not widen it.
  const LateralPath path = straight_path();
  PredictedObstacle walker = pedestrian("p", 30.0, -3.0, 1.0);
  walker.crossing = true;
  const StGraph no_gap = build_st_graph({walker}, path, vru_spec(0.0, 0.0, 0.0));
  ASSERT_EQ(no_gap.boundaries.size(), 1u);
  EXPECT_NEAR(occupied_span(no_gap.boundaries[0]).first, 1.5, 1e-9);
  EXPECT_NEAR(occupied_span(no_gap.boundaries[0]).second, 4.5, 1e-9);
  const StGraph gap = build_st_graph({walker}, path, vru_spec(0.0, 1.0, 0.0));
  EXPECT_NEAR(occupied_span(gap.boundaries[0]).first, 1.5, 1e-9);
  EXPECT_NEAR(occupied_span(gap.boundaries[0]).second, 5.5, 1e-9);
  // The same motion not flagged crossing (a walker along the road would be): no time gap.
  walker.crossing = false;
  const StGraph along = build_st_graph({walker}, path, vru_spec(0.0, 1.0, 0.0));
  EXPECT_NEAR(occupied_span(along.boundaries[0]).second, 4.5, 1e-9);
  // One who left the zone 0.45 s before this cycle (l = 2.0 now): still held for 0.55 s.
  PredictedObstacle gone = pedestrian("q", 30.0, 2.0, 1.0);
  gone.crossing = true;
  const StGraph held = build_st_graph({gone}, path, vru_spec(0.0, 1.0, 0.0));
  ASSERT_EQ(held.boundaries.size(), 1u);
  EXPECT_NEAR(occupied_span(held.boundaries[0]).first, 0.0, 1e-9);
  EXPECT_NEAR(occupied_span(held.boundaries[0]).second, 0.5, 1e-9);
}

TEST(Eq4StGraph, TheCapBesideAPedestrianIsEq4AtTheFootprintGap) {
  // A pedestrian standing at s = 30, l = -2.0 beside the path l = 0: its near edge is at
  // -1.7, the ego's side at -0.95, a gap of 0.75 m wherever the ego's side is beside it (the
  // centre-line segment [s - 2.4, s + 2.4] covers [29.7, 30.3]: s in [27.9, 32.1]).
  const LateralPath path = straight_path();
  const double cap_gap_max = eq4_margin(16.7);
  const StGraph g = build_st_graph({standing("p", 30.0, -2.0)}, path, vru_spec(0.74, 0.0, cap_gap_max));
  ASSERT_EQ(g.caps.size(), 1u);
  EXPECT_TRUE(g.boundaries.empty());  // 0.75 m > the least gap: no region
  for (const double s : {28.0, 30.0, 32.0}) EXPECT_NEAR(g.speed_cap(0, s), eq4_speed(0.75), 1e-9) << s;
  // With the ego centre at 33 the rear end of the segment, at 30.6, is the nearest point:
  // the gap is hypot(0.3, 1.7) - 0.95; the segment is rounded up to whole 0.1 m path steps,
  // so the cap may be that of a segment up to 0.1 m longer, never more lenient.
  EXPECT_LE(g.speed_cap(0, 33.0), eq4_speed(std::hypot(0.3, 1.7) - 0.95) + 1e-9);
  EXPECT_GE(g.speed_cap(0, 33.0), eq4_speed(std::hypot(0.2, 1.7) - 0.95) - 1e-9);
  // Far ahead and behind no cap; the same at every graph step (it stands still).
  EXPECT_EQ(g.speed_cap(0, 35.0), kInf);
  EXPECT_EQ(g.speed_cap(0, 25.0), kInf);
  EXPECT_NEAR(g.speed_cap(50, 30.0), eq4_speed(0.75), 1e-9);
  // A cyclist riding along at 4 m/s: its cap moves with it.
  PredictedObstacle bike = standing("b", 30.0, -2.0);
  bike.kind = ObstacleKind::kBicycle;
  bike.s_dot = 4.0;
  bike.dynamic = true;
  const StGraph moving = build_st_graph({bike}, path, vru_spec(0.74, 0.0, cap_gap_max));
  ASSERT_EQ(moving.caps.size(), 1u);
  EXPECT_NEAR(moving.speed_cap(20, 30.0 + 4.0 * 2.0), eq4_speed(0.75), 1e-9);
  EXPECT_EQ(moving.speed_cap(20, 30.0), kInf);
  // Beyond cap_gap_max no cap at all.
  const StGraph far = build_st_graph({standing("p", 30.0, -3.2)}, path, vru_spec(0.74, 0.0, cap_gap_max));
  EXPECT_TRUE(far.caps.empty());
}

// The DP, its speed between two grid columns, and the QP on a straight path past a pedestrian
// standing at s = 40 with the footprint gap `gap` (m).
struct PassCase {
  double gap;
  double cap_gap_max;
  StGraph graph;
  StSamplingGrid grid;
  DpSpeedResult dp;
  SpeedQpResult qp;

  PassCase(double g, double cap_max) : gap(g), cap_gap_max(cap_max) {
    const Params p = default_params();
    const LateralPath path = straight_path(0.0, 140.0);
    const std::vector<PredictedObstacle> obstacles = {standing("p", 40.0, -(0.95 + gap + 0.3))};
    graph = build_st_graph(obstacles, path, vru_spec(0.74, 1.0, cap_gap_max));
    const PotentialField field(p.apf, -1.75, 5.25, FieldEgo{9.72, 0.0, kEgoWidth}, obstacles);
    grid = StSamplingGrid::build(graph, field, path, p.st_sampling, SamplingMode::kUniform);
    const SpeedStart start{0.0, 9.72, 0.0};
    const SpeedLimits limits = testing::default_limits();
    dp = DpSpeedSearch(p.dp_speed).search(grid, graph, start, limits);
    auto solver = make_qp_solver(p.solver.backend, p.solver);
    qp = SpeedQp(p.speed_qp, p.st).solve(*solver, dp, graph, start, limits, nullptr);
  }
  // Is the ego centre at s beside the pedestrian's flat side (the cap is exactly Eq. 4 there)?
  static bool beside(double s) { return s >= 37.9 && s <= 42.1; }
};

TEST(Eq4DpSpeed, TheDpKeepsEq4sSpeedBesideAPedestrianAtEveryGraphStep) {
  // Gap 0.85 m: Eq. 4 allows (40 + 200 (0.85 - 0.94)) / 3.6 = 6.11 m/s there.
  const PassCase c(0.85, eq4_margin(16.7));
  ASSERT_TRUE(c.dp.ok);
  const double cap = eq4_speed(0.85);
  EXPECT_LT(cap, 9.72 - 3.0);
  int checked = 0;
  const SpeedProfile& p = c.dp.profile;
  for (std::size_t i = 1; i < p.t.size(); ++i) {
    const double v = (p.s[i] - p.s[i - 1]) / (p.t[i] - p.t[i - 1]);  // the edge's speed
    // Every graph step of the edge (0.1 s) that is beside the pedestrian.
    for (double t = p.t[i - 1] + 0.1; t <= p.t[i] + 1e-9; t += 0.1) {
      if (!PassCase::beside(p.eval(t))) continue;
      ++checked;
      EXPECT_LE(v, cap + 1e-6) << "t = " << t;
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_GT(p.s.back(), 45.0);  // it does pass
  // The QP keeps the cap too (its bound is at the DP's s of that time).
  ASSERT_EQ(c.qp.status, QpStatus::kOptimal);
  for (std::size_t i = 0; i < c.qp.profile.t.size(); ++i) {
    const double t = c.qp.profile.t[i];
    if (PassCase::beside(c.qp.profile.s[i]) && PassCase::beside(p.eval(t))) {
      EXPECT_LE(c.qp.profile.v[i], cap + 1e-3) << "t = " << t;
    }
  }
  // Without the cap (cap_gap_max 0) the DP keeps the target speed beside it.
  const PassCase free(0.85, 0.0);
  double v_beside = 0.0;
  const SpeedProfile& q = free.dp.profile;
  for (std::size_t i = 1; i < q.t.size(); ++i) {
    for (double t = q.t[i - 1] + 0.1; t <= q.t[i] + 1e-9; t += 0.1) {
      if (PassCase::beside(q.eval(t))) v_beside = std::max(v_beside, (q.s[i] - q.s[i - 1]) / 0.5);
    }
  }
  EXPECT_GT(v_beside, 9.0);
}

TEST(Eq4DpSpeed, BelowTheLeastGapThePedestrianBlocks) {
  // Gap 0.6 m < 0.74 m: its region covers the path; the DP stops behind it (0.5 m short of the
  // region, Eq. 25) and never comes beside.
  const PassCase c(0.6, eq4_margin(16.7));
  ASSERT_TRUE(c.dp.ok);
  ASSERT_EQ(c.graph.boundaries.size(), 1u);
  const double lo = c.graph.boundaries[0].s_lo[0];
  for (std::size_t i = 0; i < c.dp.profile.s.size(); ++i) EXPECT_LE(c.dp.profile.s[i], lo - 0.5 + 1e-9);
}

TEST(SpeedQpRelaxation, ARegionBelowTheHardestStopIsReportedAndOneAboveIsNot) {
  const Params p = default_params();
  const LateralPath path = straight_path(0.0, 140.0);
  const SpeedStart start{0.0, 9.72, 0.0};
  const SpeedLimits limits = testing::default_limits();
  // The hardest stop from 9.72 m/s (jerk 4 m/s^3 to -4 m/s^2) takes 16.67 m.
  const auto report = [&](double car_s) {
    testing::SpeedCase c;
    c.obstacles = {car("c", car_s, 0.0, 0.0)};
    c.path = path;
    c.run();
    RelaxedBounds relaxed;
    SpeedQp(p.speed_qp, p.st).make_spec(c.dp, c.graph, start, limits, &relaxed);
    return relaxed;
  };
  // Car 15 m ahead (its region starts at 15 - 2.4 - 1.25 - 2.4 = 8.95 m): no stop keeps
  // below it.
  EXPECT_TRUE(report(15.0).yield);
  EXPECT_FALSE(report(15.0).overtake);
  // 60 m ahead: the DP stops behind it, nothing relaxed.
  EXPECT_FALSE(report(60.0).yield);
  EXPECT_FALSE(report(60.0).overtake);
}

TEST(SpeedQpRelaxation, ARegionThatComesAndGoesTakesTheDpsSidePerStepWithoutRelaxing) {
  // One obstacle's region ahead of the ego early (the path passes beside it), then again
  // behind the ego later (it meets the path again): the DP is below the first piece and above
  // the second, which the per-boundary decision calls a yield. The bounds follow the DP's
  // side at each step: an upper bound under the first piece, a lower bound over the second.
  const Params p = default_params();
  StGraph g;
  g.horizon = p.st.horizon;
  g.dt = p.st.dt;
  g.s_start = 0.0;
  g.s_end = 140.0;
  StBoundary b;
  b.id = "twice";
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    b.t.push_back(t);
    const bool early = t <= 1.0, late = t >= 6.0;
    b.occupied.push_back(early || late);
    b.s_lo.push_back(early ? 50.0 : late ? 20.0 : 0.0);
    b.s_hi.push_back(early ? 60.0 : late ? 25.0 : 0.0);
  }
  g.boundaries.push_back(b);
  DpSpeedResult dp;
  dp.ok = true;
  for (int k = 0; k <= 80; ++k) {
    dp.profile.t.push_back(0.1 * k);
    dp.profile.s.push_back(9.72 * 0.1 * k);
    dp.profile.v.push_back(9.72);
    dp.profile.a.push_back(0.0);
  }
  dp.decisions = {StDecision::kYield};
  RelaxedBounds relaxed;
  const PiecewiseJerkSpec spec = SpeedQp(p.speed_qp, p.st)
                                     .make_spec(dp, g, SpeedStart{0.0, 9.72, 0.0},
                                                testing::default_limits(), &relaxed);
  EXPECT_FALSE(relaxed.yield);
  EXPECT_FALSE(relaxed.overtake);
  EXPECT_NEAR(spec.x_upper[5], 50.0, 1e-9);   // t = 0.5: below the early piece
  EXPECT_NEAR(spec.x_lower[70], 25.0, 1e-9);  // t = 7.0: above the late piece
}

}  // namespace
}  // namespace apfplan
