#pragma once

// Every tunable number of apfplan, grouped by stage. The defaults, units, ranges and doc lines
// live in one place, the registry (registry.cc); a Params is only ever made by
// default_params() and changed through set_param(), so a value outside its range cannot exist.
// Equation numbers refer to ../shared/PAPER.md.

namespace apfplan {

enum class Tracking : int { kIdeal = 0, kKinematicBicycle = 1, kKs2 = 2 };
/// The tracking modes whose ego records carry the body's heading and the steering angle.
constexpr bool records_steer(Tracking t) { return t == Tracking::kKinematicBicycle || t == Tracking::kKs2; }
enum class QpBackend : int { kIpm = 0, kIpopt = 1 };
enum class BoundaryField : int { kLanes = 0, kRoad = 1 };
/// The APF guide line beside a passed obstacle: the band potential of issue 14 (walls at the
/// band's edges) or the field's own minimum (U_att + U_rep + U_dyn, the earlier reading).
enum class ApfGuideForm : int { kBand = 0, kField = 1 };

struct ApfParams {           // the improved artificial potential field, Eqs. 5-13
  double k_rep{};            // repulsive gain k_rep (Eqs. 7, 10)
  double d0{};               // influence distance d0 [m]
  double m_d{};              // distance-adjustment constant m_d in k_d(alpha)
  double m_ref{};            // equivalent mass of the reference car M_ref [kg] (k_Mi = M_i/M_ref k_d)
  double eta{};              // road-boundary gain eta (Eq. 9)
  double k_v{};              // relative-velocity gain k_v (Eq. 10)
  double k_a{};              // relative-acceleration gain k_a (Eq. 10)
  double k_att{};            // attraction to the lane centre for the APF guide line
  double moving_speed{};     // obstacles faster than this get U_dyn instead of U_rep [m/s]
  BoundaryField boundary{};  // Eq. 9 measured to the edges of the point's lane, or of the road
  ApfGuideForm guide{};      // the guide line beside a passed obstacle: band walls or field minimum
  double k_band{};           // lower band wall gain (Eq. 7's form, distance from Eq. 4's margin) [m^2]
  double eta_band{};         // upper band wall gain (Eq. 9's form, at safety.gap_max) [m^2]
  double band_lead{};        // the band's walls act at full weight this far before and after an obstacle [m]
  double band_ramp{};        // ... and ease off over this distance beyond [m]
};

struct SamplingParams {      // SL sampling grid (uniform | adaptive)
  double horizon{};          // path planning horizon ahead of the start station [m]
  double ds{};               // station spacing [m]
  double dl{};               // lateral spacing [m]
  double u_max{};            // adaptive mode drops points with U_APF above this
};

struct DpPathParams {        // DP path cost, Eqs. 14-17
  double w1{}, w2{}, w3{};   // smoothness weights on l', l'', l'''
  double w4{};               // safety weight (g = w4 / d_sl)
  double w5{};               // reference (lane centre) weight on l^2
  double d_safe{};           // safety cost acts below this obstacle distance [m]
  double eval_ds{};          // spacing of the cost points along each quintic edge [m]
};

struct CorridorParams {
  double buffer{};           // extra lateral clearance beyond half the ego width [m]
  double lane_window_stations{};  // lanes the DP path uses within this many SL stations
};

struct PathQpParams {        // piecewise-jerk path QP, Eqs. 18-21
  double ds{};               // station spacing [m]
  double w6{}, w7{}, w8{};   // weights on l', l'', l'''
  double w9{};               // traditional guide line (corridor midline) weight
  double w_dp{};             // DP guide line weight
  double w_rrt{};            // RRT guide line weight
  double w10_base{};         // APF guide line base weight
  double w10_gain{};         // c in w10 = w10_base (1 + c U_rep / U_ref)
  double w10_max{};          // clip of w10
  double w10_wall{};         // w10 where a band wall is active (Eq. 20: large where the field is strong)
  double u_ref{};            // U_ref in the adaptive weight
  double dl_max{};           // |l'| bound
  double kappa_max{};        // vehicle curvature limit [1/m]
  double dddl_max{};         // |l'''| bound [1/m^2]
  bool start_funnel{};       // a start beside the corridor widens it back to the start
};

struct RrtParams {           // RRT guide line in the SL free space
  int max_iterations{};      // RRT iterations per cycle (count based, so it is deterministic)
  double range{};            // max extension length in the scaled SL space [m]
  double goal_bias{};        // probability of sampling the goal region
  double l_scale{};          // lateral axis scale of the SL metric
};

struct StParams {            // ST graph
  double horizon{};          // speed planning horizon [s]
  double dt{};               // time step of the ST graph and of the speed QP [s]
  double buffer{};           // extra clearance around obstacle footprints [m]
  double path_step{};        // spacing of the path points tested against the obstacles [m]
  double follow_time_gap{};  // time gap kept behind a car ahead on the path [s]
  double follow_decel{};     // the most braking a car nearer than that gap asks for [m/s^2]
  bool follower_beyond_track{};  // a recorded car behind keeps its region past its recording
};

struct StSamplingParams {    // ST sampling grid (uniform | adaptive), paper Fig. 5 e/f
  double dt{};               // column spacing of the DP speed grid [s]
  double ds{};               // row spacing of the DP speed grid [m]
  double u_max{};            // adaptive mode drops points with U_dyn above this
};

struct DpSpeedParams {       // DP speed cost, Eqs. 22-25
  double w11{};              // speed towards V_ref
  double w12{};              // acceleration
  double w13{};              // jerk
  double w14{};              // obstacle cost
  double rest_decel{};  // V_ref below a rest behind a standing obstacle: a stop at this [m/s^2]
};

struct SpeedQpParams {       // speed QP, Eqs. 26-27
  double w15{};              // distance to the DP profile
  double w16{};              // acceleration
  double w17{};              // jerk
  double v_max{};            // road speed limit [m/s]
  double a_max{};            // acceleration limit [m/s^2]
  double a_min{};            // deceleration limit (negative) [m/s^2]
  double jerk_max{};         // |jerk| limit [m/s^3]
  double lat_acc_max{};      // lateral acceleration limit for the curvature speed limit [m/s^2]
};

struct SolverParams {
  QpBackend backend{};       // ipm (fast, default) | ipopt (reference)
  int max_iterations{};      // iteration cap per QP solve
  double tolerance{};        // optimality tolerance
};

struct PlannerParams {
  double stitch_lateral{};       // replan from the measured state beyond this lateral error [m]
  double stitch_longitudinal{};  // ... or beyond this longitudinal error [m]
  double crossing_speed{};       // obstacles crossing faster than this are left to the speed planner [m/s]
  double time_speed_min{};       // speed floor when placing moving obstacles along the path [m/s]
  double hold_length{};          // length of the lateral-hold path of a stop without a path [m]
  bool use_oncoming{};           // the path stages may use the oncoming lanes
  bool known_tracks{};           // a recorded obstacle is predicted along its recorded track
  bool goal_lane_change{};       // change lanes towards the goal's lane
  bool goal_follow{};  // a car ahead that a goal area in the kept lane lies behind is followed
  bool map_end{};      // barriers at a map's end when the goal has no area (reading 61)
  bool stop_in_lane{};           // a stop across a lane line plans once more inside one lane
  double lane_change_time_gap{}; // time gap a lane change leaves to the cars in the new lane [s]
  double lane_change_gap_min{};  // standstill gap it leaves to them [m]
  double goal_weight{};          // J_ref's weight along a goal area in the kept lane, times w5
  double goal_room_margin{};     // the goal gate keeps the ego centre this far inside a goal area's
                                 // sides [m]
};

struct TrackingParams {      // kinematic bicycle ego and its controllers
  double wheelbase{};        // [m]
  double max_steer{};        // [rad]
  double max_steer_rate{};   // [rad/s]
  double lookahead_base{};   // pure-pursuit lookahead at standstill [m]
  double lookahead_gain{};   // pure-pursuit lookahead per speed [s]
  double speed_kp{};         // speed controller gain [1/s]
  int substeps{};            // integration sub-steps per simulation step
  double ks2_heading_time{};  // ks2 tracking: time to take a heading error away [s]
  double ks2_lateral_time{};  // ks2 tracking: time to take a lateral error away [s]
};

struct VehicleParams {       // the ego's physical limits, beyond the planner's comfortable ones
  double a_emergency{};      // emergency deceleration (negative) [m/s^2]
  double jerk_emergency{};   // jerk of the ramp into a_emergency [m/s^3]
  double steer_rate_max{};   // steering rate limit [rad/s]
  double accel_max{};        // longitudinal acceleration limit [m/s^2]
  double accel_switch_speed{};  // above it the acceleration limit falls as accel_max v_switch / v [m/s]
};

struct SafetyParams {        // the safe lateral gap band, Eq. 4 and Section 2.2
  double gap_min{};          // [m]
  double gap_max{};          // [m]
  double band_min_width{};   // the band [e(v), gap_max] keeps at least this width [m]
  double pass_gap_min{};     // least footprint gap at which a pedestrian or cyclist is passed [m]
  double crossing_time_gap{};  // the ego reaches a crossing one's conflict zone this long after it [s]
  bool yield_to_crossing{};    // the ego never passes ahead of a crossing pedestrian or cyclist
  double side_contact_horizon{};  // side contacts across a lane line count this far ahead [s]
};

struct SimulationParams {
  double duration{};         // [s]
  double dt{};               // planning and simulation step [s]
  int seed{};                // seeds the RRT guide line (per cycle) and random perturbations
  Tracking tracking{};       // ideal | kinematic_bicycle | ks2
};

struct EvalParams {
  double yaw_rate_deadband{};  // yaw-rate sign changes count only beyond this [rad/s]
  double stopped_speed{};      // ego or obstacle at or below this speed stands (safety metrics) [m/s]
  double ttc_horizon{};        // time-to-collision projection horizon [s]
  double ttc_step{};           // time-to-collision projection step [s]
  double ttc_ahead_angle{};    // obstacles within this bearing of the ego's heading are ahead [rad]
  double ttc_behind_angle{};   // obstacles beyond this bearing are behind [rad]
  double time_margin_min{};    // smallest relative time difference `reproduce` calls measured
  double density_sl_ds{};      // sampling-density experiment: SL station spacing [m]
  double density_sl_dl{};      // ... SL lateral spacing [m]
  double density_st_dt{};      // ... ST column spacing [s]
  double density_st_ds{};      // ... ST row spacing [m]
};

struct Params {
  ApfParams apf;
  SamplingParams sampling;
  DpPathParams dp_path;
  CorridorParams corridor;
  PathQpParams path_qp;
  RrtParams rrt;
  StParams st;
  StSamplingParams st_sampling;
  DpSpeedParams dp_speed;
  SpeedQpParams speed_qp;
  SolverParams solver;
  PlannerParams planner;
  TrackingParams tracking;
  VehicleParams vehicle;
  SafetyParams safety;
  SimulationParams simulation;
  EvalParams eval;
};

}  // namespace apfplan
