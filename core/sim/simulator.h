#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/planner/planner.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// The ego at one step of the closed loop, and what its planning cycle reported.
struct EgoRecord {
  double t = 0.0;
  double x = 0.0, y = 0.0, heading = 0.0, speed = 0.0, accel = 0.0, curvature = 0.0;
  double s = 0.0, l = 0.0;
  double steer = 0.0;  ///< kinematic_bicycle and ks2 only [rad]
  PlanStatus status = PlanStatus::kOk;
  PlanReason reason = PlanReason::kNone;
  PathSource path_source = PathSource::kNone;
  SpeedSource speed_source = SpeedSource::kStop;
  bool replanned = false;
  LaneDecision lane;  ///< the cycle's lane: l_ref, and a lane change under way or aborted
  StageTimings ms;
  int samples_total = 0, samples_kept = 0, st_samples_total = 0, st_samples_kept = 0;
};

/// An obstacle at one step, with the clearance measures of DESIGN.md "Metrics".
struct ObstacleRecord {
  double t = 0.0;
  std::string id;
  ObstacleKind kind = ObstacleKind::kVehicle;
  double x = 0.0, y = 0.0, heading = 0.0, speed = 0.0, length = 0.0, width = 0.0;
  double s = 0.0, l = 0.0;
  bool overlap = false;     ///< longitudinal extents [s -/+ L/2] of ego and obstacle intersect
  double lateral_gap = 0.0; ///< |l_ego - l_obs| - (W_ego + W_obs)/2; meaningful when overlap
  double distance = 0.0;    ///< least distance between the footprints, 0 when they intersect
  /// The obstacle exists at this step (ObstacleSpec::exists_at). An absent one's record keeps
  /// only t, id, kind and size: it is in no measure, metric or figure.
  bool present = true;
};

/// The obstacle touches the ego at this step (a collision step counts any such obstacle).
inline bool touching(const ObstacleRecord& o) { return o.present && o.distance <= 0.0; }

struct SimulationResult {
  std::vector<EgoRecord> ego;            ///< one per step, t = 0, dt, ..., duration
  std::vector<ObstacleRecord> obstacles; ///< one per step and obstacle
  int collisions = 0;                    ///< steps with an obstacle footprint touching the ego's
};

/// The clearance measures between the ego (centre s, l in the Frenet frame; x, y, heading in
/// the plane) and an obstacle, as DESIGN.md defines them.
void measure_clearance(const EgoSpec& ego_size, double ego_s, double ego_l, double ego_x,
                       double ego_y, double ego_heading, ObstacleRecord& obstacle);

/// The closed loop of DESIGN.md: every simulation.dt the planner sees the ego's state and the
/// obstacles' current states, plans, and the ego follows the plan for one step (`ideal`: it is
/// where the trajectory says at t + dt; `kinematic_bicycle`: pure pursuit on the trajectory
/// and a speed controller drive a kinematic bicycle with steering and acceleration limits;
/// `ks2`: CommonRoad's KS model of vehicle 2, inputs held over each step, tracks the plan, and
/// x, y is its footprint's centre, heading its body's orientation, speed its rear axle's).
/// Deterministic: the same scenario, parameters and config give the same result.
class Simulator {
 public:
  Simulator(const Scenario& scenario, const Params& params, const PlannerConfig& config);

  /// inputs_seen (optional) receives the planner's input of every step, for replaying.
  SimulationResult run(std::vector<PlanningInput>* inputs_seen = nullptr);

  /// For `apfplan plan --at T`: runs the loop until the first step at or after T and returns
  /// that step's planning result with its debug layers (and the states the planner saw).
  PlanningResult run_until(double t, PlanningInput& input_seen);

 private:
  struct EgoState {
    CartesianState state;
    double steer = 0.0;
  };
  EgoState initial_ego() const;
  PlanningInput input_at(double t, const EgoState& ego) const;
  EgoState advance(const EgoState& ego, const Trajectory& traj, double t, double dt) const;
  EgoState advance_ks2(const EgoState& ego, const Trajectory& traj, double t, double dt) const;

  const Scenario& scenario_;
  Params params_;
  PlannerConfig config_;
};

}  // namespace apfplan
