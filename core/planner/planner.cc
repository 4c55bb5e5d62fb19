#include "core/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace apfplan {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A path that holds the start's lateral position: what the ego follows when no path is found.
LateralPath hold_lane(double s0, double l, double length) {
  LateralPath p;
  p.s = {s0, s0 + length};
  p.l = {l, l};
  p.dl = {0.0, 0.0};
  p.ddl = {0.0, 0.0};
  return p;
}

// The rest of `last` from the start (s0, l0, dl0, ddl0) on, when the start lies on it (within
// `tolerance` laterally) and it goes on beyond: what a stop follows when this cycle finds no
// path, so that braking keeps to the way the last cycles found around an obstacle instead of
// straightening into it. Empty otherwise.
LateralPath rest_of(const LateralPath& last, double s0, double l0, double dl0, double ddl0,
                    double tolerance) {
  LateralPath p;
  if (last.empty() || s0 < last.s.front() || s0 >= last.s.back() ||
      !(std::abs(last.eval(s0) - l0) <= tolerance)) {
    return p;
  }
  p.s = {s0};
  p.l = {l0};
  p.dl = {dl0};
  p.ddl = {ddl0};
  for (std::size_t i = 0; i < last.s.size(); ++i) {
    if (last.s[i] <= s0 + 1e-6) continue;
    p.s.push_back(last.s[i]);
    p.l.push_back(last.l[i]);
    p.dl.push_back(last.dl[i]);
    p.ddl.push_back(last.ddl[i]);
  }
  return p;
}

// The path continued straight beyond its last station up to `s_end`, so that the speed
// planner is not held back by the end of the path horizon when nothing blocks the road.
LateralPath extend_path(LateralPath path, double s_end, double ds) {
  if (path.empty()) return path;
  const double l = path.l.back();
  for (double s = path.s.back() + ds; s <= s_end + 1e-9; s += ds) {
    path.s.push_back(s);
    path.l.push_back(l);
    path.dl.push_back(0.0);
    path.ddl.push_back(0.0);
  }
  return path;
}

bool same_shape(const QpWarmStart& w, const PiecewiseJerkSpec& spec) {
  return w.x.size() == 3 * static_cast<Eigen::Index>(spec.n);
}

}  // namespace

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kFallback:
      return "fallback";
    case PlanStatus::kStop:
      return "stop";
    case PlanStatus::kEmergency:
      return "emergency";
  }
  return "?";
}

std::string_view to_string(PlanReason reason) {
  switch (reason) {
    case PlanReason::kEmergency:
      return "emergency";
    case PlanReason::kNoPath:
      return "no_path";
    case PlanReason::kNoSpeedProfile:
      return "no_speed_profile";
    case PlanReason::kContactPredicted:
      return "contact_predicted";
    case PlanReason::kQpInfeasible:
      return "qp_infeasible";
    case PlanReason::kQpIterationCap:
      return "qp_iteration_cap";
    case PlanReason::kQpNumerical:
      return "qp_numerical";
    case PlanReason::kQpInvalidInput:
      return "qp_invalid_input";
    case PlanReason::kGuideFailed:
      return "guide_failed";
    case PlanReason::kRrtUnsolved:
      return "rrt_unsolved";
    case PlanReason::kYieldBoundsRelaxed:
      return "yield_bounds_relaxed";
    case PlanReason::kOvertakeBoundsRelaxed:
      return "overtake_bounds_relaxed";
    case PlanReason::kSamplingRetry:
      return "sampling_retry";
    case PlanReason::kNone:
      return "none";
  }
  return "?";
}

PlanReason qp_reason(QpStatus status) {
  switch (status) {
    case QpStatus::kInfeasible:
      return PlanReason::kQpInfeasible;
    case QpStatus::kMaxIterations:
      return PlanReason::kQpIterationCap;
    case QpStatus::kNumericalError:
      return PlanReason::kQpNumerical;
    case QpStatus::kInvalidInput:
      return PlanReason::kQpInvalidInput;
    case QpStatus::kOptimal:
    case QpStatus::kNotRun:
      break;
  }
  return PlanReason::kNone;
}

std::string_view to_string(PathSource source) {
  switch (source) {
    case PathSource::kQp:
      return "qp";
    case PathSource::kDp:
      return "dp";
    case PathSource::kLast:
      return "last";
    case PathSource::kHold:
      return "hold";
    case PathSource::kNone:
      return "none";
  }
  return "?";
}

std::string_view to_string(SpeedSource source) {
  switch (source) {
    case SpeedSource::kQp:
      return "qp";
    case SpeedSource::kDp:
      return "dp";
    case SpeedSource::kStop:
      return "stop";
  }
  return "?";
}

std::uint64_t cycle_seed(std::uint64_t run_seed, std::uint64_t cycle) {
  std::uint64_t z = run_seed * 0x9E3779B97F4A7C15ull + cycle + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Planner::Planner(const Scenario& scenario, const Params& params, const PlannerConfig& config)
    : road_(scenario.road),
      line_(scenario.reference_line),
      ego_(scenario.ego),
      params_(params),
      config_(config),
      path_solver_(make_qp_solver(params.solver.backend, params.solver)),
      speed_solver_(make_qp_solver(params.solver.backend, params.solver)),
      dp_speed_search_(params.dp_speed) {
  lane_edges_.push_back(road_.l_lb());
  for (const double l : road_.lane_lines()) lane_edges_.push_back(l);
  lane_edges_.push_back(road_.l_ub());
}

Planner::~Planner() = default;

std::vector<PredictedObstacle> Planner::predict(const std::vector<ObstacleState>& obstacles,
                                                double ego_s) const {
  std::vector<PredictedObstacle> out;
  const double behind = params_.apf.d0;
  const double ahead = std::max(params_.sampling.horizon,
                                params_.speed_qp.v_max * params_.st.horizon) + params_.apf.d0;
  for (const ObstacleState& o : obstacles) {
    double s = 0.0, l = 0.0;
    xy_to_frenet(line_, o.x, o.y, s, l);
    // Anything that can reach the horizon within it stays: a fast car from behind matters.
    const double reach = o.speed * params_.st.horizon;
    if (s < ego_s - behind - reach || s > ego_s + ahead + reach) continue;
    const RefPoint r = line_.at(s);
    const double dtheta = normalize_angle(o.heading - r.heading);
    const double one_minus_kl = std::max(1.0 - r.kappa * l, 1e-3);
    PredictedObstacle p;
    p.id = o.id;
    p.kind = o.kind;
    p.length = o.length;
    p.width = o.width;
    p.mass = o.mass;
    p.s = s;
    p.l = l;
    p.heading = dtheta;
    p.s_dot = o.speed * std::cos(dtheta) / one_minus_kl;
    p.l_dot = o.speed * std::sin(dtheta);
    p.s_ddot = o.accel * std::cos(dtheta) / one_minus_kl;
    p.l_ddot = o.accel * std::sin(dtheta);
    p.dynamic = o.speed > params_.apf.moving_speed;
    p.crossing = std::abs(p.l_dot) > params_.planner.crossing_speed;
    out.push_back(std::move(p));
  }
  return out;
}

FrenetState Planner::stitch(const PlanningInput& input, bool& replanned,
                            double& lateral_error) const {
  replanned = true;
  lateral_error = 0.0;
  if (!last_.empty() && input.time >= last_.start_time() && input.time <= last_.end_time()) {
    // Apollo's trajectory stitcher: continue the last plan where the ego should be now, unless
    // the ego has drifted too far from it.
    const TrajectoryPoint p = last_.at(input.time);
    const double dx = input.ego.x - p.x, dy = input.ego.y - p.y;
    const double c = std::cos(p.heading), sn = std::sin(p.heading);
    const double lon = dx * c + dy * sn, lat = -dx * sn + dy * c;
    if (std::abs(lat) <= params_.planner.stitch_lateral &&
        std::abs(lon) <= params_.planner.stitch_longitudinal) {
      replanned = false;
      lateral_error = std::abs(lat);
      return p.frenet();
    }
  }
  return to_frenet(line_, input.ego);
}

PlanningResult Planner::plan(const PlanningInput& input) {
  const auto t_cycle = Clock::now();
  PlanningResult out;
  const Params& p = params_;
  const std::uint64_t cycle = cycle_++;
  double tracking_error = 0.0;
  out.start = stitch(input, out.replanned, tracking_error);
  const FrenetState& start = out.start;
  const double v0 = std::max(start.s_dot, 0.0);

  // ---- field and SL sampling
  auto t0 = Clock::now();
  // A road whose lanes vary in width: this cycle's edges over its horizon (RoadSpec::edges_over).
  const std::vector<double> lane_edges =
      road_.varying_width() ? road_.edges_over(start.s, start.s + p.sampling.horizon) : lane_edges_;
  const PotentialField field(p.apf, lane_edges.front(), lane_edges.back(),
                             FieldEgo{v0, start.s_ddot, ego_.width},
                             predict(input.obstacles, start.s), lane_edges);
  const TimeMapping time{start.s, v0, p.st.horizon, p.planner.time_speed_min};
  SlGridSpec grid_spec;
  grid_spec.s0 = start.s;
  grid_spec.horizon = p.sampling.horizon;
  grid_spec.ds = p.sampling.ds;
  grid_spec.dl = p.sampling.dl;
  grid_spec.u_max = p.sampling.u_max;
  grid_spec.mode = config_.sampling;
  grid_spec.time = time;
  grid_spec.margin = eq4_margin(v0);
  SamplingGrid grid = SamplingGrid::build(field, grid_spec);
  out.samples_total = grid.total_count();
  out.samples_kept = grid.kept_count();
  out.ms.sampling = ms_since(t0);

  // ---- DP path
  t0 = Clock::now();
  const PathStart path_start{start.s, start.l, start.dl, start.ddl};
  DpPathResult dp = DpPathSearch(p.dp_path, ego_.length, p.safety.pass_gap_min).search(field, grid, path_start);
  out.dp_edges = dp.edges_evaluated;
  // Adaptive sampling may drop every point of a narrow passage (their potential is high
  // exactly because they are near obstacles); when its DP cannot reach the horizon, the cycle
  // searches the uniform grid again and reports a fallback, so that only a real blockage
  // shortens the path.
  bool sampling_fallback = false;
  if (config_.sampling == SamplingMode::kAdaptive &&
      (dp.status != DpPathStatus::kOk || dp.path.knot_s.size() < grid.stations().size() + 1)) {
    SlGridSpec uniform_spec = grid_spec;
    uniform_spec.mode = SamplingMode::kUniform;
    SamplingGrid uniform = SamplingGrid::build(field, uniform_spec);
    DpPathResult retry = DpPathSearch(p.dp_path, ego_.length, p.safety.pass_gap_min).search(field, uniform, path_start);
    out.dp_edges += retry.edges_evaluated;
    if (retry.status == DpPathStatus::kOk &&
        (dp.status != DpPathStatus::kOk || retry.path.end_s() > dp.path.end_s() + 1e-9)) {
      dp = std::move(retry);
      grid = std::move(uniform);
      sampling_fallback = true;
    }
  }
  out.ms.dp_path = ms_since(t0);

  // ---- corridor, guide line, path QP
  LateralPath path;
  Corridor corridor;
  GuideReference guide;
  bool blocked = true;
  if (dp.status == DpPathStatus::kOk) {
    t0 = Clock::now();
    CorridorSpec cspec;
    const int n = static_cast<int>(std::floor((dp.path.end_s() - start.s) / p.path_qp.ds + 1e-9));
    for (int i = 0; i <= n; ++i) cspec.stations.push_back(start.s + i * p.path_qp.ds);
    cspec.ego_length = ego_.length;
    cspec.ego_width = ego_.width;
    // The corridor keeps the measured ego clear, not only the planned one: a cycle that
    // continues the last trajectory while the vehicle runs beside it (pure pursuit cutting a
    // swerve's corner) widens the buffer by that lateral error (0 with ideal tracking).
    cspec.buffer = p.corridor.buffer + tracking_error;
    cspec.lane_edges = lane_edges;
    cspec.lane_window = std::max(ego_.length, p.corridor.lane_window_stations * p.sampling.ds);
    cspec.time = time;
    cspec.band = safe_band(v0, p.safety.gap_max, p.safety.band_min_width);
    cspec.band_lead = p.apf.band_lead + p.apf.band_ramp;
    corridor = build_corridor(field, dp.path, cspec);
    keep_vulnerable_gap(corridor, field.obstacles(), dp.path, cspec, p.safety.pass_gap_min,
                        eq4_margin(ego_.target_speed));
    blocked = corridor.blocked_at >= 0 ||
              dp.path.end_s() < start.s + p.sampling.horizon - 0.5 * p.sampling.ds;
    out.ms.corridor = ms_since(t0);

    if (corridor.size() >= 2) {
      t0 = Clock::now();
      const GuideLineInput gin{corridor, dp.path, field, path_start, time, p,
                               cycle_seed(static_cast<std::uint64_t>(p.simulation.seed), cycle),
                               lane_edges, cspec.lane_window, v0};
      guide = make_guide_line(config_.guide)->build(gin);
      out.ms.guide = ms_since(t0);

      t0 = Clock::now();
      std::vector<double> kappa_ref(corridor.s.size());
      for (std::size_t i = 0; i < corridor.s.size(); ++i) kappa_ref[i] = line_.at(corridor.s[i]).kappa;
      const PathQp qp(p.path_qp);
      const PiecewiseJerkSpec shape = qp.make_spec(corridor, guide, path_start, kappa_ref);
      const QpWarmStart* warm =
          path_warm_ && same_shape(*path_warm_, shape) ? &*path_warm_ : nullptr;
      PathQpResult qp_result =
          guide.ok ? qp.solve(*path_solver_, corridor, guide, path_start, kappa_ref, warm)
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
        if (last_path_drivable_) {
          path = rest_of(last_path_, start.s, start.l, start.dl, start.ddl, p.planner.stitch_lateral);
        }
        if (!path.empty()) {
          out.path_source = PathSource::kLast;
        } else {
          path = sample_dp_path(dp.path, corridor.s);
          out.path_source = PathSource::kDp;
        }
      }
      out.ms.qp_path = ms_since(t0);
    }
  }
  const bool have_path = !path.empty();
  if (!have_path) {
    // No path this cycle: the stop follows the rest of the last path when the ego is on it,
    // else holds the lateral position.
    path = rest_of(last_path_, start.s, start.l, start.dl, start.ddl, p.planner.stitch_lateral);
    if (path.empty()) path = hold_lane(start.s, start.l, p.planner.hold_length);
  }

  // ---- ST graph, ST sampling, DP speed, speed QP
  const double reach = std::max(p.sampling.horizon, p.speed_qp.v_max * p.st.horizon);
  LateralPath speed_path =
      have_path && !blocked ? extend_path(path, start.s + reach, p.path_qp.ds) : path;
  const SpeedStart speed_start{start.s, v0, start.s_ddot};
  RelaxedBounds relaxed;  // of the speed QP whose profile the cycle uses
  SpeedProfile profile;
  StGraph graph;
  std::optional<StSamplingGrid> st_grid;
  DpSpeedResult dp_speed;
  if (have_path) {
    t0 = Clock::now();
    StGraphSpec gspec;
    gspec.horizon = p.st.horizon;
    gspec.dt = p.st.dt;
    gspec.buffer = p.st.buffer;
    gspec.ego_length = ego_.length;
    gspec.ego_width = ego_.width;
    gspec.path_step = p.st.path_step;
    // Eq. 4 read for speed, for pedestrians and cyclists (StGraphSpec).
    gspec.vru_gap_min = p.safety.pass_gap_min;
    gspec.crossing_time_gap = p.safety.crossing_time_gap;
    gspec.cap_gap_max = eq4_margin(std::max(p.speed_qp.v_max, v0));
    // Regions come from the planned path only: beyond its end the straight continuation would
    // run into obstacles that the next cycles' paths go around. Unless the road is blocked, the
    // speed planner may still go past the end (the continuation sets the rows and the bound).
    graph = build_st_graph(field.obstacles(), path, gspec);
    graph.s_end = std::max(graph.s_end, speed_path.s.back());
    // The DP resolves speed in steps of ds/dt: the row spacing is narrowed (never widened) so
    // that V_ref is a whole number of rows per column and free-road cruising is exact. Never
    // widened, because the DP's accelerations are whole multiples of ds/dt^2: a spacing 2 %
    // wider than 0.25 m at 0.5 s made 2 m/s^2 two steps of 1.02 and so out of reach, and the DP
    // accelerated at half of speed_qp.a_max and braked at -3.07 instead of -4 m/s^2.
    StSamplingParams st_sampling = p.st_sampling;
    const double rows_per_column = ego_.target_speed * st_sampling.dt / st_sampling.ds;
    if (rows_per_column >= 1.0) {
      st_sampling.ds = ego_.target_speed * st_sampling.dt / std::ceil(rows_per_column - 1e-9);
    }
    st_grid = StSamplingGrid::build(graph, field, speed_path, st_sampling, config_.sampling,
                                    std::move(st_grid_spare_));
    out.st_samples_total = st_grid->total_count();
    out.st_samples_kept = st_grid->kept_count();
    out.ms.st_graph = ms_since(t0);

    SpeedLimits limits;
    limits.v_ref = ego_.target_speed;
    limits.v_max = p.speed_qp.v_max;
    limits.a_max = p.speed_qp.a_max;
    limits.a_min = p.speed_qp.a_min;
    limits.jerk_max = p.speed_qp.jerk_max;
    limits.stations = speed_path.s;
    limits.v_max_at.resize(speed_path.s.size());
    for (std::size_t i = 0; i < speed_path.s.size(); ++i) {
      // kappa ~ kappa_ref + l'' for small l and l'.
      const double kappa = std::abs(line_.at(speed_path.s[i]).kappa + speed_path.ddl[i]);
      limits.v_max_at[i] = kappa > 1e-6 ? std::sqrt(p.speed_qp.lat_acc_max / kappa) : p.speed_qp.v_max;
    }

    t0 = Clock::now();
    dp_speed = dp_speed_search_.search(*st_grid, graph, speed_start, limits);
    out.ms.dp_speed = ms_since(t0);

    t0 = Clock::now();
    if (dp_speed.ok) {
      const SpeedQp sqp(p.speed_qp, p.st);
      const PiecewiseJerkSpec shape = sqp.make_spec(dp_speed, graph, speed_start, limits);
      const QpWarmStart* warm =
          speed_warm_ && same_shape(*speed_warm_, shape) ? &*speed_warm_ : nullptr;
      SpeedQpResult qp_result = sqp.solve(*speed_solver_, dp_speed, graph, speed_start, limits, warm);
      out.speed_qp_status = qp_result.status;
      if (qp_result.status == QpStatus::kOptimal) {
        profile = std::move(qp_result.profile);
        speed_warm_ = std::move(qp_result.warm_start);
        out.speed_source = SpeedSource::kQp;
        relaxed = {qp_result.yield_bounds_relaxed, qp_result.overtake_bounds_relaxed};
      } else {
        profile = dp_speed.profile;
        speed_warm_.reset();
        out.speed_source = SpeedSource::kDp;
      }
    }
    out.ms.qp_speed = ms_since(t0);
  }
  if (profile.empty()) {
    profile = stop_profile(speed_start, p.speed_qp.a_min, p.speed_qp.jerk_max, p.st.horizon, p.st.dt);
    out.speed_source = SpeedSource::kStop;
  }

  // ---- predicted contact: the profile, else a comfortable stop, else an emergency stop
  // Reading of "no comfortable profile avoids the predicted contact": the speed planner's
  // profile and the stop at speed_qp.a_min are the comfortable candidates; when both touch an
  // obstacle ahead, the cycle brakes at vehicle.a_emergency (after a vehicle.jerk_emergency
  // ramp). Beyond the end of a free path the next cycles' paths go around what lies there
  // (as for the ST graph); before a blockage, or along a stop without a path, they do not.
  const ContactSpec contact{ego_.length, ego_.width,
                            have_path && !blocked ? path.s.back()
                                                  : std::numeric_limits<double>::infinity(),
                            p.st.dt};
  bool contact_stop = false, emergency = false;
  const auto emergency_stop = [&] {
    return stop_profile(speed_start, p.vehicle.a_emergency, p.vehicle.jerk_emergency,
                        p.st.horizon, p.st.dt);
  };
  if (predicted_contact(profile, speed_path, field.obstacles(), contact)) {
    if (out.speed_source != SpeedSource::kStop) {
      SpeedProfile calm =
          stop_profile(speed_start, p.speed_qp.a_min, p.speed_qp.jerk_max, p.st.horizon, p.st.dt);
      if (!predicted_contact(calm, speed_path, field.obstacles(), contact)) {
        profile = std::move(calm);
        contact_stop = true;
      }
    }
    if (!contact_stop) {
      profile = emergency_stop();
      emergency = true;
      // An emergency stop whose path still leads into the contact (a lane change towards what
      // stands in the other lane) brakes holding the lateral offset instead, when that stays
      // clear: braking hard is safer straight than in the middle of a swerve.
      if (predicted_contact(profile, speed_path, field.obstacles(), contact)) {
        LateralPath straight = hold_lane(start.s, start.l, p.planner.hold_length);
        const ContactSpec straight_contact{ego_.length, ego_.width,
                                           std::numeric_limits<double>::infinity(), p.st.dt};
        if (!predicted_contact(profile, straight, field.obstacles(), straight_contact)) {
          speed_path = std::move(straight);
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
  const bool stops = !profile.v.empty() && profile.v.back() <= p.eval.stopped_speed;
  if (!emergency && last_emergency_ && stops && v0 > 0.0) {
    profile = emergency_stop();
    emergency = true;
  }
  last_emergency_ = emergency;

  out.trajectory = combine_trajectory(line_, speed_path, profile, input.time);
  last_ = out.trajectory;
  last_path_ = speed_path;
  last_path_drivable_ =
      out.path_source == PathSource::kQp || out.path_source == PathSource::kLast;
  // The reason (the most severe, PlanReason's order) and the status.
  const auto note = [&out](PlanReason r) { out.reason = std::min(out.reason, r); };
  if (emergency) note(PlanReason::kEmergency);
  if (contact_stop) note(PlanReason::kContactPredicted);
  if (out.path_source == PathSource::kNone) note(PlanReason::kNoPath);
  if (have_path && !dp_speed.ok) note(PlanReason::kNoSpeedProfile);
  note(qp_reason(out.path_qp_status));
  note(qp_reason(out.speed_qp_status));
  if (corridor.size() >= 2 && !guide.ok) note(PlanReason::kGuideFailed);
  if (config_.guide == GuideKind::kRrt && guide.ok && !guide.rrt_solved && corridor.size() >= 2) {
    note(PlanReason::kRrtUnsolved);
  }
  if (relaxed.yield) note(PlanReason::kYieldBoundsRelaxed);
  if (relaxed.overtake) note(PlanReason::kOvertakeBoundsRelaxed);
  if (sampling_fallback) note(PlanReason::kSamplingRetry);
  if (emergency) {
    out.status = PlanStatus::kEmergency;
  } else if (out.path_source == PathSource::kNone || out.speed_source == SpeedSource::kStop) {
    out.status = PlanStatus::kStop;
  } else if (out.reason == PlanReason::kNone) {
    out.status = PlanStatus::kOk;
  } else {
    out.status = PlanStatus::kFallback;
  }
  out.ms.total = ms_since(t_cycle);

  if (config_.keep_debug) {
    auto debug = std::make_shared<PlanningDebug>();
    debug->obstacles = field.obstacles();
    debug->grid = std::move(grid);
    debug->dp_path = std::move(dp.path);
    debug->corridor = std::move(corridor);
    debug->guide = std::move(guide);
    debug->path = path;
    debug->st_graph = std::move(graph);
    debug->st_grid = std::move(st_grid);
    debug->dp_speed = std::move(dp_speed);
    if (out.speed_source == SpeedSource::kQp) debug->qp_speed = profile;
    debug->field.emplace(field);
    out.debug = std::move(debug);
  } else if (st_grid) {
    st_grid_spare_ = std::move(*st_grid);
  }
  return out;
}

}  // namespace apfplan
