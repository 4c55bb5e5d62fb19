#include "core/path/path_stage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/stage_timer.h"
#include "core/field/prediction.h"
#include "core/field/safety_margin.h"
#include "core/path/path_fallbacks.h"
#include "core/path/pedestrian_cyclist_gap.h"

namespace apfplan {
namespace {

PathStart path_start(const FrenetState& s) { return {s.s, s.l, s.dl, s.ddl}; }

// The timings of a try that was not kept, added to the one that is.
void add_timings(const PathStageOutput& from, PathStageOutput& to) {
  to.sampling_ms += from.sampling_ms;
  to.dp_path_ms += from.dp_path_ms;
  to.corridor_ms += from.corridor_ms;
  to.guide_ms += from.guide_ms;
  to.qp_path_ms += from.qp_path_ms;
}

}  // namespace

std::uint64_t cycle_seed(std::uint64_t run_seed, std::uint64_t cycle) {
  std::uint64_t z = run_seed * 0x9E3779B97F4A7C15ull + cycle + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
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

PathStageSpec path_stage_spec(const Params& p, SamplingMode mode, Guide guide, const EgoSpec& ego,
                              ReferenceLine line) {
  PathStageSpec spec;
  spec.shared = guide_params(p);
  spec.sampling = p.sampling;
  spec.dp_path = p.dp_path;
  spec.solver = p.solver;
  spec.stitch_lateral = p.planner.stitch_lateral;
  spec.hold_length = p.planner.hold_length;
  spec.seed = static_cast<std::uint64_t>(p.simulation.seed);
  spec.mode = mode;
  spec.guide = guide;
  spec.ego_length = ego.length;
  spec.ego_width = ego.width;
  spec.target_speed = ego.target_speed;
  spec.line = std::move(line);
  return spec;
}

PathStage::PathStage(PathStageSpec spec)
    : spec_(std::move(spec)), solver_(make_qp_solver(spec_.solver.backend, spec_.solver)) {}

PathStageOutput PathStage::plan(const PathStageInput& in) {
  PathStageOutput out = sample(in, *in.obstacles);
  plan_on(in, out);
  if (out.have_path) return out;
  // When the followers were what shut the ego's lane, the cycle drives on. A try that finds
  // no path either leaves the cycle's record as the first made it (but for the time both took).
  std::vector<PredictedObstacle> lean =
      without_followers(*in.obstacles, in.state, spec_.ego_length, in.lane_edges);
  if (lean.size() == in.obstacles->size()) return out;  // none to leave out
  PathStageOutput retry = sample(in, std::move(lean));
  plan_on(in, retry);
  if (retry.have_path) {
    add_timings(out, retry);
    return retry;
  }
  add_timings(retry, out);
  return out;
}

PathStageOutput PathStage::sample(const PathStageInput& in,
                                  std::vector<PredictedObstacle> obstacles) const {
  double ms = 0.0;
  PathStageOutput out = [&] {
    const StageTimer timer(ms);
    PotentialField field(spec_.shared.apf, in.lane_edges.front(), in.lane_edges.back(),
                         FieldEgo{in.v0, in.state.s_ddot, spec_.ego_width}, std::move(obstacles),
                         in.lane_edges);
    SlGridSpec grid_spec;
    grid_spec.s0 = in.state.s;
    grid_spec.horizon = spec_.sampling.horizon;
    grid_spec.ds = spec_.sampling.ds;
    grid_spec.dl = spec_.sampling.dl;
    grid_spec.u_max = spec_.sampling.u_max;
    grid_spec.mode = spec_.mode;
    grid_spec.time = in.time;
    grid_spec.margin = eq4_margin(in.v0);
    SamplingGrid grid = SamplingGrid::build(field, grid_spec);
    PathStageOutput made(std::move(field));
    made.grid_spec = grid_spec;
    made.grid = std::move(grid);
    return made;
  }();
  out.sampling_ms = ms;  // the timer has added the field's and the grid's time by now
  out.samples_total = out.grid.total_count();
  out.samples_kept = out.grid.kept_count();
  return out;
}

void PathStage::search_dp_path(const PathStageInput& in, PathStageOutput& out) const {
  const StageTimer timer(out.dp_path_ms);
  const DpPathSearch search(spec_.dp_path, spec_.ego_length, spec_.shared.safety.pass_gap_min,
                            in.l_ref);
  out.dp = search.search(out.field, out.grid, path_start(in.state));
  out.dp_edges = out.dp.edges_evaluated;
  // Adaptive sampling may drop every point of a narrow passage (their potential is high
  // exactly because they are near obstacles); when its DP cannot reach the horizon, the cycle
  // searches the uniform grid again and reports a fallback, so that only a real blockage
  // shortens the path.
  out.sampling_retry = false;
  if (spec_.mode == SamplingMode::kAdaptive &&
      (out.dp.status != DpPathStatus::kOk ||
       out.dp.path.knot_s.size() < out.grid.stations().size() + 1)) {
    SlGridSpec uniform_spec = out.grid_spec;
    uniform_spec.mode = SamplingMode::kUniform;
    SamplingGrid uniform = SamplingGrid::build(out.field, uniform_spec);
    DpPathResult retry = search.search(out.field, uniform, path_start(in.state));
    out.dp_edges += retry.edges_evaluated;
    if (retry.status == DpPathStatus::kOk &&
        (out.dp.status != DpPathStatus::kOk || retry.path.end_s() > out.dp.path.end_s() + 1e-9)) {
      out.dp = std::move(retry);
      out.grid = std::move(uniform);
      out.sampling_retry = true;
    }
  }
}

CorridorSpec PathStage::corridor_spec(const PathStageInput& in, const DpPath& dp) const {
  const GuideParams& p = spec_.shared;
  const FrenetState& s0 = in.state;
  CorridorSpec cspec;
  const int n = static_cast<int>(std::floor((dp.end_s() - s0.s) / p.path_qp.ds + 1e-9));
  for (int i = 0; i <= n; ++i) cspec.stations.push_back(s0.s + i * p.path_qp.ds);
  cspec.kappa.reserve(cspec.stations.size());
  for (const double s : cspec.stations) cspec.kappa.push_back(spec_.line.at(s).kappa);
  cspec.ego_length = spec_.ego_length;
  cspec.ego_width = spec_.ego_width;
  // The corridor keeps the measured ego clear, not only the planned one: a cycle that
  // continues the last trajectory while the vehicle runs beside it (pure pursuit cutting a
  // swerve's corner) widens the buffer by that lateral error (0 with ideal tracking).
  cspec.buffer = p.corridor.buffer + in.tracking_error;
  cspec.lane_edges = in.lane_edges;
  cspec.lane_window =
      std::max(spec_.ego_length, p.corridor.lane_window_stations * spec_.sampling.ds);
  cspec.time = in.time;
  cspec.band = safe_band(in.v0, p.safety.gap_max, p.safety.band_min_width);
  cspec.band_lead = p.apf.band_lead + p.apf.band_ramp;
  cspec.home_l = in.l_ref.l;
  cspec.leaving_l = in.leaving_l;
  if (in.changing) {
    // The lane left stays open as far from where the change started as a lateral move
    // into the new lane takes within the path QP's l'' and l''' bounds
    // (lateral_move_distance), d the distance between the two lanes' centres.
    const double d = std::abs(in.lane_l_ref - in.leaving_l);
    cspec.leaving_open =
        in.change_started_s - s0.s + lateral_move_distance(d, in.ddl_comfort, in.dddl_max);
  }
  cspec.goal = in.goal_gate;
  return cspec;
}

void PathStage::plan_on(const PathStageInput& in, PathStageOutput& out) {
  const GuideParams& p = spec_.shared;
  const FrenetState& s0 = in.state;
  search_dp_path(in, out);
  const DpPath& dp = out.dp.path;
  if (out.dp.status == DpPathStatus::kOk) {
    CorridorSpec cspec;
    {
      const StageTimer timer(out.corridor_ms);
      cspec = corridor_spec(in, dp);
      out.corridor = build_corridor(out.field, dp, cspec);
      keep_pedestrian_cyclist_gap(out.corridor, out.field.obstacles(), dp, cspec,
                                  p.safety.pass_gap_min, eq4_margin(spec_.target_speed));
      out.blocked = out.corridor.blocked_at >= 0 ||
                    dp.end_s() < s0.s + spec_.sampling.horizon - 0.5 * spec_.sampling.ds;
    }
    if (out.corridor.size() >= 2) {
      {
        const StageTimer timer(out.guide_ms);
        const GuideLineInput gin{
            out.corridor,
            dp,
            out.field,
            path_start(s0),
            in.time,
            p,
            cycle_seed(spec_.seed, in.cycle),
            in.lane_edges,
            cspec.lane_window,
            in.v0,
            in.changing ? in.lane_l_ref : std::numeric_limits<double>::quiet_NaN()};
        out.guide = make_guide_line(spec_.guide)->build(gin);
      }
      solve_qp(in, out, cspec.kappa);
    }
  }
  out.have_path = !out.path.empty();
  if (!out.have_path) {
    // No path this cycle: the stop follows the rest of the last path when the ego is on it,
    // else holds the lateral position.
    out.path = rest_of(*in.previous_path, s0.s, s0.l, s0.dl, s0.ddl, spec_.stitch_lateral);
    if (out.path.empty()) out.path = hold_lane(s0.s, s0.l, spec_.hold_length);
  }
}

// Reading 45: outside a lane change, the comfort bound holds on a move of the ego's own: from a
// start more than kOwnMoveMin off the l that J_ref pulls to (back to the lane's centre from an
// offset start, or after a swerve), while the corridor passes no obstacle near: within the
// distance that a move of the ego's width takes at that bound, or within kComfortNearTime of the
// start (the time the corridor maps its stations to). A move around an obstacle is the paper's
// evasive manoeuvre (Eq. 4's gap as soon as the field asks for it) and stays as sharp as the
// vehicle allows. The two limits were set after stress seed 91817 (docs/readings.md, reading
// 45): with the distance alone a move around a cyclist 3.4 s ahead started at comfort and a car
// cutting in caught the slower ego; with the bound on a centred ego too, its small corrections
// changed how the ego met that car (tests/integration/side_contact_test.cc).
double PathStage::comfort_bound(const PathStageInput& in, const Corridor& corridor) const {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  constexpr double kComfortNearTime = 3.0;  // [s]
  constexpr double kOwnMoveMin = 0.3;       // [m]
  if (in.changing || !std::isfinite(in.ddl_comfort)) return in.ddl_comfort;
  if (std::abs(in.state.l - in.l_ref.at(in.state.s)) <= kOwnMoveMin) return kNone;
  const double near =
      in.state.s + lateral_move_distance(spec_.ego_width, in.ddl_comfort, in.dddl_max);
  for (int i = 0; i < corridor.size(); ++i) {
    if (corridor.s[i] > near && in.time.at(corridor.s[i]) > kComfortNearTime) break;
    if (corridor.passed_right[i].obstacle >= 0 || corridor.passed_left[i].obstacle >= 0) {
      return kNone;
    }
  }
  return in.ddl_comfort;
}

void PathStage::solve_qp(const PathStageInput& in, PathStageOutput& out,
                         const std::vector<double>& kappa_ref) {
  const StageTimer timer(out.qp_path_ms);
  const FrenetState& s0 = in.state;
  const Corridor& corridor = out.corridor;
  PathQpParams qp_params = spec_.shared.path_qp;
  qp_params.dddl_max = in.dddl_max;
  const double ddl_comfort = comfort_bound(in, corridor);
  const PathQp qp(qp_params, ddl_comfort);
  const PiecewiseJerkSpec shape = qp.make_spec(corridor, out.guide, path_start(s0), kappa_ref);
  const QpWarmStart* warm = warm_ && warm_start_fits(*warm_, shape) ? &*warm_ : nullptr;
  PathQpResult qp_result =
      out.guide.ok ? qp.solve(*solver_, corridor, out.guide, path_start(s0), kappa_ref, warm)
                   : PathQpResult{};
  if (qp_result.status == QpStatus::kInfeasible && std::isfinite(ddl_comfort)) {
    // Reading 45: the comfort bound is a preference, not a limit: where the corridor asks for
    // a sharper move than it allows (an obstacle that cuts in), the path bends as sharply as
    // the vehicle can, and the speed planner slows for that curve.
    out.comfort_relaxed = true;
    qp_result =
        PathQp(qp_params).solve(*solver_, corridor, out.guide, path_start(s0), kappa_ref, nullptr);
  }
  out.qp_status = qp_result.status;
  if (qp_result.status == QpStatus::kOptimal) {
    out.path = std::move(qp_result.path);
    warm_ = std::move(qp_result.warm_start);
    out.source = PathSource::kQp;
    return;
  }
  // The QP failed: the rest of the last cycle's QP path when the ego is on it (smooth and
  // drivable at this speed, as Apollo falls back to its last path), else the DP path,
  // whose knots may swing across lanes in a way no vehicle follows at speed.
  warm_.reset();
  if (in.previous_drivable) {
    out.path = rest_of(*in.previous_path, s0.s, s0.l, s0.dl, s0.ddl, spec_.stitch_lateral);
  }
  if (!out.path.empty()) {
    out.source = PathSource::kLast;
  } else {
    out.path = sample_dp_path(out.dp.path, corridor.s);
    out.source = PathSource::kDp;
  }
}

}  // namespace apfplan
