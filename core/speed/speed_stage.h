#pragma once

// The speed stage of a planning cycle (Planner::plan's sixth step): along the cycle's path, the
// ST graph of the predicted obstacles, the ST sampling grid, the DP speed search and the speed
// QP (Eqs. 22-27), with their fallbacks: the DP profile when the QP fails, a comfortable stop
// without a path or a DP profile. Plain data in, the stage's products and status out; the
// stage keeps what it carries from cycle to cycle (the QP's warm start, the DP's tables, the ST
// grid's storage).

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "core/field/potential_field.h"
#include "core/field/predicted_obstacle.h"
#include "core/field/sampling_grid.h"
#include "core/geometry/reference_line.h"
#include "core/params/params.h"
#include "core/path/path_qp.h"
#include "core/scenario/scenario.h"
#include "core/solver/qp_solver.h"
#include "core/speed/dp_speed.h"
#include "core/speed/speed_qp.h"
#include "core/speed/st_graph.h"

namespace apfplan {

/// The goal as the speed objective reads it: its stations, its time interval and its speed
/// interval.
struct GoalTiming {
  double s_lo = 0.0, s_hi = 0.0;               ///< [m]
  double t_from = 0.0, t_to = 0.0;             ///< [s]
  std::optional<std::array<double, 2>> speed;  ///< [m/s]
};

/// What the stage keeps for a whole run: its parameter groups, the ego, the road.
struct SpeedStageSpec {
  StParams st;
  StSamplingParams st_sampling;
  DpSpeedParams dp_speed;
  SpeedQpParams speed_qp;
  SafetyParams safety;
  VehicleParams vehicle;
  SolverParams solver;
  double follower_reach = 0.0;    ///< a car behind this close counts as following (apf.d0) [m]
  double sampling_horizon = 0.0;  ///< the path stages' horizon (sampling.horizon) [m]
  double path_ds = 0.0;           ///< station spacing of the continued path (path_qp.ds) [m]
  SamplingMode sampling = SamplingMode::kAdaptive;
  double ego_length = 0.0, ego_width = 0.0, target_speed = 0.0;
  RoadSpec road;
  ReferenceLine line;
  std::optional<GoalTiming> goal;
};

/// The spec of a run: the parameter groups of `p` the stage uses (st, st_sampling, dp_speed,
/// speed_qp, safety, vehicle, solver, apf.d0, sampling.horizon, path_qp.ds), the ego, the road
/// and the goal.
SpeedStageSpec speed_stage_spec(const Params& p, SamplingMode sampling, const EgoSpec& ego,
                                RoadSpec road, ReferenceLine line, std::optional<GoalTiming> goal);

/// One cycle's input.
struct SpeedStageInput {
  SpeedStart start;    ///< s, v (at least 0), a at the cycle's start
  double l = 0.0;      ///< the ego's lateral offset [m]
  double clock = 0.0;  ///< the cycle's simulation time [s]
  const std::vector<PredictedObstacle>* obstacles = nullptr;  ///< every predicted one
  const PotentialField* field = nullptr;                      ///< the path stages' field
  const LateralPath* path = nullptr;  ///< the cycle's path (or the hold / rest of the last)
  bool have_path = false;             ///< the path stages gave a path
  bool blocked = true;                ///< the corridor stops before the horizon
};

/// What the stage makes.
struct SpeedStageOutput {
  LateralPath path;  ///< the path the profile runs along (the planned path, continued straight)
  StGraph graph;
  std::optional<StSamplingGrid> st_grid;
  DpSpeedResult dp;
  SpeedProfile profile;       ///< never empty: the QP's, the DP's or a comfortable stop
  RelaxedBounds relaxed;      ///< of the speed QP whose profile is used
  double limit_excess = 0.0;  ///< that QP's SpeedQpResult::speed_limit_excess [m/s]
  SpeedSource source = SpeedSource::kStop;
  QpStatus qp_status = QpStatus::kNotRun;
  /// The DP found no profile with the regions of the cars behind the ego in its path, and
  /// found one without them (SpeedStage::drop_followers): graph, st_grid and dp are those
  /// of the search without them.
  bool followers_dropped = false;
  int st_samples_total = 0, st_samples_kept = 0;
  double st_graph_ms = 0.0, dp_speed_ms = 0.0, qp_speed_ms = 0.0;  ///< wall time [ms]
};

class SpeedStage {
 public:
  explicit SpeedStage(SpeedStageSpec spec);

  SpeedStageOutput plan(const SpeedStageInput& in);
  /// The storage of a grid the caller is done with, for the next cycle's grid.
  void recycle(StSamplingGrid grid) { st_grid_spare_ = std::move(grid); }

  /// The row spacing of this run's DP speed grid (narrowed so V_ref is whole rows).
  StSamplingParams st_sampling() const;
  /// The speed limits along `path`: speed_qp's and the curvature's; V_ref as the goal asks at
  /// cycle time t (goal_v_ref; v_follower: the speed of the car behind in the ego's path).
  SpeedLimits speed_limits(const LateralPath& path, double t, double v_follower) const;
  /// V_ref kept so that the ego, driving at it from station s at time t, is in the goal's
  /// stations during the goal's time interval (holding back no lower than v_follower), and
  /// slows into the goal's speed interval (no change without a goal with areas, or once past it).
  double goal_v_ref(double t, double s, double v_ref, double v_max, double v_follower) const;
  /// Reading 57 (st.follower_beyond_track no): the ST regions of the recorded cars behind the
  /// ego in its path end where their recordings end.
  void end_followers_with_tracks(const SpeedStageInput& in, StGraph& graph) const;
  /// Reading 56: where the ego comes to rest behind an obstacle ahead that stands in its path at
  /// the horizon's end (its region occupied from the start to the end; its follow bound, else
  /// its lower edge, at the end), +inf where none does.
  double rest_station(const SpeedStageInput& in, const StGraph& graph) const;
  /// The highest speed the road allows anywhere: its speed limits where it gives them, else
  /// speed_qp.v_max.
  double v_top() const { return spec_.road.speed_limit_max(spec_.speed_qp.v_max); }
  /// V_ref at station s: the ego's target speed, kept to the road's limit there.
  double limits_target(double s) const {
    return std::min(spec_.target_speed, spec_.road.speed_limit_at(s, spec_.target_speed));
  }

 private:
  /// The ST graph of the obstacles along in.path (with the followers' time gap) and its grid.
  void build_graph(const SpeedStageInput& in, SpeedStageOutput& out);
  /// Whether `o` overlaps the ego's width laterally, the ego at lateral offset l.
  bool in_path(const PredictedObstacle& o, double l) const;
  /// The nearest car behind in the ego's path, within follower_reach (nullptr: none).
  const PredictedObstacle* follower(const SpeedStageInput& in) const;
  /// The obstacle of region b when it is a car behind the ego in its path (its centre behind the
  /// ego's at the cycle's start, laterally overlapping it; not a yield-only region), else null.
  const PredictedObstacle* behind_in_path(const SpeedStageInput& in, const StBoundary& b) const;
  /// When the DP found no profile: the regions of the cars behind the ego in its path taken
  /// out of out.graph and the search run again (reading 50); out unchanged when there are
  /// none or the search fails without them as well.
  void drop_followers(const SpeedStageInput& in, const SpeedLimits& limits, SpeedStageOutput& out);
  /// The speed QP on the DP's profile; the DP's profile when it fails.
  void solve_qp(const SpeedStageInput& in, const SpeedLimits& limits, SpeedStageOutput& out);

  SpeedStageSpec spec_;
  std::unique_ptr<QpSolver> solver_;
  std::optional<QpWarmStart> warm_;
  DpSpeedSearch dp_search_;       ///< keeps its tables from cycle to cycle
  StSamplingGrid st_grid_spare_;  ///< the last cycle's ST grid, whose storage the next one takes
};

}  // namespace apfplan
