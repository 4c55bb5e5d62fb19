#pragma once

// Shared helpers of the speed tests: straight and lane-change paths, obstacles, and the
// ST graph -> ST grid -> DP chain with the registry's defaults.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/params/registry.h"
#include "core/speed/dp_speed.h"
#include "core/speed/speed_qp.h"
#include "core/speed/st_graph.h"
#include "tests/common/predicted_car.h"

namespace apfplan::testing {

constexpr double kEgoLength = 4.8, kEgoWidth = 1.9;

/// l(s) = 0 from s0 to s1, stations every step.
inline LateralPath straight_path(double s0 = 0.0, double s1 = 100.0, double step = 1.0) {
  LateralPath p;
  const int n = static_cast<int>(std::lround((s1 - s0) / step));
  for (int i = 0; i <= n; ++i) {
    p.s.push_back(s0 + step * i);
    p.l.push_back(0.0);
    p.dl.push_back(0.0);
    p.ddl.push_back(0.0);
  }
  return p;
}

/// l = 0 up to s_a, linear to l_b at s_b, l_b after (stations every metre up to s_end).
inline LateralPath ramp_path(double s_a, double s_b, double l_b, double s_end = 100.0) {
  LateralPath p;
  for (int i = 0; i <= static_cast<int>(s_end); ++i) {
    const double s = i;
    const double f = std::clamp((s - s_a) / (s_b - s_a), 0.0, 1.0);
    p.s.push_back(s);
    p.l.push_back(f * l_b);
    p.dl.push_back(s > s_a && s < s_b ? l_b / (s_b - s_a) : 0.0);
    p.ddl.push_back(0.0);
  }
  return p;
}

/// Walks across the road (+l) at l_dot; 0.6 m along its heading and across it.
inline PredictedObstacle pedestrian(const std::string& id, double s, double l, double l_dot) {
  PredictedObstacle ob;
  ob.id = id;
  ob.kind = ObstacleKind::kPedestrian;
  ob.length = 0.6;
  ob.width = 0.6;
  ob.mass = 70.0;
  ob.s = s;
  ob.l = l;
  ob.l_dot = l_dot;
  ob.heading = std::numbers::pi / 2.0;
  ob.dynamic = true;
  return ob;
}

/// ST buffer of the test graphs [m], fixed so the hand-computed regions do not follow the default.
inline constexpr double kTestBuffer = 0.3;

inline StGraphSpec default_graph_spec() {
  const Params p = default_params();
  StGraphSpec spec;
  spec.horizon = p.st.horizon;
  spec.dt = p.st.dt;
  spec.buffer = kTestBuffer;  // the hand computations of the tests assume this buffer
  spec.ego_length = kEgoLength;
  spec.ego_width = kEgoWidth;
  return spec;
}

inline SpeedLimits default_limits(double v_ref = 9.72) {
  return make_speed_limits(default_params().speed_qp, v_ref, {}, {});
}

/// One speed-planning case run through the chain up to the DP.
struct SpeedCase {
  std::vector<PredictedObstacle> obstacles;
  LateralPath path = straight_path();
  SpeedStart start{0.0, 9.72, 0.0};
  SpeedLimits limits = default_limits();
  SamplingMode mode = SamplingMode::kUniform;
  StGraphSpec spec = default_graph_spec();

  StGraph graph;
  StSamplingGrid grid;
  DpSpeedResult dp;

  SpeedCase& run() {
    const Params p = default_params();
    graph = build_st_graph(obstacles, path, spec);
    const PotentialField field(p.apf, -1.75, 5.25, FieldEgo{start.v, start.a, kEgoWidth},
                               obstacles);
    grid = StSamplingGrid::build(graph, field, path, p.st_sampling, mode);
    dp = DpSpeedSearch(p.dp_speed).search(grid, graph, start, limits);
    return *this;
  }
};

inline bool all_finite(const SpeedProfile& p) {
  for (const auto* v : {&p.t, &p.s, &p.v, &p.a}) {
    for (double x : *v) {
      if (!std::isfinite(x)) return false;
    }
  }
  return true;
}

/// s non-decreasing, v >= 0 (tolerance tol), sizes consistent.
inline void expect_monotone(const SpeedProfile& p, double tol = 1e-9) {
  ASSERT_EQ(p.s.size(), p.t.size());
  ASSERT_EQ(p.v.size(), p.t.size());
  ASSERT_EQ(p.a.size(), p.t.size());
  for (std::size_t i = 0; i < p.t.size(); ++i) {
    EXPECT_GE(p.v[i], -tol) << "t = " << p.t[i];
    if (i > 0) {
      EXPECT_GE(p.s[i], p.s[i - 1] - tol) << "t = " << p.t[i];
      EXPECT_GT(p.t[i], p.t[i - 1]);
    }
  }
}

/// The profile is outside every region at every graph step after t = 0, on the side the
/// decision names, and (margin) at least that far from it.
inline void expect_on_decided_side(const SpeedProfile& p, const StGraph& graph,
                                   const std::vector<StDecision>& decisions, double margin,
                                   double tol = 1e-6) {
  ASSERT_EQ(decisions.size(), graph.boundaries.size());
  for (std::size_t b = 0; b < graph.boundaries.size(); ++b) {
    const StBoundary& boundary = graph.boundaries[b];
    for (std::size_t k = 1; k < boundary.t.size(); ++k) {
      if (!boundary.occupied[k]) continue;
      const double s = p.eval(boundary.t[k]);
      if (decisions[b] == StDecision::kYield) {
        EXPECT_LE(s, boundary.s_lo[k] - margin + tol) << boundary.id << " t = " << boundary.t[k];
      } else {
        EXPECT_GE(s, boundary.s_hi[k] + margin - tol) << boundary.id << " t = " << boundary.t[k];
      }
    }
  }
}

}  // namespace apfplan::testing
