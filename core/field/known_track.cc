#include "core/field/known_track.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/frenet.h"

namespace apfplan {

FrenetTrack::FrenetTrack(const std::vector<TrajectoryState>& states, const ReferenceLine& line) {
  t_.reserve(states.size());
  poses_.reserve(states.size());
  double previous_heading = 0.0;
  for (const TrajectoryState& state : states) {
    TrackPose p;
    xy_to_frenet(line, state.x, state.y, p.s, p.l);
    const RefPoint r = line.at(p.s);
    const double dtheta = normalize_angle(state.heading - r.heading);
    // Unwrapped along the track, so that interpolation takes the shorter turn.
    p.heading = poses_.empty() ? dtheta
                               : previous_heading + normalize_angle(dtheta - previous_heading);
    previous_heading = p.heading;
    // As predict_obstacles converts a current state's speed (core/field/prediction.cc).
    p.s_dot = state.speed * std::cos(dtheta) / std::max(1.0 - r.kappa * p.l, 1e-3);
    p.l_dot = state.speed * std::sin(dtheta);
    t_.push_back(state.t);
    poses_.push_back(p);
  }
  if (t_.size() >= 2) {
    const double step = (t_.back() - t_.front()) / static_cast<double>(t_.size() - 1);
    bool uniform = step > 0.0;
    for (std::size_t k = 1; k < t_.size() && uniform; ++k) {
      uniform = std::abs(t_[k] - t_.front() - step * static_cast<double>(k)) <= 1e-9;
    }
    dt_ = uniform ? step : 0.0;
  }
}

TrackPose FrenetTrack::at(double t) const {
  if (t <= t_.front()) return poses_.front();
  if (t >= t_.back()) {
    TrackPose p = poses_.back();
    const double tau = t - t_.back();
    p.s += p.s_dot * tau;
    p.l += p.l_dot * tau;
    return p;
  }
  std::size_t k = 0;
  double f = 0.0;
  locate(t, k, f);
  const TrackPose& a = poses_[k];
  const TrackPose& b = poses_[k + 1];
  auto mix = [f](double x, double y) { return x + f * (y - x); };
  return {mix(a.s, b.s), mix(a.l, b.l), mix(a.heading, b.heading), mix(a.s_dot, b.s_dot),
          mix(a.l_dot, b.l_dot)};
}

void FrenetTrack::locate(double t, std::size_t& k, double& f) const {
  if (dt_ > 0.0) {
    k = std::min(static_cast<std::size_t>((t - t_.front()) / dt_), t_.size() - 2);
  } else {
    k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  }
  f = std::clamp((t - t_[k]) / (t_[k + 1] - t_[k]), 0.0, 1.0);
}

double FrenetTrack::component(double t, double TrackPose::*value, double TrackPose::*rate) const {
  if (t <= t_.front()) return poses_.front().*value;
  if (t >= t_.back()) return poses_.back().*value + poses_.back().*rate * (t - t_.back());
  std::size_t k = 0;
  double f = 0.0;
  locate(t, k, f);
  return poses_[k].*value + f * (poses_[k + 1].*value - poses_[k].*value);
}

double FrenetTrack::s_at(double t) const { return component(t, &TrackPose::s, &TrackPose::s_dot); }
double FrenetTrack::l_at(double t) const { return component(t, &TrackPose::l, &TrackPose::l_dot); }

void FrenetTrack::s_range(double t_from, double t_to, double& lo, double& hi) const {
  lo = std::min(s_at(t_from), s_at(t_to));
  hi = std::max(s_at(t_from), s_at(t_to));
  const auto first = std::upper_bound(t_.begin(), t_.end(), t_from);
  for (auto it = first; it != t_.end() && *it < t_to; ++it) {
    const double s = poses_[static_cast<std::size_t>(it - t_.begin())].s;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

}  // namespace apfplan
