#pragma once

#include "core/common/nan.h"
#include "core/field/safety_margin.h"

// Passes of obstacles and the safe band of Eq. 4 (issue 14: does the lateral gap stay in the
// band on roads nobody tuned for?). Pure functions of the simulator's records, the scenario
// and the parameters; compute_metrics stores the result per obstacle and summary.json carries
// it, so that `apfplan evaluate`, sweeps and `tune` read the same numbers.
//
// Definitions (docs/generalisation.md repeats them):
// - A *pass* is an obstacle with passing steps (overlap, DESIGN.md "Metrics") that is not
//   crossing: its lateral speed |l_dot| = speed |sin(heading - road heading)| (as the planner
//   computes it) stays at or below planner.crossing_speed at every passing step. An obstacle
//   with passing steps that crosses at some step of them is *crossing*; one without passing
//   steps is *not passed*.
// - Per passing step k: e_k = 0.94 + (3.6 v_k - 40) / 200 (Eq. 4, v_k the ego speed in m/s),
//   band [e_k, safety.gap_max]; the step is *in band*, *below* (gap < e_k) or *above* (gap >
//   gap_max). Steps below e_k - 0.05 m are counted apart (*below 5 cm*).
// - A pass is *counted* (the road has room for the band) when (a) the obstacle is in the way:
//   at some passing step its lateral gap to an ego at the ego-lane centre (l = 0), |l_obs| -
//   (W_ego + W_obs) / 2, is below gap_max; and (b) on the side the ego passes (the sign of
//   l_ego - l_obs at the passing step of least gap), at every passing step the free lateral
//   room between the obstacle's edge and the drivable band's edge, or the nearest edge of
//   another non-crossing obstacle overlapping the ego longitudinally at that step on that
//   side, is at least W_ego + e_k. (a) failing is reported as not_in_way, else (b) failing as
//   no_room.
// - The *lane-centre gap* of a pass: among the lane centres (l = j lane_width, j from
//   -lanes_right to lanes_left) on the passing side of the obstacle (at its l and width at
//   the step of least gap) at which an ego would clear it (gap >= 0), the smallest such gap;
//   NaN when no lane centre clears. Geometry only: the same for every guide that passes on
//   that side of an obstacle that keeps its l.

#include <limits>
#include <string_view>
#include <vector>

#include "core/params/params.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan {


/// A step more than this below e_k counts as *below 5 cm* [m].
inline constexpr double kDeepBelowMargin_m = 0.05;
/// A window with at least this share of its steps in band is *mostly in band*.
inline constexpr double kMostlyInBandShare = 0.8;


enum class PassKind { kNotPassed, kCrossing, kPass };
/// "not_passed", "crossing", "pass".
std::string_view to_string(PassKind kind);

/// Whether a pass enters the band shares, and why not.
enum class PassFilter { kNotAPass, kCounted, kNotInWay, kNoRoom };
/// "not_a_pass", "counted", "not_in_way", "no_room".
std::string_view to_string(PassFilter filter);

/// Obstacle groups of the generalisation table: car = static vehicle, slow car = moving
/// vehicle, truck, cyclist (bicycle), pedestrian, other (barrier).
enum class ObstacleGroup { kCar, kSlowCar, kTruck, kCyclist, kPedestrian, kOther };
inline constexpr ObstacleGroup kAllObstacleGroups[] = {
    ObstacleGroup::kCar,     ObstacleGroup::kSlowCar,    ObstacleGroup::kTruck,
    ObstacleGroup::kCyclist, ObstacleGroup::kPedestrian, ObstacleGroup::kOther};
/// "car", "slow_car", "truck", "cyclist", "pedestrian", "other".
std::string_view to_string(ObstacleGroup group);
ObstacleGroup obstacle_group(const ObstacleSpec& spec);

/// One obstacle of one run against the band of Eq. 4.
struct PassMetrics {
  PassKind kind = PassKind::kNotPassed;
  PassFilter filter = PassFilter::kNotAPass;
  int steps = 0;  ///< passing steps of a pass (0 for crossing and not passed obstacles)
  int in_band = 0, below = 0, above = 0;  ///< steps, adding up to `steps`
  int below_5cm = 0;                      ///< steps with gap < e_k - 0.05 m (among `below`)
  double margin_min_m = kNaN, margin_max_m = kNaN;  ///< e_k over the window
  int side = 0;  ///< +1: passed on its left (l_ego > l_obs at the least gap), -1: on its right
  double centre_gap_m = kNaN;       ///< least gap to an ego at l = 0 over the window
  double room_min_m = kNaN;         ///< least free room on the passing side over the window
  double room_excess_min_m = kNaN;  ///< least (room_k - (W_ego + e_k)); >= 0 for room
  double lane_centre_gap_m = kNaN;  ///< NaN: no lane centre on the passing side clears it
  /// Per passing step of a pass: the lateral gap and e_k (in memory only, for figures).
  std::vector<double> step_gap_m, step_margin_m;

  bool counted() const { return filter == PassFilter::kCounted; }
};

/// The lateral extent [lo, hi] of an obstacle (l -/+ W/2).
struct LateralExtent {
  double lo = 0.0, hi = 0.0;
};

/// Free lateral room on `side` (+1 left, -1 right) of an obstacle with extent `obstacle`:
/// from its edge on that side to the drivable band's edge [band_lo, band_hi], or to the
/// nearest edge of an `others` extent whose centre lies on that side of the obstacle's
/// centre, whichever is nearer. Negative when the obstacle reaches beyond the band edge or
/// overlaps such another one laterally.
double free_room_m(double band_lo, double band_hi, const LateralExtent& obstacle, int side,
                   const std::vector<LateralExtent>& others);

/// The lane-centre gap (see above) of an obstacle centred at obs_l with width obs_width, for
/// an ego of width ego_width passing on `side`; NaN when no lane centre on that side clears.
double lane_centre_gap_m(const RoadSpec& road, double ego_width, double obs_l, double obs_width,
                         int side);

/// One PassMetrics per scenario obstacle, in scenario order. `result` holds
/// scenario.obstacles.size() obstacle records per ego record, in scenario order (as the
/// simulator writes them).
std::vector<PassMetrics> compute_passes(const Scenario& scenario, const Params& params,
                                        const SimulationResult& result);

/// Ordinary least squares y = intercept + slope x. slope needs n >= 2 points with distinct
/// x, its standard error sqrt(SSR / (n - 2) / Sxx) needs n >= 3; NaN otherwise.
struct LineFit {
  int n = 0;
  double slope = kNaN, intercept = kNaN, slope_se = kNaN;
};
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace apfplan
