#include "core/planner/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/stage_timer.h"
#include "core/path/path_fallbacks.h"
#include "core/speed/follow_gap.h"

namespace apfplan {

namespace {

bool same_shape(const QpWarmStart& w, const PiecewiseJerkSpec& spec) {
  return w.x.size() == 3 * static_cast<Eigen::Index>(spec.n);
}

}  // namespace

std::uint64_t cycle_seed(std::uint64_t run_seed, std::uint64_t cycle) {
  std::uint64_t z = run_seed * 0x9E3779B97F4A7C15ull + cycle + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

std::optional<GoalTiming> goal_timing(const std::optional<GoalWindow>& goal) {
  if (!goal) return std::nullopt;
  return GoalTiming{goal->s_lo, goal->s_hi, goal->t_from, goal->t_to, goal->speed};
}

}  // namespace

Planner::Planner(const Scenario& scenario, const Params& params, const PlannerConfig& config)
    : road_(scenario.road),
      goal_(goal_window(scenario.goal, scenario.reference_line)),
      line_(scenario.reference_line),
      ego_(scenario.ego),
      params_(params),
      config_(config),
      path_solver_(make_qp_solver(params.solver.backend, params.solver)),
      speed_stage_(speed_stage_spec(params, config.sampling, scenario.ego, scenario.road,
                                    scenario.reference_line, goal_timing(goal_))) {
  lane_edges_.push_back(road_.l_lb());
  for (const double l : road_.lane_lines()) lane_edges_.push_back(l);
  lane_edges_.push_back(road_.l_ub());
}

Planner::~Planner() = default;

std::vector<PredictedObstacle> Planner::predict(const std::vector<ObstacleState>& obstacles,
                                                double ego_s) const {
  PredictionSpec spec;
  spec.behind = params_.apf.d0;
  spec.ahead = std::max(params_.sampling.horizon, v_top() * params_.st.horizon) + params_.apf.d0;
  spec.horizon = params_.st.horizon;
  spec.moving_speed = params_.apf.moving_speed;
  spec.crossing_speed = params_.planner.crossing_speed;
  return predict_obstacles(obstacles, line_, ego_s, spec);
}

struct Planner::CycleStart {
  FrenetState state;
  bool replanned = true;
  /// The measured ego's lateral distance from the previous trajectory when the cycle
  /// continues it (0 when it replans from the measured state).
  double tracking_error = 0.0;
  double v0 = 0.0;                 ///< the start speed, at least 0
  std::vector<double> lane_edges;  ///< this cycle's road edges and lane lines
  TimeMapping time;
  double clock = 0.0;  ///< the cycle's simulation time [s]
  /// The l that J_ref pulls towards (LaneDecision::l_ref, then the middle of a goal area in
  /// the kept lane); the corridor keeps the lane of l_ref.l.
  LateralRef l_ref;
  LaneDecision lane;
  CorridorSpec::GoalGate goal_gate;  ///< the goal area the corridor passes through (reading 44)
  double dddl_max = 0.0;  ///< the path QP's |l'''| bound this cycle (path_dddl_max)
  /// The path QP's bound on the lateral motion's own curvature (PathQp): during a lane change
  /// the curvature the speed planner allows at the path's speed without braking
  /// (speed_qp.lat_acc_max / v^2), else none [1/m].
  double ddl_comfort = std::numeric_limits<double>::infinity();
  PathStart path_start() const { return {state.s, state.l, state.dl, state.ddl}; }
  SpeedStart speed_start() const { return {state.s, v0, state.s_ddot}; }
};

struct Planner::Sampled {
  PotentialField field;  ///< the path stages' obstacles (the second try's: without_followers)
  SlGridSpec grid_spec;
  SamplingGrid grid;
  std::vector<PredictedObstacle> obstacles;  ///< every predicted one: the speed stage's
};

struct Planner::PathPlan {
  DpPathResult dp;
  bool sampling_retry = false;  ///< the DP of the uniform grid was used
  Corridor corridor;
  GuideReference guide;
  /// The path QP's path, or its fallback; without a path, the rest of the previous path or a
  /// hold of the lateral offset (have_path false).
  LateralPath path;
  bool have_path = false;
  bool blocked = true;  ///< the corridor stops before the horizon (an obstacle blocks the road)
};

struct Planner::SpeedPlan {
  LateralPath path;  ///< the path the profile runs along (the planned path, continued straight)
  StGraph graph;
  std::optional<StSamplingGrid> st_grid;
  DpSpeedResult dp;
  SpeedProfile profile;
  RelaxedBounds relaxed;  // of the speed QP whose profile the cycle uses
  double limit_excess = 0.0;  ///< that QP's SpeedQpResult::speed_limit_excess [m/s]
  bool followers_dropped = false;  ///< SpeedStageOutput::followers_dropped
  bool contact_stop = false;  ///< a comfortable stop replaced a profile that touched an obstacle
};

PreviousCycle handover(const PlanningResult& result) {
  PreviousCycle next;
  next.trajectory = result.trajectory;
  next.path = result.path;
  next.path_drivable =
      result.path_source == PathSource::kQp || result.path_source == PathSource::kLast;
  next.emergency = result.status == PlanStatus::kEmergency;
  return next;
}

Planner::CycleStart Planner::stitch(const PlanningInput& input) const {
  CycleStart c;
  const Trajectory& last = input.previous.trajectory;
  if (!last.empty() && input.time >= last.start_time() && input.time <= last.end_time()) {
    // Apollo's trajectory stitcher: continue the last plan where the ego should be now, unless
    // the ego has drifted too far from it.
    const TrajectoryPoint p = last.at(input.time);
    const double dx = input.ego.x - p.x, dy = input.ego.y - p.y;
    const double cs = std::cos(p.heading), sn = std::sin(p.heading);
    const double lon = dx * cs + dy * sn, lat = -dx * sn + dy * cs;
    if (std::abs(lat) <= params_.planner.stitch_lateral &&
        std::abs(lon) <= params_.planner.stitch_longitudinal) {
      c.replanned = false;
      c.tracking_error = std::abs(lat);
      c.state = p.frenet();
    }
  }
  if (c.replanned) c.state = to_frenet(line_, input.ego);
  c.v0 = std::max(c.state.s_dot, 0.0);
  // A road whose lanes vary in width, or with oncoming lanes: this cycle's band over its horizon
  // (RoadSpec::planning_edges). A lane narrower than the ego plus kLaneMargin there is the road's
  // edge (reading: a lane that begins or ends along the road is a lane where it fits the ego).
  constexpr double kLaneMargin = 0.2;  // [m]
  const bool oncoming = road_.oncoming_left > 0 || road_.oncoming_right > 0;
  c.lane_edges = road_.varying_width() || oncoming
                     ? road_.planning_edges(c.state.s, c.state.s + params_.sampling.horizon,
                                            ego_.width + kLaneMargin, params_.planner.use_oncoming)
                     : lane_edges_;
  c.time = TimeMapping{c.state.s, c.v0, params_.st.horizon, params_.planner.time_speed_min};
  c.clock = input.time;
  c.dddl_max = path_dddl_max(c);
  return c;
}

PlanningResult Planner::plan(const PlanningInput& input) {
  PlanningResult out;
  {
    const StageTimer cycle_timer(out.ms.total);
    CycleStart start = stitch(input);
    out.start = start.state;
    out.replanned = start.replanned;
    std::vector<PredictedObstacle> predicted;
    {
      const StageTimer timer(out.ms.predict);
      predicted = predict(input.obstacles, start.state.s);
    }
    {
      const StageTimer timer(out.ms.sampling);
      choose_lane(start, predicted);
    }
    out.lane = start.lane;
    std::vector<PredictedObstacle> path_obstacles = predicted;
    Sampled sampled = sample(start, std::move(predicted), std::move(path_obstacles), out);
    PathPlan path = plan_path(start, sampled, input.previous, out);
    if (!path.have_path) retry_without_followers(start, input.previous, sampled, path, out);
    SpeedPlan speed = plan_speed(start, sampled, path, out);
    const bool emergency =
        check_contact(start, sampled.obstacles, path, input.previous, speed, out);
    assemble(input, path, speed, emergency, out);
    if (config_.keep_debug) {
      keep_debug(sampled, path, speed, out);
    } else if (speed.st_grid) {
      speed_stage_.recycle(std::move(*speed.st_grid));
    }
  }
  ++cycle_;
  return out;
}

void Planner::choose_lane(CycleStart& start, const std::vector<PredictedObstacle>& predicted) {
  // Before the goal: its areas' lanes are the ones to change to (none past it, or when
  // planner.goal_lane_change is off: the lane kept so far).
  const bool ahead = goal_ && start.state.s < goal_->s_hi;
  std::vector<double> goal_l;
  if (ahead && params_.planner.goal_lane_change) {
    for (const GoalAreaSl& a : goal_->areas) goal_l.push_back(0.5 * (a.l_lo + a.l_hi));
  }
  start.lane = lane_keeper_.update(start.lane_edges, start.state.s, start.state.l, start.v0, goal_l,
                                   predicted, gap_spec(start.v0));
  GoalObjectiveInput in;
  in.s = start.state.s;
  in.l = start.state.l;
  in.v = start.v0;
  in.lane_l_ref = start.lane.l_ref;
  in.changing = start.lane.changing;
  in.gated = goal_gated_;
  in.min_ramp = ego_.length;
  in.weight = params_.planner.goal_weight;
  in.dddl_max = start.dddl_max;
  static const std::vector<GoalAreaSl> kNoAreas;
  const GoalObjective goal = goal_objective(ahead ? goal_->areas : kNoAreas, start.lane_edges, in);
  start.l_ref = goal.l_ref;
  start.goal_gate = goal.gate;
  goal_gated_ = goal.gated;
  // Reading 45: a lane change is a manoeuvre of comfort, not of evasion: it bends the path no more
  // than the speed planner allows at the path's speed, so that it never brakes for its own
  // curve (sharper changes braked at 3 m/s^2 on US-101, and the recorded cars behind ran up);
  // unless the goal's areas end before such a change would be done (a gap that opened late),
  // when it may bend as sharply as the vehicle can and the speed planner slows for it.
  if (start.lane.changing) {
    const double v = path_speed(start);
    const double comfort = params_.speed_qp.lat_acc_max / (v * v);
    const double left =
        lateral_move_distance(start.lane.l_ref - start.state.l, comfort, start.dddl_max);
    if (!goal_ || start.state.s + left <= goal_->s_hi) start.ddl_comfort = comfort;
  }
}

double Planner::path_dddl_max(const CycleStart& start) const {
  // Reading: the path is no sharper than the ego can steer along it. dkappa/dt = v dkappa/ds,
  // and dkappa/ds ~ l''' near the line, so |l'''| <= steer_rate_max / (wheelbase v) at the
  // speed it is driven: the start's, or the target speed it will be driven at when higher.
  const double steer_limited =
      params_.vehicle.steer_rate_max / (params_.tracking.wheelbase * path_speed(start));
  return std::min(params_.path_qp.dddl_max, steer_limited);
}

double Planner::path_speed(const CycleStart& start) const {
  return std::max({start.v0, limits_target(start.state.s), 1.0});
}

GapSpec Planner::gap_spec(double v) const {
  GapSpec spec;
  spec.ego_length = ego_.length;
  spec.ego_width = ego_.width;
  spec.time_gap = params_.planner.lane_change_time_gap;
  spec.gap_min = params_.planner.lane_change_gap_min;
  spec.decel = std::abs(params_.speed_qp.a_min);
  spec.lateral_min = eq4_margin(v);
  return spec;
}

void Planner::retry_without_followers(const CycleStart& start, const PreviousCycle& previous,
                                      Sampled& sampled, PathPlan& path, PlanningResult& out) {
  // When the followers were what shut the ego's lane, the cycle drives on. A try that finds
  // no path either leaves the cycle's record as the first made it (but for the time both took).
  std::vector<PredictedObstacle> lean =
      without_followers(sampled.obstacles, start.state, ego_.length, start.lane_edges);
  if (lean.size() == sampled.obstacles.size()) return;  // none to leave out
  const PlanningResult first = out;
  Sampled tried = sample(start, sampled.obstacles, std::move(lean), out);
  PathPlan retry = plan_path(start, tried, previous, out);
  if (retry.have_path) {
    sampled = std::move(tried);
    path = std::move(retry);
    return;
  }
  const StageTimings ms = out.ms;
  out = first;
  out.ms = ms;
}

Planner::Sampled Planner::sample(const CycleStart& start,
                                 std::vector<PredictedObstacle> predicted,
                                 std::vector<PredictedObstacle> path_obstacles,
                                 PlanningResult& out) const {
  const StageTimer timer(out.ms.sampling);
  const Params& p = params_;
  PotentialField field(p.apf, start.lane_edges.front(), start.lane_edges.back(),
                       FieldEgo{start.v0, start.state.s_ddot, ego_.width},
                       std::move(path_obstacles), start.lane_edges);
  SlGridSpec grid_spec;
  grid_spec.s0 = start.state.s;
  grid_spec.horizon = p.sampling.horizon;
  grid_spec.ds = p.sampling.ds;
  grid_spec.dl = p.sampling.dl;
  grid_spec.u_max = p.sampling.u_max;
  grid_spec.mode = config_.sampling;
  grid_spec.time = start.time;
  grid_spec.margin = eq4_margin(start.v0);
  SamplingGrid grid = SamplingGrid::build(field, grid_spec);
  out.samples_total = grid.total_count();
  out.samples_kept = grid.kept_count();
  return Sampled{std::move(field), grid_spec, std::move(grid), std::move(predicted)};
}

DpPathResult Planner::search_dp_path(const CycleStart& start, Sampled& sampled, bool& retried,
                                     PlanningResult& out) const {
  const StageTimer timer(out.ms.dp_path);
  const Params& p = params_;
  const DpPathSearch search(p.dp_path, ego_.length, p.safety.pass_gap_min, start.l_ref);
  DpPathResult dp = search.search(sampled.field, sampled.grid, start.path_start());
  out.dp_edges = dp.edges_evaluated;
  // Adaptive sampling may drop every point of a narrow passage (their potential is high
  // exactly because they are near obstacles); when its DP cannot reach the horizon, the cycle
  // searches the uniform grid again and reports a fallback, so that only a real blockage
  // shortens the path.
  retried = false;
  if (config_.sampling == SamplingMode::kAdaptive &&
      (dp.status != DpPathStatus::kOk ||
       dp.path.knot_s.size() < sampled.grid.stations().size() + 1)) {
    SlGridSpec uniform_spec = sampled.grid_spec;
    uniform_spec.mode = SamplingMode::kUniform;
    SamplingGrid uniform = SamplingGrid::build(sampled.field, uniform_spec);
    DpPathResult retry = search.search(sampled.field, uniform, start.path_start());
    out.dp_edges += retry.edges_evaluated;
    if (retry.status == DpPathStatus::kOk &&
        (dp.status != DpPathStatus::kOk || retry.path.end_s() > dp.path.end_s() + 1e-9)) {
      dp = std::move(retry);
      sampled.grid = std::move(uniform);
      retried = true;
    }
  }
  return dp;
}

CorridorSpec Planner::corridor_spec(const CycleStart& start, const DpPath& dp) const {
  const Params& p = params_;
  const FrenetState& s0 = start.state;
  CorridorSpec cspec;
  const int n = static_cast<int>(std::floor((dp.end_s() - s0.s) / p.path_qp.ds + 1e-9));
  for (int i = 0; i <= n; ++i) cspec.stations.push_back(s0.s + i * p.path_qp.ds);
  cspec.ego_length = ego_.length;
  cspec.ego_width = ego_.width;
  // The corridor keeps the measured ego clear, not only the planned one: a cycle that
  // continues the last trajectory while the vehicle runs beside it (pure pursuit cutting a
  // swerve's corner) widens the buffer by that lateral error (0 with ideal tracking).
  cspec.buffer = p.corridor.buffer + start.tracking_error;
  cspec.lane_edges = start.lane_edges;
  cspec.lane_window = std::max(ego_.length, p.corridor.lane_window_stations * p.sampling.ds);
  cspec.time = start.time;
  cspec.band = safe_band(start.v0, p.safety.gap_max, p.safety.band_min_width);
  cspec.band_lead = p.apf.band_lead + p.apf.band_ramp;
  cspec.home_l = start.l_ref.l;
  cspec.leaving_l = start.lane.leaving_l;
  if (start.lane.changing) {
    // The lane left stays open as far from where the change started as a lateral move
    // into the new lane takes within the path QP's l'' and l''' bounds
    // (lateral_move_distance), d the distance between the two lanes' centres.
    const double d = std::abs(start.lane.l_ref - start.lane.leaving_l);
    cspec.leaving_open = start.lane.started_s - s0.s +
                         lateral_move_distance(d, start.ddl_comfort, start.dddl_max);
  }
  cspec.goal = start.goal_gate;
  return cspec;
}

Planner::PathPlan Planner::plan_path(const CycleStart& start, Sampled& sampled,
                                     const PreviousCycle& previous, PlanningResult& out) {
  const Params& p = params_;
  const PotentialField& field = sampled.field;
  const FrenetState& s0 = start.state;
  PathPlan plan;
  plan.dp = search_dp_path(start, sampled, plan.sampling_retry, out);
  const DpPath& dp = plan.dp.path;
  LateralPath& path = plan.path;
  if (plan.dp.status == DpPathStatus::kOk) {
    CorridorSpec cspec;
    {
      const StageTimer timer(out.ms.corridor);
      cspec = corridor_spec(start, dp);
      plan.corridor = build_corridor(field, dp, cspec);
      keep_vulnerable_gap(plan.corridor, field.obstacles(), dp, cspec, p.safety.pass_gap_min,
                          eq4_margin(ego_.target_speed));
      plan.blocked = plan.corridor.blocked_at >= 0 ||
                     dp.end_s() < s0.s + p.sampling.horizon - 0.5 * p.sampling.ds;
    }
    const Corridor& corridor = plan.corridor;
    if (corridor.size() >= 2) {
      {
        const StageTimer timer(out.ms.guide);
        const GuideLineInput gin{corridor, dp, field, start.path_start(), start.time, p,
                                 cycle_seed(static_cast<std::uint64_t>(p.simulation.seed), cycle_),
                                 start.lane_edges, cspec.lane_window, start.v0,
                                 start.lane.changing ? start.lane.l_ref
                                                     : std::numeric_limits<double>::quiet_NaN()};
        plan.guide = make_guide_line(config_.guide)->build(gin);
      }
      const StageTimer timer(out.ms.qp_path);
      std::vector<double> kappa_ref(corridor.s.size());
      for (std::size_t i = 0; i < corridor.s.size(); ++i) kappa_ref[i] = line_.at(corridor.s[i]).kappa;
      PathQpParams qp_params = p.path_qp;
      qp_params.dddl_max = start.dddl_max;
      const PathQp qp(qp_params, start.ddl_comfort);
      const PiecewiseJerkSpec shape = qp.make_spec(corridor, plan.guide, start.path_start(), kappa_ref);
      const QpWarmStart* warm =
          path_warm_ && same_shape(*path_warm_, shape) ? &*path_warm_ : nullptr;
      PathQpResult qp_result =
          plan.guide.ok
              ? qp.solve(*path_solver_, corridor, plan.guide, start.path_start(), kappa_ref, warm)
              : PathQpResult{};
      out.path_qp_status = qp_result.status;
      if (qp_result.status == QpStatus::kOptimal) {
        path = std::move(qp_result.path);
        path_warm_ = std::move(qp_result.warm_start);
        out.path_source = PathSource::kQp;
      } else {
        // The QP failed: the rest of the last cycle's QP path when the ego is on it (smooth and
        // drivable at this speed, as Apollo falls back to its last path), else the DP path,
        // whose knots may swing across lanes in a way no vehicle follows at speed.
        path_warm_.reset();
        if (previous.path_drivable) {
          path = rest_of(previous.path, s0.s, s0.l, s0.dl, s0.ddl, p.planner.stitch_lateral);
        }
        if (!path.empty()) {
          out.path_source = PathSource::kLast;
        } else {
          path = sample_dp_path(dp, corridor.s);
          out.path_source = PathSource::kDp;
        }
      }
    }
  }
  plan.have_path = !path.empty();
  if (!plan.have_path) {
    // No path this cycle: the stop follows the rest of the last path when the ego is on it,
    // else holds the lateral position.
    path = rest_of(previous.path, s0.s, s0.l, s0.dl, s0.ddl, p.planner.stitch_lateral);
    if (path.empty()) path = hold_lane(s0.s, s0.l, p.planner.hold_length);
  }
  return plan;
}

SpeedProfile Planner::stop(const SpeedStart& start, double a_min, double jerk_max) const {
  return stop_profile(start, a_min, jerk_max, params_.st.horizon, params_.st.dt);
}

Planner::SpeedPlan Planner::plan_speed(const CycleStart& start, const Sampled& sampled,
                                       const PathPlan& path, PlanningResult& out) {
  SpeedStageInput in;
  in.start = start.speed_start();
  in.l = start.state.l;
  in.clock = start.clock;
  in.obstacles = &sampled.obstacles;
  in.field = &sampled.field;
  in.path = &path.path;
  in.have_path = path.have_path;
  in.blocked = path.blocked;
  SpeedStageOutput made = speed_stage_.plan(in);
  out.ms.st_graph += made.st_graph_ms;
  out.ms.dp_speed += made.dp_speed_ms;
  out.ms.qp_speed += made.qp_speed_ms;
  out.st_samples_total = made.st_samples_total;
  out.st_samples_kept = made.st_samples_kept;
  out.speed_qp_status = made.qp_status;
  out.speed_source = made.source;
  SpeedPlan plan;
  plan.path = std::move(made.path);
  plan.graph = std::move(made.graph);
  plan.st_grid = std::move(made.st_grid);
  plan.dp = std::move(made.dp);
  plan.profile = std::move(made.profile);
  plan.relaxed = made.relaxed;
  plan.limit_excess = made.limit_excess;
  plan.followers_dropped = made.followers_dropped;
  return plan;
}

bool Planner::check_contact(const CycleStart& start,
                            const std::vector<PredictedObstacle>& obstacles,
                            const PathPlan& path, const PreviousCycle& previous,
                            SpeedPlan& speed, PlanningResult& out) const {
  // Reading of "no comfortable profile avoids the predicted contact": the speed planner's
  // profile and the stop at speed_qp.a_min are the comfortable candidates; when both touch an
  // obstacle (ahead, or beside the ego while it is across a lane line: predicted_contact), the
  // cycle brakes at vehicle.a_emergency (after a vehicle.jerk_emergency
  // ramp). Beyond the end of a free path the next cycles' paths go around what lies there
  // (as for the ST graph); before a blockage, or along a stop without a path, they do not.
  const Params& p = params_;
  const SpeedStart speed_start = start.speed_start();
  const ContactSpec contact{ego_.length,
                            ego_.width,
                            path.have_path && !path.blocked
                                ? path.path.s.back()
                                : std::numeric_limits<double>::infinity(),
                            p.st.dt,
                            p.safety.pass_gap_min,
                            &road_,
                            p.safety.side_contact_horizon};
  bool emergency = false;
  if (predicted_contact(speed.profile, speed.path, obstacles, contact)) {
    if (out.speed_source != SpeedSource::kStop) {
      SpeedProfile calm = stop(speed_start, p.speed_qp.a_min, p.speed_qp.jerk_max);
      if (!predicted_contact(calm, speed.path, obstacles, contact)) {
        speed.profile = std::move(calm);
        speed.contact_stop = true;
      }
    }
    if (!speed.contact_stop) {
      speed.profile = stop(speed_start, p.vehicle.a_emergency, p.vehicle.jerk_emergency);
      emergency = true;
      // An emergency stop whose path still leads into the contact (a lane change towards what
      // stands in the other lane) brakes holding the lateral offset instead, when that stays
      // clear: braking hard is safer straight than in the middle of a swerve.
      if (predicted_contact(speed.profile, speed.path, obstacles, contact)) {
        LateralPath straight = hold_lane(start.state.s, start.state.l, p.planner.hold_length);
        const ContactSpec straight_contact{ego_.length,
                                           ego_.width,
                                           std::numeric_limits<double>::infinity(),
                                           p.st.dt,
                                           p.safety.pass_gap_min,
                                           &road_,
                                           p.safety.side_contact_horizon};
        if (!predicted_contact(speed.profile, straight, obstacles, straight_contact)) {
          speed.path = std::move(straight);
          out.path_source = PathSource::kHold;
        }
      }
    }
    out.speed_source = SpeedSource::kStop;
  }
  // An emergency stop, once begun, brakes to a standstill (as an AEB latches): a later cycle
  // whose profile stops anyway does not ease back towards speed_qp.a_min, which would lengthen
  // the stop it was started for (our choice, after stress_1_0737: a pedestrian who stepped
  // in and stood was touched at 0.1 m/s once the comfortable stop took over).
  const bool stops = !speed.profile.v.empty() && speed.profile.v.back() <= p.eval.stopped_speed;
  if (!emergency && previous.emergency && stops && start.v0 > 0.0) {
    speed.profile = stop(speed_start, p.vehicle.a_emergency, p.vehicle.jerk_emergency);
    emergency = true;
  }
  return emergency;
}

void Planner::assemble(const PlanningInput& input, const PathPlan& path, SpeedPlan& speed,
                       bool emergency, PlanningResult& out) const {
  out.trajectory = combine_trajectory(line_, speed.path, speed.profile, input.time);
  out.path = std::move(speed.path);  // the speed stage is done with it
  // The reason (the most severe, PlanReason's order) and the status.
  const auto note = [&out](PlanReason r) { out.reason = std::min(out.reason, r); };
  if (emergency) note(PlanReason::kEmergency);
  if (speed.contact_stop) note(PlanReason::kContactPredicted);
  if (out.path_source == PathSource::kNone) note(PlanReason::kNoPath);
  if (path.have_path && !speed.dp.ok) note(PlanReason::kNoSpeedProfile);
  note(qp_reason(out.path_qp_status));
  note(qp_reason(out.speed_qp_status));
  const bool guided = path.corridor.size() >= 2;
  if (guided && !path.guide.ok) note(PlanReason::kGuideFailed);
  if (config_.guide == GuideKind::kRrt && guided && path.guide.ok && !path.guide.rrt_solved) {
    note(PlanReason::kRrtUnsolved);
  }
  if (speed.relaxed.yield) note(PlanReason::kYieldBoundsRelaxed);
  if (speed.relaxed.overtake) note(PlanReason::kOvertakeBoundsRelaxed);
  if (speed.followers_dropped) note(PlanReason::kFollowersDropped);
  if (out.speed_source == SpeedSource::kQp && speed.limit_excess > kSpeedLimitTolerance) {
    note(PlanReason::kSpeedLimitExceeded);
  }
  if (path.sampling_retry) note(PlanReason::kSamplingRetry);
  if (emergency) {
    out.status = PlanStatus::kEmergency;
  } else if (out.path_source == PathSource::kNone || out.speed_source == SpeedSource::kStop) {
    out.status = PlanStatus::kStop;
  } else if (out.reason == PlanReason::kNone) {
    out.status = PlanStatus::kOk;
  } else {
    out.status = PlanStatus::kFallback;
  }
}

void Planner::keep_debug(Sampled& sampled, PathPlan& path, SpeedPlan& speed, PlanningResult& out) {
  auto debug = std::make_shared<PlanningDebug>();
  debug->obstacles = sampled.obstacles;
  debug->grid = std::move(sampled.grid);
  debug->dp_path = std::move(path.dp.path);
  debug->corridor = std::move(path.corridor);
  debug->guide = std::move(path.guide);
  debug->path = path.path;
  debug->st_graph = std::move(speed.graph);
  debug->st_grid = std::move(speed.st_grid);
  debug->dp_speed = std::move(speed.dp);
  if (out.speed_source == SpeedSource::kQp) debug->qp_speed = speed.profile;
  debug->field.emplace(sampled.field);
  out.debug = std::move(debug);
}

}  // namespace apfplan
