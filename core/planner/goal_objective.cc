#include "core/planner/goal_objective.h"

#include <algorithm>
#include <limits>

#include "core/planner/lane_change.h"

namespace apfplan {

GoalObjective goal_objective(const std::vector<GoalAreaSl>& areas,
                             const std::vector<double>& lane_edges, const GoalObjectiveInput& in) {
  GoalObjective out;
  out.l_ref = LateralRef{in.lane_l_ref};
  const int kept = lane_of(lane_edges, in.lane_l_ref);
  for (const GoalAreaSl& a : areas) {
    const double middle = 0.5 * (a.l_lo + a.l_hi);
    if (kept < 0 || lane_of(lane_edges, middle) != kept || a.s_hi < in.s) continue;
    const double inside = 0.25 * (a.l_hi - a.l_lo);
    const double room_lo = a.l_lo + inside, room_hi = a.l_hi - inside;
    LateralRef& r = out.l_ref;
    r.s_goal = a.s_lo;
    r.s_goal_end = a.s_hi;
    r.l_goal = std::clamp(in.lane_l_ref, room_lo, room_hi);
    r.ramp = std::max(in.lead_time * in.v, in.min_ramp);
    r.s_weight = a.s_lo > in.s ? a.s_lo : in.s + r.ramp;
    r.goal_weight = in.weight;
    const double d = std::max({room_lo - in.l, in.l - room_hi, 0.0});
    const double reach = r.s_weight - in.s;
    const double unbounded = std::numeric_limits<double>::infinity();  // no l'' bound
    if (!in.changing && (in.gated || lateral_move_distance(d, unbounded, in.dddl_max) <= reach)) {
      out.gate = {r.s_weight, a.s_hi, a.l_lo, a.l_hi, room_lo, room_hi, r.ramp};
      out.gated = true;
    }
    break;
  }
  return out;
}

}  // namespace apfplan
