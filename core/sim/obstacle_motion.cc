#include "core/sim/obstacle_motion.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

namespace {

// Distance and speed after tau seconds of accelerating at a from v, stopping at v = 0.
void travel(double v, double a, double tau, double& distance, double& speed) {
  if (a < 0.0 && v + a * tau < 0.0) {
    const double t_stop = -v / a;
    distance = v * t_stop + 0.5 * a * t_stop * t_stop;
    speed = 0.0;
    return;
  }
  distance = v * tau + 0.5 * a * tau * tau;
  speed = v + a * tau;
}

struct FrenetPose {
  double s, l, heading;  // heading relative to the road
  double speed, accel;
};

FrenetPose waypoint_pose(const ObstacleSpec& spec, double tau) {
  // The path (0, s, l) -> waypoints, linear in between, standing after the last.
  double t_prev = 0.0, s_prev = spec.s, l_prev = spec.l;
  for (const Waypoint& w : spec.waypoints) {
    if (tau <= w.t) {
      const double f = (tau - t_prev) / (w.t - t_prev);
      const double ds = w.s - s_prev, dl = w.l - l_prev, dt = w.t - t_prev;
      const double moving = std::hypot(ds, dl);
      return {s_prev + f * ds, l_prev + f * dl, moving > 0.0 ? std::atan2(dl, ds) : spec.heading,
              moving / dt, 0.0};
    }
    t_prev = w.t;
    s_prev = w.s;
    l_prev = w.l;
  }
  return {s_prev, l_prev, spec.heading, 0.0, 0.0};
}

// A recorded track at time t: linear in position and speed between states, the heading along
// the shorter turn, the acceleration of the interval; standing (speed 0) at the first state
// before it and at the last after it.
void trajectory_pose(const std::vector<TrajectoryState>& states, double t, ObstacleState& o) {
  const TrajectoryState& first = states.front();
  const TrajectoryState& last = states.back();
  if (t <= first.t || t >= last.t) {
    const TrajectoryState& p = t <= first.t ? first : last;
    const bool on_time = states.size() == 1 || t == p.t;
    o.x = p.x;
    o.y = p.y;
    o.heading = normalize_angle(p.heading);
    o.speed = on_time ? p.speed : 0.0;
    o.accel = 0.0;
    return;
  }
  const auto it = std::upper_bound(states.begin(), states.end(), t,
                                   [](double value, const TrajectoryState& p) { return value < p.t; });
  const TrajectoryState& b = *it;
  const TrajectoryState& a = *std::prev(it);
  const double f = (t - a.t) / (b.t - a.t);
  o.x = a.x + f * (b.x - a.x);
  o.y = a.y + f * (b.y - a.y);
  o.heading = normalize_angle(a.heading + f * normalize_angle(b.heading - a.heading));
  o.speed = a.speed + f * (b.speed - a.speed);
  o.accel = (b.speed - a.speed) / (b.t - a.t);
}

}  // namespace

ObstacleState obstacle_state_at(const ObstacleSpec& spec, const ReferenceLine& line, double t) {
  ObstacleState o;
  o.id = spec.id;
  o.kind = spec.kind;
  o.length = spec.length;
  o.width = spec.width;
  o.mass = spec.mass;
  const double tau = std::max(0.0, t - spec.start_time);
  const bool started = t >= spec.start_time;
  switch (spec.motion) {
    case MotionKind::kStatic: {
      double x = 0, y = 0;
      frenet_to_xy(line, spec.s, spec.l, x, y);
      o.x = x;
      o.y = y;
      o.heading = normalize_angle(line.at(spec.s).heading + spec.heading);
      break;
    }
    case MotionKind::kLaneFollow: {
      double distance = 0.0, speed = 0.0;
      travel(spec.speed, spec.accel, tau, distance, speed);
      const double s = spec.s + distance;
      frenet_to_xy(line, s, spec.l, o.x, o.y);
      o.heading = normalize_angle(line.at(s).heading + spec.heading);
      o.speed = started ? speed : 0.0;
      o.accel = started && speed > 0.0 ? spec.accel : 0.0;
      break;
    }
    case MotionKind::kConstantVelocity: {
      double x0 = 0, y0 = 0;
      frenet_to_xy(line, spec.s, spec.l, x0, y0);
      const double heading = normalize_angle(line.at(spec.s).heading + spec.heading);
      double distance = 0.0, speed = 0.0;
      travel(spec.speed, spec.accel, tau, distance, speed);
      o.x = x0 + distance * std::cos(heading);
      o.y = y0 + distance * std::sin(heading);
      o.heading = heading;
      o.speed = started ? speed : 0.0;
      o.accel = started && speed > 0.0 ? spec.accel : 0.0;
      break;
    }
    case MotionKind::kWaypoints: {
      const FrenetPose pose = started ? waypoint_pose(spec, tau)
                                      : FrenetPose{spec.s, spec.l, spec.heading, 0.0, 0.0};
      frenet_to_xy(line, pose.s, pose.l, o.x, o.y);
      o.heading = normalize_angle(line.at(pose.s).heading + pose.heading);
      o.speed = pose.speed;
      o.accel = 0.0;
      break;
    }
    case MotionKind::kTrajectory:
      trajectory_pose(spec.trajectory, t, o);
      break;
  }
  return o;
}

void obstacle_frenet_at(const ObstacleSpec& spec, const ReferenceLine& line, double t, double& s,
                        double& l) {
  const ObstacleState o = obstacle_state_at(spec, line, t);
  xy_to_frenet(line, o.x, o.y, s, l);
}

}  // namespace apfplan
