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
#include "core/planner/trajectory.h"
#include "core/scenario/scenario.h"
#include "core/solver/qp_solver.h"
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

/// ok: path QP and speed QP solved; fallback: a QP failed and the DP result (path or speed)
/// was used; stop: no path or no speed profile: a stop within the deceleration limit.
enum class PlanStatus { kOk, kFallback, kStop };
std::string_view to_string(PlanStatus status);

enum class PathSource { kQp, kDp, kNone };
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
  PathSource path_source = PathSource::kNone;
  SpeedSource speed_source = SpeedSource::kStop;
  QpStatus path_qp_status = QpStatus::kNumericalError;
  QpStatus speed_qp_status = QpStatus::kNumericalError;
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
  FrenetState stitch(const PlanningInput& input, bool& replanned) const;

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
  std::uint64_t cycle_ = 0;
};

/// splitmix64 of the run seed and the cycle index: the RRT seed of one cycle.
std::uint64_t cycle_seed(std::uint64_t run_seed, std::uint64_t cycle);

}  // namespace apfplan
