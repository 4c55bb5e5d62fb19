#pragma once

// The path stage of a planning cycle (Planner::plan's fourth step): the potential field and
// SL grid of the obstacles, the DP path search (with the uniform grid's retry), the corridor,
// the guide line and the path QP (Eqs. 11-21), with their fallbacks: the rest of the last path
// or the DP path when the QP fails, the rest of the last path or a hold of the lateral offset
// when there is no path, and the whole stage once more without the followers when the first
// try finds none. Plain data in, the stage's products and status out; the stage keeps what it
// carries from cycle to cycle (the path QP's solver and warm start).

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/field/potential_field.h"
#include "core/field/predicted_obstacle.h"
#include "core/field/sampling_grid.h"
#include "core/geometry/frenet.h"
#include "core/geometry/reference_line.h"
#include "core/params/params.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/path/guide_line.h"
#include "core/path/path_qp.h"
#include "core/scenario/scenario.h"
#include "core/solver/qp_solver.h"

namespace apfplan {

/// Where a cycle's path comes from: the path QP; the DP path (the QP failed and the ego is not
/// on a drivable last path); the rest of the last cycle's drivable path (the QP failed);
/// a hold of the lateral offset (an emergency stop whose path leads into the contact); none.
enum class PathSource { kQp, kDp, kLast, kHold, kNone };
std::string_view to_string(PathSource source);

/// splitmix64 of the run seed and the cycle index: the RRT seed of one cycle.
std::uint64_t cycle_seed(std::uint64_t run_seed, std::uint64_t cycle);

/// What the stage keeps for a whole run: its parameter groups, the guide line, the ego, the
/// reference line.
struct PathStageSpec {
  GuideParams shared;  ///< apf, corridor, path_qp, rrt, safety: the guide lines' and the stage's
  SamplingParams sampling;
  DpPathParams dp_path;
  SolverParams solver;
  double stitch_lateral = 0.5;  ///< planner.stitch_lateral [m]
  double hold_length = 1.0;     ///< planner.hold_length [m]
  std::uint64_t seed = 0;       ///< simulation.seed (the RRT's, mixed with the cycle index)
  SamplingMode mode = SamplingMode::kAdaptive;
  Guide guide = Guide::kApf;
  double ego_length = 0.0, ego_width = 0.0, target_speed = 0.0;
  ReferenceLine line;
};

/// The spec of a run: the parameter groups of `p` the stage uses (apf, corridor, path_qp, rrt,
/// safety, sampling, dp_path, solver, planner.stitch_lateral and hold_length, simulation.seed),
/// the sampling mode and guide line, the ego and the reference line.
PathStageSpec path_stage_spec(const Params& p, SamplingMode mode, Guide guide, const EgoSpec& ego,
                              ReferenceLine line);

/// One cycle's input.
struct PathStageInput {
  FrenetState state;               ///< the cycle's (stitched) start
  double v0 = 0.0;                 ///< the start speed, at least 0 [m/s]
  double tracking_error = 0.0;     ///< the measured ego's lateral distance from the plan [m]
  std::vector<double> lane_edges;  ///< this cycle's road edges and lane lines, increasing [m]
  TimeMapping time;
  LateralRef l_ref;  ///< what J_ref pulls towards; the corridor keeps the lane of l_ref.l
  /// The lane decision (LaneDecision): a change under way, the lane changed to, the lane
  /// left and the station where the change started.
  bool changing = false;
  double lane_l_ref = 0.0, leaving_l = 0.0, change_started_s = 0.0;
  CorridorSpec::GoalGate goal_gate;  ///< the goal area the corridor passes through
  double dddl_max = 0.0;             ///< the path QP's |l'''| bound this cycle
  /// PathQp's bound on the lateral motion's own curvature (LaneChoice::ddl_comfort): outside a
  /// lane change it is dropped for a start near J_ref's l and where the corridor passes an
  /// obstacle near the start (PathStage::comfort_bound), and for a second solve when the QP is
  /// infeasible within it [1/m].
  double ddl_comfort = std::numeric_limits<double>::infinity();
  std::uint64_t cycle = 0;                                    ///< the cycle's index (seeds the RRT)
  const std::vector<PredictedObstacle>* obstacles = nullptr;  ///< every predicted one
  const LateralPath* previous_path = nullptr;  ///< the last cycle's path (may be empty)
  bool previous_drivable = false;              ///< the ego may follow the rest of previous_path
};

/// What the stage makes.
struct PathStageOutput {
  explicit PathStageOutput(PotentialField f) : field(std::move(f)) {}
  PotentialField field;  ///< the path stages' obstacles (the second try's: without followers)
  SlGridSpec grid_spec;
  SamplingGrid grid;
  DpPathResult dp;
  bool sampling_retry = false;  ///< the DP of the uniform grid was used
  Corridor corridor;
  GuideReference guide;
  /// The path QP's path, or its fallback; without a path, the rest of the previous path or a
  /// hold of the lateral offset (have_path false).
  LateralPath path;
  bool have_path = false;
  bool blocked = true;  ///< the corridor stops before the horizon (an obstacle blocks the road)
  PathSource source = PathSource::kNone;
  QpStatus qp_status = QpStatus::kNotRun;  ///< kNotRun: no corridor or no guide line
  /// The path QP was infeasible within the comfort bound (PathStageInput::ddl_comfort) and
  /// was solved again without it.
  bool comfort_relaxed = false;
  int samples_total = 0, samples_kept = 0, dp_edges = 0;
  /// Wall time [ms], over both tries when there were two.
  double sampling_ms = 0.0, dp_path_ms = 0.0, corridor_ms = 0.0, guide_ms = 0.0, qp_path_ms = 0.0;
};

class PathStage {
 public:
  explicit PathStage(PathStageSpec spec);

  PathStageOutput plan(const PathStageInput& in);

 private:
  /// The field and SL grid of `obstacles`.
  PathStageOutput sample(const PathStageInput& in, std::vector<PredictedObstacle> obstacles) const;
  /// The stage on a sampled field: DP path, corridor, guide line, path QP and fallbacks.
  void plan_on(const PathStageInput& in, PathStageOutput& out);
  /// The DP path of out's grid, and of the uniform grid when adaptive sampling leaves no way.
  void search_dp_path(const PathStageInput& in, PathStageOutput& out) const;
  /// The corridor's spec this cycle: stations along the DP path, the ego, the band, the lanes
  /// kept and left, the goal gate.
  CorridorSpec corridor_spec(const PathStageInput& in, const DpPath& dp) const;
  /// The path QP's comfort bound this cycle: in.ddl_comfort, or none (a start within 0.3 m of
  /// J_ref's l, or an obstacle passed near the start; reading 45).
  double comfort_bound(const PathStageInput& in, const Corridor& corridor) const;
  /// The path QP on the corridor and guide line, its fallbacks when it fails.
  /// kappa_ref: the reference line's curvature at the corridor's stations (CorridorSpec::kappa,
  /// computed once per cycle; it may be longer than a corridor that stops where it is blocked).
  void solve_qp(const PathStageInput& in, PathStageOutput& out,
                const std::vector<double>& kappa_ref);

  PathStageSpec spec_;
  std::unique_ptr<QpSolver> solver_;
  std::optional<QpWarmStart> warm_;
};

}  // namespace apfplan
