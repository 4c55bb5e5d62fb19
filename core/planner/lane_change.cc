#include "core/planner/lane_change.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

double required_gap(double v_follower, double v_leader, const GapSpec& spec) {
  const double vf = std::max(v_follower, 0.0), vl = std::max(v_leader, 0.0);
  return spec.gap_min + vf * spec.time_gap + std::max(0.0, vf * vf - vl * vl) / (2.0 * spec.decel);
}

GapCheck check_gap(const std::vector<PredictedObstacle>& obstacles, double s, double v,
                   double lane_lo, double lane_hi, const GapSpec& spec) {
  GapCheck out;
  out.ahead = out.behind = std::numeric_limits<double>::infinity();
  const double centre = 0.5 * (lane_lo + lane_hi);
  const auto refuse = [&out](const PredictedObstacle& o) {
    if (out.accepted) out.blocker = o.id;
    out.accepted = false;
  };
  for (const PredictedObstacle& o : obstacles) {
    if (is_vulnerable(o.kind)) continue;
    double half_s = 0.0, half_l = 0.0;
    box_half_extents(o.sl_box(0.0, 0.0), half_s, half_l);
    const double overlap = std::min(o.l + half_l, lane_hi) - std::max(o.l - half_l, lane_lo);
    const double gap_s = std::abs(o.s - s) - half_s - 0.5 * spec.ego_length;
    if (overlap > kLaneOverlap) {
      if (gap_s <= 0.0) {
        refuse(o);
      } else if (o.s > s) {
        out.ahead = std::min(out.ahead, gap_s);
        if (gap_s < required_gap(v, o.s_dot, spec)) refuse(o);
      } else {
        out.behind = std::min(out.behind, gap_s);
        if (gap_s < required_gap(o.s_dot, v, spec)) refuse(o);
      }
    } else if (gap_s <= 0.0) {
      const double gap_l = std::abs(o.l - centre) - half_l - 0.5 * spec.ego_width;
      if (gap_l < spec.lateral_min) refuse(o);
    }
  }
  return out;
}

int lane_of(const std::vector<double>& edges, double l) {
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    if (l >= edges[k] && l <= edges[k + 1]) return static_cast<int>(k);
  }
  return -1;
}

LaneDecision LaneKeeper::update(const std::vector<double>& edges, double s, double l, double v,
                                const std::vector<double>& goal_l,
                                const std::vector<PredictedObstacle>& obstacles,
                                const GapSpec& spec) {
  LaneDecision out;
  const int reference = lane_of(edges, 0.0);
  int kept = kept_ ? lane_of(edges, *kept_) : reference;
  if (kept < 0) kept = reference;
  const auto centre = [&edges](int k) {
    return 0.5 * (edges[static_cast<std::size_t>(k)] + edges[static_cast<std::size_t>(k) + 1]);
  };
  const auto accepted = [&](int k, double scale) {
    GapSpec relaxed = spec;
    relaxed.time_gap *= scale;
    relaxed.gap_min *= scale;
    return check_gap(obstacles, s, v, edges[static_cast<std::size_t>(k)],
                     edges[static_cast<std::size_t>(k) + 1], relaxed).accepted;
  };
  if (from_ && kept >= 0) {
    const int from = lane_of(edges, *from_);
    const int ego = lane_of(edges, l);
    const auto k = static_cast<std::size_t>(kept);
    const double half = 0.5 * spec.ego_width;
    if (from < 0 || (l - half >= edges[k] && l + half <= edges[k + 1])) {
      from_.reset();  // done: the ego's footprint is inside the new lane
    } else if (ego == from && !accepted(kept, 0.5)) {
      kept_ = from_;  // aborted: back to the lane it left
      kept = from;
      from_.reset();
      out.aborted = true;
    }
  }
  if (!from_ && kept >= 0 && !out.aborted) {
    // The goal lane nearest to the kept one, unless the kept one is a goal lane.
    int target = -1;
    for (const double g : goal_l) {
      const int k = lane_of(edges, g);
      if (k < 0) continue;
      if (k == kept) {
        target = -1;
        break;
      }
      if (target < 0 || std::abs(k - kept) < std::abs(target - kept)) target = k;
    }
    if (target >= 0) {
      const int next = kept + (target > kept ? 1 : -1);
      if (accepted(next, 1.0)) {
        from_ = centre(kept);
        started_s_ = s;
        kept_ = centre(next);
        kept = next;
        out.started = true;
      }
    }
  }
  out.changing = from_.has_value();
  if (from_) {
    out.leaving_l = *from_;
    out.started_s = started_s_;
  }
  if (kept >= 0 && kept != reference) out.l_ref = centre(kept);
  return out;
}

}  // namespace apfplan
