#include "core/speed/speed_stage.h"

#include <algorithm>
#include <cmath>

#include "core/common/stage_timer.h"
#include "core/field/safety_margin.h"
#include "core/path/path_fallbacks.h"
#include "core/speed/follow_gap.h"

namespace apfplan {
SpeedStageSpec speed_stage_spec(const Params& p, SamplingMode sampling, const EgoSpec& ego,
                                RoadSpec road, ReferenceLine line, std::optional<GoalTiming> goal) {
  SpeedStageSpec spec;
  spec.st = p.st;
  spec.st_sampling = p.st_sampling;
  spec.dp_speed = p.dp_speed;
  spec.speed_qp = p.speed_qp;
  spec.safety = p.safety;
  spec.vehicle = p.vehicle;
  spec.solver = p.solver;
  spec.follower_reach = p.apf.d0;
  spec.sampling_horizon = p.sampling.horizon;
  spec.path_ds = p.path_qp.ds;
  spec.sampling = sampling;
  spec.ego_length = ego.length;
  spec.ego_width = ego.width;
  spec.target_speed = ego.target_speed;
  spec.road = std::move(road);
  spec.line = std::move(line);
  spec.goal = std::move(goal);
  return spec;
}

SpeedStage::SpeedStage(SpeedStageSpec spec)
    : spec_(std::move(spec)),
      solver_(make_qp_solver(spec_.solver.backend, spec_.solver)),
      dp_search_(spec_.dp_speed) {}

StSamplingParams SpeedStage::st_sampling() const {
  // The DP resolves speed in steps of ds/dt: the row spacing is narrowed (never widened) so
  // that V_ref is a whole number of rows per column and free-road cruising is exact. Never
  // widened, because the DP's accelerations are whole multiples of ds/dt^2: a spacing 2 %
  // wider than 0.25 m at 0.5 s made 2 m/s^2 two steps of 1.02 and so out of reach, and the DP
  // accelerated at half of speed_qp.a_max and braked at -3.07 instead of -4 m/s^2.
  StSamplingParams st_sampling = spec_.st_sampling;
  const double rows_per_column = spec_.target_speed * st_sampling.dt / st_sampling.ds;
  if (rows_per_column >= 1.0) {
    st_sampling.ds = spec_.target_speed * st_sampling.dt / std::ceil(rows_per_column - 1e-9);
  }
  return st_sampling;
}

double SpeedStage::goal_v_ref(double t, double s, double v_ref, double v_max,
                              double v_follower) const {
  if (!spec_.goal || s >= spec_.goal->s_hi) return v_ref;
  const GoalTiming& g = *spec_.goal;
  // Reading: aim a quarter of the way into the goal's stations and times, not at their edges.
  const double s_margin = 0.25 * (g.s_hi - g.s_lo);
  const double t_margin = 0.25 * (g.t_to - g.t_from);
  double v = v_ref;
  // Not too late: in the goal's first stations before the interval's last quarter.
  if (s < g.s_lo + s_margin && g.t_to - t_margin > t + 1e-6) {
    v = std::max(v, std::min(v_max, (g.s_lo + s_margin - s) / (g.t_to - t_margin - t)));
  }
  // Not too early: no further than its last stations when the interval's first quarter is over.
  // Reading: never by holding back below the car behind in the ego's path (a recorded car does
  // not react: it would run into the ego, which CommonRoad counts as unsolved as well).
  if (g.t_from + t_margin > t + 1e-6) {
    const double early = std::max(0.0, (g.s_hi - s_margin - s) / (g.t_from + t_margin - t));
    v = std::min(v, std::max(early, std::min(v, v_follower)));
  }
  // The goal's speed: slow into its interval before its stations (at half of speed_qp.a_min,
  // a comfortable braking), and keep within it inside them.
  if (g.speed) {
    const double brake = 0.5 * std::abs(spec_.speed_qp.a_min);
    const double ahead = std::max(0.0, g.s_lo - s);
    v = std::min(v, std::sqrt((*g.speed)[1] * (*g.speed)[1] + 2.0 * brake * ahead));
    if (ahead == 0.0) v = std::max(v, (*g.speed)[0]);
  }
  return std::clamp(v, 0.0, v_max);
}

SpeedLimits SpeedStage::speed_limits(const LateralPath& path, double t, double v_follower) const {
  std::vector<double> kappa(path.s.size());
  for (std::size_t i = 0; i < path.s.size(); ++i) {
    // kappa ~ kappa_ref + l'' for small l and l'.
    kappa[i] = spec_.line.at(path.s[i]).kappa + path.ddl[i];
  }
  SpeedLimits limits = make_speed_limits(spec_.speed_qp, spec_.target_speed, path.s, kappa);
  // The comfortable a_max within what the vehicle can do at the highest speed the road allows
  // (above v_switch its engine gives a_max v_switch / v; binds only above 42 m/s by default).
  const VehicleParams& vehicle = spec_.vehicle;
  limits.a_max = std::min(limits.a_max, vehicle.accel_max * vehicle.accel_switch_speed /
                                            std::max(v_top(), vehicle.accel_switch_speed));
  const double s0 = path.s.empty() ? 0.0 : path.s.front();
  if (spec_.road.speed_limits.empty()) {
    limits.v_ref = goal_v_ref(t, s0, limits.v_ref, limits.v_max, v_follower);
    return limits;
  }
  // The road's speed limits stand for speed_qp.v_max, station by station (SpeedLimits::limit_at
  // takes the least of v_max and these), and cap V_ref where the cycle starts.
  limits.v_max = v_top();
  limits.v_ref = goal_v_ref(t, s0, limits_target(s0), limits.v_max, v_follower);
  for (std::size_t i = 0; i < path.s.size(); ++i) {
    const double road = spec_.road.speed_limit_at(path.s[i], limits.v_max);
    limits.v_max_at[i] =
        std::abs(kappa[i]) > kStraightCurvature ? std::min(road, limits.v_max_at[i]) : road;
  }
  return limits;
}

void SpeedStage::build_graph(const SpeedStageInput& in, SpeedStageOutput& out) {
  const StageTimer timer(out.st_graph_ms);
  StGraphSpec gspec;
  gspec.horizon = spec_.st.horizon;
  gspec.dt = spec_.st.dt;
  gspec.buffer = spec_.st.buffer;
  gspec.ego_length = spec_.ego_length;
  gspec.ego_width = spec_.ego_width;
  gspec.path_step = spec_.st.path_step;
  // Eq. 4 read for speed, for pedestrians and cyclists (StGraphSpec).
  gspec.vru_gap_min = spec_.safety.pass_gap_min;
  gspec.crossing_time_gap = spec_.safety.crossing_time_gap;
  gspec.yield_to_crossing = spec_.safety.yield_to_crossing;
  gspec.cap_gap_max = eq4_margin(std::max(v_top(), in.start.v));
  // Regions come from the planned path only: beyond its end the straight continuation
  // would run into obstacles that the next cycles' paths go around. Unless the road is
  // blocked, the speed planner may still go past the end (the continuation sets the rows
  // and the bound).
  out.graph = build_st_graph(*in.obstacles, *in.path, gspec);
  out.graph.s_end = std::max(out.graph.s_end, out.path.s.back());
  // Before the grid: a region that ends with its recording leaves its samples after the end.
  if (!spec_.st.follower_beyond_track) end_followers_with_tracks(in, out.graph);
  out.st_grid = StSamplingGrid::build(out.graph, *in.field, out.path, st_sampling(), spec_.sampling,
                                      std::move(st_grid_spare_));
  out.st_samples_total = out.st_grid->total_count();
  out.st_samples_kept = out.st_grid->kept_count();
}

bool SpeedStage::in_path(const PredictedObstacle& o, double l) const {
  return std::abs(o.l - l) < 0.5 * (spec_.ego_width + o.width);
}

const PredictedObstacle* SpeedStage::follower(const SpeedStageInput& in) const {
  double gap = HUGE_VAL;
  const PredictedObstacle* follower = nullptr;
  for (const PredictedObstacle& o : *in.obstacles) {
    const double behind = in.start.s - o.s;
    if (in_path(o, in.l) && behind > 0.0 && behind < std::min(gap, spec_.follower_reach)) {
      gap = behind;
      follower = &o;
    }
  }
  return follower;
}

const PredictedObstacle* SpeedStage::behind_in_path(const SpeedStageInput& in,
                                                    const StBoundary& b) const {
  if (b.obstacle < 0 || b.yield_only) return nullptr;
  const PredictedObstacle& o = (*in.obstacles)[static_cast<std::size_t>(b.obstacle)];
  return in_path(o, in.l) && o.s < in.start.s ? &o : nullptr;
}

void SpeedStage::end_followers_with_tracks(const SpeedStageInput& in, StGraph& graph) const {
  // Reading 57: behind the ego, a recorded car's region ends with its recording. Beyond it the
  // track goes on at its last velocity, which runs a car that was slowing behind a queue into
  // the ego standing in it; the car behind has to brake for the ego, not the ego flee it.
  for (StBoundary& b : graph.boundaries) {
    const PredictedObstacle* o = behind_in_path(in, b);
    if (!o || !o->track) continue;
    const double t_end = o->track->t_end() - o->track_time;
    for (std::size_t k = 0; k < b.t.size(); ++k) {
      if (!(b.t[k] > t_end + 1e-9)) continue;
      b.occupied[k] = false;
      b.s_lo[k] = b.s_hi[k] = 0.0;
      if (!b.s_follow.empty()) b.s_follow[k] = 0.0;
    }
  }
}

double SpeedStage::rest_station(const SpeedStageInput& in, const StGraph& graph) const {
  // Reading 56: the follow bound at the horizon's end of a region that the path meets from the
  // start to the horizon's end, of an obstacle ahead that stands then.
  double rest = HUGE_VAL;
  for (const StBoundary& b : graph.boundaries) {
    if (b.obstacle < 0 || b.yield_only || b.occupied.empty()) continue;
    if (!b.occupied.front() || !b.occupied.back()) continue;
    const PredictedObstacle& o = (*in.obstacles)[static_cast<std::size_t>(b.obstacle)];
    if (!(o.s > in.start.s)) continue;
    if (o.s_dot_at(b.t.back()) > 0.1) continue;
    rest = std::min(rest, b.s_follow.empty() ? b.s_lo.back() : b.s_follow.back());
  }
  return rest;
}

void SpeedStage::drop_followers(const SpeedStageInput& in, const SpeedLimits& limits,
                                SpeedStageOutput& out) {
  // Reading 50: a car behind the ego in its path (its centre behind the ego's at the cycle's
  // start) that the ego cannot stay ahead of, fast as it closes or with a car ahead to brake
  // for, leaves no profile; the comfortable stop that would follow is the worst answer to
  // it. The ego plans for what is ahead as if the car were not there: that car's to avoid
  // (nuPlan does not count a rear contact against the ego).
  const auto behind = [&](const StBoundary& b) { return behind_in_path(in, b) != nullptr; };
  const auto& all = out.graph.boundaries;
  if (std::none_of(all.begin(), all.end(), behind)) return;
  StGraph graph = out.graph;
  graph.boundaries.erase(std::remove_if(graph.boundaries.begin(), graph.boundaries.end(), behind),
                         graph.boundaries.end());
  StSamplingGrid grid =
      StSamplingGrid::build(graph, *in.field, out.path, st_sampling(), spec_.sampling);
  DpSpeedResult dp = dp_search_.search(grid, graph, in.start, limits);
  if (!dp.ok) return;
  out.graph = std::move(graph);
  out.st_samples_total = grid.total_count();
  out.st_samples_kept = grid.kept_count();
  out.st_grid = std::move(grid);
  out.dp = std::move(dp);
  out.followers_dropped = true;
}

void SpeedStage::solve_qp(const SpeedStageInput& in, const SpeedLimits& limits,
                          SpeedStageOutput& out) {
  const SpeedQp sqp(spec_.speed_qp, spec_.st);
  const PiecewiseJerkSpec shape = sqp.make_spec(out.dp, out.graph, in.start, limits);
  const QpWarmStart* warm = warm_ && warm_start_fits(*warm_, shape) ? &*warm_ : nullptr;
  SpeedQpResult qp_result = sqp.solve(*solver_, out.dp, out.graph, in.start, limits, warm);
  out.qp_status = qp_result.status;
  if (qp_result.status == QpStatus::kOptimal) {
    out.profile = std::move(qp_result.profile);
    warm_ = std::move(qp_result.warm_start);
    out.source = SpeedSource::kQp;
    out.relaxed = {qp_result.yield_bounds_relaxed, qp_result.overtake_bounds_relaxed};
    out.limit_excess = qp_result.speed_limit_excess;
  } else {
    out.profile = out.dp.profile;
    warm_.reset();
    out.source = SpeedSource::kDp;
  }
}

SpeedStageOutput SpeedStage::plan(const SpeedStageInput& in) {
  SpeedStageOutput out;
  const double reach = std::max(spec_.sampling_horizon, v_top() * spec_.st.horizon);
  out.path = in.have_path && !in.blocked ? extend_path(*in.path, in.start.s + reach, spec_.path_ds)
                                         : *in.path;
  if (in.have_path) {
    build_graph(in, out);
    // The nearest car behind in the ego's path, within follower_reach: with a goal, holding
    // back for the goal's interval must not go below its speed along the road; and the time
    // gap to a car ahead asks for no more than the middle of the space between the two
    // (FollowSpec).
    const PredictedObstacle* behind = follower(in);
    const double v_follower = spec_.goal && behind ? std::max(0.0, behind->s_dot) : 0.0;
    FollowSpec follow;
    follow.time_gap = spec_.st.follow_time_gap;
    follow.a_comfort = -spec_.st.follow_decel;
    follow.jerk_max = spec_.speed_qp.jerk_max;
    if (behind) {
      follow.rear_s = behind->s + 0.5 * (behind->length + spec_.ego_length) + spec_.st.buffer;
      follow.rear_v = std::max(0.0, behind->s_dot);
    }
    add_follow_bounds(out.graph, *in.obstacles, in.start, follow);
    SpeedLimits limits = speed_limits(out.path, in.clock, v_follower);
    if (spec_.dp_speed.rest_decel > 0.0) {
      limits.stop_s = rest_station(in, out.graph);
      limits.stop_decel = spec_.dp_speed.rest_decel;
    }
    {
      const StageTimer timer(out.dp_speed_ms);
      out.dp = dp_search_.search(*out.st_grid, out.graph, in.start, limits);
      if (!out.dp.ok) drop_followers(in, limits, out);
    }
    const StageTimer timer(out.qp_speed_ms);
    if (out.dp.ok) solve_qp(in, limits, out);
  }
  if (out.profile.empty()) {
    out.profile = stop_profile(in.start, spec_.speed_qp.a_min, spec_.speed_qp.jerk_max,
                               spec_.st.horizon, spec_.st.dt);
    out.source = SpeedSource::kStop;
  }
  return out;
}

}  // namespace apfplan
