#include "core/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "core/common/nan.h"
#include "core/geometry/box.h"
#include "core/sim/ks_model.h"
#include "core/sim/obstacle_motion.h"
#include "core/sim/obstacle_record.h"

namespace apfplan {

void measure_clearance(const EgoSpec& ego_size, double ego_s, double ego_l, double ego_x,
                       double ego_y, double ego_heading, ObstacleRecord& o) {
  o.overlap = std::abs(ego_s - o.s) <= 0.5 * (ego_size.length + o.length);
  o.lateral_gap = std::abs(ego_l - o.l) - 0.5 * (ego_size.width + o.width);
  o.distance = box_distance(OrientedBox{ego_x, ego_y, ego_heading, ego_size.length, ego_size.width},
                            OrientedBox{o.x, o.y, o.heading, o.length, o.width});
}

ObstacleRecord obstacle_record(const ObstacleState& o, const EgoRecord& ego,
                               const EgoSpec& ego_size, const ReferenceLine& line) {
  ObstacleRecord ob;
  ob.t = ego.t;
  ob.id = o.id;
  ob.kind = o.kind;
  ob.x = o.x;
  ob.y = o.y;
  ob.heading = o.heading;
  ob.speed = o.speed;
  ob.length = o.length;
  ob.width = o.width;
  xy_to_frenet(line, o.x, o.y, ob.s, ob.l);
  measure_clearance(ego_size, ego.s, ego.l, ego.x, ego.y, ego.heading, ob);
  return ob;
}

ObstacleRecord obstacle_record(const ObstacleSpec& spec, const EgoRecord& ego,
                               const EgoSpec& ego_size, const ReferenceLine& line) {
  if (spec.exists_at(ego.t)) return obstacle_record(obstacle_state_at(spec, line, ego.t), ego, ego_size, line);
  ObstacleRecord ob;
  ob.t = ego.t;
  ob.id = spec.id;
  ob.kind = spec.kind;
  ob.length = spec.length;
  ob.width = spec.width;
  ob.present = false;
  ob.lateral_gap = ob.distance = kNaN;
  return ob;
}

Simulator::Simulator(const Scenario& scenario, const Params& params, const PlannerConfig& config)
    : scenario_(scenario), params_(params), config_(config) {}

PlanningInput Simulator::input_at(double t, const EgoState& ego) const {
  PlanningInput in;
  in.time = t;
  in.ego = ego.state;
  if (params_.simulation.tracking == Tracking::kKs2) {
    // The planner plans the footprint centre's path: its tangent is the body's orientation
    // plus the sideslip, and it runs at the rear axle's speed over cos(beta).
    const double beta = ks_sideslip(ego.steer, ks2_limits());
    in.ego.heading = normalize_angle(ego.state.heading + beta);
    in.ego.v = ego.state.v / std::cos(beta);
  }
  for (const ObstacleSpec& spec : scenario_.obstacles) {
    if (spec.exists_at(t)) in.obstacles.push_back(obstacle_state_at(spec, scenario_.reference_line, t));
  }
  return in;
}

Simulator::EgoState Simulator::advance(const EgoState& ego, const Trajectory& traj, double t,
                                       double dt) const {
  if (params_.simulation.tracking == Tracking::kKs2) return advance_ks2(ego, traj, t, dt);
  EgoState next = ego;
  if (params_.simulation.tracking == Tracking::kIdeal || traj.empty()) {
    const TrajectoryPoint p = traj.at(t + dt);
    next.state = p.cartesian();
    return next;
  }
  // Kinematic bicycle about the centre (lf = lr = wheelbase / 2): pure pursuit on the
  // trajectory's positions for the steering, a feed-forward + proportional speed controller,
  // integrated in tracking.substeps sub-steps with the steering and acceleration limits.
  const TrackingParams& k = params_.tracking;
  const int substeps = k.substeps;
  const double h = dt / substeps;
  for (int i = 0; i < substeps; ++i) {
    const double now = t + i * h;
    CartesianState& st = next.state;
    const double lookahead = k.lookahead_base + k.lookahead_gain * st.v;
    // Target: the first trajectory point at least `lookahead` ahead of the ego along its
    // heading, from the part of the trajectory not yet passed.
    Vec2 target{st.x + lookahead * std::cos(st.heading), st.y + lookahead * std::sin(st.heading)};
    for (const TrajectoryPoint& p : traj.points) {
      if (p.t < now) continue;
      const double dx = p.x - st.x, dy = p.y - st.y;
      const double ahead = dx * std::cos(st.heading) + dy * std::sin(st.heading);
      if (ahead >= lookahead) {
        target = {p.x, p.y};
        break;
      }
      target = {p.x + (lookahead - ahead) * std::cos(p.heading),
                p.y + (lookahead - ahead) * std::sin(p.heading)};
    }
    const double alpha =
        normalize_angle(std::atan2(target.y - st.y, target.x - st.x) - st.heading);
    const double dist = std::max(std::hypot(target.x - st.x, target.y - st.y), 1e-3);
    double steer = std::atan(2.0 * k.wheelbase * std::sin(alpha) / dist);
    steer = std::clamp(steer, next.steer - k.max_steer_rate * h, next.steer + k.max_steer_rate * h);
    steer = std::clamp(steer, -k.max_steer, k.max_steer);
    next.steer = steer;
    const TrajectoryPoint ref = traj.at(now);
    double accel = ref.a + k.speed_kp * (ref.v - st.v);
    // The vehicle brakes as hard as vehicle.a_emergency (an emergency cycle asks for it).
    accel = std::clamp(accel, std::min(params_.vehicle.a_emergency, params_.speed_qp.a_min),
                       params_.speed_qp.a_max);
    const double beta = std::atan(0.5 * std::tan(steer));
    const double v_next = std::max(0.0, st.v + accel * h);
    const double v_mid = 0.5 * (st.v + v_next);
    st.x += v_mid * std::cos(st.heading + beta) * h;
    st.y += v_mid * std::sin(st.heading + beta) * h;
    st.heading = normalize_angle(st.heading + v_mid * std::cos(beta) * std::tan(steer) / k.wheelbase * h);
    st.a = (v_next - st.v) / h;
    st.v = v_next;
    st.kappa = std::cos(beta) * std::tan(steer) / k.wheelbase;
  }
  return next;
}

// The ego as CommonRoad's KS model of vehicle 2 (core/sim/ks_model.h), one pair of inputs held
// for the whole step as a CommonRoad input trajectory holds them, so that every step is one the
// solution checker can reproduce. State: x, y the footprint's centre, l_r ahead of the rear axle
// along the body's orientation `heading`; v the rear axle's speed; steer the steering angle.
// Steering: the angle the plan's curvature needs at t + dt (KsTurn), plus a yaw rate that
// takes the centre's heading and lateral errors against the plan at t away in
// tracking.ks2_heading_time and ks2_lateral_time; the steering velocity that reaches it in dt,
// within the limit. Acceleration: the one that reaches the plan's rear-axle
// speed at t + dt, within what the model gives (ks_reachable_speed), the friction circle, the
// braking the vehicle has, and no reversing; then the steering is held within the grip left.
Simulator::EgoState Simulator::advance_ks2(const EgoState& ego, const Trajectory& traj, double t,
                                           double dt) const {
  const Ks2Limits lim = ks2_limits();
  const TrackingParams& k = params_.tracking;
  const CartesianState& st = ego.state;
  KsRearState rear = ks_from_centre(st.x, st.y, ego.steer, st.v, st.heading, lim);
  double v_delta = 0.0, accel = 0.0;
  if (!traj.empty()) {
    const TrajectoryPoint now = traj.at(t), next = traj.at(t + dt);
    const KsTurn turn = ks_turn(next.kappa, lim);
    const double heading_error = normalize_angle(st.heading + ks_sideslip(ego.steer, lim) - now.heading);
    const double lateral_error =
        -(st.x - now.x) * std::sin(now.heading) + (st.y - now.y) * std::cos(now.heading);
    // The heading that closes the lateral error in ks2_lateral_time, reached in
    // ks2_heading_time (never faster than three steps: a yaw-rate correction that takes the
    // heading error away in one step overshoots, since the steering ramps over the step).
    const double v = std::max(st.v, 1.0);
    const double heading_time = std::max(k.ks2_heading_time, 3.0 * dt);
    const double lateral_time = std::max(k.ks2_lateral_time, heading_time);
    const double heading_target = -std::atan(lateral_error / (v * lateral_time));
    const double yaw_rate_correction = (heading_target - heading_error) / heading_time;
    double steer = std::atan(std::tan(turn.delta) + lim.wheelbase * yaw_rate_correction / v);
    const double v_target = std::max(0.0, next.v * std::cos(turn.beta));
    const double lateral = st.v * st.v / lim.wheelbase * std::tan(ego.steer);
    const double grip = std::sqrt(std::max(0.0, lim.a_max * lim.a_max - lateral * lateral));
    const double brake = std::max({-lim.a_max, -grip, std::min(params_.vehicle.a_emergency, params_.speed_qp.a_min)});
    const double upper = std::min((ks_reachable_speed(st.v, dt, lim) - st.v) / dt, grip);
    accel = std::clamp((v_target - st.v) / dt, std::max(brake, -st.v / dt), std::max(upper, 0.0));
    // No steering beyond the tyres' grip (the friction circle CommonRoad checks): at most
    // 0.9 a_max sideways at the next step's speed, which leaves 0.44 a_max for its acceleration.
    const double v_next = st.v + accel * dt;
    const double steer_grip = std::atan(0.9 * lim.a_max * lim.wheelbase / std::max(v_next * v_next, 1e-6));
    steer = std::clamp(steer, -std::min(lim.steering_max, steer_grip), std::min(lim.steering_max, steer_grip));
    // A hair inside the rate limit: the checker rounds the rate to 4 decimals before comparing.
    const double rate_max = lim.steering_rate_max - 1e-4;
    v_delta = std::clamp((steer - ego.steer) / dt, -rate_max, rate_max);
  } else {
    accel = std::max(std::min(params_.vehicle.a_emergency, params_.speed_qp.a_min), -st.v / dt);
  }
  rear = ks_integrate(rear, v_delta, accel, dt, lim);
  EgoState out;
  out.steer = rear.delta;
  out.state.heading = normalize_angle(rear.psi);
  const auto [x, y] = ks_centre(rear, lim);
  out.state.x = x;
  out.state.y = y;
  out.state.v = std::max(0.0, rear.v);
  out.state.a = accel;
  out.state.kappa = ks_centre_curvature(rear.delta, lim);
  return out;
}

Simulator::EgoState Simulator::initial_ego() const {
  const ReferenceLine& line = scenario_.reference_line;
  const EgoSpec& e = scenario_.ego;
  const RefPoint r = line.at(e.s);
  EgoState ego;
  frenet_to_xy(line, e.s, e.l, ego.state.x, ego.state.y);
  ego.state.heading = normalize_angle(r.heading + e.heading);
  ego.state.v = e.speed;
  ego.state.a = e.accel;
  ego.state.kappa = r.kappa;
  if (params_.simulation.tracking == Tracking::kKs2) {
    // Reading: the planning problem's state is the KS state (orientation the body's, velocity
    // the rear axle's) and gives no steering angle; the vehicle starts steered for the lane's
    // curvature.
    const Ks2Limits lim = ks2_limits();
    ego.steer = ks_turn(r.kappa, lim).delta;
    ego.state.kappa = ks_centre_curvature(ego.steer, lim);
  }
  return ego;
}

SimulationResult Simulator::run(std::vector<PlanningInput>* inputs_seen) {
  SimulationResult result;
  Planner planner(scenario_, params_, config_);
  const ReferenceLine& line = scenario_.reference_line;
  const EgoSpec& ego_spec = scenario_.ego;
  EgoState ego = initial_ego();
  const double dt = params_.simulation.dt;
  const int steps = static_cast<int>(std::lround(params_.simulation.duration / dt));
  result.ego.reserve(static_cast<std::size_t>(steps + 1));
  PreviousCycle previous;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    PlanningInput input = input_at(t, ego);
    input.previous = std::move(previous);
    const PlanningResult plan = planner.plan(input);
    if (inputs_seen) inputs_seen->push_back(input);
    previous = handover(plan);

    EgoRecord rec;
    rec.t = t;
    rec.x = ego.state.x;
    rec.y = ego.state.y;
    rec.heading = ego.state.heading;
    rec.speed = ego.state.v;
    rec.accel = ego.state.a;
    rec.curvature = ego.state.kappa;
    xy_to_frenet(line, rec.x, rec.y, rec.s, rec.l);
    rec.steer = ego.steer;
    rec.status = plan.status;
    rec.reason = plan.reason;
    rec.path_source = plan.path_source;
    rec.speed_source = plan.speed_source;
    rec.replanned = plan.replanned;
    rec.lane = plan.lane;
    rec.ms = plan.ms;
    rec.samples_total = plan.samples_total;
    rec.samples_kept = plan.samples_kept;
    rec.st_samples_total = plan.st_samples_total;
    rec.st_samples_kept = plan.st_samples_kept;
    bool collided = false;
    for (const ObstacleSpec& spec : scenario_.obstacles) {
      ObstacleRecord ob = obstacle_record(spec, rec, ego_spec, line);
      collided = collided || touching(ob);
      result.obstacles.push_back(std::move(ob));
    }
    if (collided) ++result.collisions;
    result.ego.push_back(rec);
    if (k < steps) ego = advance(ego, plan.trajectory, t, dt);
  }
  return result;
}

PlanningResult Simulator::run_until(double t_target, PlanningInput& input_seen) {
  PlannerConfig config = config_;
  config.keep_debug = true;
  Planner planner(scenario_, params_, config);
  EgoState ego = initial_ego();
  const double dt = params_.simulation.dt;
  const int steps = static_cast<int>(std::lround(params_.simulation.duration / dt));
  PlanningResult plan;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    PreviousCycle previous = k > 0 ? handover(plan) : PreviousCycle{};
    input_seen = input_at(t, ego);
    input_seen.previous = std::move(previous);
    plan = planner.plan(input_seen);
    if (t >= t_target - 1e-9 || k == steps) break;
    ego = advance(ego, plan.trajectory, t, dt);
  }
  return plan;
}

}  // namespace apfplan
