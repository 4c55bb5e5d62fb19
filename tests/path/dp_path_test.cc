#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/geometry/box.h"

#include "core/path/dp_path.h"
#include "path_fixture.h"

namespace apfplan {
namespace {

using testing::parked_car;
using testing::World;

// Dense check of a DP path against the world: every point in the band and clear of every
// obstacle footprint grown by half the ego width.
void expect_collision_free(const World& w, const PotentialField& f, const DpPath& path) {
  for (double s = path.knot_s.front(); s <= path.end_s(); s += 0.05) {
    const double l = path.eval(s);
    ASSERT_TRUE(f.in_band(l)) << "s=" << s << " l=" << l;
    ASSERT_FALSE(f.in_obstacle(s, l, w.time().at(s))) << "s=" << s << " l=" << l;
  }
}

TEST(DpPathSearch, EmptyRoadKeepsTheLaneCentre) {
  World w;
  const auto f = w.field();
  const auto grid = w.grid(f);
  const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, grid, PathStart{0.0, 0.0, 0.0, 0.0});
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  ASSERT_EQ(result.path.knot_l.size(), grid.stations().size() + 1);
  for (const double l : result.path.knot_l) EXPECT_DOUBLE_EQ(l, 0.0);
  EXPECT_DOUBLE_EQ(result.path.cost, 0.0);
}

TEST(DpPathSearch, EdgesStartFromTheStartStateAndMeetTheKnots) {
  World w;
  const auto f = w.field();
  const PathStart start{0.0, 0.6, -0.05, 0.01};
  const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), start);
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  const DpPath& p = result.path;
  EXPECT_NEAR(p.eval(0.0, 0), 0.6, 1e-12);
  EXPECT_NEAR(p.eval(0.0, 1), -0.05, 1e-12);
  EXPECT_NEAR(p.eval(0.0, 2), 0.01, 1e-12);
  for (std::size_t k = 1; k < p.knot_s.size(); ++k) {
    EXPECT_NEAR(p.eval(p.knot_s[k] - 1e-9), p.knot_l[k], 1e-6);
  }
}

TEST(DpPathSearch, AvoidsAnObstacleInTheLaneWithoutTouchingIt) {
  World w;
  w.obstacles = {parked_car(40.0, 0.3)};
  const auto f = w.field();
  for (const SamplingMode mode : {SamplingMode::kUniform, SamplingMode::kAdaptive}) {
    const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f, mode), PathStart{});
    ASSERT_EQ(result.status, DpPathStatus::kOk);
    expect_collision_free(w, f, result.path);
    EXPECT_GT(result.path.eval(40.0), 0.3 + 0.95 + 0.95);  // passes on the left
    // Uniform sampling keeps points whose edges cross the obstacle (never taken); adaptive
    // sampling has dropped the points around it.
    if (mode == SamplingMode::kUniform) {
      EXPECT_LT(result.edges_feasible, result.edges_evaluated);
    }
  }
}

TEST(DpPathSearch, MirroredWorldGivesAMirroredPath) {
  World a, b;
  a.l_lb = -5.25, a.l_ub = 5.25;
  b.l_lb = -5.25, b.l_ub = 5.25;
  a.obstacles = {parked_car(30.0, 0.4), parked_car(62.0, -2.0)};
  b.obstacles = {parked_car(30.0, -0.4), parked_car(62.0, 2.0)};
  const auto fa = a.field(), fb = b.field();
  const auto ra = DpPathSearch(a.params.dp_path, 4.8).search(fa, a.grid(fa), PathStart{0.0, 0.2, 0.0, 0.0});
  const auto rb = DpPathSearch(b.params.dp_path, 4.8).search(fb, b.grid(fb), PathStart{0.0, -0.2, 0.0, 0.0});
  ASSERT_EQ(ra.status, DpPathStatus::kOk);
  ASSERT_EQ(rb.status, DpPathStatus::kOk);
  ASSERT_EQ(ra.path.knot_l.size(), rb.path.knot_l.size());
  for (std::size_t k = 0; k < ra.path.knot_l.size(); ++k) {
    EXPECT_NEAR(ra.path.knot_l[k], -rb.path.knot_l[k], 1e-12);
  }
  EXPECT_NEAR(ra.path.cost, rb.path.cost, 1e-9 * std::max(1.0, ra.path.cost));
}

TEST(DpPathSearch, BlockedRoadEndsThePathBeforeTheBlock) {
  World w;
  w.obstacles = {parked_car(50.0, 0.0, 3.0, 3.5), parked_car(50.0, 3.5, 3.0, 3.5)};
  const auto f = w.field();
  const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{});
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  EXPECT_LT(result.path.end_s(), 50.0);
  expect_collision_free(w, f, result.path);
}

TEST(DpPathSearch, NoPathWhenTheFirstStationIsUnreachable) {
  World w;
  w.obstacles = {parked_car(8.0, 0.0, 2.0, 3.5), parked_car(8.0, 3.5, 2.0, 3.5)};
  const auto f = w.field();
  const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{});
  EXPECT_EQ(result.status, DpPathStatus::kNoPath);
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

// A start beside the band (the road's edge nearer than half the ego's width: a recorded initial
// state, a cycle that begins after a swerve) is left back into it; no point of the path is
// further out than the start, and a start one step further out gives a path as well.
TEST(DpPathSearch, AStartOutsideTheBandIsLeftBackIntoIt) {
  World w;
  const auto f = w.field();
  const double edge = w.l_lb + f.ego_half_width();  // the band's lower end
  for (const double out : {0.05, 0.3}) {
    const PathStart start{0.0, edge - out, 0.0, 0.0};
    ASSERT_FALSE(f.in_band(start.l));
    const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), start);
    ASSERT_EQ(result.status, DpPathStatus::kOk) << out;
    for (double s = 0.0; s <= result.path.end_s(); s += 0.5) {
      EXPECT_LE(f.band_excess(result.path.eval(s)), out + 1e-9) << out << " s=" << s;
    }
    EXPECT_TRUE(f.in_band(result.path.knot_l.back())) << out;
  }
}

TEST(DpPathSearch, OnATieThePathTakesTheFirstPointInTheColumnsOrder) {
  // A road symmetric about l = 0 and a car parked on it at l = 0, the start on the line, a
  // horizon long enough for the path to come back to l = 0: passing on either side costs
  // exactly the same (every term mirrors bit for bit), so the first point back on the line is
  // reached from -0.25 and from +0.25 at the same cost. The search keeps the first of them in
  // the column's order, whatever order it takes the previous column's points in (cheapest
  // first): the path passes on the right. (Seen to pass on the left when the later one wins.)
  World w;
  w.l_lb = -5.25;
  w.l_ub = 5.25;
  w.params.sampling.horizon = 200.0;
  w.obstacles = {parked_car(20.0, 0.0)};
  const auto f = w.field();
  const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{});
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  EXPECT_LT(result.path.eval(20.0), -1.0);  // passed on its right
  // The mirrored start, a hair to the left: now the left side is cheaper.
  const auto left = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{0.0, 1e-6});
  ASSERT_EQ(left.status, DpPathStatus::kOk);
  EXPECT_GT(left.path.eval(20.0), 1.0);
}

TEST(DpPathSearch, ReportedCostIsEqs14To17AlongTheReturnedPath) {
  // Recompute J_dp of the returned path from its quintic edges, point by point, with the
  // obstacle distance from point_box_distance: independent of the search's shared basis.
  testing::World w;
  w.obstacles = {testing::parked_car(40.0, 0.3), testing::parked_car(70.0, 3.4)};
  const auto f = w.field();
  const auto result = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f), PathStart{0.0, 0.2, 0.01, 0.0});
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  const DpPathParams& p = w.params.dp_path;
  double cost = 0.0;
  for (std::size_t e = 0; e < result.path.edges.size(); ++e) {
    const QuinticPolynomial& q = result.path.edges[e];
    const double s0 = result.path.knot_s[e], T = q.length();
    const int m = static_cast<int>(std::lround(T / p.eval_ds));
    for (int k = 1; k <= m; ++k) {
      const double u = T * k / m, s = s0 + u, l = q.eval(u, 0);
      double d = 1e9;
      for (const auto& ob : w.obstacles) d = std::min(d, point_box_distance(ob.sl_box(0.0, 0.95), s, l));
      cost += p.w1 * std::pow(q.eval(u, 1), 2) + p.w2 * std::pow(q.eval(u, 2), 2) +
              p.w3 * std::pow(q.eval(u, 3), 2) + (d <= p.d_safe ? p.w4 / d : 0.0) + p.w5 * l * l;
    }
  }
  EXPECT_NEAR(result.path.cost, cost, 1e-9 * std::max(1.0, cost));
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

// The least distance between the ego's rectangle (4.8 x 1.9 m, heading atan l' relative to
// the road) and every obstacle footprint at the DP's evaluation points of `path` (every
// dp_path.eval_ds along each edge; step > 0: every `step` instead), from the Cartesian box
// geometry of core/geometry (an implementation the DP does not use; the road is straight, so
// SL is Cartesian).
double rectangle_clearance(const testing::World& w, const DpPath& path, double step = 0.0) {
  double least = std::numeric_limits<double>::infinity();
  const auto check = [&](double s) {
    const OrientedBox ego{s, path.eval(s), std::atan(path.eval(s, 1)), 4.8, 1.9};
    for (const auto& ob : w.obstacles) {
      least = std::min(least, box_distance(ego, OrientedBox{ob.s, ob.l, ob.heading, ob.length,
                                                            ob.width}));
    }
  };
  for (std::size_t e = 0; e < path.edges.size(); ++e) {
    const double s0 = path.knot_s[e], T = path.edges[e].length();
    const int m = step > 0.0 ? static_cast<int>(std::ceil(T / step))
                             : static_cast<int>(std::lround(T / w.params.dp_path.eval_ds));
    for (int k = 1; k <= m; ++k) check(s0 + T * k / m - (k == m ? 1e-9 : 0.0));
  }
  return least;
}

TEST(DpPathSearch, TheEgoRectangleCatchesACornerThatTheDiscTestMisses) {
  // A car in the ego lane (s = 40, l = 0.3) and a box in the left lane (s = 46.3, l = 4.0,
  // 1.7 x 0.7 m) leave a 2.4 m passage, 0.5 m wider than the ego, just where the ego swerves
  // back towards its lane. A disc of half the ego width at the centre (ego_length 0: the old
  // test) takes an edge on which the rectangle's front corner cuts the box; the rectangle
  // test takes another edge.
  testing::World w;
  w.obstacles = {testing::parked_car(40.0, 0.3), testing::parked_car(46.3, 4.0, 1.7, 0.7)};
  const auto f = w.field();
  const auto g = w.grid(f);
  const auto disc = DpPathSearch(w.params.dp_path, 0.0).search(f, g, PathStart{});
  const auto rect = DpPathSearch(w.params.dp_path, 4.8).search(f, g, PathStart{});
  ASSERT_EQ(disc.status, DpPathStatus::kOk);
  ASSERT_EQ(rect.status, DpPathStatus::kOk);
  EXPECT_EQ(disc.path.end_s(), 80.0);
  EXPECT_EQ(rect.path.end_s(), 80.0);
  EXPECT_LE(rectangle_clearance(w, disc.path), 0.0);
  EXPECT_GT(rectangle_clearance(w, rect.path), 0.0);
  EXPECT_GT(rectangle_clearance(w, rect.path, 0.05), 0.0);  // and between the points, here
}

TEST(DpPathSearch, NoEvaluationPointOfAPathTouchesAnObstacleWithTheEgoRectangle) {
  // 300 random worlds of up to four obstacles of random size, position and heading on the
  // two-lane road: wherever the DP finds a path, the ego's rectangle at each of its
  // evaluation points is clear of every footprint (by the independent box geometry).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> s_draw(12.0, 78.0), l_draw(-1.5, 5.0),
      size_draw(0.3, 5.0), heading_draw(-1.6, 1.6);
  int paths = 0;
  for (int trial = 0; trial < 300; ++trial) {
    testing::World w;
    const int n = 1 + trial % 4;
    for (int i = 0; i < n; ++i) {
      auto ob = testing::parked_car(s_draw(rng), l_draw(rng), size_draw(rng), 0.3 + 0.4 * size_draw(rng));
      ob.heading = heading_draw(rng);
      w.obstacles.push_back(ob);
    }
    const auto f = w.field();
    for (const SamplingMode mode : {SamplingMode::kUniform, SamplingMode::kAdaptive}) {
      const auto r = DpPathSearch(w.params.dp_path, 4.8).search(f, w.grid(f, mode), PathStart{});
      if (r.status != DpPathStatus::kOk) continue;
      ++paths;
      EXPECT_GT(rectangle_clearance(w, r.path), 0.0) << "trial " << trial;
    }
  }
  EXPECT_GT(paths, 300);  // most worlds have a way through
}

}  // namespace
}  // namespace apfplan
