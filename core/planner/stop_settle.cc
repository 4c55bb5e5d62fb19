#include "core/planner/stop_settle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planner/lane_change.h"

namespace apfplan {

std::optional<double> rest_station(const SpeedProfile& profile) {
  if (profile.empty() || !(profile.v.back() < kStopSettleSpeed)) return std::nullopt;
  std::size_t k = profile.v.size() - 1;
  while (k > 0 && profile.v[k - 1] < kStopSettleSpeed) --k;
  return profile.s[k];
}

namespace {

// The footprint's half extent across the road at station s of path.
double half_extent(const LateralPath& path, double s, double ego_length, double ego_width) {
  const double heading = std::atan(path.eval(s, 1));
  return 0.5 * ego_width * std::cos(heading) + 0.5 * ego_length * std::abs(std::sin(heading));
}

}  // namespace

bool footprint_across_line(const LateralPath& path, double s, const std::vector<double>& lane_edges,
                           double ego_length, double ego_width, double spare) {
  const double l = path.eval(s), half = half_extent(path, s, ego_length, ego_width);
  for (std::size_t k = 1; k + 1 < lane_edges.size(); ++k) {
    if (l - half < lane_edges[k] - spare && l + half > lane_edges[k] + spare) return true;
  }
  return false;
}

namespace {
constexpr double kLineSpare = 0.01;  // [m] a footprint within 1 cm of a line does not cross it
}  // namespace

bool rests_across_line(const SpeedProfile& profile, const LateralPath& path,
                       const std::vector<double>& lane_edges, double ego_length, double ego_width) {
  const std::optional<double> rest = rest_station(profile);
  return rest && !path.empty() &&
         footprint_across_line(path, *rest, lane_edges, ego_length, ego_width, kLineSpare);
}

bool stands_across_line(const LateralPath& path, double s, double v,
                        const std::vector<double>& lane_edges, double ego_length,
                        double ego_width) {
  return v < kStopSettleSpeed && !path.empty() &&
         footprint_across_line(path, s, lane_edges, ego_length, ego_width, kLineSpare);
}

std::optional<CorridorSpec::GoalGate> stop_gate(const StopSettleInput& in) {
  if (in.profile == nullptr || in.path == nullptr || in.path->empty()) return std::nullopt;
  const std::optional<double> rest = rest_station(*in.profile);
  if (!rest || !footprint_across_line(*in.path, *rest, in.lane_edges, in.ego_length, in.ego_width,
                                      kLineSpare)) {
    return std::nullopt;
  }
  const int lane = lane_of(in.lane_edges, in.path->eval(*rest));
  if (lane < 0) return std::nullopt;
  const auto k = static_cast<std::size_t>(lane);
  CorridorSpec::GoalGate gate;
  gate.l_lo = in.lane_edges[k];
  gate.l_hi = in.lane_edges[k + 1];
  gate.room_lo = gate.l_lo + 0.5 * in.ego_width + kStopSettleSpare;
  gate.room_hi = gate.l_hi - 0.5 * in.ego_width - kStopSettleSpare;
  if (!(gate.room_lo <= gate.room_hi)) return std::nullopt;
  gate.s_lo = *rest - 0.5 * in.ego_length;
  gate.s_hi = std::numeric_limits<double>::infinity();
  const double reach = gate.s_lo - in.s;
  const double d = std::max({gate.room_lo - in.l, in.l - gate.room_hi, 0.0});
  const double unbounded = std::numeric_limits<double>::infinity();  // no l'' bound
  if (!(reach > 0.0) || lateral_move_distance(d, unbounded, in.dddl_max) > reach) {
    return std::nullopt;
  }
  gate.taper = reach;
  return gate;
}

}  // namespace apfplan
