#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/field/sampling_grid.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/path/guide_line.h"
#include "core/path/path_qp.h"
#include "core/path/vulnerable_gap.h"
#include "core/planner/trajectory.h"
#include "core/scenario/scenario.h"
#include "core/solver/qp_solver.h"
#include "core/speed/contact.h"
#include "core/speed/dp_speed.h"
#include "core/speed/speed_qp.h"
#include "core/speed/st_graph.h"

namespace apfplan {

/// What the planner is told about an obstacle at the current time: its state, no future.
struct ObstacleState {
  std::string id;
  ObstacleKind kind = ObstacleKind::kVehicle;
  double x = 0.0, y = 0.0, heading = 0.0;  ///< [m], [rad]
  double speed = 0.0, accel = 0.0;         ///< along its heading [m/s], [m/s^2]
  double length = 0.0, width = 0.0, mass = 0.0;
};

/// One planning cycle's input.
struct PlanningInput {
  double time = 0.0;                     ///< simulation time [s]
  CartesianState ego;                    ///< measured ego state
  std::vector<ObstacleState> obstacles;  ///< current states
};

/// ok: path QP and speed QP solved, nothing relaxed; fallback: the cycle used a second-best
/// result (a QP failed and the DP result was used, a guide line did not reach its goal, the
/// speed QP relaxed a region bound, the uniform-grid retry); stop: no path or no speed
/// profile, or the planned profile would touch an obstacle that a comfortable stop avoids: a
/// stop within the comfortable deceleration limit (speed_qp.a_min); emergency: no comfortable
/// profile avoids a predicted contact: a stop at vehicle.a_emergency.
enum class PlanStatus { kOk, kFallback, kStop, kEmergency };
std::string_view to_string(PlanStatus status);

/// Why a cycle is not ok: one word per cycle (ego.csv's `reason` column). A cycle with
/// several reasons reports the first of this list, most severe first (the enum's order):
///   emergency          no comfortable profile avoids a predicted contact (status emergency)
///   no_path            the DP found no path, or the corridor is shorter than two stations
///   no_speed_profile   the DP speed reached no node (status stop)
///   contact_predicted  the planned profile touches an obstacle, a comfortable stop does not
///   qp_infeasible      a QP (path or speed) is infeasible; the DP result was used
///   qp_iteration_cap   a QP hit solver.max_iterations; the DP result was used
///   qp_numerical       a QP failed numerically; the DP result was used
///   qp_invalid_input   a QP was given non-finite or inconsistent data; the DP result was used
///   guide_failed       the guide line could not be built; the path QP did not run (DP path)
///   rrt_unsolved       the RRT did not reach its goal: its path to the tree node nearest the
///                      goal, held at its last l, is the guide line
///   yield_bounds_relaxed     the speed QP moved a yield bound up to the hardest comfortable
///                            stop (or to the DP's own s): the profile may enter that region
///   overtake_bounds_relaxed  likewise for an overtaken region's lower bound
///   sampling_retry     adaptive sampling left no way through; the uniform grid's DP was used
///   none               ok
/// The path_source, speed_source and the QP statuses say which stages the fallback used.
enum class PlanReason {
  kEmergency,
  kNoPath,
  kNoSpeedProfile,
  kContactPredicted,
  kQpInfeasible,
  kQpIterationCap,
  kQpNumerical,
  kQpInvalidInput,
  kGuideFailed,
  kRrtUnsolved,
  kYieldBoundsRelaxed,
  kOvertakeBoundsRelaxed,
  kSamplingRetry,
  kNone,
};
std::string_view to_string(PlanReason reason);
/// The reason a failed QP gives (kNone for kOptimal and kNotRun).
PlanReason qp_reason(QpStatus status);
/// Every reason, in priority order (kNone last).
inline constexpr PlanReason kAllPlanReasons[] = {
    PlanReason::kEmergency,          PlanReason::kNoPath,
    PlanReason::kNoSpeedProfile,     PlanReason::kContactPredicted,
    PlanReason::kQpInfeasible,       PlanReason::kQpIterationCap,
    PlanReason::kQpNumerical,        PlanReason::kQpInvalidInput,
    PlanReason::kGuideFailed,        PlanReason::kRrtUnsolved,
    PlanReason::kYieldBoundsRelaxed, PlanReason::kOvertakeBoundsRelaxed,
    PlanReason::kSamplingRetry,      PlanReason::kNone};

/// Where a cycle's path comes from: the path QP; the DP path (the QP failed and the ego is not
/// on a drivable last path); the rest of the last cycle's drivable path (the QP failed);
/// a hold of the lateral offset (an emergency stop whose path leads into the contact); none.
enum class PathSource { kQp, kDp, kLast, kHold, kNone };
std::string_view to_string(PathSource source);
std::string_view to_string(SpeedSource source);

/// Wall time of each stage of one cycle [ms].
struct StageTimings {
  double total = 0.0;
  double sampling = 0.0;   ///< field + SL grid
  double dp_path = 0.0;
  double corridor = 0.0;
  double guide = 0.0;
  double qp_path = 0.0;
  double st_graph = 0.0;   ///< ST graph + ST grid
  double dp_speed = 0.0;
  double qp_speed = 0.0;
};

/// Everything a figure of one cycle draws. Filled only when PlannerConfig::keep_debug.
struct PlanningDebug {
  std::vector<PredictedObstacle> obstacles;
  std::optional<SamplingGrid> grid;
  DpPath dp_path;
  Corridor corridor;
  GuideReference guide;
  LateralPath path;
  StGraph st_graph;
  std::optional<StSamplingGrid> st_grid;
  DpSpeedResult dp_speed;
  SpeedProfile qp_speed;
  std::optional<PotentialField> field;
};

struct PlanningResult {
  PlanStatus status = PlanStatus::kStop;
  PlanReason reason = PlanReason::kNone;
  PathSource path_source = PathSource::kNone;
  SpeedSource speed_source = SpeedSource::kStop;
  QpStatus path_qp_status = QpStatus::kNotRun;   ///< kNotRun: no corridor or no guide line
  QpStatus speed_qp_status = QpStatus::kNotRun;  ///< kNotRun: no path or no DP speed profile
  bool replanned = false;   ///< started from the measured state, not the last trajectory
  FrenetState start;        ///< the (stitched) start state
  Trajectory trajectory;
  StageTimings ms;
  int samples_total = 0, samples_kept = 0;        ///< SL grid
  int st_samples_total = 0, st_samples_kept = 0;  ///< ST grid
  int dp_edges = 0;
  std::shared_ptr<PlanningDebug> debug;
};

struct PlannerConfig {
  GuideKind guide = GuideKind::kApf;
  SamplingMode sampling = SamplingMode::kAdaptive;
  bool keep_debug = false;
};

/// One planning cycle, top to bottom (DESIGN.md "One planning cycle"):
///   stitch -> Frenet projection -> field + SL grid -> DP path -> corridor -> guide line ->
///   path QP -> ST graph -> ST grid -> DP speed -> speed QP -> trajectory.
/// A Planner belongs to one run: it keeps the last trajectory (for stitching), the QP warm
/// starts and the cycle count (which seeds the RRT guide line), and is used by one thread.
class Planner {
 public:
  Planner(const Scenario& scenario, const Params& params, const PlannerConfig& config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  PlanningResult plan(const PlanningInput& input);

  const Params& params() const { return params_; }
  const PlannerConfig& config() const { return config_; }

  /// The obstacles as the planner predicts them, in the Frenet frame (used by plan()).
  std::vector<PredictedObstacle> predict(const std::vector<ObstacleState>& obstacles,
                                         double ego_s) const;

 private:
  /// The start state; lateral_error: the measured ego's lateral distance from the last
  /// trajectory when the cycle continues it (0 when it replans from the measured state).
  FrenetState stitch(const PlanningInput& input, bool& replanned, double& lateral_error) const;

  RoadSpec road_;
  std::vector<double> lane_edges_;  ///< road edges and lane lines, increasing [m]
  ReferenceLine line_;
  EgoSpec ego_;
  Params params_;
  PlannerConfig config_;
  std::unique_ptr<QpSolver> path_solver_, speed_solver_;
  std::optional<QpWarmStart> path_warm_, speed_warm_;
  DpSpeedSearch dp_speed_search_;  ///< keeps its tables from cycle to cycle
  StSamplingGrid st_grid_spare_;   ///< the last cycle's ST grid, whose storage the next one takes
  Trajectory last_;
  LateralPath last_path_;  ///< the path the last trajectory followed (empty before the first)
  bool last_path_drivable_ = false;  ///< last_path_ came from a path QP (directly or as kLast)
  bool last_emergency_ = false;      ///< the last cycle braked at vehicle.a_emergency
  std::uint64_t cycle_ = 0;
};

/// splitmix64 of the run seed and the cycle index: the RRT seed of one cycle.
std::uint64_t cycle_seed(std::uint64_t run_seed, std::uint64_t cycle);

}  // namespace apfplan
