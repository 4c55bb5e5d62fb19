#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/geometry/box.h"
#include "core/params/params.h"

namespace apfplan {

/// A path search by RRT in the SL plane, for the `rrt` guide line (paper Section 4: the RRT
/// baseline). Points are (s, l) = (Vec2::x, Vec2::y).
struct RrtProblem {
  Vec2 start;           ///< (s, l) of the start; must be free
  double goal_s = 0.0;  ///< goal region: every point with s >= goal_s
  /// Sampling bounds [m]; they are stretched to take in the start and goal_s (an ego just
  /// outside the band still plans), and samples of the goal region are drawn from
  /// [goal_s, s_max] x [l_min, l_max].
  double s_min = 0.0, s_max = 0.0;  ///< along s
  double l_min = 0.0, l_max = 0.0;  ///< across
  /// State validity: true when the ego centre may be at (s, l). Must be thread-compatible
  /// (called from the thread that calls plan_rrt only).
  std::function<bool(double s, double l)> is_free;
  double motion_resolution = 0.25;  ///< [m] spacing of validity checks along an edge
  RrtParams params;                 ///< iterations, range, goal bias, lateral scale
  std::uint64_t seed = 0;           ///< the whole search is a function of this seed
};

struct RrtResult {
  bool solved = false;  ///< reached the goal region (else: the tree point nearest to it)
  /// (s, l) from exactly `start` to the goal region (solved) or to the tree node of largest s,
  /// greedily shortcut; just {start} when the start is not free, the input is not finite or
  /// the tree never grew. Every chord is free at motion_resolution spacing.
  std::vector<Vec2> path;
  int iterations = 0;  ///< RRT iterations run (<= params.max_iterations)
  int tree_size = 0;   ///< tree nodes, the start included
};

/// Runs OMPL's RRT (goal-biased, extension `range` in the metric of (s, l * l_scale)) until a
/// node reaches s >= goal_s or params.max_iterations iterations have run. Deterministic: the
/// result depends on the problem and seed only, whatever runs on other threads (every random
/// generator is seeded from `seed`, the tree uses a linear nearest-neighbour scan, no clock is
/// read). A start already in the goal region gives solved with path {start}. Sets OMPL's
/// process-wide log level to LOG_NONE on first use.
RrtResult plan_rrt(const RrtProblem& problem);

}  // namespace apfplan
