#pragma once

#include <limits>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/eval/feasibility.h"
#include "core/eval/passes.h"
#include "core/eval/safety_metrics.h"
#include "core/params/params.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan {

/// Clearance to one obstacle over its passing window (DESIGN.md "Metrics"): the steps where
/// the longitudinal extents of ego and obstacle overlap.
struct ClearanceMetrics {
  std::string id;
  int present_steps = 0;             ///< steps it exists at (0: never; then min_distance is NaN)
  int passing_steps = 0;             ///< 0: never passed (then the gap fields are NaN)
  double passing_start = kNaN, passing_end = kNaN;  ///< [s]
  double gap_min = kNaN, gap_max = kNaN, gap_mean = kNaN;  ///< lateral gap [m]
  double in_band_share = kNaN;        ///< share of the window with gap in [gap_min, gap_max] of the band
  double max_lateral_offset = kNaN;   ///< max |l_ego| during the window [m]
  double min_distance = kNaN;         ///< least footprint distance over the whole run [m]
  int collision_steps = 0;           ///< steps with the footprints touching
  /// Least ego speed while the obstacle's centre is 0-30 m ahead of the ego's [m/s] (NaN if
  /// never): how much the ego slowed for it.
  double ego_speed_min_near = kNaN;
  /// The ego passed it and ended ahead of it (its rear beyond the obstacle's front).
  bool overtaken = false;
  ObstacleGroup group = ObstacleGroup::kOther;
  /// The pass against the band of Eq. 4 (passes.h); step_gap_m / step_margin_m are not
  /// written to summary.json.
  PassMetrics pass;
};

/// The counted passes of a run pooled (passes.h): what `tune`'s band_eq4 objective reads.
struct BandEq4Summary {
  int counted_passes = 0;
  int steps = 0, in_band = 0, below = 0, above = 0, below_5cm = 0;  ///< counted passing steps
  double in_share() const { return steps > 0 ? static_cast<double>(in_band) / steps : kNaN; }
  double below_share() const { return steps > 0 ? static_cast<double>(below) / steps : kNaN; }
  double above_share() const { return steps > 0 ? static_cast<double>(above) / steps : kNaN; }
};

/// Heading smoothness of the ego over the run.
struct SmoothnessMetrics {
  double yaw_rate_rms = 0.0, yaw_rate_max = 0.0;  ///< [rad/s]
  int yaw_rate_sign_changes = 0;                  ///< beyond eval.yaw_rate_deadband
  double lat_acc_peak = 0.0;                      ///< |v yaw_rate| [m/s^2]
  double lat_jerk_rms = 0.0;                      ///< [m/s^3]
  double curvature_max = 0.0;                     ///< [1/m]
  double heading_range = 0.0;                     ///< max - min heading relative to the road [rad]
};

/// Share of steps within nuPlan's comfort limits.
struct ComfortMetrics {
  double lon_acc = 0.0;    ///< a in [-4.05, 2.40] m/s^2
  double lat_acc = 0.0;    ///< |a_lat| <= 4.89 m/s^2
  double yaw_rate = 0.0;   ///< |yaw rate| <= 0.95 rad/s
  double yaw_acc = 0.0;    ///< |yaw acceleration| <= 1.93 rad/s^2
  double lon_jerk = 0.0;   ///< |longitudinal jerk| <= 4.13 m/s^3
  double jerk = 0.0;       ///< |jerk vector| <= 8.37 m/s^3
  double all = 0.0;        ///< all six at once
};

/// Per-cycle planning time statistics [ms] and sample counts.
struct TimingMetrics {
  double plan_median = 0.0, plan_p95 = 0.0, plan_p99 = 0.0, plan_max = 0.0, plan_mean = 0.0;
  std::map<std::string, double> stage_median;  ///< "sampling", "dp_path", ...
  std::map<std::string, double> stage_mean;
  double samples_total_mean = 0.0, samples_kept_mean = 0.0;
  double st_samples_total_mean = 0.0, st_samples_kept_mean = 0.0;
};

/// The part of a run that a CommonRoad solution holds, and what CommonRoad's solution checker
/// judges on it. With a goal that the run reaches, the solution ends at the first step in the
/// goal (reading 59): CommonRoad's reference planner (commonroad-reactive-planner,
/// run_planner.py) plans `while not goal.is_reached(x_0)` and submits the states recorded up to
/// there, and the checker (commonroad_dc/feasibility/solution_checker.py, valid_solution) finds
/// collisions, boundary crossings and infeasibility on the submitted states only. Otherwise it
/// is the whole run.
struct SolutionMetrics {
  int steps = 0;                      ///< states in the solution, from the first
  double t_end = kNaN;                ///< the last one's time [s]
  int collision_steps = 0;            ///< of those, steps with the ego touching an obstacle
  double drivable_area_share = kNaN;  ///< of those, the share with the footprint on the road
  FeasibilityMetrics feasibility;     ///< those states against KS2
};

struct RunMetrics {
  std::string scenario, guide, sampling;
  std::vector<ClearanceMetrics> obstacles;  ///< in scenario order
  BandEq4Summary band_eq4;
  SmoothnessMetrics smoothness;
  ComfortMetrics comfort;
  /// The same shares over the steps whose motion no emergency cycle made (see
  /// emergency_motion_steps); NaN (null in summary.json) when every step is one.
  ComfortMetrics comfort_without_emergency;
  int comfort_steps_without_emergency = 0;  ///< the steps those shares count
  TimingMetrics timing;
  double s_end = 0.0;        ///< station at the end [m]
  double progress = 0.0;     ///< s_end - s_start [m]
  double l_end = 0.0;        ///< lateral position at the end [m]
  double speed_min = 0.0;    ///< [m/s]
  double target_speed = 0.0; ///< the ego's V_ref [m/s]
  int status_ok = 0, status_fallback = 0, status_stop = 0, status_emergency = 0;
  /// Cycles per reason (to_string(PlanReason) -> count), every reason listed.
  std::map<std::string, int> reason_cycles;
  int collision_steps = 0;
  int steps = 0;
  SafetyMetrics safety;  ///< nuPlan-style safety metrics (safety_metrics.h)
  /// The scenario's goal (CommonRoad input, core/eval/goal_reached.h): -1 none, 0 not reached, 1
  /// reached (first at goal_reached_time [s]).
  int goal_reached = -1;
  double goal_reached_time = kNaN;
  /// The ego trajectory against CommonRoad's KS model of vehicle 2 (feasibility.h).
  FeasibilityMetrics feasibility;
  /// The states a solution.xml holds and their evidence; the whole run without a goal.
  SolutionMetrics solution;
};

/// Steps whose comfort measures involve the motion of an emergency cycle: step k's
/// acceleration comes from cycle k - 1's trajectory and its jerks are central differences over
/// steps k - 1 and k + 1, so step k counts as emergency motion when cycle k - 2, k - 1 or k
/// was an emergency (true entries).
std::vector<bool> emergency_motion_steps(const std::vector<EgoRecord>& ego);

/// Every metric of one run (one scenario, guide and sampling mode), from its records.
RunMetrics compute_metrics(const Scenario& scenario, const Params& params,
                           const SimulationResult& result, std::string guide, std::string sampling);

/// summary.json: the metrics with units in every key (e.g. "gap_min_m").
nlohmann::json metrics_to_json(const RunMetrics& metrics);
/// Reads summary.json back (for tables and figures of an existing run).
RunMetrics metrics_from_json(const nlohmann::json& json);

/// Quantile q in [0, 1] of the values (linear interpolation); NaN when empty.
double quantile(std::vector<double> values, double q);

}  // namespace apfplan
