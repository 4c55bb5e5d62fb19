#include <gtest/gtest.h>

#include <cmath>

#include "core/path/corridor.h"
#include "core/path/guide_line.h"
#include "path_fixture.h"

namespace apfplan {
namespace {

using testing::parked_car;
using testing::World;

struct Planned {
  DpPath dp;
  Corridor corridor;
};

Planned plan(const World& w, const PotentialField& f) {
  const auto dp = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{});
  EXPECT_EQ(dp.status, DpPathStatus::kOk);
  CorridorSpec spec;
  spec.stations = w.qp_stations();
  spec.buffer = w.params.corridor.buffer;
  spec.time = w.time();
  spec.lane_edges = {w.l_lb, 1.75, w.l_ub};
  return {dp.path, build_corridor(f, dp.path, spec)};
}

TEST(Corridor, EmptyRoadIsTheEgoLaneShrunkByHalfTheEgoWidth) {
  World w;
  const auto f = w.field();
  const auto p = plan(w, f);
  ASSERT_EQ(p.corridor.size(), static_cast<int>(w.qp_stations().size()));
  EXPECT_EQ(p.corridor.blocked_at, -1);
  for (int i = 0; i < p.corridor.size(); ++i) {
    EXPECT_NEAR(p.corridor.l_min[i], -1.75 + 0.95, 1e-12);
    EXPECT_NEAR(p.corridor.l_max[i], 1.75 - 0.95, 1e-12);
  }
}

TEST(Corridor, SpansTheNextLaneWhereTheDpPathBorrowsIt) {
  World w;
  w.obstacles = {parked_car(40.0, 0.3)};
  const auto f = w.field();
  const auto p = plan(w, f);
  for (int i = 0; i < p.corridor.size(); ++i) {
    const double s = p.corridor.s[i];
    if (p.dp.eval(s) > 1.75) {
      EXPECT_GT(p.corridor.l_max[i], 1.75) << s;  // both lanes
    }
    EXPECT_LE(p.corridor.l_max[i], 5.25 - 0.95 + 1e-12);
  }
  EXPECT_NEAR(p.corridor.l_max.front(), 1.75 - 0.95, 1e-9);  // still in its lane at the start
}

TEST(Corridor, ObstacleCutsTheBandWhereTheEgoFootprintOverlapsIt) {
  World w;
  w.obstacles = {parked_car(40.0, 0.3)};
  const auto f = w.field();
  const auto p = plan(w, f);
  ASSERT_EQ(p.corridor.side.size(), 1u);
  EXPECT_EQ(p.corridor.side[0], 1);  // passed on its left
  const double obstacle_left_edge = 0.3 + 0.95;
  for (int i = 0; i < p.corridor.size(); ++i) {
    const double s = p.corridor.s[i];
    const double heading = std::atan(p.dp.eval(s, 1));
    const double half_s = 2.4 * std::cos(heading) + 0.95 * std::abs(std::sin(heading));
    const double half_l = 2.4 * std::abs(std::sin(heading)) + 0.95 * std::cos(heading);
    const bool overlaps = std::abs(s - 40.0) <= 2.4 + half_s;
    if (overlaps) {
      EXPECT_NEAR(p.corridor.l_min[i], obstacle_left_edge + half_l + w.params.corridor.buffer, 1e-9)
          << "s=" << s;
    } else {
      EXPECT_NEAR(p.corridor.l_min[i], -1.75 + half_l, 1e-9) << "s=" << s;
    }
    EXPECT_LE(p.corridor.l_min[i], p.corridor.l_max[i]);
  }
  // The ego's length counts: 4.5 m before the obstacle's rear the centre is clear of it but
  // the footprint is not.
  const auto it = std::find_if(p.corridor.s.begin(), p.corridor.s.end(),
                               [](double s) { return s >= 40.0 - 2.4 - 2.0; });
  ASSERT_NE(it, p.corridor.s.end());
  const auto i = static_cast<std::size_t>(std::distance(p.corridor.s.begin(), it));
  EXPECT_GT(p.corridor.l_min[i], obstacle_left_edge);
}

TEST(Corridor, StopsBeforeAFullBlock) {
  World w;
  w.obstacles = {parked_car(50.0, 0.0, 3.0, 3.5), parked_car(50.0, 3.5, 3.0, 3.5)};
  const auto f = w.field();
  const auto p = plan(w, f);
  ASSERT_GE(p.corridor.blocked_at, 1);
  EXPECT_LT(p.corridor.s.back(), 50.0 - 1.5 - 2.4 + 1e-9);
}

TEST(GuideLine, TraditionalIsTheMidlineAndDpIsTheDpPath) {
  World w;
  w.obstacles = {parked_car(40.0, 0.3)};
  const auto f = w.field();
  const auto p = plan(w, f);
  const GuideLineInput in{p.corridor, p.dp, f, PathStart{}, w.time(), w.params, 1,
                          {w.l_lb, 1.75, w.l_ub}};
  const auto trad = make_guide_line(GuideKind::kTraditional)->build(in);
  const auto dp = make_guide_line(GuideKind::kDp)->build(in);
  for (int i = 0; i < p.corridor.size(); ++i) {
    EXPECT_DOUBLE_EQ(trad.ref[i], 0.5 * (p.corridor.l_min[i] + p.corridor.l_max[i]));
    EXPECT_DOUBLE_EQ(trad.weight[i], w.params.path_qp.w9);
    EXPECT_DOUBLE_EQ(dp.ref[i], p.dp.eval(p.corridor.s[i]));
  }
}

TEST(GuideLine, ApfLineIsTheLaneCentreWhereNoObstacleActs) {
  World w;
  const auto f = w.field();
  const auto p = plan(w, f);
  const GuideLineInput in{p.corridor, p.dp, f, PathStart{}, w.time(), w.params, 1,
                          {w.l_lb, 1.75, w.l_ub}};
  const auto apf = make_guide_line(GuideKind::kApf)->build(in);
  for (int i = 0; i < p.corridor.size(); ++i) {
    EXPECT_NEAR(apf.ref[i], 0.0, 1e-3);
    EXPECT_DOUBLE_EQ(apf.weight[i], w.params.path_qp.w10_base);
  }
}

TEST(GuideLine, ApfLineBesideAnObstacleBalancesAttractionAndRepulsion) {
  World w;
  w.obstacles = {parked_car(40.0, 0.3)};
  const auto f = w.field();
  const auto p = plan(w, f);
  const GuideLineInput in{p.corridor, p.dp, f, PathStart{}, w.time(), w.params, 1,
                          {w.l_lb, 1.75, w.l_ub}};
  const auto apf = make_guide_line(GuideKind::kApf)->build(in);
  const auto i = static_cast<std::size_t>(40.0 / w.params.path_qp.ds);
  ASSERT_NEAR(p.corridor.s[i], 40.0, 1e-9);
  const double l = apf.ref[i];
  EXPECT_GE(l, p.corridor.l_min[i]);
  EXPECT_LE(l, p.corridor.l_max[i]);
  if (l > p.corridor.l_min[i] + 1e-3 && l < p.corridor.l_max[i] - 1e-3) {
    // Stationary point of k_att (l - l_att)^2 / 2 + U_rep(l), l_att the centre of the lane
    // the DP path is in (here the left one): k_att (l - l_att) = F_rep (central difference).
    const double l_att = p.dp.eval(40.0) > 1.75 ? 3.5 : 0.0;
    EXPECT_DOUBLE_EQ(l_att, 3.5);
    const double h = 1e-5;
    const double du = (f.u_obstacles(40.0, l + h, 0.0) - f.u_obstacles(40.0, l - h, 0.0)) / (2 * h);
    EXPECT_NEAR(w.params.apf.k_att * (l - l_att) + du, 0.0, 1e-3);
  }
  EXPECT_GT(apf.weight[i], w.params.path_qp.w10_base);  // the weight grows with the field
  EXPECT_LE(apf.weight[i], w.params.path_qp.w10_max);
}

TEST(GuideLine, LaneCentreFollowsTheLaneEdges) {
  const std::vector<double> edges = {-1.75, 1.75, 5.25};
  EXPECT_DOUBLE_EQ(lane_centre_at(edges, 0.3), 0.0);
  EXPECT_DOUBLE_EQ(lane_centre_at(edges, 2.0), 3.5);
  EXPECT_DOUBLE_EQ(lane_centre_at(edges, -9.0), 0.0);
  EXPECT_DOUBLE_EQ(lane_centre_at(edges, 9.0), 3.5);
}

TEST(GuideLine, ParsesItsNames) {
  for (const GuideKind k : kAllGuideKinds) EXPECT_EQ(parse_guide_kind(to_string(k)), k);
  EXPECT_FALSE(parse_guide_kind("astar").has_value());
}

}  // namespace
}  // namespace apfplan
