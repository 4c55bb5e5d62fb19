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
  Vec2 start;                 ///< (s, l) of the start; must be free
  double goal_s = 0.0;        ///< goal region: every point with s >= goal_s
  double s_min = 0.0, s_max = 0.0;  ///< sampling bounds along s (s_max >= goal_s)
  double l_min = 0.0, l_max = 0.0;  ///< sampling bounds across
  /// State validity: true when the ego centre may be at (s, l). Must be thread-compatible
  /// (called from the thread that calls plan_rrt only).
  std::function<bool(double s, double l)> is_free;
  double motion_resolution = 0.25;  ///< [m] spacing of validity checks along an edge
  RrtParams params;                 ///< iterations, range, goal bias, lateral scale
  std::uint64_t seed = 0;           ///< the whole search is a function of this seed
};

struct RrtResult {
  bool solved = false;      ///< reached the goal region (else: the tree point nearest to it)
  std::vector<Vec2> path;   ///< from the start to the goal region, (s, l)
  int iterations = 0;
  int tree_size = 0;
};

/// Runs RRT; deterministic for a given problem and seed, whatever runs on other threads.
RrtResult plan_rrt(const RrtProblem& problem);

}  // namespace apfplan
