#include "core/planner/cycle_start.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

StitchSpec stitch_spec(const Params& p, const EgoSpec& ego, const ReferenceLine& line,
                       const RoadSpec& road) {
  StitchSpec spec;
  spec.line = &line;
  spec.road = &road;
  spec.lane_edges = road.edges_at(0.0);  // used only on a road of one width, the same all along
  spec.ego_width = ego.width;
  spec.stitch_lateral = p.planner.stitch_lateral;
  spec.stitch_longitudinal = p.planner.stitch_longitudinal;
  spec.horizon = p.sampling.horizon;
  spec.st_horizon = p.st.horizon;
  spec.time_speed_min = p.planner.time_speed_min;
  spec.use_oncoming = p.planner.use_oncoming;
  return spec;
}

CycleStart stitch(const StitchSpec& spec, const Trajectory& last, double time,
                  const CartesianState& ego) {
  CycleStart c;
  if (!last.empty() && time >= last.start_time() && time <= last.end_time()) {
    // Apollo's trajectory stitcher: continue the last plan where the ego should be now, unless
    // the ego has drifted too far from it.
    const TrajectoryPoint p = last.at(time);
    const double dx = ego.x - p.x, dy = ego.y - p.y;
    const double cs = std::cos(p.heading), sn = std::sin(p.heading);
    const double lon = dx * cs + dy * sn, lat = -dx * sn + dy * cs;
    if (std::abs(lat) <= spec.stitch_lateral && std::abs(lon) <= spec.stitch_longitudinal) {
      c.replanned = false;
      c.tracking_error = std::abs(lat);
      c.state = p.frenet();
    }
  }
  if (c.replanned) c.state = to_frenet(*spec.line, ego);
  c.v0 = std::max(c.state.s_dot, 0.0);
  // A road whose lanes vary in width, or with oncoming lanes: this cycle's band over its horizon
  // (RoadSpec::planning_edges). A lane narrower than the ego plus kLaneMargin there is the road's
  // edge (reading: a lane that begins or ends along the road is a lane where it fits the ego).
  constexpr double kLaneMargin = 0.2;  // [m]
  const RoadSpec& road = *spec.road;
  const bool oncoming = road.oncoming_left > 0 || road.oncoming_right > 0;
  c.lane_edges = road.varying_width() || oncoming
                     ? road.planning_edges(c.state.s, c.state.s + spec.horizon,
                                           spec.ego_width + kLaneMargin, spec.use_oncoming)
                     : spec.lane_edges;
  c.time = TimeMapping{c.state.s, c.v0, spec.st_horizon, spec.time_speed_min};
  c.clock = time;
  return c;
}

PathStageInput path_stage_input(const CycleStart& start,
                                const std::vector<PredictedObstacle>& predicted,
                                const LateralPath& previous_path, bool previous_drivable,
                                std::uint64_t cycle) {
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
  in.cycle = cycle;
  in.obstacles = &predicted;
  in.previous_path = &previous_path;
  in.previous_drivable = previous_drivable;
  return in;
}

SpeedStageInput speed_stage_input(const CycleStart& start,
                                  const std::vector<PredictedObstacle>& predicted,
                                  const PathStageOutput& path) {
  SpeedStageInput in;
  in.start = start.speed_start();
  in.l = start.state.l;
  in.clock = start.clock;
  in.obstacles = &predicted;
  in.field = &path.field;
  in.path = &path.path;
  in.have_path = path.have_path;
  in.blocked = path.blocked;
  return in;
}

}  // namespace apfplan
