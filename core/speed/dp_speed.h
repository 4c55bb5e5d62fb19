#pragma once

#include <vector>

#include "core/params/params.h"
#include "core/speed/speed_profile.h"
#include "core/speed/st_graph.h"

namespace apfplan {

/// For each ST boundary: does the ego pass before the obstacle (stay above the region) or
/// yield behind it (stay below)?
enum class StDecision { kYield, kOvertake };

struct SpeedStart {
  double s = 0.0;  ///< station [m]
  double v = 0.0;  ///< s_dot [m/s]
  double a = 0.0;  ///< s_ddot [m/s^2]
};

struct DpSpeedResult {
  bool ok = false;
  SpeedProfile profile;                ///< at the grid's times, starting with t = 0
  std::vector<StDecision> decisions;   ///< per StGraph boundary
  double cost = 0.0;
  int transitions_evaluated = 0;
};

struct SpeedLimits {
  double v_ref = 9.72;      ///< V_ref of Eq. 22 (the ego's target speed) [m/s]
  double v_max = 16.7;      ///< [m/s]
  double a_max = 2.0;       ///< [m/s^2]
  double a_min = -4.0;      ///< [m/s^2]
  double jerk_max = 4.0;    ///< [m/s^3]
  /// v_max_at[k]: speed limit from the path curvature sqrt(a_lat / |kappa|) at station
  /// stations[k] (increasing); empty = no curvature limit.
  std::vector<double> stations, v_max_at;
  double limit_at(double s) const;
};

/// DP over the kept points of an StSamplingGrid, column by column in t (Eqs. 22-25):
///   J = w11 sum (v_i - V_ref)^2 + w12 sum a_i^2 + w13 sum j_i^2 + w14 sum_k cost_obs(k)
/// with v, a, jerk as finite differences of s (Eq. 22), transitions limited to 0 <= v <=
/// v_max and a_min <= a <= a_max, and cost_obs = +inf for d_min < 0.5 m, exp(1.5 - d_min) for
/// 0.5 <= d_min <= 1.5 m, 0 beyond (Eq. 25), d_min the distance along s to the region at that
/// time. The decisions follow from where the cheapest profile passes each region.
class DpSpeedSearch {
 public:
  explicit DpSpeedSearch(const DpSpeedParams& params) : params_(params) {}
  DpSpeedResult search(const StSamplingGrid& grid, const StGraph& graph, const SpeedStart& start,
                       const SpeedLimits& limits) const;

 private:
  DpSpeedParams params_;
};

}  // namespace apfplan
