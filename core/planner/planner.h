#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/field/prediction.h"
#include "core/field/sampling_grid.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/path/guide_line.h"
#include "core/path/path_qp.h"
#include "core/path/path_stage.h"
#include "core/path/pedestrian_cyclist_gap.h"
#include "core/planner/cycle_start.h"
#include "core/planner/goal_objective.h"
#include "core/planner/lane_change.h"
#include "core/planner/lane_choice.h"
#include "core/planner/trajectory.h"
#include "core/scenario/scenario.h"
#include "core/solver/qp_solver.h"
#include "core/speed/contact.h"
#include "core/speed/contact_check.h"
#include "core/speed/dp_speed.h"
#include "core/speed/speed_qp.h"
#include "core/speed/speed_stage.h"
#include "core/speed/st_graph.h"

namespace apfplan {

/// What one cycle hands to the next (DESIGN.md: PlanningInput's "previous trajectory"); empty
/// before a run's first cycle. handover() makes it from a PlanningResult.
struct PreviousCycle {
  Trajectory trajectory;       ///< the next cycle stitches its start to it
  LateralPath path;            ///< the path the trajectory runs along
  bool path_drivable = false;  ///< `path` came from a path QP (directly or as its rest)
  bool emergency = false;      ///< that cycle braked at vehicle.a_emergency
};

/// One planning cycle's input.
struct PlanningInput {
  double time = 0.0;                     ///< simulation time [s]
  CartesianState ego;                    ///< measured ego state
  std::vector<ObstacleState> obstacles;  ///< current states
  PreviousCycle previous;                ///< the run's last cycle (empty for the first)
};

/// ok: path QP and speed QP solved, nothing relaxed; fallback: the cycle used a second-best
/// result (a QP failed and the DP result was used, a guide line did not reach its goal, the
/// speed QP relaxed a region bound or exceeds a speed limit, the uniform-grid retry); stop: no
/// path or no speed profile, or the planned profile would touch an obstacle that a
/// comfortable stop avoids: a stop within the comfortable deceleration limit
/// (speed_qp.a_min); emergency: no comfortable profile avoids a predicted contact: a stop at
/// vehicle.a_emergency.
enum class PlanStatus { kOk, kFallback, kStop, kEmergency };
std::string_view to_string(PlanStatus status);

/// Why a cycle is not ok: one word per cycle (ego.csv's `reason` column). A cycle with
/// several reasons reports the first of this list, most severe first (the enum's order):
///   emergency          no comfortable profile avoids a predicted contact (status emergency)
///   no_path            the DP found no path, or the corridor is shorter than two stations
///   stop_across_line   the ego stands with its footprint across a lane line, or the profile
///                      comes to rest so (not an emergency stop): no path the path QP allows
///                      brings it inside one lane before the stop (planner.stop_in_lane)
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
///   followers_dropped  the speed search found no profile with the regions of the cars
///                      behind the ego in its path and plans without them (reading 50): such
///                      a car may run into the ego
///   speed_limit_exceeded     the speed QP's profile is faster than v_max, the curvature limit
///                            or an Eq. 4 cap at its own station by more than
///                            kSpeedLimitTolerance (no comfortable stop gets below it in time)
///   sampling_retry     adaptive sampling left no way through; the uniform grid's DP was used
///   none               ok
/// The path_source, speed_source and the QP statuses say which stages the fallback used.
enum class PlanReason {
  kEmergency,
  kNoPath,
  kStopAcrossLine,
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
  kFollowersDropped,
  kSpeedLimitExceeded,
  kSamplingRetry,
  kNone,
};
std::string_view to_string(PlanReason reason);
/// The reason a failed QP gives (kNone for kOptimal and kNotRun).
PlanReason qp_reason(QpStatus status);
/// Every reason, in priority order (kNone last).
inline constexpr PlanReason kAllPlanReasons[] = {PlanReason::kEmergency,
                                                 PlanReason::kNoPath,
                                                 PlanReason::kStopAcrossLine,
                                                 PlanReason::kNoSpeedProfile,
                                                 PlanReason::kContactPredicted,
                                                 PlanReason::kQpInfeasible,
                                                 PlanReason::kQpIterationCap,
                                                 PlanReason::kQpNumerical,
                                                 PlanReason::kQpInvalidInput,
                                                 PlanReason::kGuideFailed,
                                                 PlanReason::kRrtUnsolved,
                                                 PlanReason::kYieldBoundsRelaxed,
                                                 PlanReason::kOvertakeBoundsRelaxed,
                                                 PlanReason::kFollowersDropped,
                                                 PlanReason::kSpeedLimitExceeded,
                                                 PlanReason::kSamplingRetry,
                                                 PlanReason::kNone};

std::string_view to_string(SpeedSource source);

/// Wall time of each stage of one cycle [ms].
struct StageTimings {
  double total = 0.0;
  double predict = 0.0;    ///< the obstacles' predicted motion
  double sampling = 0.0;   ///< lane choice, field and SL grid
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
  std::vector<PredictedObstacle> obstacles;  ///< every predicted one (the ST graph's indices); field holds the path stages'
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
  LateralPath path;         ///< the path the trajectory runs along
  StageTimings ms;
  int samples_total = 0, samples_kept = 0;        ///< SL grid
  int st_samples_total = 0, st_samples_kept = 0;  ///< ST grid
  int dp_edges = 0;
  LaneDecision lane;  ///< the lane kept this cycle, and whether a lane change is under way
  std::shared_ptr<PlanningDebug> debug;
};

struct PlannerConfig {
  Guide guide = Guide::kApf;
  SamplingMode sampling = SamplingMode::kAdaptive;
  bool keep_debug = false;
};

/// The cycle's reason (the most severe of what the stages report, PlanReason's order) and
/// status, from the stages' outputs and out's path_source, speed_source and QP statuses.
/// across_line: the final profile rests with the ego across a lane line.
void note_reason_and_status(const PathStageOutput& path, const SpeedStageOutput& speed,
                            bool contact_stop, bool emergency, bool across_line, Guide guide,
                            PlanningResult& out);

/// The path stage's timings (added: a cycle may run the stage twice), sample counts, QP status
/// and path source into out (core/planner/plan_result.cc).
void note_path_stage(const PathStageOutput& path, PlanningResult& out);
/// Likewise for the speed stage: its timings, ST sample counts, QP status and speed source.
void note_speed_stage(const SpeedStageOutput& speed, PlanningResult& out);
/// What a figure of the cycle draws, moved out of the stages' products (keep_debug);
/// speed_source: the cycle's (a QP profile is kept only when the cycle drives it).
std::shared_ptr<PlanningDebug> planning_debug(const std::vector<PredictedObstacle>& predicted,
                                              PathStageOutput& path, SpeedStageOutput& speed,
                                              SpeedSource speed_source);

/// The next cycle's PlanningInput::previous from this cycle's result.
PreviousCycle handover(const PlanningResult& result);

/// One planning cycle, top to bottom (DESIGN.md "One planning cycle"), in eight steps, each
/// a unit with plain data in and out in its own folder; Planner::plan composes them and hands
/// each its inputs:
///   stitch (core/planner/cycle_start.h: the start state from PlanningInput::previous, or the
///   measured state) -> predict (predict_obstacles: the obstacles in the Frenet frame over the
///   horizon) -> choose_lane (LaneChooser: the lane kept or changed to, J_ref's target, the
///   goal gate) -> plan_path (PathStage: field, SL grid, DP path, corridor, guide line, path
///   QP; once more without the followers when it finds no path) -> plan_speed (SpeedStage: ST
///   graph, ST grid, DP speed, speed QP) -> settle_stop (core/planner/stop_settle.h: the path
///   and speed stages once more when the plan rests across a lane line) -> check_contact
///   (comfortable or emergency stop) -> assemble (trajectory, and note_reason_and_status).
///   Each has its StageTimings column but choose_lane (in sampling) and stitch and assemble
///   (in total only).
/// A Planner belongs to one run and one thread: its stages keep their caches (the QPs' warm
/// starts, the DP tables), the lane chooser the lane decision carried from cycle to cycle,
/// and the planner the cycle count (which seeds the RRT guide line) and the lane a stop is
/// held inside.
class Planner {
 public:
  Planner(const Scenario& scenario, const Params& params, const PlannerConfig& config);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  PlanningResult plan(const PlanningInput& input);

  const Params& params() const { return params_; }
  const PlannerConfig& config() const { return config_; }

  /// The obstacles as the planner predicts them at scenario time `time`, in the Frenet frame
  /// (used by plan()); a recorded obstacle along its track (planner.known_tracks).
  std::vector<PredictedObstacle> predict(const std::vector<ObstacleState>& obstacles, double ego_s,
                                         double time) const;

 private:
  using PathPlan = PathStageOutput;  // field, SL grid, DP path, corridor, guide line, path
  struct SpeedPlan;   // the speed stage's path, ST graph, ST grid, DP speed, profile

  /// The path stage (PathStage) on this cycle's start, lane and goal gate.
  PathPlan plan_path(const CycleStart& start, const std::vector<PredictedObstacle>& predicted,
                     const PreviousCycle& previous, PlanningResult& out);
  SpeedPlan plan_speed(const CycleStart& start, const std::vector<PredictedObstacle>& predicted,
                       const PathPlan& path, PlanningResult& out);
  /// A stop inside one lane (core/planner/stop_settle.h): when the plan comes to rest with the
  /// ego across a lane line, the path and speed stages once more with the corridor held
  /// inside the lane at the stop (stop_gate); that plan replaces path and speed when it rests
  /// inside one lane, and its gate is kept (settle_) while the ego comes to rest there. held:
  /// this cycle's plan was made with the kept gate (it ends when the plan no longer rests,
  /// or plans once more without it when it no longer rests inside the lane).
  void settle_stop(const CycleStart& start, bool held,
                   const std::vector<PredictedObstacle>& predicted, const PreviousCycle& previous,
                   PathPlan& path, SpeedPlan& speed, PlanningResult& out);
  /// The path QP's path and a speed profile that does not rest across a lane line.
  bool rests_in_lane(const CycleStart& start, const PathPlan& path, const SpeedPlan& speed) const;
  /// The path and speed stages once more from `start`; their plan replaces path and speed
  /// (true) unless must_rest_in_lane and it does not (out is then as before, but its times).
  bool replan(const CycleStart& start, bool must_rest_in_lane,
              const std::vector<PredictedObstacle>& predicted, const PreviousCycle& previous,
              PathPlan& path, SpeedPlan& speed, PlanningResult& out);
  static bool gated(const CorridorSpec::GoalGate& g) { return g.s_lo <= g.s_hi; }
  /// The profile, else a comfortable stop, else an emergency stop; true: an emergency stop.
  bool check_contact(const CycleStart& start, const std::vector<PredictedObstacle>& obstacles,
                     const PathPlan& path, const PreviousCycle& previous, SpeedPlan& speed,
                     PlanningResult& out) const;
  void assemble(const PlanningInput& input, const CycleStart& start, const PathPlan& path,
                SpeedPlan& speed, bool emergency, PlanningResult& out) const;

  /// The highest speed the road allows anywhere (SpeedStage::v_top).
  double v_top() const { return speed_stage_.v_top(); }
  /// V_ref at station s (SpeedStage::limits_target).
  double limits_target(double s) const { return speed_stage_.limits_target(s); }

  RoadSpec road_;
  ContactCheckSpec contact_spec_;  ///< the contact check's (it points at road_)
  std::optional<GoalWindow> goal_;
  ReferenceLine line_;
  EgoSpec ego_;
  Params params_;
  PlannerConfig config_;
  PathStage path_stage_;    ///< field, SL grid, DP path, corridor, guide line, path QP
  SpeedStage speed_stage_;  ///< ST graph, DP and QP speed, with what they keep between cycles
  LaneChooser lane_chooser_;  ///< the lane kept, and a lane change towards the goal's
  StitchSpec stitch_spec_;    ///< points at road_ and line_
  std::uint64_t cycle_ = 0;
  std::optional<CorridorSpec::GoalGate> settle_;  ///< the lane a stop is held inside
  std::vector<PredictedObstacle> map_end_;        ///< map_end_barriers (planner.map_end), or none
  KnownTracks tracks_;  ///< the recorded obstacles' tracks (planner.known_tracks), by id
};

}  // namespace apfplan
