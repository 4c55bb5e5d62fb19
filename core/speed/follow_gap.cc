#include "core/speed/follow_gap.h"

#include <algorithm>
#include <limits>

#include "core/speed/speed_qp.h"

namespace apfplan {

void add_follow_bounds(StGraph& graph, const std::vector<PredictedObstacle>& obstacles,
                       const SpeedStart& start, const FollowSpec& spec) {
  if (!(spec.time_gap > 0.0) || graph.boundaries.empty()) return;
  SpeedProfile comfort;  // built on first use: most cycles have no leader
  for (StBoundary& b : graph.boundaries) {
    if (b.obstacle < 0 || static_cast<std::size_t>(b.obstacle) >= obstacles.size()) continue;
    const double gap = spec.time_gap * obstacles[static_cast<std::size_t>(b.obstacle)].s_dot;
    if (!(gap > 0.0)) continue;
    if (comfort.empty() && !b.t.empty()) {
      comfort = stop_profile(start, spec.a_comfort, spec.jerk_max, b.t.back(), graph.dt);
    }
    b.s_follow.assign(b.t.size(), 0.0);
    for (std::size_t k = 0; k < b.t.size(); ++k) {
      const double floor = k < comfort.s.size() ? comfort.s[k] : comfort.s.back();
      const double mid = 0.5 * (spec.rear_s + spec.rear_v * b.t[k] + b.s_lo[k]);
      b.s_follow[k] = std::min(b.s_lo[k], std::max({b.s_lo[k] - gap, floor, mid}));
    }
  }
}

}  // namespace apfplan
