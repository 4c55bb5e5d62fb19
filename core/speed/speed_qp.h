#pragma once

#include "core/solver/piecewise_jerk.h"
#include "core/solver/qp_solver.h"
#include "core/speed/dp_speed.h"

namespace apfplan {

enum class SpeedSource { kQp, kDp, kStop };

struct SpeedQpResult {
  QpStatus status = QpStatus::kNumericalError;
  SpeedProfile profile;  ///< t every st.dt from 0 to st.horizon
  int iterations = 0;
};

/// The speed QP of Eq. 26 with Eq. 27's limits on the piecewise-jerk builder (x = s, x' = v,
/// x'' = a over steps of st.dt): w15 (s - s_dp)^2 + w16 a^2 + w17 jerk^2; start state fixed;
/// 0 <= v <= min(v_max, curvature limit at s_dp(t)); a_min <= a <= a_max; |jerk| <= jerk_max;
/// s within the path and on the side of each ST region that the DP chose (below a yielded
/// region, above an overtaken one).
class SpeedQp {
 public:
  SpeedQp(const SpeedQpParams& qp, const StParams& st) : qp_(qp), st_(st) {}
  PiecewiseJerkSpec make_spec(const DpSpeedResult& dp, const StGraph& graph,
                              const SpeedStart& start, const SpeedLimits& limits) const;
  SpeedQpResult solve(QpSolver& solver, const DpSpeedResult& dp, const StGraph& graph,
                      const SpeedStart& start, const SpeedLimits& limits,
                      const QpWarmStart* warm_start) const;

 private:
  SpeedQpParams qp_;
  StParams st_;
};

/// A stop within the deceleration limit: from the start state, brake with jerk_max up to
/// a_min and hold it until v = 0, then stand, at steps of dt over the horizon.
SpeedProfile stop_profile(const SpeedStart& start, double a_min, double jerk_max, double horizon,
                          double dt);

}  // namespace apfplan
