#include "core/params/registry.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace apfplan {

namespace {

#define APFPLAN_REAL(path, unit, def, lo, hi, doc)                                  \
  ParamSpec {                                                                       \
    #path, unit, ParamType::kReal, def, lo, hi, doc, {},                            \
        [](const Params& p) { return static_cast<double>(p.path); },               \
        [](Params& p, double v) { p.path = v; }                                     \
  }
#define APFPLAN_INT(path, unit, def, lo, hi, doc)                                   \
  ParamSpec {                                                                       \
    #path, unit, ParamType::kInteger, def, lo, hi, doc, {},                         \
        [](const Params& p) { return static_cast<double>(p.path); },               \
        [](Params& p, double v) { p.path = static_cast<int>(v); }                   \
  }
#define APFPLAN_CHOICE(path, def, doc, ...)                                         \
  ParamSpec {                                                                       \
    #path, "", ParamType::kChoice, def, 0, std::size({__VA_ARGS__}) - 1.0, doc,     \
        {__VA_ARGS__},                                                              \
        [](const Params& p) { return static_cast<double>(static_cast<int>(p.path)); }, \
        [](Params& p, double v) { p.path = static_cast<decltype(p.path)>(static_cast<int>(v)); } \
  }

// The parameters, one function per group (the groups as in Params, the order in which
// `apfplan params` lists them).
// clang-format off
// Improved APF, Eqs. 5-13
std::vector<ParamSpec> apf_params() {
  return {
    APFPLAN_REAL(apf.k_rep, "1", 1.0, 0.0, 1e6, "repulsive gain k_rep of U_rep and U_dyn (Eqs. 7, 10)"),
    APFPLAN_REAL(apf.d0, "m", 40.0, 30.0, 60.0, "influence distance d0 of the repulsive fields (paper: 30-60 m)"),
    APFPLAN_REAL(apf.m_d, "1", 0.6, 0.0, 10.0, "constant m_d of the distance factor k_d(alpha) (paper: 0.6)"),
    APFPLAN_REAL(apf.m_ref, "kg", 501.75, 1.0, 1e6, "reference equivalent mass M_ref in k_Mi = k_d M_i / M_ref (reading; default: a 1500 kg car at rest, Eq. 6)"),
    APFPLAN_REAL(apf.eta, "1", 5.0, 0.0, 1e6, "road-boundary gain eta of U_b (Eq. 9; paper: 5)"),
    APFPLAN_REAL(apf.k_v, "s^2/m^2", 0.01, 0.0, 1e6, "relative-velocity gain k_v of U_dyn (Eq. 10)"),
    APFPLAN_REAL(apf.k_a, "s^4/m^2", 0.01, 0.0, 1e6, "relative-acceleration gain k_a of U_dyn (Eq. 10)"),
    APFPLAN_REAL(apf.k_att, "1/m^2", 10.0, 0.0, 1e6, "attraction to the lane centre, U_att = k_att l^2 / 2, of the APF guide line (reading)"),
    APFPLAN_CHOICE(apf.boundary, 0, "U_b (Eq. 9) measured to the boundaries of the sample's own lane (lanes, default; reading: thins samples around lane lines, as the paper's Fig. 5 describes) or to the road edges l_lb, l_ub (road: the formula as written); +inf outside the road band either way", "lanes", "road"),
    APFPLAN_CHOICE(apf.guide, 0, "APF guide line beside a passed obstacle: band (default; reading, issue 14: the minimum of U_att plus walls at Eq. 4's margin e(v) and at safety.gap_max, placed by the obstacle's equivalent mass) or field (the minimum of U_att + U_rep + U_dyn in the corridor, the earlier reading)", "band", "field"),
    APFPLAN_REAL(apf.k_band, "m^2", 7.5, 1e-6, 1e6, "gain of the band's lower wall, 1/2 k_band (k_Mi/delta - 1/d0)^2 with delta the gap above Eq. 4's margin e(v) (Eq. 7's strip-leaf form; reading). Calibrated on the training suite (README, Calibration)"),
    APFPLAN_REAL(apf.eta_band, "m^2", 140.0, 1e-6, 1e6, "gain of the band's upper wall, 1/2 eta_band / (gap_max - gap)^2 (Eq. 9's form; reading)"),
    APFPLAN_REAL(apf.band_lead, "m", 3.0, 0.0, 50.0, "the band's walls act at full weight w10_wall this far before and after the footprints overlap along s"),
    APFPLAN_REAL(apf.band_ramp, "m", 0.0, 0.0, 100.0, "beyond band_lead the band's weight eases from w10_wall to w10_base over this distance (smoothstep); the corridor leaves room for the band over band_lead + band_ramp"),
    APFPLAN_REAL(apf.moving_speed, "m/s", 0.1, 0.0, 10.0, "obstacles faster than this are dynamic (U_dyn), the others static (U_rep)"),
  };
}

// SL sampling
std::vector<ParamSpec> sampling_params() {
  return {
    APFPLAN_REAL(sampling.horizon, "m", 80.0, 10.0, 300.0, "path planning horizon ahead of the start station"),
    APFPLAN_REAL(sampling.ds, "m", 20.0, 1.0, 50.0, "SL grid station spacing"),
    APFPLAN_REAL(sampling.dl, "m", 0.25, 0.05, 2.0, "SL grid lateral spacing"),
    APFPLAN_REAL(sampling.u_max, "1", 2.8, 0.0, 1e9, "adaptive sampling drops SL points with U_APF above this"),
  };
}

// DP path, Eqs. 14-17
std::vector<ParamSpec> dp_path_params() {
  return {
    APFPLAN_REAL(dp_path.w1, "1", 200.0, 0.0, 1e9, "DP path weight w1 on l'^2"),
    APFPLAN_REAL(dp_path.w2, "m^2", 100.0, 0.0, 1e9, "DP path weight w2 on l''^2"),
    APFPLAN_REAL(dp_path.w3, "m^4", 100.0, 0.0, 1e9, "DP path weight w3 on l'''^2"),
    APFPLAN_REAL(dp_path.w4, "m", 1.0, 0.0, 1e9, "DP path safety weight w4 in g = w4 / d_sl (reading)"),
    APFPLAN_REAL(dp_path.w5, "1/m^2", 0.25, 0.0, 1e9, "DP path weight w5 on l^2 (lane centre)"),
    APFPLAN_REAL(dp_path.d_safe, "m", 2.0, 0.0, 50.0, "DP path safety cost acts below this distance to an obstacle"),
    APFPLAN_REAL(dp_path.eval_ds, "m", 1.0, 0.1, 10.0, "spacing of the cost points along each quintic DP edge"),
  };
}

// Corridor
std::vector<ParamSpec> corridor_params() {
  return {
    APFPLAN_REAL(corridor.buffer, "m", 0.2, 0.0, 5.0, "extra lateral clearance of the corridor beyond the ego footprint"),
    APFPLAN_REAL(corridor.lane_window_stations, "1", 2.0, 0.0, 20.0, "the corridor (and the APF guide line's attraction) takes the lanes the DP path's footprint uses within this many SL stations ahead, at least the ego length (reading)"),
  };
}

// Path QP, Eqs. 18-21
std::vector<ParamSpec> path_qp_params() {
  return {
    APFPLAN_REAL(path_qp.ds, "m", 0.4, 0.05, 5.0, "path QP station spacing"),
    APFPLAN_REAL(path_qp.w6, "1", 1.0, 0.0, 1e9, "path QP weight w6 on l'^2"),
    APFPLAN_REAL(path_qp.w7, "m^2", 500.0, 0.0, 1e9, "path QP weight w7 on l''^2"),
    APFPLAN_REAL(path_qp.w8, "m^4", 2e5, 0.0, 1e9, "path QP weight w8 on l'''^2"),
    APFPLAN_REAL(path_qp.w9, "1/m^2", 10.0, 0.0, 1e9, "traditional guide line (corridor midline) weight w9, constant (Eq. 18)"),
    APFPLAN_REAL(path_qp.w_dp, "1/m^2", 1.0, 0.0, 1e9, "DP guide line weight"),
    APFPLAN_REAL(path_qp.w_rrt, "1/m^2", 1.0, 0.0, 1e9, "RRT guide line weight"),
    APFPLAN_REAL(path_qp.w10_base, "1/m^2", 0.5, 0.0, 1e9, "APF guide line base weight w10 (Eq. 19)"),
    APFPLAN_REAL(path_qp.w10_gain, "1", 20.0, 0.0, 1e9, "c in w10 = w10_base (1 + c U_rep / U_ref) (reading)"),
    APFPLAN_REAL(path_qp.w10_max, "1/m^2", 20.0, 0.0, 1e9, "upper clip of the adaptive weight w10"),
    APFPLAN_REAL(path_qp.w10_wall, "1/m^2", 750.0, 0.0, 1e9, "APF guide line weight w10 at stations where a band wall is active (Eq. 20: large where the field is strong)"),
    APFPLAN_REAL(path_qp.u_ref, "1", 2.0, 1e-9, 1e9, "U_ref in the adaptive weight w10"),
    APFPLAN_REAL(path_qp.dl_max, "1", 0.5, 0.01, 2.0, "bound on |l'| (heading relative to the road)"),
    APFPLAN_REAL(path_qp.kappa_max, "1/m", 0.2, 0.001, 1.0, "vehicle curvature limit; bounds l'' with the reference curvature"),
    APFPLAN_REAL(path_qp.dddl_max, "1/m^2", 0.1, 1e-4, 100.0, "bound on |l'''|"),
    APFPLAN_CHOICE(path_qp.start_funnel, 1, "a start beside the corridor's first interval (a recorded initial state beside the band, a start after a fallback) widens the bounds from the start back to the corridor along a rest-to-rest move of bang-bang jerk 10 % longer than path_qp.kappa_max and dddl_max allow (yes, default; reading 58: without it such a QP is infeasible and the cycle falls back to the DP path) or not (no)", "no", "yes"),
  };
}

// RRT guide line
std::vector<ParamSpec> rrt_params() {
  return {
    APFPLAN_INT(rrt.max_iterations, "1", 3000, 10, 1000000, "RRT iterations per cycle (count based: deterministic)"),
    APFPLAN_REAL(rrt.range, "m", 6.0, 0.1, 100.0, "RRT extension length in the scaled SL space"),
    APFPLAN_REAL(rrt.goal_bias, "1", 0.1, 0.0, 1.0, "RRT probability of sampling the goal region"),
    APFPLAN_REAL(rrt.l_scale, "1", 4.0, 0.1, 100.0, "lateral scale of the SL metric RRT plans in"),
  };
}

// ST graph
std::vector<ParamSpec> st_params() {
  return {
    APFPLAN_REAL(st.horizon, "s", 8.0, 1.0, 30.0, "speed planning horizon"),
    APFPLAN_REAL(st.dt, "s", 0.1, 0.01, 1.0, "ST graph and speed QP time step"),
    APFPLAN_REAL(st.path_step, "m", 0.1, 0.01, 5.0, "the ST graph tests the path against the obstacles every this (each first and last hit then refined by bisection)"),
    APFPLAN_REAL(st.follow_time_gap, "s", 0.3, 0.0, 10.0, "behind a car ahead on the path the speed planner keeps this time gap: the car's speed along the road times it, beyond the ST region's margin (Apollo's follow distance), or the middle of the space to the car behind when that is less; 0: none. Calibrated on ../shared/commonroad/real (results/commonroad/follow_gap, 0 to 1.5 s: 0.3 s has the most ok cycles of the gaps without an at-fault run for three of the four guide lines and solves as many files as any but 0.6 s with st.follow_decel 0.5, which solves one more with the RRT and has 0.8-3.2 points fewer ok cycles with the others)"),
    APFPLAN_REAL(st.follow_decel, "m/s^2", 0.25, 0.05, 10.0, "a car ahead nearer than st.follow_time_gap (a cut-in) asks for no more braking than this (after a ramp at speed_qp.jerk_max) to open the gap again; calibrated on ../shared/commonroad/real (up to 3e8bab9 0.25 did better than 0.5 and 1 at every time gap tried; since 7fb7775 not at 0.6 s, where 0.5 solves one more file with the RRT)"),
    APFPLAN_CHOICE(st.follower_beyond_track, 0, "whether the ST region of a recorded car behind the ego in its path goes on past the end of its recording, along its track's constant-velocity continuation (yes) or ends with it (no, default; reading 57: a car slowing behind a queue when its recording ends would otherwise run on into the ego standing in the queue)", "no", "yes"),
    APFPLAN_REAL(st.buffer, "m", 0.1, 0.0, 10.0, "extra clearance of ST regions beyond half the ego width (keep it below corridor.buffer, or a path the corridor allows counts as a collision)"),
  };
}

// ST sampling
std::vector<ParamSpec> st_sampling_params() {
  return {
    APFPLAN_REAL(st_sampling.dt, "s", 0.5, 0.05, 4.0, "DP speed grid column spacing"),
    APFPLAN_REAL(st_sampling.ds, "m", 0.25, 0.05, 10.0, "DP speed grid row spacing (the DP resolves a in steps of ds / dt^2)"),
    APFPLAN_REAL(st_sampling.u_max, "1", 4.0, 0.0, 1e9, "adaptive ST sampling drops points with U_dyn above this"),
  };
}

// DP speed, Eqs. 22-25
std::vector<ParamSpec> dp_speed_params() {
  return {
    APFPLAN_REAL(dp_speed.w11, "s^2/m^2", 1.0, 0.0, 1e9, "DP speed weight w11 on (v - V_ref)^2"),
    APFPLAN_REAL(dp_speed.w12, "s^4/m^2", 1.0, 0.0, 1e9, "DP speed weight w12 on a^2"),
    APFPLAN_REAL(dp_speed.w13, "s^6/m^2", 0.1, 0.0, 1e9, "DP speed weight w13 on jerk^2"),
    APFPLAN_REAL(dp_speed.w14, "1", 100.0, 0.0, 1e9, "DP speed weight w14 on the obstacle cost (Eq. 25)"),
    APFPLAN_REAL(dp_speed.rest_decel, "m/s^2", 2.0, 0.0, 10.0, "behind an obstacle that stands in the path at the horizon's end, V_ref (Eq. 22) at a station is at most the speed from which a stop at this deceleration ends at the obstacle's follow bound (reading 56: otherwise the cheapest profile to a forced stop crawls, paying (v - V_ref)^2 at every step it stands); 0: off. Default: half of |speed_qp.a_min|, the comfortable braking of reading 41"),
  };
}

// Speed QP, Eqs. 26-27
std::vector<ParamSpec> speed_qp_params() {
  return {
    APFPLAN_REAL(speed_qp.w15, "1/m^2", 1.0, 0.0, 1e9, "speed QP weight w15 on (s - s_dp)^2"),
    APFPLAN_REAL(speed_qp.w16, "s^4/m^2", 1.0, 0.0, 1e9, "speed QP weight w16 on a^2"),
    APFPLAN_REAL(speed_qp.w17, "s^6/m^2", 1.0, 0.0, 1e9, "speed QP weight w17 on jerk^2"),
    APFPLAN_REAL(speed_qp.v_max, "m/s", 16.7, 0.1, 70.0, "road speed limit"),
    APFPLAN_REAL(speed_qp.a_max, "m/s^2", 2.0, 0.1, 10.0, "acceleration limit"),
    APFPLAN_REAL(speed_qp.a_min, "m/s^2", -4.0, -10.0, -0.1, "deceleration limit (negative)"),
    APFPLAN_REAL(speed_qp.jerk_max, "m/s^3", 4.0, 0.1, 100.0, "|jerk| limit"),
    APFPLAN_REAL(speed_qp.lat_acc_max, "m/s^2", 2.5, 0.1, 20.0, "lateral acceleration limit, v <= sqrt(a_lat / |kappa|)"),
  };
}

// QP back end
std::vector<ParamSpec> solver_params() {
  return {
    APFPLAN_CHOICE(solver.backend, 0, "QP back end: ipm (banded interior point, default) or ipopt (reference)", "ipm", "ipopt"),
    APFPLAN_INT(solver.max_iterations, "1", 100, 1, 10000, "iteration cap per QP solve"),
    APFPLAN_REAL(solver.tolerance, "1", 1e-8, 1e-14, 1e-2, "QP optimality tolerance"),
  };
}

// Planning cycle
std::vector<ParamSpec> planner_params() {
  return {
    APFPLAN_REAL(planner.stitch_lateral, "m", 0.5, 0.0, 10.0, "replan from the measured state beyond this lateral error to the last trajectory"),
    APFPLAN_REAL(planner.crossing_speed, "m/s", 0.5, 0.0, 100.0, "obstacles moving across the road faster than this are not path obstacles; the speed planner yields to them"),
    APFPLAN_REAL(planner.stitch_longitudinal, "m", 2.5, 0.0, 50.0, "replan from the measured state beyond this longitudinal error"),
    APFPLAN_REAL(planner.time_speed_min, "m/s", 1.0, 0.01, 20.0, "the path stages place moving obstacles where they are when the ego gets there at its current speed, but at least this speed (a stopped ego still sees them move)"),
    APFPLAN_REAL(planner.hold_length, "m", 1.0, 0.1, 100.0, "length of the path that holds the lateral offset when a cycle finds no path and the ego is not on the last one"),
    APFPLAN_CHOICE(planner.use_oncoming, 0, "whether the path stages may use the road's oncoming lanes (road.oncoming_left / oncoming_right, from CommonRoad's opposite-direction lanelets) to overtake: no (default; reading: they stay the road's edge for planning, their traffic stays real) or yes", "no", "yes"),
    APFPLAN_CHOICE(planner.known_tracks, 1, "how the planner predicts an obstacle whose motion is a recorded track (a CommonRoad file's dynamic obstacle; its format calls such a trajectory known behaviour, a TrajectoryPrediction): along that track (yes, default; reading 52: its position and heading at every time of the horizon, at constant Frenet velocity after its last state) or at constant Frenet velocity from its current state, as every other obstacle (no). Obstacles that do not exist yet stay unknown either way", "no", "yes"),
    APFPLAN_CHOICE(planner.goal_lane_change, 1, "whether the planner changes lanes towards a goal whose areas lie in another lane (yes, default: the lane J_ref pulls towards and the corridor keeps moves one lane at a time when the gap there is accepted; no: it keeps the reference line's lane)", "no", "yes"),
    APFPLAN_CHOICE(planner.map_end, 1, "whether the planner sees a map's road end (road.ends) as standing barriers across it, one per lane, when the goal has no area (yes, default; reading 61: a goal of time only is met wherever the ego is then, and past the map's last lanelet nothing is drivable, so the speed planner stops before it) or not (no: the road runs on past the map)", "no", "yes"),
    APFPLAN_CHOICE(planner.goal_follow, 1, "whether a car ahead that a goal area in the kept lane lies behind is followed instead of passed (yes, default; reading 55: a vehicle or truck ahead of the ego in that lane, moving or standing, whose rear will be at or beyond the area's start when the goal's interval opens, along its prediction, is left to the speed planner, which follows it, until the interval has passed) or passed like any other (no)", "no", "yes"),
    APFPLAN_CHOICE(planner.stop_in_lane, 1, "whether a cycle whose speed profile comes to rest with the ego across a lane line plans its path once more with the corridor held inside the lane of the ego's centre at the stop, and takes that plan when it rests inside one lane (yes, default; core/planner/stop_settle.h) or keeps the first plan (no)", "no", "yes"),
    APFPLAN_REAL(planner.lane_change_time_gap, "s", 0.5, 0.0, 10.0, "a lane change starts only when every car in the new lane leaves the ego this time gap, plus lane_change_gap_min and the difference of two comfortable stops at speed_qp.a_min (ahead: the ego follows it; behind: it follows the ego); it is aborted while the ego is still in its lane when half of that is no longer left"),
    APFPLAN_REAL(planner.lane_change_gap_min, "m", 2.0, 0.0, 50.0, "the standstill gap of a lane change's gap check (IDM's s0)"),
    APFPLAN_REAL(planner.goal_room_margin, "m", 0.2, 0.0, 100.0, "the goal's lateral room (reading 44): J_ref's pull and the corridor's gate keep the ego centre this far inside a goal area's sides, but at most a quarter of the area's width (a large value: always the quarter). Calibrated on ../shared/commonroad/real"),
    APFPLAN_REAL(planner.goal_weight, "1", 100.0, 1.0, 1e6, "along the stations of a goal area in the kept lane the DP path's J_ref (w5 (l - l_ref)^2, pulling to the area's middle there) weighs this many times as much, so the path passes through the area unless an obstacle is in the way (reading 44)"),
  };
}

// Ego tracking (kinematic_bicycle, ks2)
std::vector<ParamSpec> tracking_params() {
  return {
    APFPLAN_REAL(tracking.wheelbase, "m", 2.8, 0.5, 10.0, "ego wheelbase of the kinematic bicycle"),
    APFPLAN_REAL(tracking.max_steer, "rad", 0.6, 0.01, 1.5, "steering angle limit"),
    APFPLAN_REAL(tracking.max_steer_rate, "rad/s", 0.8, 0.01, 20.0, "steering rate limit"),
    APFPLAN_REAL(tracking.lookahead_base, "m", 4.0, 0.1, 50.0, "pure-pursuit lookahead at standstill"),
    APFPLAN_REAL(tracking.lookahead_gain, "s", 0.5, 0.0, 10.0, "pure-pursuit lookahead growth with speed"),
    APFPLAN_REAL(tracking.speed_kp, "1/s", 1.5, 0.0, 100.0, "speed controller gain"),
    APFPLAN_INT(tracking.substeps, "1", 10, 1, 1000, "integration sub-steps of the kinematic bicycle per simulation step"),
    APFPLAN_REAL(tracking.ks2_heading_time, "s", 0.6, 0.01, 10.0, "ks2 tracking: the centre's heading error against the plan is taken away at this time constant (at least three steps)"),
    APFPLAN_REAL(tracking.ks2_lateral_time, "s", 1.5, 0.01, 30.0, "ks2 tracking: the lateral error against the plan is taken away at this time constant (at least ks2_heading_time)"),
  };
}

// The ego's physical limits
std::vector<ParamSpec> vehicle_params() {
  return {
    APFPLAN_REAL(vehicle.a_emergency, "m/s^2", -8.0, -15.0, -0.1, "emergency deceleration (negative, at most speed_qp.a_min): a cycle whose comfortable profiles all touch an obstacle brakes at it"),
    APFPLAN_REAL(vehicle.jerk_emergency, "m/s^3", 40.0, 0.1, 1000.0, "jerk of the ramp into vehicle.a_emergency (default: 0.2 s from 0 to -8 m/s^2, a brake system's pressure build-up)"),
    APFPLAN_REAL(vehicle.accel_max, "m/s^2", 11.5, 0.1, 50.0, "the ego's longitudinal acceleration limit (default: CommonRoad's vehicle 2); with accel_switch_speed it caps speed_qp.a_max where the road lets the ego go faster than accel_max accel_switch_speed / speed_qp.a_max"),
    APFPLAN_REAL(vehicle.accel_switch_speed, "m/s", 7.319, 0.1, 100.0, "above this speed the acceleration limit falls as vehicle.accel_max accel_switch_speed / v (CommonRoad's v_switch of vehicle 2, whose engine limits it)"),
    APFPLAN_REAL(vehicle.steer_rate_max, "rad/s", 0.4, 0.01, 10.0, "steering rate limit (default: CommonRoad's vehicle 2, the KS2 benchmark's): the path QP bounds |l'''| by steer_rate_max / (tracking.wheelbase v) at the speed the path is driven (reading)"),
  };
}

// Safety band, Eq. 4
std::vector<ParamSpec> safety_params() {
  return {
    APFPLAN_REAL(safety.gap_min, "m", 0.87, 0.0, 10.0, "lower end of the safe lateral gap band (paper: 0.87 m)"),
    APFPLAN_REAL(safety.gap_max, "m", 1.25, 0.0, 10.0, "upper end of the safe lateral gap band (paper: 1.25 m)"),
    APFPLAN_REAL(safety.band_min_width, "m", 0.1, 0.01, 1.0, "the safe band [e(v), gap_max] keeps at least this width: above about 100 km/h, where Eq. 4's e(v) reaches gap_max, its upper end moves up (reading)"),
    APFPLAN_REAL(safety.pass_gap_min, "m", 0.74, 0.0, 5.0, "least footprint gap at which the ego passes a pedestrian or cyclist; nearer, its ST region blocks (follow or yield). Default: Eq. 4's e(v) at v = 0, below which Eq. 4 read for speed allows no speed"),
    APFPLAN_REAL(safety.side_contact_horizon, "s", 2.0, 0.0, 30.0, "the contact check (comfortable or emergency stop) counts a predicted contact with a car beside the ego or faster than it, not only one the ego runs into, where the ego is then not inside one lane (a side contact it is at fault for), up to this far ahead: beyond it the constant-velocity prediction of a car beside is not trusted; 0: never. Calibrated on apfplan stress --count 300 --seed 4242 and ../shared/commonroad/real: 1 and 2 s both 7 at-fault runs (9 at 0), 3 s one more collision and up to 2 points fewer ok cycles on the real files"),
    APFPLAN_REAL(safety.crossing_time_gap, "s", 1.0, 0.0, 10.0, "a crossing pedestrian's or cyclist's ST region lasts this long after it has left the ego's path (post-encroachment time; below 1 s is a serious conflict)"),
    APFPLAN_CHOICE(safety.yield_to_crossing, 1, "whether the DP speed search never places the ego ahead of a crossing pedestrian's or cyclist's ST region (it yields, as Apollo's speed decider stops for pedestrians), unless the ego is already at or past the region when it first appears (yes, default) or it may pass ahead of it, speeding up to the road limit (no)", "no", "yes"),
  };
}

// Closed-loop simulation
std::vector<ParamSpec> simulation_params() {
  return {
    APFPLAN_REAL(simulation.duration, "s", 20.0, 0.1, 3600.0, "simulated time"),
    APFPLAN_REAL(simulation.dt, "s", 0.1, 0.001, 1.0, "planning and simulation step (10 Hz)"),
    APFPLAN_INT(simulation.seed, "1", 1, 0, 2147483647, "seed of the RRT guide line and of random perturbations"),
    APFPLAN_CHOICE(simulation.tracking, 0, "ego tracking: ideal (trajectory at t + dt), kinematic_bicycle (pure pursuit) or ks2 (CommonRoad's KS model of vehicle 2, inputs constant over each step: what CommonRoad's feasibility check asks; the default of imported CommonRoad scenarios)", "ideal", "kinematic_bicycle", "ks2"),
  };
}

// Evaluation
std::vector<ParamSpec> eval_params() {
  return {
    APFPLAN_REAL(eval.yaw_rate_deadband, "rad/s", 0.02, 0.0, 10.0, "yaw-rate sign changes count only beyond this dead band"),
    APFPLAN_REAL(eval.stopped_speed, "m/s", 0.05, 0.0, 5.0, "safety metrics: the ego or an obstacle at or below this speed stands (nuPlan: 0.05 m/s)"),
    APFPLAN_REAL(eval.ttc_horizon, "s", 3.0, 0.1, 20.0, "time to collision: ego and obstacles projected at constant velocity up to this horizon (nuPlan: 3 s)"),
    APFPLAN_REAL(eval.ttc_step, "s", 0.1, 0.01, 1.0, "time to collision: projection step (nuPlan: 0.1 s)"),
    APFPLAN_REAL(eval.ttc_ahead_angle, "rad", 0.3490658503988659, 0.0, 3.141592653589793, "time to collision: an obstacle whose bearing from the ego's rear axle is within this of its heading is ahead (nuPlan: 20 deg)"),
    APFPLAN_REAL(eval.ttc_behind_angle, "rad", 2.6179938779914944, 0.0, 3.141592653589793, "time to collision: beyond this bearing an obstacle is behind and never counts (nuPlan: 150 deg)"),
    APFPLAN_REAL(eval.time_margin_min, "1", 0.1, 0.0, 1.0, "reproduce: a uniform/adaptive time ratio within this share of 1 (or within the spread of the repeats, if larger) reads 'no difference measured' (default: above the 1.01-1.05 the apf ratio moved between invocations on a loaded 2-core machine, far below the paper's 3.66)"),
    APFPLAN_REAL(eval.density_sl_ds, "m", 2.0, 1.0, 50.0, "reproduce, sampling-density experiment: SL station spacing of the dense grid (reading: ten times the calibrated density; the behaviour runs keep sampling.ds)"),
    APFPLAN_REAL(eval.density_sl_dl, "m", 0.25, 0.05, 2.0, "reproduce, sampling-density experiment: SL lateral spacing of the dense grid (the calibrated quarter metre)"),
    APFPLAN_REAL(eval.density_st_dt, "s", 0.25, 0.05, 4.0, "reproduce, sampling-density experiment: ST column spacing of the dense grid (twice the calibrated columns; the behaviour runs keep st_sampling.dt)"),
    APFPLAN_REAL(eval.density_st_ds, "m", 0.0625, 0.01, 10.0, "reproduce, sampling-density experiment: ST row spacing of the dense grid (four times the calibrated rows: ds / dt^2 stays at the calibrated 1 m/s^2)"),
  };
}
// clang-format on

std::vector<ParamSpec> make_registry() {
  std::vector<ParamSpec> registry;
  for (auto* group :
       {&apf_params, &sampling_params, &dp_path_params, &corridor_params, &path_qp_params,
        &rrt_params, &st_params, &st_sampling_params, &dp_speed_params, &speed_qp_params,
        &solver_params, &planner_params, &tracking_params, &vehicle_params, &safety_params,
        &simulation_params, &eval_params}) {
    const std::vector<ParamSpec> specs = group();
    registry.insert(registry.end(), specs.begin(), specs.end());
  }
  return registry;
}

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string range_text(const ParamSpec& spec) {
  // Appended piecewise: g++ 12 gives a false -Wrestrict on "[" + std::string&& (GCC PR 105651).
  std::string out = "[";
  out += format_number(spec.min_value);
  out += ", ";
  out += format_number(spec.max_value);
  out += "]";
  if (spec.unit != "1" && !spec.unit.empty()) {
    out += " ";
    out += spec.unit;
  }
  return out;
}

}  // namespace

const std::vector<ParamSpec>& param_registry() {
  static const std::vector<ParamSpec> registry = make_registry();
  return registry;
}

const ParamSpec* find_param(std::string_view name) {
  for (const auto& spec : param_registry()) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

Params default_params() {
  Params params;
  for (const auto& spec : param_registry()) spec.set(params, spec.default_value);
  return params;
}

Status set_param(Params& params, std::string_view name, double value) {
  const ParamSpec* spec = find_param(name);
  if (spec == nullptr) {
    return Error{std::string(name) + ": unknown parameter (apfplan params lists them)"};
  }
  if (!std::isfinite(value)) {
    return Error{std::string(name) + ": must be a finite number (got " + format_number(value) + ")"};
  }
  if (spec->type != ParamType::kReal && std::floor(value) != value) {
    return Error{std::string(name) + ": must be an integer (got " + format_number(value) + ")"};
  }
  if (value < spec->min_value || value > spec->max_value) {
    if (spec->type == ParamType::kChoice) {
      return Error{std::string(name) + ": unknown choice index " + format_number(value)};
    }
    return Error{std::string(name) + ": must be in " + range_text(*spec) + " (got " +
                 format_number(value) + ")"};
  }
  spec->set(params, value);
  return Status::Ok();
}

Status set_param_text(Params& params, std::string_view name, std::string_view text) {
  const ParamSpec* spec = find_param(name);
  if (spec == nullptr) {
    return Error{std::string(name) + ": unknown parameter (apfplan params lists them)"};
  }
  if (spec->type == ParamType::kChoice) {
    for (std::size_t i = 0; i < spec->choices.size(); ++i) {
      if (spec->choices[i] == text) return set_param(params, name, static_cast<double>(i));
    }
    std::string expected;
    for (const auto& c : spec->choices) expected += (expected.empty() ? "" : " | ") + std::string(c);
    return Error{std::string(name) + ": must be one of " + expected + " (got '" + std::string(text) +
                 "')"};
  }
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || text.empty()) {
    return Error{std::string(name) + ": expected a number, got '" + std::string(text) + "'"};
  }
  return set_param(params, name, value);
}

Status check_params(const Params& params) {
  if (!(params.safety.gap_min < params.safety.gap_max)) {
    return Error{"safety.gap_min: must be < safety.gap_max = " +
                 format_number(params.safety.gap_max) + " m (got " +
                 format_number(params.safety.gap_min) + ")"};
  }
  if (!(params.speed_qp.a_min < 0.0)) {
    return Error{"speed_qp.a_min: must be < 0 m/s^2 (got " + format_number(params.speed_qp.a_min) +
                 ")"};
  }
  if (!(params.vehicle.a_emergency <= params.speed_qp.a_min)) {
    return Error{"vehicle.a_emergency: must be <= speed_qp.a_min = " +
                 format_number(params.speed_qp.a_min) + " m/s^2 (got " +
                 format_number(params.vehicle.a_emergency) + ")"};
  }
  if (!(params.speed_qp.a_max > 0.0)) {
    return Error{"speed_qp.a_max: must be > 0 m/s^2 (got " + format_number(params.speed_qp.a_max) +
                 ")"};
  }
  if (!(params.eval.ttc_step <= params.eval.ttc_horizon)) {
    return Error{"eval.ttc_step: must be <= eval.ttc_horizon = " +
                 format_number(params.eval.ttc_horizon) + " s (got " +
                 format_number(params.eval.ttc_step) + ")"};
  }
  if (!(params.simulation.dt <= params.simulation.duration)) {
    return Error{"simulation.duration: must be >= simulation.dt = " +
                 format_number(params.simulation.dt) + " s (got " +
                 format_number(params.simulation.duration) + ")"};
  }
  return Status::Ok();
}

Status apply_override(Params& params, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    return Error{"--set " + std::string(assignment) + ": expected KEY=VALUE, e.g. apf.d0=45"};
  }
  return set_param_text(params, assignment.substr(0, eq), assignment.substr(eq + 1));
}

Status apply_overrides(Params& params, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    if (Status st = apply_override(params, a); !st) return Error{"--set " + a + ": " + st.error().message};
  }
  if (Status st = check_params(params); !st) return Error{"--set: " + st.error().message};
  return Status::Ok();
}

std::string format_param(const ParamSpec& spec, const Params& params) {
  const double v = spec.get(params);
  if (spec.type == ParamType::kChoice) return std::string(spec.choices.at(static_cast<std::size_t>(v)));
  return format_number(v);
}

namespace {
nlohmann::json value_json(const ParamSpec& spec, const Params& params) {
  const double v = spec.get(params);
  switch (spec.type) {
    case ParamType::kChoice:
      return std::string(spec.choices.at(static_cast<std::size_t>(v)));
    case ParamType::kInteger:
      return static_cast<long long>(v);
    case ParamType::kReal:
      break;
  }
  return v;
}
}  // namespace

nlohmann::json params_to_json(const Params& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& spec : param_registry()) {
    out[std::string(spec.group())][std::string(spec.field())] = value_json(spec, params);
  }
  return out;
}

nlohmann::json params_diff_json(const Params& params, const Params& base) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& spec : param_registry()) {
    if (spec.get(params) != spec.get(base)) {
      out[std::string(spec.group())][std::string(spec.field())] = value_json(spec, params);
    }
  }
  return out;
}

bool params_equal(const Params& a, const Params& b) {
  for (const auto& spec : param_registry()) {
    if (spec.get(a) != spec.get(b)) return false;
  }
  return true;
}

}  // namespace apfplan
