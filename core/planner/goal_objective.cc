#include "core/planner/goal_objective.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/frenet.h"
#include "core/planner/lane_change.h"

namespace apfplan {

std::optional<GoalWindow> goal_window(const std::optional<GoalSpec>& goal,
                                      const ReferenceLine& line) {
  if (!goal || goal->areas.empty()) return std::nullopt;
  GoalWindow g;
  g.s_lo = HUGE_VAL;
  g.s_hi = -HUGE_VAL;
  GoalAreaSl area;
  const auto extend = [&](double x, double y, double pad) {
    double s = 0.0, l = 0.0;
    xy_to_frenet(line, x, y, s, l);
    g.s_lo = std::min(g.s_lo, s - pad);
    g.s_hi = std::max(g.s_hi, s + pad);
    area.s_lo = std::min(area.s_lo, s - pad);
    area.s_hi = std::max(area.s_hi, s + pad);
    area.l_lo = std::min(area.l_lo, l - pad);
    area.l_hi = std::max(area.l_hi, l + pad);
  };
  for (const GoalArea& a : goal->areas) {
    area = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    if (a.polygon.empty()) extend(a.cx, a.cy, a.radius);
    for (const auto& v : a.polygon) extend(v[0], v[1], 0.0);
    g.areas.push_back(area);
  }
  g.t_from = goal->t_from;
  g.t_to = goal->t_to;
  g.speed = goal->speed;
  if (g.s_hi > g.s_lo) return g;
  return std::nullopt;
}

GoalObjective goal_objective(const std::vector<GoalAreaSl>& areas,
                             const std::vector<double>& lane_edges, const GoalObjectiveInput& in) {
  GoalObjective out;
  out.l_ref = LateralRef{in.lane_l_ref};
  const int kept = lane_of(lane_edges, in.lane_l_ref);
  for (const GoalAreaSl& a : areas) {
    const double middle = 0.5 * (a.l_lo + a.l_hi);
    if (kept < 0 || lane_of(lane_edges, middle) != kept || a.s_hi < in.s) continue;
    // The room: the area less room_margin on each side, or less a quarter of its width where
    // that is less (planner.goal_room_margin).
    const double inside = std::min(0.25 * (a.l_hi - a.l_lo), in.room_margin);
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

void mark_followed(std::vector<PredictedObstacle>& obstacles, const LateralRef& l_ref,
                   const std::vector<double>& lane_edges, double ego_front, double wait) {
  if (!std::isfinite(l_ref.s_goal_end)) return;
  const int kept = lane_of(lane_edges, l_ref.l);
  if (kept < 0) return;
  for (PredictedObstacle& ob : obstacles) {
    const bool vehicle = ob.kind == ObstacleKind::kVehicle || ob.kind == ObstacleKind::kTruck;
    if (ob.crossing || !vehicle || lane_of(lane_edges, ob.l) != kept) continue;
    const double half = 0.5 * ob.length;
    if (ob.s - half > ego_front && ob.s_at(wait) - half >= l_ref.s_goal) ob.followed = true;
  }
}

}  // namespace apfplan
