#include "core/planner/trajectory.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

TrajectoryPoint Trajectory::at(double t) const {
  if (points.empty()) return {};
  if (t <= points.front().t) return points.front();
  if (t >= points.back().t) return points.back();
  const auto it = std::upper_bound(points.begin(), points.end(), t,
                                   [](double v, const TrajectoryPoint& p) { return v < p.t; });
  const TrajectoryPoint& b = *it;
  const TrajectoryPoint& a = *std::prev(it);
  const double f = (t - a.t) / (b.t - a.t);
  auto mix = [f](double u, double v) { return u + f * (v - u); };
  TrajectoryPoint p;
  p.t = t;
  p.x = mix(a.x, b.x);
  p.y = mix(a.y, b.y);
  p.heading = normalize_angle(a.heading + f * normalize_angle(b.heading - a.heading));
  p.kappa = mix(a.kappa, b.kappa);
  p.v = mix(a.v, b.v);
  p.a = mix(a.a, b.a);
  p.s = mix(a.s, b.s);
  p.s_dot = mix(a.s_dot, b.s_dot);
  p.s_ddot = mix(a.s_ddot, b.s_ddot);
  p.l = mix(a.l, b.l);
  p.dl = mix(a.dl, b.dl);
  p.ddl = mix(a.ddl, b.ddl);
  return p;
}

Trajectory combine_trajectory(const ReferenceLine& line, const LateralPath& path,
                              const SpeedProfile& speed, double t0) {
  Trajectory traj;
  traj.points.reserve(speed.t.size());
  for (std::size_t k = 0; k < speed.t.size(); ++k) {
    FrenetState f;
    f.s = speed.s[k];
    f.s_dot = std::max(speed.v[k], 0.0);
    f.s_ddot = speed.a[k];
    f.l = path.eval(f.s, 0);
    f.dl = path.eval(f.s, 1);
    f.ddl = path.eval(f.s, 2);
    const CartesianState c = frenet_to_cartesian(line.at(f.s), f);
    TrajectoryPoint p;
    p.t = t0 + speed.t[k];
    p.x = c.x;
    p.y = c.y;
    p.heading = c.heading;
    p.kappa = c.kappa;
    p.v = c.v;
    p.a = c.a;
    p.s = f.s;
    p.s_dot = f.s_dot;
    p.s_ddot = f.s_ddot;
    p.l = f.l;
    p.dl = f.dl;
    p.ddl = f.ddl;
    traj.points.push_back(p);
  }
  return traj;
}

}  // namespace apfplan
