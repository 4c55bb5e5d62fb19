#include "core/planner/planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/stage_timer.h"
#include "core/path/path_fallbacks.h"
#include "core/planner/stop_settle.h"
#include "core/speed/follow_gap.h"

namespace apfplan {

namespace {

std::optional<GoalTiming> goal_timing(const std::optional<GoalWindow>& goal) {
  if (!goal) return std::nullopt;
  return GoalTiming{goal->s_lo, goal->s_hi, goal->t_from, goal->t_to, goal->speed};
}

}  // namespace

Planner::Planner(const Scenario& scenario, const Params& params, const PlannerConfig& config)
    : road_(scenario.road),
      contact_spec_(contact_check_spec(params, scenario.ego, &road_)),
      goal_(goal_window(scenario.goal, scenario.reference_line)),
      line_(scenario.reference_line),
      ego_(scenario.ego),
      params_(params),
      config_(config),
      path_stage_(path_stage_spec(params, config.sampling, config.guide, scenario.ego,
                                  scenario.reference_line)),
      speed_stage_(speed_stage_spec(params, config.sampling, scenario.ego, scenario.road,
                                    scenario.reference_line, goal_timing(goal_))),
      lane_chooser_(lane_choice_spec(params, scenario.ego, goal_)) {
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
  LaneChoice lane;     ///< the lane kept, J_ref's target, the goal gate, the lateral bounds
  SpeedStart speed_start() const { return {state.s, v0, state.s_ddot}; }
};

// The speed stage's products, and whether the contact check replaced its profile.
struct Planner::SpeedPlan : SpeedStageOutput {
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
      const double v_path = std::max({start.v0, limits_target(start.state.s), 1.0});
      start.lane =
          lane_chooser_.choose({start.state, start.v0, v_path, start.lane_edges, &predicted});
    }
    out.lane = start.lane.lane;
    // A stop held inside one lane keeps its gate while the ego comes to rest there.
    const bool held = settle_ && params_.planner.stop_in_lane && !gated(start.lane.goal_gate);
    const CycleStart* first = &start;
    std::optional<CycleStart> held_start;  // a copy only while a stop is held
    if (held) {
      held_start = start;
      held_start->lane.goal_gate = *settle_;
      first = &*held_start;
    }
    PathPlan path = plan_path(*first, predicted, input.previous, out);
    SpeedPlan speed = plan_speed(*first, predicted, path, out);
    settle_stop(start, held, predicted, input.previous, path, speed, out);
    const bool emergency = check_contact(start, predicted, path, input.previous, speed, out);
    assemble(input, start, path, speed, emergency, out);
    if (config_.keep_debug) {
      keep_debug(predicted, path, speed, out);
    } else if (speed.st_grid) {
      speed_stage_.recycle(std::move(*speed.st_grid));
    }
  }
  ++cycle_;
  return out;
}

Planner::PathPlan Planner::plan_path(const CycleStart& start,
                                     const std::vector<PredictedObstacle>& predicted,
                                     const PreviousCycle& previous, PlanningResult& out) {
  PathStageInput in;
  in.state = start.state;
  in.v0 = start.v0;
  in.tracking_error = start.tracking_error;
  in.lane_edges = start.lane_edges;
  in.time = start.time;
  in.l_ref = start.lane.l_ref;
  in.changing = start.lane.lane.changing;
  in.lane_l_ref = start.lane.lane.l_ref;
  in.leaving_l = start.lane.lane.leaving_l;
  in.change_started_s = start.lane.lane.started_s;
  in.goal_gate = start.lane.goal_gate;
  in.dddl_max = start.lane.dddl_max;
  in.ddl_comfort = start.lane.ddl_comfort;
  in.cycle = cycle_;
  in.obstacles = &predicted;
  in.previous_path = &previous.path;
  in.previous_drivable = previous.path_drivable;
  PathPlan made = path_stage_.plan(in);
  out.ms.sampling += made.sampling_ms;
  out.ms.dp_path += made.dp_path_ms;
  out.ms.corridor += made.corridor_ms;
  out.ms.guide += made.guide_ms;
  out.ms.qp_path += made.qp_path_ms;
  out.samples_total = made.samples_total;
  out.samples_kept = made.samples_kept;
  out.dp_edges = made.dp_edges;
  out.path_qp_status = made.qp_status;
  out.path_source = made.source;
  return made;
}

Planner::SpeedPlan Planner::plan_speed(const CycleStart& start,
                                       const std::vector<PredictedObstacle>& predicted,
                                       const PathPlan& path, PlanningResult& out) {
  SpeedStageInput in;
  in.start = start.speed_start();
  in.l = start.state.l;
  in.clock = start.clock;
  in.obstacles = &predicted;
  in.field = &path.field;
  in.path = &path.path;
  in.have_path = path.have_path;
  in.blocked = path.blocked;
  SpeedPlan plan{speed_stage_.plan(in)};
  out.ms.st_graph += plan.st_graph_ms;
  out.ms.dp_speed += plan.dp_speed_ms;
  out.ms.qp_speed += plan.qp_speed_ms;
  out.st_samples_total = plan.st_samples_total;
  out.st_samples_kept = plan.st_samples_kept;
  out.speed_qp_status = plan.qp_status;
  out.speed_source = plan.source;
  return plan;
}

bool Planner::rests_in_lane(const CycleStart& start, const PathPlan& path,
                            const SpeedPlan& speed) const {
  return path.source == PathSource::kQp && speed.dp.ok &&
         !rests_across_line(speed.profile, speed.path, start.lane_edges, ego_.length, ego_.width);
}

bool Planner::replan(const CycleStart& start, bool must_rest_in_lane,
                     const std::vector<PredictedObstacle>& predicted, const PreviousCycle& previous,
                     PathPlan& path, SpeedPlan& speed, PlanningResult& out) {
  // The try writes its stage times into out (the cycle took them); the rest of out is the
  // try's only when it is taken.
  const PlanningResult before = out;
  PathPlan path2 = plan_path(start, predicted, previous, out);
  SpeedPlan speed2 = plan_speed(start, predicted, path2, out);
  if (!must_rest_in_lane || rests_in_lane(start, path2, speed2)) {
    if (speed.st_grid) speed_stage_.recycle(std::move(*speed.st_grid));
    path = std::move(path2);
    speed = std::move(speed2);
    return true;
  }
  const StageTimings ms = out.ms;
  out = before;
  out.ms = ms;
  return false;
}

void Planner::settle_stop(const CycleStart& start, bool held,
                          const std::vector<PredictedObstacle>& predicted,
                          const PreviousCycle& previous, PathPlan& path, SpeedPlan& speed,
                          PlanningResult& out) {
  if (held) {
    if (rests_in_lane(start, path, speed)) {
      if (!rest_station(speed.profile)) settle_.reset();  // it drives on: the hold is over
      return;
    }
    // The held lane no longer gives a plan that rests in it: plan as without it.
    settle_.reset();
    replan(start, false, predicted, previous, path, speed, out);
    return;
  }
  if (!params_.planner.stop_in_lane || gated(start.lane.goal_gate) || !path.have_path) return;
  StopSettleInput in;
  in.s = start.state.s;
  in.l = start.state.l;
  in.profile = &speed.profile;
  in.path = &speed.path;
  in.lane_edges = start.lane_edges;
  in.ego_length = ego_.length;
  in.ego_width = ego_.width;
  in.dddl_max = start.lane.dddl_max;
  const std::optional<CorridorSpec::GoalGate> gate = stop_gate(in);
  if (!gate) return;
  CycleStart gated_start = start;
  gated_start.lane.goal_gate = *gate;
  if (replan(gated_start, true, predicted, previous, path, speed, out)) settle_ = gate;
}

bool Planner::check_contact(const CycleStart& start,
                            const std::vector<PredictedObstacle>& obstacles,
                            const PathPlan& path, const PreviousCycle& previous,
                            SpeedPlan& speed, PlanningResult& out) const {
  ContactCheckInput in;
  in.start = start.speed_start();
  in.l = start.state.l;
  in.s_max = path.have_path && !path.blocked ? path.path.s.back()
                                             : std::numeric_limits<double>::infinity();
  in.stopping = out.speed_source == SpeedSource::kStop;
  in.previous_emergency = previous.emergency;
  in.obstacles = &obstacles;
  const ContactCheckOutput made =
      apfplan::check_contact(contact_spec_, in, speed.profile, speed.path);
  speed.contact_stop = made.contact_stop;
  if (made.held) out.path_source = PathSource::kHold;
  if (made.stopped) out.speed_source = SpeedSource::kStop;
  return made.emergency;
}

void Planner::assemble(const PlanningInput& input, const CycleStart& start, const PathPlan& path,
                       SpeedPlan& speed, bool emergency, PlanningResult& out) const {
  out.trajectory = combine_trajectory(line_, speed.path, speed.profile, input.time);
  out.path = std::move(speed.path);  // the speed stage is done with it
  // The ego stands across a lane line at the start, or the profile comes to rest so.
  const bool across =
      stands_across_line(out.path, start.state.s, start.v0, start.lane_edges, ego_.length,
                         ego_.width) ||
      rests_across_line(speed.profile, out.path, start.lane_edges, ego_.length, ego_.width);
  note_reason_and_status(path, speed, speed.contact_stop, emergency, across, config_.guide, out);
}

void Planner::keep_debug(const std::vector<PredictedObstacle>& predicted, PathPlan& path,
                         SpeedPlan& speed, PlanningResult& out) {
  auto debug = std::make_shared<PlanningDebug>();
  debug->obstacles = predicted;
  debug->grid = std::move(path.grid);
  debug->dp_path = std::move(path.dp.path);
  debug->corridor = std::move(path.corridor);
  debug->guide = std::move(path.guide);
  debug->path = path.path;
  debug->st_graph = std::move(speed.graph);
  debug->st_grid = std::move(speed.st_grid);
  debug->dp_speed = std::move(speed.dp);
  if (out.speed_source == SpeedSource::kQp) debug->qp_speed = speed.profile;
  debug->field.emplace(std::move(path.field));
  out.debug = std::move(debug);
}

}  // namespace apfplan
