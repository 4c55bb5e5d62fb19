#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

CorridorSpec corridor_spec(const World& w) {
  CorridorSpec spec;
  spec.stations = w.qp_stations();
  spec.buffer = w.params.corridor.buffer;
  spec.time = w.time();
  spec.lane_edges = {w.l_lb, 1.75, w.l_ub};
  return spec;
}

// The DP path from the ego's start and the corridor `spec` builds around it.
Planned plan_with(const World& w, const PotentialField& f, const CorridorSpec& spec) {
  const auto dp = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{});
  EXPECT_EQ(dp.status, DpPathStatus::kOk);
  return {dp.path, build_corridor(f, dp.path, spec)};
}

Planned plan(const World& w, const PotentialField& f) { return plan_with(w, f, corridor_spec(w)); }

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

TEST(Corridor, TheLaneWindowOpensEveryLaneTouchedWithinItAgainstADirectScan) {
  // Random DP paths weaving over three lanes from the middle one on an empty road, random lane
  // windows: at each
  // station the corridor spans the ego's lane and every lane the DP footprint touches at any
  // station within the window, as a direct scan of the window finds them (build_corridor keeps
  // them in monotone queues), shrunk by half the ego width.
  World w;
  w.l_ub = 8.75;
  const auto f = w.field();
  const std::vector<double> edges{-1.75, 1.75, 5.25, 8.75};
  std::mt19937 rng(20261228);
  std::uniform_real_distribution<double> lateral(-0.8, 7.8), window(0.0, 30.0);
  int widened = 0;
  for (int trial = 0; trial < 40; ++trial) {
    DpPath dp;
    dp.knot_s = {0.0};
    dp.knot_l = {3.5};
    for (int k = 1; k <= 20; ++k) {  // a knot every 4 m: the lanes touched change often
      const double l = k % 4 == 0 ? 3.5 : lateral(rng);
      dp.edges.emplace_back(dp.knot_l.back(), 0.0, 0.0, l, 0.0, 0.0, 4.0);
      dp.knot_s.push_back(4.0 * k);
      dp.knot_l.push_back(l);
    }
    CorridorSpec spec = corridor_spec(w);
    spec.lane_edges = edges;
    spec.lane_window = window(rng);
    spec.home_l = 3.5;  // the middle lane: the window widens to either side
    const Corridor c = build_corridor(f, dp, spec);
    ASSERT_EQ(c.size(), static_cast<int>(spec.stations.size()));
    const std::size_t n = spec.stations.size();
    std::vector<double> lo(n), hi(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double l = dp.eval(spec.stations[j]);
      lo[j] = edges[1];  // the ego's lane, [1.75, 5.25]
      hi[j] = edges[2];
      for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        if (l + 0.95 > edges[k] && l - 0.95 < edges[k + 1]) {
          lo[j] = std::min(lo[j], edges[k]);
          hi[j] = std::max(hi[j], edges[k + 1]);
        }
      }
    }
    const double reach = std::max(spec.lane_window, spec.ego_length);
    for (std::size_t i = 0; i < n; ++i) {
      double want_lo = lo[i], want_hi = hi[i];
      for (std::size_t j = 0; j < n; ++j) {
        if (spec.stations[j] >= spec.stations[i] - reach &&
            spec.stations[j] <= spec.stations[i] + reach) {
          want_lo = std::min(want_lo, lo[j]);
          want_hi = std::max(want_hi, hi[j]);
        }
      }
      EXPECT_EQ(c.l_min[i], want_lo + 0.95) << trial << " " << spec.stations[i];
      EXPECT_EQ(c.l_max[i], want_hi - 0.95) << trial << " " << spec.stations[i];
      widened += want_hi > hi[i] || want_lo < lo[i];
    }
  }
  EXPECT_GT(widened, 500);  // the window does widen the lanes touched at many stations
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
    // The ego straight along the road.
    const double half_s = 2.4, half_l = 0.95;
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

// Issue 14: beside an obstacle in the way, the corridor admits every gap of the safe band on
// the side the DP chose, within band_lead of the overlap, as far as the road goes.
Planned plan_with_band(const World& w, const PotentialField& f, std::vector<double> edges,
                       double lead) {
  CorridorSpec spec = corridor_spec(w);
  spec.lane_edges = std::move(edges);
  spec.band = safe_band(w.speed, w.params.safety.gap_max, w.params.safety.band_min_width);
  spec.band_lead = lead;
  return plan_with(w, f, spec);
}

TEST(Corridor, AdmitsTheSafeBandBesideAnObstacleInTheWay) {
  World w;
  // A cyclist 0.6 m inside the right lane edge: the DP stays in its lane, passing at 0.15 m.
  PredictedObstacle bike = parked_car(40.0, -1.75 + 0.6, 1.8, 0.6);
  bike.mass = 90.0;
  w.obstacles = {bike};
  const auto f = w.field();
  const double lead = 5.0;
  const auto p = plan_with_band(w, f, {w.l_lb, 1.75, w.l_ub}, lead);
  ASSERT_EQ(p.corridor.side[0], 1);
  const SafeBand band = safe_band(w.speed, 1.25, 0.1);
  const double edge = bike.l + 0.3;
  int beside = 0;
  for (int i = 0; i < p.corridor.size(); ++i) {
    const double s = p.corridor.s[i];
    const bool near = std::abs(s - 40.0) <= 0.9 + 2.4 + lead + 1e-9;
    EXPECT_EQ(p.corridor.passed_right[i].obstacle >= 0, near) << s;
    EXPECT_LT(p.corridor.passed_left[i].obstacle, 0) << s;
    if (!near) {
      EXPECT_NEAR(p.corridor.l_max[i], 1.75 - 0.95, 1e-9) << s;  // the ego lane
      continue;
    }
    ++beside;
    EXPECT_DOUBLE_EQ(p.corridor.passed_right[i].edge, edge);
    // Every gap of the band fits: from the obstacle's cut up to gap_max.
    EXPECT_LE(p.corridor.l_min[i], edge + 0.95 + band.lo) << s;
    EXPECT_NEAR(p.corridor.l_max[i], edge + 0.95 + band.hi, 1e-9) << s;
  }
  EXPECT_GT(beside, 0);
  // On a one-lane road the road edge bounds the room: the band does not fit.
  World one = w;
  one.l_ub = 1.75;
  const auto f1 = one.field();
  const auto p1 = plan_with_band(one, f1, {one.l_lb, one.l_ub}, lead);
  for (int i = 0; i < p1.corridor.size(); ++i) EXPECT_LE(p1.corridor.l_max[i], 1.75 - 0.95 + 1e-9);
}

TEST(Corridor, AnObstacleOutOfTheWayIsNotPassedAtTheBand) {
  World w;
  // A car in the middle of the left lane: 1.6 m from an ego at the ego-lane centre.
  w.obstacles = {parked_car(40.0, 3.5)};
  const auto f = w.field();
  const auto p = plan_with_band(w, f, {w.l_lb, 1.75, w.l_ub}, 5.0);
  for (int i = 0; i < p.corridor.size(); ++i) {
    EXPECT_LT(p.corridor.passed_right[i].obstacle, 0);
    EXPECT_LT(p.corridor.passed_left[i].obstacle, 0);
    EXPECT_LE(p.corridor.l_max[i], 1.75 - 0.95 + 1e-9);
  }
}

TEST(GuideLine, ApfBandLineSitsInsideTheBandBesideTheObstacleAndOnTheLaneCentreElsewhere) {
  World w;
  w.obstacles = {parked_car(40.0, 0.3)};
  w.params.apf.band_ramp = 10.0;  // the default is 0; the easing is tested here
  const auto f = w.field();
  const double lead = w.params.apf.band_lead, ramp = w.params.apf.band_ramp;
  const auto p = plan_with_band(w, f, {w.l_lb, 1.75, w.l_ub}, lead + ramp);
  const GuideParams gp = guide_params(w.params);
  const GuideLineInput in{
      p.corridor, p.dp, f, PathStart{}, w.time(), gp, 1, {w.l_lb, 1.75, w.l_ub}, 4.8, w.speed};
  const auto apf = make_guide_line(Guide::kApf)->build(in);
  const SafeBand band = safe_band(w.speed, 1.25, 0.1);
  const auto& q = w.params.path_qp;
  int beside = 0, easing = 0;
  for (int i = 1; i < p.corridor.size(); ++i) {
    const Corridor::Passed& passed = p.corridor.passed_right[i];
    if (passed.obstacle >= 0) {
      ++beside;
      const double gap = apf.ref[i] - (0.3 + 0.95) - 0.95;
      EXPECT_GT(gap, band.lo) << p.corridor.s[i];
      EXPECT_LT(gap, band.hi) << p.corridor.s[i];
      // Full weight up to band_lead from the overlap, easing to the base over band_ramp.
      EXPECT_NEAR(passed.distance, std::max(0.0, std::abs(p.corridor.s[i] - 40.0) - 4.8), 1e-9);
      if (passed.distance <= lead) {
        EXPECT_DOUBLE_EQ(apf.weight[i], q.w10_wall) << p.corridor.s[i];
      } else {
        ++easing;
        EXPECT_LT(apf.weight[i], q.w10_wall) << p.corridor.s[i];
        EXPECT_GE(apf.weight[i], q.w10_base) << p.corridor.s[i];
        const Corridor::Passed& nearer = p.corridor.s[i] < 40.0 ? p.corridor.passed_right[i + 1]
                                                                : p.corridor.passed_right[i - 1];
        if (nearer.distance < passed.distance) {
          EXPECT_GE(apf.weight[p.corridor.s[i] < 40.0 ? i + 1 : i - 1], apf.weight[i]);
        }
      }
    } else {
      const double centre = lane_centre_at({w.l_lb, 1.75, w.l_ub}, p.dp.eval(p.corridor.s[i]));
      EXPECT_DOUBLE_EQ(apf.ref[i], std::clamp(centre, p.corridor.l_min[i], p.corridor.l_max[i]));
      EXPECT_LE(apf.weight[i], w.params.path_qp.w10_max);
    }
  }
  EXPECT_GT(beside, 10);
  EXPECT_GT(easing, 10);
}

TEST(Corridor, AGoalGateEasesInOverItsTaperAndHoldsTheRoomInsideTheArea) {
  // A 2 m long area over the ego lane's left part: the room [0.2, 0.6] at its stations, eased
  // in linearly over the 20 m before it; nothing where the DP path does not pass inside.
  World w;
  const auto f = w.field();
  const Planned p = plan(w, f);
  const Corridor& open = p.corridor;
  CorridorSpec spec = corridor_spec(w);
  spec.goal = {40.0, 42.0, -0.2, 1.0, 0.2, 0.6, 20.0};
  const Corridor gated = build_corridor(f, p.dp, spec);
  // The corridor's centre bounds sit `shift` inside its footprint band (the ego's half width
  // and the buffer), so a band bound b gives the centre bound b + shift.
  const double shift = open.l_min.front() - w.l_lb;
  const double lo = 0.2 - 0.5 * spec.ego_width + shift, hi = 0.6 + 0.5 * spec.ego_width - shift;
  int in_area = 0, in_taper = 0;
  for (int i = 0; i < gated.size(); ++i) {
    const double s = gated.s[i];
    if (s >= 40.0 && s <= 42.0) {
      ++in_area;
      EXPECT_NEAR(gated.l_min[i], lo, 1e-9) << s;
      EXPECT_NEAR(gated.l_max[i], hi, 1e-9) << s;
    } else if (s > 20.0 && s < 40.0) {
      ++in_taper;
      const double x = (s - 20.0) / 20.0;
      EXPECT_NEAR(gated.l_min[i], open.l_min[i] + x * (lo - open.l_min[i]), 1e-9) << s;
      EXPECT_NEAR(gated.l_max[i], open.l_max[i] - x * (open.l_max[i] - hi), 1e-9) << s;
    } else {
      EXPECT_EQ(gated.l_min[i], open.l_min[i]) << s;
      EXPECT_EQ(gated.l_max[i], open.l_max[i]) << s;
    }
  }
  EXPECT_GE(in_area, 5);
  EXPECT_GE(in_taper, 40);
  // The DP path (on the lane centre) does not pass inside an area over the next lane.
  spec.goal = {40.0, 42.0, 2.5, 4.0, 2.9, 3.6, 20.0};
  const Corridor elsewhere = build_corridor(f, p.dp, spec);
  EXPECT_EQ(elsewhere.l_min, open.l_min);
  EXPECT_EQ(elsewhere.l_max, open.l_max);
}

// The ego's rectangle straight along a circle of radius R (turning left, centre at l = R): its
// outer corners, at half length a ahead and behind, lie sqrt((R - l + b)^2 + a^2) from the
// centre. With the ego centre outer_overhang + b inside the outer edge, those corners are on
// the edge exactly; on the right-hand turn, mirrored.
TEST(Corridor, TheOuterOverhangPutsTheOuterCornersOnTheEdgeOfACurve) {
  const double a = 2.4, b = 0.95;
  for (const double radius : {8.0, 20.0, 300.0}) {
    for (const double edge : {-1.75, -3.0, 0.5}) {
      const double l = edge + b + outer_overhang(1.0 / radius, edge, a);
      const double corner_l = radius - std::hypot(radius - l + b, a);
      EXPECT_NEAR(corner_l, edge, 1e-9) << radius << " " << edge;
      // Turning right: the centre at l = -R, the outer edge the upper one.
      const double l_right = -edge - b - outer_overhang(-1.0 / radius, -edge, a);
      EXPECT_NEAR(-radius + std::hypot(radius + l_right + b, a), -edge, 1e-9) << radius;
    }
  }
  EXPECT_EQ(outer_overhang(0.0, -1.75, a), 0.0);
  // A gentle curve: a^2 / (2 R) to first order, without cancellation.
  EXPECT_NEAR(outer_overhang(1e-7, 0.0, a), a * a / 2.0 * 1e-7, 1e-15);
  // An edge nearer the centre than half the ego's length leaves no room.
  EXPECT_TRUE(std::isinf(outer_overhang(1.0 / 2.0, 0.0, a)));
}

TEST(Corridor, OnACurveTheOuterBoundKeepsTheCornersInsideTheRoad) {
  World w;
  const auto f = w.field();
  CorridorSpec spec = corridor_spec(w);
  const double kappa = 1.0 / 20.0;
  spec.kappa.assign(spec.stations.size(), kappa);
  const Planned left = plan_with(w, f, spec);
  spec.kappa.assign(spec.stations.size(), -kappa);
  const Planned right = plan_with(w, f, spec);
  const double overhang_left = outer_overhang(kappa, -1.75, 2.4);
  const double overhang_right = outer_overhang(-kappa, 1.75, 2.4);
  EXPECT_GT(overhang_left, 0.1);
  for (int i = 0; i < left.corridor.size(); ++i) {
    // Turning left the right side is the outer one, and only it moves in.
    EXPECT_NEAR(left.corridor.l_min[i], -1.75 + 0.95 + overhang_left, 1e-12);
    EXPECT_NEAR(left.corridor.l_max[i], 1.75 - 0.95, 1e-12);
    EXPECT_NEAR(right.corridor.l_min[i], -1.75 + 0.95, 1e-12);
    EXPECT_NEAR(right.corridor.l_max[i], 1.75 - 0.95 - overhang_right, 1e-12);
  }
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
  const GuideParams gp = guide_params(w.params);
  const GuideLineInput in{p.corridor, p.dp, f, PathStart{},
                          w.time(),   gp,   1, {w.l_lb, 1.75, w.l_ub}};
  const auto trad = make_guide_line(Guide::kTraditional)->build(in);
  const auto dp = make_guide_line(Guide::kDp)->build(in);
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
  const GuideParams gp = guide_params(w.params);
  const GuideLineInput in{p.corridor, p.dp, f, PathStart{},
                          w.time(),   gp,   1, {w.l_lb, 1.75, w.l_ub}};
  const auto apf = make_guide_line(Guide::kApf)->build(in);
  for (int i = 0; i < p.corridor.size(); ++i) {
    EXPECT_NEAR(apf.ref[i], 0.0, 1e-3);
    EXPECT_DOUBLE_EQ(apf.weight[i], w.params.path_qp.w10_base);
  }
}

TEST(GuideLine, ApfLineHeadsForTheLaneBeingChangedToFromTheFirstStation) {
  // The DP path keeps the right lane; the corridor spans both lanes, as during a lane change.
  World w;
  const auto f = w.field();
  Planned p = plan(w, f);
  std::fill(p.corridor.l_max.begin(), p.corridor.l_max.end(), 5.25 - 0.95);
  for (ApfGuideForm form : {ApfGuideForm::kBand, ApfGuideForm::kField}) {
    w.params.apf.guide = form;
    const GuideParams gp = guide_params(w.params);
    GuideLineInput in{p.corridor, p.dp, f, PathStart{}, w.time(), gp, 1, {w.l_lb, 1.75, w.l_ub}};
    const auto keeping = make_guide_line(Guide::kApf)->build(in);
    in.changing_to = 3.5;
    const auto changing = make_guide_line(Guide::kApf)->build(in);
    for (int i = 1; i < p.corridor.size(); ++i) {
      EXPECT_NEAR(keeping.ref[i], 0.0, 1e-3) << i;
      EXPECT_NEAR(changing.ref[i], 3.5, 1e-3) << i;
    }
  }
}

TEST(GuideLine, ApfFieldLineBesideAnObstacleBalancesAttractionAndRepulsion) {
  World w;
  w.params.apf.guide = ApfGuideForm::kField;  // the earlier reading
  w.obstacles = {parked_car(40.0, 0.3)};
  const auto f = w.field();
  const auto p = plan(w, f);
  const GuideParams gp = guide_params(w.params);
  const GuideLineInput in{p.corridor, p.dp, f, PathStart{},
                          w.time(),   gp,   1, {w.l_lb, 1.75, w.l_ub}};
  const auto apf = make_guide_line(Guide::kApf)->build(in);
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
  for (const Guide k : kAllGuides) EXPECT_EQ(parse_guide(to_string(k)), k);
  EXPECT_FALSE(parse_guide("astar").has_value());
}

}  // namespace
}  // namespace apfplan
