#include "core/planner/planner.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "core/common/stage_timer.h"
#include "core/path/path_fallbacks.h"
#include "core/planner/map_end.h"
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
      lane_chooser_(lane_choice_spec(params, scenario.ego, goal_)),
      stitch_spec_(stitch_spec(params, ego_, line_, road_)) {
  if (params.planner.map_end) map_end_ = map_end_barriers(road_, line_, scenario.goal);
  if (!params.planner.known_tracks) return;
  for (const ObstacleSpec& o : scenario.obstacles) {
    if (o.motion == MotionKind::kTrajectory && !o.trajectory.empty()) {
      tracks_.emplace(o.id, std::make_shared<const FrenetTrack>(o.trajectory, line_));
    }
  }
}

Planner::~Planner() = default;

std::vector<PredictedObstacle> Planner::predict(const std::vector<ObstacleState>& obstacles,
                                                double ego_s, double time) const {
  PredictionSpec spec;
  spec.behind = params_.apf.d0;
  spec.ahead = std::max(params_.sampling.horizon, v_top() * params_.st.horizon) + params_.apf.d0;
  spec.horizon = params_.st.horizon;
  spec.moving_speed = params_.apf.moving_speed;
  spec.crossing_speed = params_.planner.crossing_speed;
  spec.tracks = tracks_.empty() ? nullptr : &tracks_;
  spec.time = time;
  std::vector<PredictedObstacle> out = predict_obstacles(obstacles, line_, ego_s, spec);
  for (const PredictedObstacle& b : map_end_) {
    if (b.s - 0.5 * b.length <= ego_s + spec.ahead) out.push_back(b);  // reading 61
  }
  return out;
}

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

PlanningResult Planner::plan(const PlanningInput& input) {
  PlanningResult out;
  {
    const StageTimer cycle_timer(out.ms.total);
    CycleStart start = stitch(stitch_spec_, input.previous.trajectory, input.time, input.ego);
    out.start = start.state;
    out.replanned = start.replanned;
    std::vector<PredictedObstacle> predicted;
    {
      const StageTimer timer(out.ms.predict);
      predicted = predict(input.obstacles, start.state.s, input.time);
    }
    {
      const StageTimer timer(out.ms.sampling);
      const double v_path = std::max({start.v0, limits_target(start.state.s), 1.0});
      start.lane =
          lane_chooser_.choose({start.state, start.v0, v_path, start.lane_edges, &predicted});
    }
    if (params_.planner.goal_follow && goal_ && input.time <= goal_->t_to) {
      mark_followed(predicted, start.lane.l_ref, start.lane_edges,
                    start.state.s + 0.5 * ego_.length, std::max(0.0, goal_->t_from - input.time));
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
      out.debug = planning_debug(predicted, path, speed, out.speed_source);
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
  // Reading 55: the path stages do not see a followed car (mark_followed).
  const auto followed = [](const PredictedObstacle& o) { return o.followed; };
  std::vector<PredictedObstacle> unfollowed;
  if (std::any_of(predicted.begin(), predicted.end(), followed)) {
    std::remove_copy_if(predicted.begin(), predicted.end(), std::back_inserter(unfollowed),
                        followed);
  }
  const std::vector<PredictedObstacle>& seen = unfollowed.empty() ? predicted : unfollowed;
  PathPlan made = path_stage_.plan(
      path_stage_input(start, seen, previous.path, previous.path_drivable, cycle_));
  note_path_stage(made, out);
  return made;
}

Planner::SpeedPlan Planner::plan_speed(const CycleStart& start,
                                       const std::vector<PredictedObstacle>& predicted,
                                       const PathPlan& path, PlanningResult& out) {
  SpeedPlan plan{speed_stage_.plan(speed_stage_input(start, predicted, path))};
  note_speed_stage(plan, out);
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

}  // namespace apfplan
