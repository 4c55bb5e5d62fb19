#include "core/eval/goal_reached.h"

#include <cmath>
#include <numbers>

namespace apfplan {

namespace {

bool heading_in(double heading, const std::array<double, 2>& interval) {
  // The interval may lie outside (-pi, pi]: try the heading's turns that could fall in it.
  const double two_pi = 2.0 * std::numbers::pi;
  const double k0 = std::floor((interval[0] - heading) / two_pi);
  for (double k = k0; k <= k0 + 2.0; k += 1.0) {
    const double h = heading + k * two_pi;
    if (h >= interval[0] && h <= interval[1]) return true;
  }
  return false;
}

}  // namespace

GoalOutcome evaluate_goal(const GoalSpec& goal, const std::vector<EgoRecord>& ego) {
  for (std::size_t k = 0; k < ego.size(); ++k) {
    const EgoRecord& r = ego[k];
    if (r.t < goal.t_from - kGoalTimeTolerance || r.t > goal.t_to + kGoalTimeTolerance) continue;
    if (goal.speed && !(r.speed >= (*goal.speed)[0] && r.speed <= (*goal.speed)[1])) continue;
    if (goal.heading && !heading_in(r.heading, *goal.heading)) continue;
    bool inside = goal.areas.empty();
    for (const GoalArea& a : goal.areas) inside = inside || a.contains(r.x, r.y);
    if (!inside) continue;
    return {true, r.t, k};
  }
  return {};
}

}  // namespace apfplan
