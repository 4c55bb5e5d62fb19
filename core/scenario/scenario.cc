#include "core/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

double RoadSpec::l_lb() const {
  if (lane_edges.empty()) return -lane_width * (0.5 + lanes_right);
  double lo = lane_edges.front().l.front();
  for (const LaneEdgeSample& e : lane_edges) lo = std::min(lo, e.l.front());
  return lo;
}

double RoadSpec::l_ub() const {
  if (lane_edges.empty()) return lane_width * (0.5 + lanes_left);
  double hi = lane_edges.front().l.back();
  for (const LaneEdgeSample& e : lane_edges) hi = std::max(hi, e.l.back());
  return hi;
}

bool RoadSpec::inside_one_lane(double s, double lo, double hi) const {
  constexpr double kRoundOff = 1e-9;  // [m]
  const std::vector<double> edges = edges_at(s);
  if (lo < edges.front() - kRoundOff || hi > edges.back() + kRoundOff) return false;
  auto lane_of = [&](double l) {
    const auto it = std::upper_bound(edges.begin() + 1, edges.end() - 1, l);
    return it - edges.begin();
  };
  return lane_of(lo + kRoundOff) == lane_of(hi - kRoundOff);
}

std::vector<double> RoadSpec::edges_at(double s) const {
  if (lane_edges.empty()) {
    std::vector<double> edges = {l_lb()};
    for (const double l : lane_lines()) edges.push_back(l);
    edges.push_back(l_ub());
    return edges;
  }
  auto it = std::upper_bound(lane_edges.begin(), lane_edges.end(), s,
                             [](double value, const LaneEdgeSample& e) { return value < e.s; });
  if (it == lane_edges.begin()) return lane_edges.front().l;
  if (it == lane_edges.end()) return lane_edges.back().l;
  const LaneEdgeSample& a = *std::prev(it);
  const LaneEdgeSample& b = *it;
  const double f = (s - a.s) / (b.s - a.s);
  std::vector<double> edges(a.l.size());
  for (std::size_t i = 0; i < edges.size(); ++i) edges[i] = a.l[i] + f * (b.l[i] - a.l[i]);
  return edges;
}

std::vector<double> RoadSpec::edges_over(double s0, double s1) const {
  if (lane_edges.empty()) return edges_at(s0);
  constexpr double kMinLane = 0.5;  // [m]
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(s1 - s0, 0.0))));
  std::vector<double> out = edges_at(s0);
  std::vector<double> sum = out;
  for (int k = 1; k <= n; ++k) {
    const std::vector<double> e = edges_at(s0 + (s1 - s0) * k / n);
    out.front() = std::max(out.front(), e.front());
    out.back() = std::min(out.back(), e.back());
    for (std::size_t i = 0; i < e.size(); ++i) sum[i] += e[i];
  }
  for (std::size_t i = 1; i + 1 < out.size(); ++i) out[i] = sum[i] / (n + 1);
  // Keep every lane at least kMinLane wide: the road edges give way to the lines.
  if (out.size() >= 3) {
    out.front() = std::min(out.front(), out[1] - kMinLane);
    out.back() = std::max(out.back(), out[out.size() - 2] + kMinLane);
  } else if (out.back() - out.front() < kMinLane) {
    const double mid = 0.5 * (out.front() + out.back());
    out = {mid - 0.5 * kMinLane, mid + 0.5 * kMinLane};
  }
  return out;
}

bool ObstacleSpec::exists_at(double t) const {
  // Simulation steps are k dt, recorded states step dt: a tolerance far below any step.
  constexpr double kTimeTolerance = 1e-6;  // [s]
  if (motion != MotionKind::kTrajectory || trajectory.empty()) return true;
  return t >= trajectory.front().t - kTimeTolerance && t <= trajectory.back().t + kTimeTolerance;
}

bool GoalArea::contains(double x, double y) const {
  if (polygon.empty()) return std::hypot(x - cx, y - cy) <= radius;
  // Even-odd rule; a point on an edge counts as inside (CommonRoad's shapes are closed).
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const auto& a = polygon[i];
    const auto& b = polygon[j];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    // A repeated point (CommonRoad closes a polygon by repeating its first point) is no edge:
    // as one, every point would lie "on" it.
    if (ex == 0.0 && ey == 0.0) continue;
    const double cross = ex * (y - a[1]) - ey * (x - a[0]);
    const double dot = (x - a[0]) * ex + (y - a[1]) * ey;
    if (std::abs(cross) <= 1e-9 * std::hypot(ex, ey) && dot >= 0.0 && dot <= ex * ex + ey * ey) {
      return true;
    }
    if ((a[1] > y) != (b[1] > y) && x < a[0] + ex * (y - a[1]) / ey) inside = !inside;
  }
  return inside;
}

std::vector<double> RoadSpec::planning_edges(double s0, double s1, double min_lane, bool use_oncoming) const {
  if (lane_edges.empty() && (use_oncoming || (oncoming_left == 0 && oncoming_right == 0))) return edges_over(s0, s1);
  // The lanes kept: [first, last] of the lanes right to left (the reference lane is lanes_right).
  int first = use_oncoming ? 0 : oncoming_right;
  int last = lanes_right + lanes_left - (use_oncoming ? 0 : oncoming_left);
  if (!lane_edges.empty()) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(s1 - s0, 0.0))));
    std::vector<double> narrowest(static_cast<std::size_t>(lanes_left + lanes_right + 1),
                                  std::numeric_limits<double>::infinity());
    for (int k = 0; k <= n; ++k) {
      const std::vector<double> e = edges_at(s0 + (s1 - s0) * k / n);
      for (std::size_t i = 0; i + 1 < e.size(); ++i) narrowest[i] = std::min(narrowest[i], e[i + 1] - e[i]);
    }
    while (first < lanes_right && narrowest[static_cast<std::size_t>(first)] < min_lane) ++first;
    while (last > lanes_right && narrowest[static_cast<std::size_t>(last)] < min_lane) --last;
  }
  const std::vector<double> all = edges_over(s0, s1);
  std::vector<double> kept(all.begin() + first, all.begin() + last + 2);
  if (first > 0 || last < lanes_right + lanes_left) {
    // The new outer edges at their narrowest over the horizon, as edges_over's road edges.
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(s1 - s0, 0.0))));
    for (int k = 0; k <= n; ++k) {
      const std::vector<double> e = edges_at(s0 + (s1 - s0) * k / n);
      kept.front() = std::max(kept.front(), e[static_cast<std::size_t>(first)]);
      kept.back() = std::min(kept.back(), e[static_cast<std::size_t>(last + 1)]);
    }
  }
  return kept;
}

double RoadSpec::speed_limit_at(double s, double fallback) const {
  if (speed_limits.empty()) return fallback;
  double v = speed_limits.front().v;
  for (const SpeedLimitSample& sample : speed_limits) {
    if (sample.s > s) break;
    v = sample.v;
  }
  return v;
}

double RoadSpec::speed_limit_max(double fallback) const {
  if (speed_limits.empty()) return fallback;
  double v = 0.0;
  for (const SpeedLimitSample& sample : speed_limits) v = std::max(v, sample.v);
  return v;
}

std::vector<double> RoadSpec::lane_lines() const {
  if (!lane_edges.empty()) {
    const std::vector<double>& e = lane_edges.front().l;
    return std::vector<double>(e.begin() + 1, e.end() - 1);
  }
  std::vector<double> lines;
  for (int k = lanes_right - 1; k >= 0; --k) lines.push_back(-lane_width * (0.5 + k));
  for (int k = 0; k < lanes_left; ++k) lines.push_back(lane_width * (0.5 + k));
  return lines;
}

bool is_vulnerable(ObstacleKind kind) {
  return kind == ObstacleKind::kPedestrian || kind == ObstacleKind::kBicycle;
}

std::string_view to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kVehicle:
      return "vehicle";
    case ObstacleKind::kTruck:
      return "truck";
    case ObstacleKind::kBicycle:
      return "bicycle";
    case ObstacleKind::kPedestrian:
      return "pedestrian";
    case ObstacleKind::kBarrier:
      return "barrier";
  }
  return "unknown";
}

std::string_view to_string(MotionKind motion) {
  switch (motion) {
    case MotionKind::kStatic:
      return "static";
    case MotionKind::kLaneFollow:
      return "lane_follow";
    case MotionKind::kConstantVelocity:
      return "constant_velocity";
    case MotionKind::kWaypoints:
      return "waypoints";
    case MotionKind::kTrajectory:
      return "trajectory";
  }
  return "unknown";
}

}  // namespace apfplan
