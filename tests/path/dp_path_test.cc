#include <gtest/gtest.h>

#include <cmath>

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
  const auto result = DpPathSearch(w.params.dp_path).search(f, grid, PathStart{0.0, 0.0, 0.0, 0.0});
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  ASSERT_EQ(result.path.knot_l.size(), grid.stations().size() + 1);
  for (const double l : result.path.knot_l) EXPECT_DOUBLE_EQ(l, 0.0);
  EXPECT_DOUBLE_EQ(result.path.cost, 0.0);
}

TEST(DpPathSearch, EdgesStartFromTheStartStateAndMeetTheKnots) {
  World w;
  const auto f = w.field();
  const PathStart start{0.0, 0.6, -0.05, 0.01};
  const auto result = DpPathSearch(w.params.dp_path).search(f, w.grid(f), start);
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
    const auto result = DpPathSearch(w.params.dp_path).search(f, w.grid(f, mode), PathStart{});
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
  const auto ra = DpPathSearch(a.params.dp_path).search(fa, a.grid(fa), PathStart{0.0, 0.2, 0.0, 0.0});
  const auto rb = DpPathSearch(b.params.dp_path).search(fb, b.grid(fb), PathStart{0.0, -0.2, 0.0, 0.0});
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
  const auto result = DpPathSearch(w.params.dp_path).search(f, w.grid(f), PathStart{});
  ASSERT_EQ(result.status, DpPathStatus::kOk);
  EXPECT_LT(result.path.end_s(), 50.0);
  expect_collision_free(w, f, result.path);
}

TEST(DpPathSearch, NoPathWhenTheFirstStationIsUnreachable) {
  World w;
  w.obstacles = {parked_car(8.0, 0.0, 2.0, 3.5), parked_car(8.0, 3.5, 2.0, 3.5)};
  const auto f = w.field();
  const auto result = DpPathSearch(w.params.dp_path).search(f, w.grid(f), PathStart{});
  EXPECT_EQ(result.status, DpPathStatus::kNoPath);
}

}  // namespace
}  // namespace apfplan

namespace apfplan {
namespace {

TEST(DpPathSearch, ReportedCostIsEqs14To17AlongTheReturnedPath) {
  // Recompute J_dp of the returned path from its quintic edges, point by point, with the
  // obstacle distance from point_box_distance: independent of the search's shared basis.
  testing::World w;
  w.obstacles = {testing::parked_car(40.0, 0.3), testing::parked_car(70.0, 3.4)};
  const auto f = w.field();
  const auto result = DpPathSearch(w.params.dp_path).search(f, w.grid(f), PathStart{0.0, 0.2, 0.01, 0.0});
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
