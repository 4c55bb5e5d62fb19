#pragma once

// The start of a planning cycle (Planner::plan's first step): Apollo's trajectory stitcher,
// the lane edges of this cycle's horizon and the time mapping every stage derives from the
// start, and the path and speed stages' inputs made from it. Plain data in and out.

#include <cstdint>
#include <vector>

#include "core/field/predicted_obstacle.h"
#include "core/field/sampling_grid.h"
#include "core/geometry/frenet.h"
#include "core/geometry/reference_line.h"
#include "core/params/params.h"
#include "core/path/path_stage.h"
#include "core/planner/lane_choice.h"
#include "core/planner/trajectory.h"
#include "core/scenario/scenario.h"
#include "core/speed/dp_speed.h"
#include "core/speed/speed_stage.h"

namespace apfplan {

/// The stitched start and what every stage derives from it.
struct CycleStart {
  FrenetState state;
  bool replanned = true;
  /// The measured ego's lateral distance from the previous trajectory when the cycle
  /// continues it (0 when it replans from the measured state).
  double tracking_error = 0.0;
  double v0 = 0.0;                 ///< the start speed, at least 0
  std::vector<double> lane_edges;  ///< this cycle's road edges and lane lines
  TimeMapping time;
  double clock = 0.0;  ///< the cycle's simulation time [s]
  LaneChoice lane;     ///< the lane kept, J_ref's target, the goal gate, the lateral bounds
  SpeedStart speed_start() const { return {state.s, v0, state.s_ddot}; }
};

/// What stitching reads for a whole run. line and road point at the planner's own copies.
struct StitchSpec {
  const ReferenceLine* line = nullptr;
  const RoadSpec* road = nullptr;
  std::vector<double> lane_edges;  ///< a one-width road's edges and lane lines, increasing [m]
  double ego_width = 0.0;          ///< [m]
  double stitch_lateral = 0.0, stitch_longitudinal = 0.0;  ///< planner.stitch_* [m]
  double horizon = 0.0;                                    ///< sampling.horizon [m]
  double st_horizon = 0.0;                                 ///< st.horizon [s]
  double time_speed_min = 0.0;                             ///< planner.time_speed_min [m/s]
  bool use_oncoming = false;                               ///< planner.use_oncoming
};

StitchSpec stitch_spec(const Params& p, const EgoSpec& ego, const ReferenceLine& line,
                       const RoadSpec& road);

/// The cycle's start: the last trajectory `last` at `time` when the measured `ego` is within
/// the stitch limits of it, else the measured state; its lane edges and time mapping. The
/// lane choice is left to LaneChooser.
CycleStart stitch(const StitchSpec& spec, const Trajectory& last, double time,
                  const CartesianState& ego);

/// The path stage's input on this cycle's start, lane and goal gate.
PathStageInput path_stage_input(const CycleStart& start,
                                const std::vector<PredictedObstacle>& predicted,
                                const LateralPath& previous_path, bool previous_drivable,
                                std::uint64_t cycle);

/// The speed stage's input on this cycle's start and the path stage's products.
SpeedStageInput speed_stage_input(const CycleStart& start,
                                  const std::vector<PredictedObstacle>& predicted,
                                  const PathStageOutput& path);

}  // namespace apfplan
