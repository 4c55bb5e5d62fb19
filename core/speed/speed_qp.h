#pragma once

#include "core/solver/piecewise_jerk.h"
#include "core/solver/qp_solver.h"
#include "core/speed/dp_speed.h"

namespace apfplan {

enum class SpeedSource { kQp, kDp, kStop };

struct SpeedQpResult {
  QpStatus status = QpStatus::kNotRun;
  SpeedProfile profile;  ///< t every st.dt from 0 to st.horizon (empty unless kOptimal)
  int iterations = 0;
  /// The solver's raw solution and multipliers (variables as build_piecewise_jerk_qp orders
  /// them): the next cycle's warm start; unpack_piecewise_jerk(spec, warm_start.x) gives the
  /// unclipped s, v, a. Empty unless kOptimal.
  QpWarmStart warm_start;
  /// A yield bound (below a yielded region) was moved up, at some t > 0, because the hardest
  /// comfortable stop (stop_profile with a_min and jerk_max) or the DP's own s lies above it:
  /// the profile may enter that region. Set whether or not the solve succeeded.
  bool yield_bounds_relaxed = false;
  /// Likewise for the lower bound above an overtaken region (moved down to the DP's s).
  bool overtake_bounds_relaxed = false;
  /// The most the profile's v exceeds the speed limit at its own s (SpeedLimits::limit_at:
  /// v_max and the curvature limit; StGraph::speed_cap_at: the Eq. 4 caps) [m/s], 0 when it
  /// never does. Above kSpeedLimitTolerance the cycle is not ok: where the hardest comfortable
  /// stop is above a limit the bound is raised to that stop (make_spec), so the plan drives
  /// faster than its own limit (a curve or a cyclist too near to slow for in time).
  double speed_limit_excess = 0.0;
};

/// The speed QP's profile exceeding a speed limit by more than this is a fallback
/// (`speed_limit_exceeded`): twice the stop margin jerk_max dt^2 at the defaults (4 m/s^3,
/// 0.1 s), above what the QP's tolerance and the limit's interpolation leave.
inline constexpr double kSpeedLimitTolerance = 0.05;  // [m/s]

/// Which region bounds make_spec relaxed (see SpeedQpResult).
struct RelaxedBounds {
  bool yield = false, overtake = false;
};

/// The speed QP of Eq. 26 with Eq. 27's limits on the piecewise-jerk builder (x = s, x' = v,
/// x'' = a over steps of st.dt): w15 (s - s_dp)^2 + w16 a^2 + w17 jerk^2; start state fixed;
/// 0 <= v <= min(v_max, curvature limit at s_dp(t), Eq. 4 cap StGraph::speed_cap_at(t,
/// s_dp(t))) (where the solution's own s(t) has a lower limit, the bound takes it and the
/// QP is solved once more); a_min <= a <= a_max; |jerk| <= jerk_max;
/// s within the path and on the side of each ST region that the DP profile is on at that
/// time (below it or above it; the DP's decision where the DP's s is inside). N = horizon/dt
/// + 1 points; the reference s_dp is the DP profile interpolated at the QP times (the stop
/// profile when the DP gave none).
///
/// Bounds that the start state or the DP make inconsistent are relaxed, not failed:
/// - every upper bound (path end, yielded regions, v, a) is kept at or above the hardest stop
///   from the start (stop_profile with a_min and jerk_max, plus a margin of jerk_max dt^2 in v
///   and jerk_max dt^2 (t + dt) in s), so braking always stays feasible: a start above the
///   speed limit, beyond the a limits, or too close to a yielded region or the path end
///   brakes as hard as allowed instead of making the QP infeasible; the jerk bound is raised
///   to that stop's own jerk where it needs more (a start braking harder than jerk_max allows
///   to end at v = 0);
/// - a region bound that would exclude the DP's own s at that time (the start inside a region,
///   the DP's stop extension) is moved to the DP's s;
/// - a lower bound above the upper one is lowered to it.
/// make_spec reports (relaxed) whether a region bound was moved at some t > 0: a yield bound
/// because the hardest stop or the DP's s lies above it, an overtake bound because the DP's
/// s lies below it (the planner reports the cycle as a fallback for it).
/// The SpeedLimits give the bounds (make_speed_limits builds them from SpeedQpParams); the
/// SpeedQpParams give the weights. Fallbacks belong to the caller: a QP that does not reach
/// kOptimal -> the DP profile; a DP that is not ok -> stop_profile.
class SpeedQp {
 public:
  SpeedQp(const SpeedQpParams& qp, const StParams& st) : qp_(qp), st_(st) {}
  PiecewiseJerkSpec make_spec(const DpSpeedResult& dp, const StGraph& graph,
                              const SpeedStart& start, const SpeedLimits& limits,
                              RelaxedBounds* relaxed = nullptr) const;
  SpeedQpResult solve(QpSolver& solver, const DpSpeedResult& dp, const StGraph& graph,
                      const SpeedStart& start, const SpeedLimits& limits,
                      const QpWarmStart* warm_start) const;

 private:
  // make_spec, handing out the hardest stop its bounds are kept at or above (solve's second
  // pass keeps to it too).
  PiecewiseJerkSpec spec_and_stop(const DpSpeedResult& dp, const StGraph& graph,
                                  const SpeedStart& start, const SpeedLimits& limits,
                                  RelaxedBounds* relaxed, SpeedProfile& stop) const;
  SpeedQpParams qp_;
  StParams st_;
};

/// A stop within the deceleration limit: from the start state, brake with jerk_max up to
/// a_min and hold it until v = 0, then stand, at steps of dt over the horizon. So that jerk_max
/// holds at the end too, a ramps back to 0 at jerk_max as v reaches 0 (stopping distance from
/// a0 = 0: v0^2 / (2 |a_min|) + v0 |a_min| / (2 jerk_max)); too slow a start to reach a_min
/// brakes in a triangle (peak a = -sqrt((a0^2 + 2 jerk_max v0) / 2)). The profile is the
/// exact constant-jerk motion sampled at t = k dt, the start at t = 0 as given (v clamped at
/// >= 0). Two cases cannot keep jerk_max: a start braking so hard that ramping back at
/// jerk_max would pass v = 0 ramps with the jerk a0^2 / (2 v0) instead, and a start at v = 0
/// stands with a = 0 from the first step. v >= 0 and s non-decreasing always.
SpeedProfile stop_profile(const SpeedStart& start, double a_min, double jerk_max, double horizon,
                          double dt);

}  // namespace apfplan
