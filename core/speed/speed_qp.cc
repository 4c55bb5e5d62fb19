#include "core/speed/speed_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace apfplan {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A stretch of constant jerk.
struct JerkSegment {
  double duration = 0.0;  // [s]
  double jerk = 0.0;      // [m/s^3]
};

// The jerk-limited stop from (v0 >= 0, a0): a trapezoid of a (ramp to a_min, hold, ramp back to
// 0 so that v and a reach 0 together), a triangle when v0 is too small to reach a_min, and a
// single ramp with the jerk a0^2 / (2 v0) when the start brakes so hard that even ramping back
// at jerk_max would pass v = 0.
std::vector<JerkSegment> stop_segments(double v0, double a0, double a_min, double jerk_max) {
  if (!(v0 > 0.0)) return {};
  const double j = jerk_max;
  if (a0 < 0.0 && a0 * a0 >= 2.0 * j * v0) {
    const double j_stop = a0 * a0 / (2.0 * v0);
    return {{-a0 / j_stop, j_stop}};
  }
  const double d1 = std::abs(a_min - a0) / j;
  const double dv1 = 0.5 * (a0 + a_min) * d1;
  const double d3 = -a_min / j;
  const double dv3 = 0.5 * a_min * d3;
  const double hold = (v0 + dv1 + dv3) / -a_min;
  if (hold >= 0.0) return {{d1, a_min < a0 ? -j : j}, {hold, 0.0}, {d3, j}};
  // Here a0 >= a_min (below it, hold < 0 is the hard-braking case above).
  const double a_peak = -std::sqrt(0.5 * (a0 * a0 + 2.0 * j * v0));
  return {{(a0 - a_peak) / j, -j}, {-a_peak / j, j}};
}

// The speed limit at time t and station s: v_max and the curvature limit (SpeedLimits), and
// the Eq. 4 caps of the ST graph.
double speed_limit(const SpeedLimits& limits, const StGraph& graph, double t, double s) {
  return std::min(limits.limit_at(s), graph.speed_cap_at(t, s));
}

}  // namespace

SpeedProfile stop_profile(const SpeedStart& start, double a_min, double jerk_max, double horizon,
                          double dt) {
  SpeedProfile p;
  const double s0 = std::isfinite(start.s) ? start.s : 0.0;
  const double v0 = std::isfinite(start.v) ? std::max(start.v, 0.0) : 0.0;
  const double a0 = std::isfinite(start.a) ? start.a : 0.0;
  p.t.push_back(0.0);
  p.s.push_back(s0);
  p.v.push_back(v0);
  p.a.push_back(a0);
  if (!(dt > 0.0) || !(horizon > 0.0) || !std::isfinite(horizon)) return p;
  const double brake = std::isfinite(a_min) && a_min < 0.0 ? a_min : -1e-3;
  const double jerk = std::isfinite(jerk_max) && jerk_max > 0.0 ? jerk_max : 1e-3;
  const std::vector<JerkSegment> segments = stop_segments(v0, a0, brake, jerk);

  const int steps = static_cast<int>(std::lround(horizon / dt));
  std::size_t seg = 0;
  double seg_t = 0.0, ss = s0, sv = v0, sa = a0;  // the state at the start of segment seg
  for (int k = 1; k <= steps; ++k) {
    const double t = dt * k;
    while (seg < segments.size() && t >= seg_t + segments[seg].duration) {
      const double d = segments[seg].duration, jj = segments[seg].jerk;
      ss += sv * d + sa * d * d / 2.0 + jj * d * d * d / 6.0;
      sv += sa * d + jj * d * d / 2.0;
      sa += jj * d;
      seg_t += d;
      ++seg;
    }
    double s = ss, v = 0.0, a = 0.0;
    if (seg < segments.size()) {
      const double tau = t - seg_t, jj = segments[seg].jerk;
      s = ss + sv * tau + sa * tau * tau / 2.0 + jj * tau * tau * tau / 6.0;
      v = sv + sa * tau + jj * tau * tau / 2.0;
      a = sa + jj * tau;
    }
    p.t.push_back(t);
    p.s.push_back(std::max(s, p.s.back()));
    p.v.push_back(std::max(v, 0.0));
    p.a.push_back(a);
  }
  return p;
}

PiecewiseJerkSpec SpeedQp::make_spec(const DpSpeedResult& dp, const StGraph& graph,
                                     const SpeedStart& start, const SpeedLimits& limits,
                                     RelaxedBounds* relaxed) const {
  SpeedProfile stop;
  return spec_and_stop(dp, graph, start, limits, relaxed, stop);
}

namespace {

// The DP's side of each region at each step: below it (an upper bound) where the DP's s is
// at or below the region, above it (a lower bound) where the DP's s is at or above it. The
// DP keeps outside every region at every graph step, so this is its decision wherever the
// region is one piece in time, and stays right where a region comes and goes (a car the
// path passes beside, then meets again). Where the DP's own s is inside (a start inside a
// region, the DP's stop extension) the bound on the decision's side is moved to that s: a
// relaxation. Every upper bound is then kept at or above the hardest stop. Returns which
// bounds were relaxed.
RelaxedBounds bound_by_regions(const DpSpeedResult& dp, const StGraph& graph, double dt,
                               const SpeedProfile& stop, double v_margin, PiecewiseJerkSpec& spec) {
  const auto count = static_cast<std::size_t>(spec.n);
  constexpr double kRelaxEps = 1e-6;  // [m] below this a moved bound is rounding, not relaxing
  RelaxedBounds moved;
  // yield_bound[i]: the lowest upper region bound at step i before relaxation.
  std::vector<double> yield_bound(count, kInfinity);
  for (std::size_t b = 0; b < graph.boundaries.size(); ++b) {
    const StBoundary& boundary = graph.boundaries[b];
    const StDecision decision = b < dp.decisions.size() ? dp.decisions[b] : StDecision::kYield;
    for (std::size_t i = 0; i < count; ++i) {
      const auto iv = boundary.interval_at(dt * static_cast<double>(i));
      if (!iv) continue;
      const double ref = spec.x_ref[i];
      const bool below = ref <= iv->lo + kRelaxEps, above = ref >= iv->hi - kRelaxEps;
      // i = 0 is the fixed start: a start inside a region is where it is, not a relaxation.
      if (below || (!above && decision == StDecision::kYield)) {
        yield_bound[i] = std::min(yield_bound[i], iv->lo);
        if (i > 0 && !below) moved.yield = true;
        // A leader's time gap (StBoundary::s_follow), which the DP keeps to as well.
        const double hi = i < boundary.s_follow.size() && boundary.occupied[i]
                              ? std::min(iv->lo, boundary.s_follow[i])
                              : iv->lo;
        spec.x_upper[i] = std::min(spec.x_upper[i], std::max(hi, ref));
      } else {
        if (i > 0 && !above) moved.overtake = true;
        spec.x_lower[i] = std::max(spec.x_lower[i], std::min(iv->hi, ref));
      }
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    const double t = dt * static_cast<double>(i);
    // The margin is the sampling slack above; only the stop itself beyond a bound relaxes it.
    if (i > 0 && stop.s[i] > yield_bound[i] + kRelaxEps) moved.yield = true;
    spec.x_upper[i] = std::max(spec.x_upper[i], stop.s[i] + v_margin * (t + dt));
    spec.x_lower[i] = std::min(spec.x_lower[i], spec.x_upper[i]);
  }
  return moved;
}

}  // namespace

PiecewiseJerkSpec SpeedQp::spec_and_stop(const DpSpeedResult& dp, const StGraph& graph,
                                         const SpeedStart& start, const SpeedLimits& limits,
                                         RelaxedBounds* relaxed, SpeedProfile& stop) const {
  PiecewiseJerkSpec spec;
  const double dt = st_.dt;
  const int n = std::max(2, static_cast<int>(std::lround(st_.horizon / dt)) + 1);
  const auto count = static_cast<std::size_t>(n);
  const double s0 = std::isfinite(start.s) ? start.s : 0.0;
  const double v0 = std::isfinite(start.v) ? std::max(start.v, 0.0) : 0.0;
  const double a0 = std::isfinite(start.a) ? start.a : 0.0;
  spec.n = n;
  spec.delta = dt;
  spec.init = {s0, v0, a0};
  spec.w_dx = 0.0;
  spec.w_ddx = qp_.w16;
  spec.w_dddx = qp_.w17;

  // The hardest admissible stop: every upper bound is kept at or above it, so that braking
  // always stays possible (it also covers a start outside the v and a limits).
  stop = stop_profile({s0, v0, a0}, limits.a_min, limits.jerk_max, dt * (n - 1), dt);
  // Sampling a continuous stop whose phases switch between samples differs from the QP's
  // piecewise-constant jerk by O(jerk dt^2) in v; these margins absorb it.
  const double v_margin = limits.jerk_max * dt * dt;

  spec.x_ref.resize(count);
  spec.w_x_ref.assign(count, qp_.w15);
  spec.x_lower.assign(count, s0);
  spec.x_upper.assign(count, std::max(graph.s_end, s0));
  spec.dx_lower.assign(count, 0.0);
  spec.dx_upper.resize(count);
  spec.ddx_lower.resize(count);
  spec.ddx_upper.resize(count);
  double jerk_needed = limits.jerk_max;
  for (std::size_t i = 0; i < count; ++i) {
    const double t = dt * static_cast<double>(i);
    spec.x_ref[i] = dp.profile.empty() ? stop.s[i] : dp.profile.eval(t);
    spec.dx_upper[i] =
        std::max(speed_limit(limits, graph, t, spec.x_ref[i]), stop.v[i] + v_margin);
    spec.ddx_lower[i] = std::min(limits.a_min, stop.a[i]);
    spec.ddx_upper[i] = std::max(limits.a_max, stop.a[i]);
    if (i > 0) jerk_needed = std::max(jerk_needed, std::abs(stop.a[i] - stop.a[i - 1]) / dt);
  }
  spec.dddx_max = jerk_needed;

  const RelaxedBounds moved = bound_by_regions(dp, graph, dt, stop, v_margin, spec);
  if (relaxed) *relaxed = moved;
  return spec;
}

SpeedQpResult SpeedQp::solve(QpSolver& solver, const DpSpeedResult& dp, const StGraph& graph,
                             const SpeedStart& start, const SpeedLimits& limits,
                             const QpWarmStart* warm_start) const {
  SpeedQpResult result;
  RelaxedBounds relaxed;
  SpeedProfile stop;
  PiecewiseJerkSpec spec = spec_and_stop(dp, graph, start, limits, &relaxed, stop);
  result.yield_bounds_relaxed = relaxed.yield;
  result.overtake_bounds_relaxed = relaxed.overtake;
  const QpProblem problem = build_piecewise_jerk_qp(spec);
  if (problem.num_variables() == 0) {
    result.status = QpStatus::kInvalidInput;
    return result;
  }
  // A profile the bounds rule out is infeasible: said at once, not after the solver's
  // iterations and its elastic LP (3 ms a cycle in dense traffic).
  if (!piecewise_jerk_reachable(spec)) {
    result.status = QpStatus::kInfeasible;
    return result;
  }
  QpSolution solution = solver.solve(problem, warm_start);
  result.status = solution.status;
  result.iterations = solution.iterations;
  if (solution.status != QpStatus::kOptimal) return result;
  PiecewiseJerkSolution sol = unpack_piecewise_jerk(spec, solution.x);
  if (sol.x.size() != static_cast<std::size_t>(spec.n)) {
    result.status = QpStatus::kNumericalError;
    return result;
  }
  // The speed limits (curvature, Eq. 4 caps) bound v at the DP's s; where the QP's own s
  // differs (the QP smooths the DP's steps: it lags as the DP leaves a cap's zone, or runs
  // ahead into a curve) the limit there is lower: the bound takes it (never below the hardest
  // stop, as in make_spec) and the QP is solved once more.
  const double dt = spec.delta;
  const double v_margin = limits.jerk_max * dt * dt;
  const auto limit_at = [&](std::size_t i, double s) {
    return speed_limit(limits, graph, dt * static_cast<double>(i), s);
  };
  bool tightened = false;
  for (std::size_t i = 1; i < sol.x.size() && i < stop.v.size(); ++i) {
    const double bound = std::max(limit_at(i, sol.x[i]), stop.v[i] + v_margin);
    if (sol.dx[i] > bound + 1e-6 && bound < spec.dx_upper[i]) {
      spec.dx_upper[i] = bound;
      tightened = true;
    }
  }
  if (tightened) {
    if (!piecewise_jerk_reachable(spec)) {
      result.status = QpStatus::kInfeasible;
      return result;
    }
    const QpWarmStart first{solution.x, solution.y_eq, solution.y_in, solution.z_box};
    solution = solver.solve(build_piecewise_jerk_qp(spec), &first);
    result.status = solution.status;
    result.iterations += solution.iterations;
    if (solution.status != QpStatus::kOptimal) return result;
    sol = unpack_piecewise_jerk(spec, solution.x);
    if (sol.x.size() != static_cast<std::size_t>(spec.n)) {
      result.status = QpStatus::kNumericalError;
      return result;
    }
  }
  for (std::size_t i = 1; i < sol.x.size(); ++i) {
    result.speed_limit_excess =
        std::max(result.speed_limit_excess, sol.dx[i] - limit_at(i, sol.x[i]));
  }
  result.warm_start = {solution.x, solution.y_eq, solution.y_in, solution.z_box};
  // The solver's tolerance may leave v a hair below 0, and at a stop the cubic between two
  // points may step back by dt^2 |a| / 6 while v >= 0 at both: s is kept non-decreasing.
  SpeedProfile& p = result.profile;
  for (std::size_t i = 0; i < sol.x.size(); ++i) {
    p.t.push_back(spec.delta * static_cast<double>(i));
    p.s.push_back(i == 0 ? sol.x[i] : std::max(sol.x[i], p.s.back()));
    p.v.push_back(std::max(sol.dx[i], 0.0));
    p.a.push_back(sol.ddx[i]);
  }
  return result;
}

}  // namespace apfplan
