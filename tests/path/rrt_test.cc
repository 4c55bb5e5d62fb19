#include "core/path/rrt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "core/params/registry.h"

namespace apfplan {
namespace {

struct Rect {
  double s_lo, s_hi, l_lo, l_hi;
  bool contains(double s, double l) const {
    return s >= s_lo && s <= s_hi && l >= l_lo && l <= l_hi;
  }
};

/// The empty band s in [0, 55], l in [-2, 2] from (0, 0) to s >= 50.
RrtProblem corridor_problem(std::uint64_t seed) {
  RrtProblem p;
  p.start = {0.0, 0.0};
  p.goal_s = 50.0;
  p.s_min = 0.0;
  p.s_max = 55.0;
  p.l_min = -2.0;
  p.l_max = 2.0;
  p.is_free = [p](double s, double l) {
    return s >= p.s_min && s <= p.s_max && l >= p.l_min && l <= p.l_max;
  };
  p.params = default_params().rrt;
  p.seed = seed;
  return p;
}

/// The band l in [-1, 4.5] with the 5 m x 2.5 m box s in [27.5, 32.5], l in [-1, 1.5] in it:
/// the only way past is the 3 m gap above the box.
constexpr Rect kBox{27.5, 32.5, -1.0, 1.5};

RrtProblem box_problem(std::uint64_t seed) {
  RrtProblem p;
  p.start = {0.0, 0.0};
  p.goal_s = 60.0;
  p.s_min = 0.0;
  p.s_max = 65.0;
  p.l_min = -1.0;
  p.l_max = 4.5;
  // Checks along an edge are motion_resolution apart, so a chord could cut a corner between
  // two of them by up to half that: the planner sees the box grown by half the resolution,
  // and the tests below check the true box exactly.
  const double grow = 0.5 * p.motion_resolution;
  const Rect grown{kBox.s_lo - grow, kBox.s_hi + grow, kBox.l_lo - grow, kBox.l_hi + grow};
  p.is_free = [p, grown](double s, double l) {
    return s >= p.s_min && s <= p.s_max && l >= p.l_min && l <= p.l_max && !grown.contains(s, l);
  };
  p.params = default_params().rrt;
  p.seed = seed;
  return p;
}

/// Liang-Barsky clipping: true when the segment ab shares a point with the closed rectangle.
bool segment_hits_rect(Vec2 a, Vec2 b, const Rect& r) {
  double t0 = 0.0, t1 = 1.0;
  const double d[2] = {b.x - a.x, b.y - a.y};
  const double lo[2] = {r.s_lo - a.x, r.l_lo - a.y};
  const double hi[2] = {r.s_hi - a.x, r.l_hi - a.y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (lo[k] > 0.0 || hi[k] < 0.0) return false;
      continue;
    }
    double ta = lo[k] / d[k], tb = hi[k] / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Every point of every segment, 0.05 m apart, is free.
bool densely_free(const RrtProblem& p, const std::vector<Vec2>& path) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec2 a = path[i], b = path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / 0.05)));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (!p.is_free(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y))) return false;
    }
  }
  return true;
}

bool bit_identical(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i].x) != std::bit_cast<std::uint64_t>(b[i].x) ||
        std::bit_cast<std::uint64_t>(a[i].y) != std::bit_cast<std::uint64_t>(b[i].y)) {
      return false;
    }
  }
  return true;
}

bool same_start(const std::vector<Vec2>& path, Vec2 start) {
  return !path.empty() && path.front().x == start.x && path.front().y == start.y;
}

TEST(Rrt, EmptyCorridorReachesTheGoalInsideTheBand) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const RrtProblem p = corridor_problem(seed);
    const RrtResult r = plan_rrt(p);
    ASSERT_TRUE(r.solved) << "seed " << seed;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_TRUE(same_start(r.path, p.start));
    EXPECT_GE(r.path.back().x, p.goal_s);
    for (const Vec2& q : r.path) {
      EXPECT_TRUE(q.x >= p.s_min && q.x <= p.s_max && q.y >= p.l_min && q.y <= p.l_max);
    }
    EXPECT_TRUE(densely_free(p, r.path));
    EXPECT_GT(r.iterations, 0);
    EXPECT_LE(r.iterations, p.params.max_iterations);
    EXPECT_GE(r.tree_size, 2);
  }
}

TEST(Rrt, GoesAroundABoxAcrossPartOfTheBand) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const RrtProblem p = box_problem(seed);
    const RrtResult r = plan_rrt(p);
    ASSERT_TRUE(r.solved) << "seed " << seed;
    EXPECT_TRUE(same_start(r.path, p.start));
    EXPECT_GE(r.path.back().x, p.goal_s);
    EXPECT_TRUE(densely_free(p, r.path));
    for (std::size_t i = 0; i < r.path.size(); ++i) {
      EXPECT_FALSE(kBox.contains(r.path[i].x, r.path[i].y));
      if (i + 1 < r.path.size()) {
        EXPECT_FALSE(segment_hits_rect(r.path[i], r.path[i + 1], kBox)) << "seed " << seed;
      }
    }
    // Passing the box means crossing s = 30 above it.
    int crossings = 0;
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
      const Vec2 a = r.path[i], b = r.path[i + 1];
      if ((a.x - 30.0) * (b.x - 30.0) > 0.0 || a.x == b.x) continue;
      ++crossings;
      EXPECT_GT(a.y + (30.0 - a.x) / (b.x - a.x) * (b.y - a.y), 1.5);
    }
    EXPECT_GE(crossings, 1);
  }
}

TEST(Rrt, SegmentHitsRectAgreesWithSampling) {
  // The exact test used above, against dense sampling, on a fan of segments.
  for (int i = 0; i < 40; ++i) {
    const Vec2 a{20.0, -3.0 + 0.2 * i};
    const Vec2 b{40.0, 4.0 - 0.15 * i};
    bool sampled = false;
    for (int k = 0; k <= 20000; ++k) {
      const double t = k / 20000.0;
      sampled = sampled || kBox.contains(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    }
    EXPECT_EQ(segment_hits_rect(a, b, kBox), sampled) << i;
  }
}

TEST(Rrt, SameProblemAndSeedGiveBitIdenticalPaths) {
  const RrtResult a = plan_rrt(box_problem(11));
  const RrtResult b = plan_rrt(box_problem(11));
  EXPECT_TRUE(bit_identical(a.path, b.path));
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.tree_size, b.tree_size);
  EXPECT_EQ(a.solved, b.solved);
}

TEST(Rrt, ConcurrentRunsMatchTheSingleThreadedOne) {
  constexpr int kRuns = 20;
  const RrtResult reference = plan_rrt(box_problem(7));
  std::vector<RrtResult> other_reference;
  for (int i = 0; i < kRuns; ++i) other_reference.push_back(plan_rrt(corridor_problem(100 + i)));

  std::vector<std::vector<bool>> matches(2, std::vector<bool>(2 * kRuns, false));
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kRuns; ++i) {
        const RrtResult r = plan_rrt(box_problem(7));
        matches[t][2 * i] = bit_identical(r.path, reference.path) &&
                            r.iterations == reference.iterations &&
                            r.tree_size == reference.tree_size;
        // Thread t runs the other problems in its own order, so the two threads interleave
        // different work.
        const int j = t == 0 ? i : kRuns - 1 - i;
        const RrtResult o = plan_rrt(corridor_problem(100 + j));
        matches[t][2 * i + 1] = bit_identical(o.path, other_reference[j].path);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < 2; ++t) {
    for (int k = 0; k < 2 * kRuns; ++k)
      EXPECT_TRUE(matches[t][k]) << "thread " << t << " run " << k;
  }
}

TEST(Rrt, DifferentSeedsGiveDifferentPaths) {
  const RrtResult base = plan_rrt(box_problem(0));
  int different = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    if (!bit_identical(plan_rrt(box_problem(seed)).path, base.path)) ++different;
  }
  EXPECT_GE(different, 4);
  // Seeds that differ only above bit 32 are different seeds too.
  EXPECT_FALSE(bit_identical(plan_rrt(box_problem(1ULL << 40)).path, base.path));
}

TEST(Rrt, FullyBlockedBandIsNotSolvedAndGetsAsFarAsItCan) {
  RrtProblem p = corridor_problem(3);
  const RrtProblem open = p;
  p.is_free = [open](double s, double l) {
    return open.is_free(s, l) && !(s >= 10.0 && s <= 12.0);
  };
  const RrtResult r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(same_start(r.path, p.start));
  EXPECT_EQ(r.iterations, p.params.max_iterations);
  EXPECT_TRUE(densely_free(p, r.path));
  for (const Vec2& q : r.path) EXPECT_LT(q.x, 10.0);
  EXPECT_GT(r.path.back().x, 9.0);  // the tree fills the free part up to the wall
}

TEST(Rrt, StartNotFree) {
  RrtProblem p = corridor_problem(0);
  p.is_free = [](double, double) { return false; };
  const RrtResult r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_TRUE(same_start(r.path, p.start));
  EXPECT_EQ(r.iterations, 0);
}

TEST(Rrt, OnlyTheStartIsFree) {
  RrtProblem p = corridor_problem(0);
  p.start = {1.0, 0.5};
  p.params.max_iterations = 200;
  p.is_free = [](double s, double l) { return s == 1.0 && l == 0.5; };
  const RrtResult r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_TRUE(same_start(r.path, p.start));
  EXPECT_EQ(r.tree_size, 1);
  EXPECT_EQ(r.iterations, 200);
}

TEST(Rrt, ZeroWidthBandIsAStraightLine) {
  RrtProblem p = corridor_problem(5);
  p.l_min = p.l_max = 0.0;
  p.is_free = [](double s, double l) { return s >= 0.0 && s <= 55.0 && l == 0.0; };
  const RrtResult r = plan_rrt(p);
  ASSERT_TRUE(r.solved);
  EXPECT_TRUE(same_start(r.path, p.start));
  EXPECT_GE(r.path.back().x, p.goal_s);
  for (const Vec2& q : r.path) EXPECT_EQ(q.y, 0.0);
  EXPECT_EQ(r.path.size(), 2u);  // shortcut to one chord
}

TEST(Rrt, StartAlreadyInTheGoalRegion) {
  RrtProblem p = corridor_problem(0);
  p.start = {52.0, 0.0};
  const RrtResult r = plan_rrt(p);
  EXPECT_TRUE(r.solved);
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_TRUE(same_start(r.path, p.start));
}

TEST(Rrt, StartOutsideTheSamplingBoundsStillPlans) {
  RrtProblem p = corridor_problem(2);
  const RrtProblem open = p;
  p.start = {-1.0, 2.3};  // behind and beside the band
  p.is_free = [](double s, double l) { return s >= -1.0 && s <= 55.0 && std::abs(l) <= 2.5; };
  const RrtResult r = plan_rrt(p);
  ASSERT_TRUE(r.solved);
  EXPECT_TRUE(same_start(r.path, p.start));
  EXPECT_TRUE(densely_free(p, r.path));
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_TRUE(open.is_free(r.path[i].x, r.path[i].y) || r.path[i].y > 2.0);
  }
}

TEST(Rrt, BadInputsGiveTheStartOnly) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RrtProblem p = corridor_problem(0);
  p.goal_s = nan;
  RrtResult r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.path.size(), 1u);

  p = corridor_problem(0);
  p.l_min = 3.0;  // above l_max
  r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.path.size(), 1u);

  p = corridor_problem(0);
  p.is_free = nullptr;
  r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.path.size(), 1u);

  p = corridor_problem(0);
  p.params.max_iterations = 0;
  r = plan_rrt(p);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.path.size(), 1u);
  EXPECT_EQ(r.iterations, 0);

  p = corridor_problem(0);
  p.motion_resolution = 0.0;
  p.params.range = -1.0;
  p.params.l_scale = nan;
  r = plan_rrt(p);
  EXPECT_TRUE(r.solved);
  for (const Vec2& q : r.path) EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
}

}  // namespace
}  // namespace apfplan
