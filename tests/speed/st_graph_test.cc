#include <gtest/gtest.h>

#include <cmath>

#include "tests/speed/speed_test_util.h"

namespace apfplan {
namespace {

using testing::car;
using testing::default_graph_spec;
using testing::pedestrian;
using testing::straight_path;

// Half the ego length and the growth of every obstacle footprint: ego_width / 2 + buffer.
constexpr double kHalfEgo = 2.4;
constexpr double kInflate = 0.95 + 0.3;
// The graph's own interval edges are refined by bisection: 1e-6 m is ample.
constexpr double kTol = 1e-6;

TEST(StGraph, LeadCarIsAParallelogramWithTheCarsSlope) {
  const double v_o = 5.0;
  const StGraph graph =
      build_st_graph({car("lead", 30.0, 0.0, v_o)}, straight_path(), default_graph_spec());
  ASSERT_EQ(graph.boundaries.size(), 1u);
  const StBoundary& b = graph.boundaries[0];
  EXPECT_EQ(b.id, "lead");
  ASSERT_EQ(b.t.size(), 81u);
  // Hand-computed: the car's rear at 30 - 2.4 + v_o t, grown by 1.25, less half the ego length.
  const double width = 4.8 + 4.8 + 2.0 * kInflate;  // 12.1 m
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    ASSERT_TRUE(b.occupied[k]);
    EXPECT_NEAR(b.t[k], t, 1e-12);
    EXPECT_NEAR(b.s_lo[k], 30.0 - 2.4 - kInflate - kHalfEgo + v_o * t, kTol);
    EXPECT_NEAR(b.s_hi[k] - b.s_lo[k], width, kTol);
    if (k > 0) {
      EXPECT_NEAR((b.s_lo[k] - b.s_lo[k - 1]) / 0.1, v_o, kTol / 0.1);
      EXPECT_NEAR((b.s_hi[k] - b.s_hi[k - 1]) / 0.1, v_o, kTol / 0.1);
    }
  }
  EXPECT_DOUBLE_EQ(graph.s_start, 0.0);
  EXPECT_DOUBLE_EQ(graph.s_end, 100.0);
}

TEST(StGraph, IntervalAtInterpolatesBetweenSteps) {
  const StGraph graph =
      build_st_graph({car("lead", 30.0, 0.0, 5.0)}, straight_path(), default_graph_spec());
  const auto iv = graph.boundaries[0].interval_at(2.25);
  ASSERT_TRUE(iv.has_value());
  EXPECT_NEAR(iv->lo, 23.95 + 5.0 * 2.25, kTol);
  EXPECT_NEAR(iv->hi, 36.05 + 5.0 * 2.25, kTol);
  EXPECT_FALSE(graph.boundaries[0].interval_at(8.5).has_value());
  EXPECT_FALSE(graph.boundaries[0].interval_at(-0.1).has_value());
}

TEST(StGraph, CrossingPedestrianGivesABandInTimeConstantInS) {
  // At l = -6 at t = 0 walking at 1.2 m/s: on the path centre at t = 5 s.
  const StGraph graph =
      build_st_graph({pedestrian("ped", 50.0, -6.0, 1.2)}, straight_path(), default_graph_spec());
  ASSERT_EQ(graph.boundaries.size(), 1u);
  const StBoundary& b = graph.boundaries[0];
  // Occupied while |l(t)| <= 0.6/2 + 1.25: a band of (0.6 + 1.9 + 2 0.3) / 1.2 s around t = 5.
  const double band = (0.6 + 1.9 + 2.0 * 0.3) / 1.2;  // 2.5833 s
  int occupied = 0;
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    const bool inside_band = std::abs(b.t[k] - 5.0) <= 0.5 * band;
    EXPECT_EQ(b.occupied[k], inside_band) << "t = " << b.t[k];
    if (!b.occupied[k]) continue;
    ++occupied;
    EXPECT_NEAR(b.s_lo[k], 50.0 - 0.3 - kInflate - kHalfEgo, kTol);  // 46.05
    EXPECT_NEAR(b.s_hi[k], 50.0 + 0.3 + kInflate + kHalfEgo, kTol);  // 53.95
  }
  // Steps 3.8 ... 6.2 s: the band of 2.58 s holds 25 steps of 0.1 s.
  EXPECT_EQ(occupied, 25);
}

TEST(StGraph, OncomingCarRegionMovesDownInS) {
  const StGraph graph =
      build_st_graph({car("oncoming", 80.0, 0.0, -8.0)}, straight_path(), default_graph_spec());
  ASSERT_EQ(graph.boundaries.size(), 1u);
  const StBoundary& b = graph.boundaries[0];
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    ASSERT_TRUE(b.occupied[k]);
    EXPECT_NEAR(b.s_lo[k], 80.0 - 6.05 - 8.0 * b.t[k], kTol);
    EXPECT_NEAR(b.s_hi[k], 80.0 + 6.05 - 8.0 * b.t[k], kTol);
    if (k > 0) {
      EXPECT_LT(b.s_lo[k], b.s_lo[k - 1]);
      EXPECT_LT(b.s_hi[k], b.s_hi[k - 1]);
    }
  }
}

TEST(StGraph, ObstaclesBesideOrBehindThePathGiveNoBoundary) {
  const std::vector<PredictedObstacle> obstacles = {
      car("other_lane", 40.0, 3.5, 5.0),  // grown half width 2.2 < 3.5
      car("oncoming_other_lane", 90.0, 3.5, -10.0),
      car("parked_far_behind", -30.0, 0.0, 0.0),  // grown front at -26.35 < 0
      car("gone_ahead", 150.0, 0.0, 10.0),        // beyond the path end for good
      pedestrian("crossed_long_ago", 50.0, 7.2, 1.2),
  };
  const StGraph graph = build_st_graph(obstacles, straight_path(), default_graph_spec());
  EXPECT_TRUE(graph.boundaries.empty());
}

TEST(StGraph, OnlyThePathsExtentCounts) {
  // Oncoming from beyond the path end: the grown front reaches s = 100 at t = (116.35 - 100)/10.
  const StGraph graph =
      build_st_graph({car("late", 120.0, 0.0, -10.0)}, straight_path(), default_graph_spec());
  ASSERT_EQ(graph.boundaries.size(), 1u);
  const StBoundary& b = graph.boundaries[0];
  const double t_enter = (120.0 - 3.65 - 100.0) / 10.0;  // 1.635 s
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    EXPECT_EQ(b.occupied[k], b.t[k] >= t_enter) << "t = " << b.t[k];
    if (!b.occupied[k]) continue;
    EXPECT_NEAR(b.s_lo[k], 120.0 - 6.05 - 10.0 * b.t[k], kTol);
    // The hits stop at the path end: the hull's top is the last path point plus L/2.
    EXPECT_NEAR(b.s_hi[k], std::min(100.0, 120.0 + 3.65 - 10.0 * b.t[k]) + kHalfEgo, kTol);
  }
}

TEST(StGraph, PathLeavingTheLaneClipsTheRegion) {
  // The path leaves l = 0 at s = 20 and reaches l = 3.5 at s = 40; a parked car at s = 35 in
  // the ego lane is hit while l(s') <= 0.95 + 1.25 + 0.95, i.e. up to s' = 20 + 20 (2.2/3.5).
  const LateralPath path = testing::ramp_path(20.0, 40.0, 3.5);
  const StGraph graph = build_st_graph(
      {car("parked", 35.0, 0.0, 0.0), car("beyond", 50.0, 0.0, 0.0)}, path, default_graph_spec());
  ASSERT_EQ(graph.boundaries.size(), 1u);  // at s = 50 the path is at l = 3.5: no contact
  const StBoundary& b = graph.boundaries[0];
  EXPECT_EQ(b.id, "parked");
  const double hit_end = 20.0 + 20.0 * (0.95 + 1.25) / 3.5;
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    ASSERT_TRUE(b.occupied[k]);
    EXPECT_NEAR(b.s_lo[k], 35.0 - 3.65 - kHalfEgo, kTol);
    EXPECT_NEAR(b.s_hi[k], hit_end + kHalfEgo, kTol);
  }
}

TEST(StGraph, PedestrianNarrowerThanThePathStationsIsNotMissed) {
  // Path stations 5 m apart; the graph samples the path itself every 0.1 m.
  const StGraph graph = build_st_graph({pedestrian("ped", 47.3, 0.0, 0.0)},
                                       straight_path(0.0, 100.0, 5.0), default_graph_spec());
  ASSERT_EQ(graph.boundaries.size(), 1u);
  EXPECT_NEAR(graph.boundaries[0].s_lo[0], 47.3 - 1.55 - kHalfEgo, kTol);
  EXPECT_NEAR(graph.boundaries[0].s_hi[0], 47.3 + 1.55 + kHalfEgo, kTol);
}

TEST(StGraph, DegenerateInputsGiveFiniteEmptyResults) {
  const StGraph none =
      build_st_graph({car("a", 10.0, 0.0, 0.0)}, LateralPath{}, default_graph_spec());
  EXPECT_TRUE(none.boundaries.empty());
  LateralPath point;
  point.s = {10.0};
  point.l = {0.0};
  point.dl = {0.0};
  point.ddl = {0.0};
  const StGraph at_point = build_st_graph({car("a", 12.0, 0.0, 0.0)}, point, default_graph_spec());
  ASSERT_EQ(at_point.boundaries.size(), 1u);
  EXPECT_NEAR(at_point.boundaries[0].s_lo[0], 10.0 - kHalfEgo, kTol);
  EXPECT_NEAR(at_point.boundaries[0].s_hi[0], 10.0 + kHalfEgo, kTol);
  EXPECT_TRUE(build_st_graph({}, straight_path(), default_graph_spec()).boundaries.empty());
}

class StSamplingGridTest : public ::testing::TestWithParam<SamplingMode> {};

TEST_P(StSamplingGridTest, GridDropsRegionsAndInAdaptiveModeHighPotential) {
  const Params p = default_params();
  const std::vector<PredictedObstacle> obstacles = {car("lead", 30.0, 0.0, 5.0),
                                                    pedestrian("ped", 60.0, -6.0, 1.2)};
  const LateralPath path = straight_path();
  const StGraph graph = build_st_graph(obstacles, path, default_graph_spec());
  const PotentialField field(p.apf, -1.75, 5.25, FieldEgo{9.72, 0.0, 1.9}, obstacles);
  const auto grid = StSamplingGrid::build(graph, field, path, p.st_sampling, GetParam());
  const auto columns = static_cast<std::size_t>(std::floor(8.0 / p.st_sampling.dt + 1e-9));
  ASSERT_EQ(grid.times().size(), columns);
  EXPECT_NEAR(grid.times().front(), p.st_sampling.dt, 1e-12);
  EXPECT_NEAR(grid.times().back(), 8.0, 1e-9);
  EXPECT_DOUBLE_EQ(grid.stations().front(), 0.0);
  EXPECT_NEAR(grid.stations().back(), 100.0, 1e-9);
  EXPECT_EQ(grid.total_count(), static_cast<int>(grid.times().size() * grid.stations().size()));
  int kept = 0;
  for (int c = 0; c < static_cast<int>(grid.times().size()); ++c) {
    std::size_t next = 0;
    for (int r = 0; r < static_cast<int>(grid.stations().size()); ++r) {
      const StSample& x = grid.at(c, r);
      bool in_region = false;
      for (const auto& b : graph.boundaries) {
        const auto iv = b.interval_at(x.t);
        in_region = in_region || (iv && x.s >= iv->lo && x.s <= iv->hi);
      }
      const bool high = !(x.u <= p.st_sampling.u_max);
      const bool expect_kept = !in_region && (GetParam() == SamplingMode::kUniform || !high);
      EXPECT_EQ(x.state == SampleState::kKept, expect_kept) << x.t << "," << x.s;
      if (in_region) {
        EXPECT_EQ(x.state, SampleState::kInObstacle);
      }
      if (!in_region && std::isfinite(x.u)) {
        EXPECT_NEAR(x.u, field.u_dyn(x.s, 0.0, x.t), 1e-9 * (1.0 + x.u));
      }
      if (x.state == SampleState::kKept) {
        ASSERT_LT(next, grid.kept(c).size());
        EXPECT_EQ(grid.kept(c)[next++], r);
        ++kept;
      }
    }
    EXPECT_EQ(next, grid.kept(c).size());
  }
  EXPECT_EQ(kept, grid.kept_count());
  EXPECT_LT(kept, grid.total_count());
}

INSTANTIATE_TEST_SUITE_P(Modes, StSamplingGridTest,
                         ::testing::Values(SamplingMode::kUniform, SamplingMode::kAdaptive));

}  // namespace
}  // namespace apfplan
