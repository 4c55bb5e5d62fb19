#include "core/experiment/cycle_files.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/csv.h"
#include "core/common/file_io.h"

namespace apfplan {

namespace {

nlohmann::json timings_json(const StageTimings& ms) {
  return {{"plan_ms", ms.total},       {"predict_ms", ms.predict},   {"sampling_ms", ms.sampling},
          {"dp_path_ms", ms.dp_path},  {"corridor_ms", ms.corridor}, {"guide_ms", ms.guide},
          {"qp_path_ms", ms.qp_path},  {"st_graph_ms", ms.st_graph}, {"dp_speed_ms", ms.dp_speed},
          {"qp_speed_ms", ms.qp_speed}};
}

CsvTable lateral_table(const LateralPath& path, const ReferenceLine* line) {
  std::vector<std::string> cols = {"station", "l", "dl", "ddl"};
  if (line) cols.insert(cols.end(), {"x", "y", "heading", "curvature"});
  CsvTable csv(cols);
  for (std::size_t i = 0; i < path.s.size(); ++i) {
    csv.add(path.s[i]).add(path.l[i]).add(path.dl[i]).add(path.ddl[i]);
    if (line) {
      // Geometry of the path only: unit longitudinal rate.
      const CartesianState c = frenet_to_cartesian(
          line->at(path.s[i]), {path.s[i], 1.0, 0.0, path.l[i], path.dl[i], path.ddl[i]});
      csv.add(c.x).add(c.y).add(c.heading).add(c.kappa);
    }
    csv.end_row();
  }
  return csv;
}

// cycle.json: what the cycle decided and from what, its start, timings and counts, the road,
// the ego and the obstacles it saw.
nlohmann::json cycle_json(const Scenario& scenario, const PlanningResult& result,
                          const PlanningInput& input, const PlanningDebug& d) {
  nlohmann::json cycle = {
      {"time_s", input.time},
      {"status", to_string(result.status)},
      {"reason", to_string(result.reason)},
      {"path_source", to_string(result.path_source)},
      {"speed_source", to_string(result.speed_source)},
      {"path_qp_status", to_string(result.path_qp_status)},
      {"speed_qp_status", to_string(result.speed_qp_status)},
      {"replanned", result.replanned},
      {"start",
       {{"s_m", result.start.s},
        {"s_dot_mps", result.start.s_dot},
        {"s_ddot_mps2", result.start.s_ddot},
        {"l_m", result.start.l},
        {"dl", result.start.dl},
        {"ddl_per_m", result.start.ddl}}},
      {"timings", timings_json(result.ms)},
      {"samples_total", result.samples_total},
      {"samples_kept", result.samples_kept},
      {"st_samples_total", result.st_samples_total},
      {"st_samples_kept", result.st_samples_kept},
      {"dp_edges", result.dp_edges},
      {"road",
       {{"l_lb_m", scenario.road.l_lb()},
        {"l_ub_m", scenario.road.l_ub()},
        {"lane_lines_m", scenario.road.lane_lines()}}},
      {"ego", {{"length_m", scenario.ego.length}, {"width_m", scenario.ego.width}}},
  };
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& o : d.obstacles) {
    obstacles.push_back({{"id", o.id},
                         {"kind", to_string(o.kind)},
                         {"s_m", o.s},
                         {"l_m", o.l},
                         {"heading_rad", o.heading},
                         {"length_m", o.length},
                         {"width_m", o.width},
                         {"s_dot_mps", o.s_dot},
                         {"l_dot_mps", o.l_dot},
                         {"dynamic", o.dynamic}});
  }
  cycle["obstacles"] = obstacles;
  return cycle;
}

// dp_path.csv: the DP path every ds from its first knot.
LateralPath dp_path_samples(const DpPath& path, double ds) {
  LateralPath dp;
  for (double s = path.knot_s.front(); s <= path.end_s() + 1e-9; s += ds) {
    dp.s.push_back(s);
    dp.l.push_back(path.eval(s, 0));
    dp.dl.push_back(path.eval(s, 1));
    dp.ddl.push_back(path.eval(s, 2));
  }
  return dp;
}

// dp_knots.csv
CsvTable dp_knots_table(const DpPath& path) {
  CsvTable knots({"station", "l"});
  for (std::size_t i = 0; i < path.knot_s.size(); ++i) {
    knots.add(path.knot_s[i]).add(path.knot_l[i]);
    knots.end_row();
  }
  return knots;
}

// corridor.csv
CsvTable corridor_table(const Corridor& corridor) {
  CsvTable csv({"station", "l_min", "l_max"});
  for (int i = 0; i < corridor.size(); ++i) {
    csv.add(corridor.s[static_cast<std::size_t>(i)])
        .add(corridor.l_min[static_cast<std::size_t>(i)])
        .add(corridor.l_max[static_cast<std::size_t>(i)]);
    csv.end_row();
  }
  return csv;
}

// guide.csv: the guide line at the corridor's stations.
CsvTable guide_table(const GuideReference& guide, const Corridor& corridor) {
  CsvTable csv({"station", "ref", "weight"});
  for (std::size_t i = 0; i < guide.ref.size() && i < corridor.s.size(); ++i) {
    csv.add(corridor.s[i]).add(guide.ref[i]).add(guide.weight[i]);
    csv.end_row();
  }
  return csv;
}

// rrt_path.csv
CsvTable rrt_path_table(const std::vector<Vec2>& rrt_path) {
  CsvTable rrt({"s", "l"});
  for (const Vec2& p : rrt_path) {
    rrt.add(p.x).add(p.y);
    rrt.end_row();
  }
  return rrt;
}

// samples.csv
CsvTable samples_table(const SamplingGrid& grid) {
  CsvTable csv({"s", "l", "t", "u", "state"});
  for (const SlSample& p : grid.samples()) {
    csv.add(p.s).add(p.l).add(p.t).add(p.u).add(to_string(p.state));
    csv.end_row();
  }
  return csv;
}

// field.csv: U_APF from 10 m behind the start to the sampling horizon, every 0.5 m in s and
// 0.1 m in l, at the times the time mapping gives the stations.
CsvTable field_table(const PotentialField& field, const Scenario& scenario,
                     const FrenetState& start) {
  CsvTable csv({"s", "l", "u"});
  const double s0 = start.s;
  const double horizon = scenario.params.sampling.horizon;
  const TimeMapping time{s0, std::max(start.s_dot, 0.0), scenario.params.st.horizon,
                         scenario.params.planner.time_speed_min};
  for (double s = s0 - 10.0; s <= s0 + horizon + 1e-9; s += 0.5) {
    for (double l = scenario.road.l_lb(); l <= scenario.road.l_ub() + 1e-9; l += 0.1) {
      csv.add(s).add(l).add(field.u_apf(s, l, time.at(s)));
      csv.end_row();
    }
  }
  return csv;
}

// st_graph.csv: every region where it exists.
CsvTable st_graph_table(const StGraph& graph) {
  CsvTable csv({"id", "t", "s_lo", "s_hi"});
  for (const StBoundary& b : graph.boundaries) {
    for (std::size_t k = 0; k < b.t.size(); ++k) {
      if (!b.occupied[k]) continue;
      csv.add(b.id).add(b.t[k]).add(b.s_lo[k]).add(b.s_hi[k]);
      csv.end_row();
    }
  }
  return csv;
}

// st_samples.csv
CsvTable st_samples_table(const StSamplingGrid& grid) {
  CsvTable csv({"t", "s", "u", "state"});
  for (const StSample& p : grid.samples()) {
    csv.add(p.t).add(p.s).add(p.u).add(to_string(p.state));
    csv.end_row();
  }
  return csv;
}

// speed.csv: the DP profile, then the QP's.
CsvTable speed_table(const SpeedProfile& dp, const SpeedProfile& qp) {
  CsvTable csv({"t", "s", "v", "a", "source"});
  auto add_profile = [&csv](const SpeedProfile& p, const char* source) {
    for (int k = 0; k < p.size(); ++k) {
      const auto i = static_cast<std::size_t>(k);
      csv.add(p.t[i]).add(p.s[i]).add(p.v[i]).add(p.a[i]).add(source);
      csv.end_row();
    }
  };
  add_profile(dp, "dp");
  add_profile(qp, "qp");
  return csv;
}

// trajectory.csv
CsvTable trajectory_table(const Trajectory& trajectory) {
  CsvTable traj({"t", "x", "y", "heading", "kappa", "v", "a", "s", "l"});
  for (const TrajectoryPoint& p : trajectory.points) {
    traj.add(p.t).add(p.x).add(p.y).add(p.heading).add(p.kappa).add(p.v).add(p.a).add(p.s).add(p.l);
    traj.end_row();
  }
  return traj;
}

}  // namespace

Status write_cycle_files(const std::filesystem::path& dir, const Scenario& scenario,
                         const PlanningResult& result, const PlanningInput& input) {
  if (!result.debug) return Error{"write_cycle_files: the cycle was planned without debug layers"};
  const PlanningDebug& d = *result.debug;
  const ReferenceLine& line = scenario.reference_line;
  auto write = [&](const char* name, const std::string& text) {
    return write_file_atomic(dir / name, text);
  };

  if (Status st = write("cycle.json", cycle_json(scenario, result, input, d).dump(2) + "\n"); !st) {
    return st;
  }
  if (Status st = write("path.csv", lateral_table(d.path, &line).text()); !st) return st;
  if (!d.dp_path.empty()) {
    const LateralPath dp = dp_path_samples(d.dp_path, scenario.params.path_qp.ds);
    if (Status st = write("dp_path.csv", lateral_table(dp, nullptr).text()); !st) return st;
    if (Status st = write("dp_knots.csv", dp_knots_table(d.dp_path).text()); !st) return st;
  }
  if (Status st = write("corridor.csv", corridor_table(d.corridor).text()); !st) return st;
  if (Status st = write("guide.csv", guide_table(d.guide, d.corridor).text()); !st) return st;
  if (!d.guide.rrt_path.empty()) {
    if (Status st = write("rrt_path.csv", rrt_path_table(d.guide.rrt_path).text()); !st) return st;
  }
  if (d.grid) {
    if (Status st = write("samples.csv", samples_table(*d.grid).text()); !st) return st;
  }
  if (d.field) {
    const CsvTable field = field_table(*d.field, scenario, result.start);
    if (Status st = write("field.csv", field.text()); !st) return st;
  }
  if (Status st = write("st_graph.csv", st_graph_table(d.st_graph).text()); !st) return st;
  if (d.st_grid) {
    if (Status st = write("st_samples.csv", st_samples_table(*d.st_grid).text()); !st) return st;
  }
  const CsvTable speed = speed_table(d.dp_speed.profile, d.qp_speed);
  if (Status st = write("speed.csv", speed.text()); !st) return st;
  return write("trajectory.csv", trajectory_table(result.trajectory).text());
}

}  // namespace apfplan
