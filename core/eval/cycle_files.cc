#include "core/eval/cycle_files.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/csv.h"
#include "core/common/file_io.h"

namespace apfplan {

namespace {

nlohmann::json timings_json(const StageTimings& ms) {
  return {{"plan_ms", ms.total},         {"sampling_ms", ms.sampling}, {"dp_path_ms", ms.dp_path},
          {"corridor_ms", ms.corridor},  {"guide_ms", ms.guide},       {"qp_path_ms", ms.qp_path},
          {"st_graph_ms", ms.st_graph},  {"dp_speed_ms", ms.dp_speed}, {"qp_speed_ms", ms.qp_speed}};
}

CsvTable lateral_table(const LateralPath& path, const ReferenceLine* line) {
  std::vector<std::string> cols = {"station", "l", "dl", "ddl"};
  if (line) cols.insert(cols.end(), {"x", "y", "heading", "curvature"});
  CsvTable csv(cols);
  for (std::size_t i = 0; i < path.s.size(); ++i) {
    csv.add(path.s[i]).add(path.l[i]).add(path.dl[i]).add(path.ddl[i]);
    if (line) {
      // Geometry of the path only: unit longitudinal rate.
      const CartesianState c =
          frenet_to_cartesian(line->at(path.s[i]), {path.s[i], 1.0, 0.0, path.l[i], path.dl[i], path.ddl[i]});
      csv.add(c.x).add(c.y).add(c.heading).add(c.kappa);
    }
    csv.end_row();
  }
  return csv;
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

  nlohmann::json cycle = {
      {"time_s", input.time},
      {"status", to_string(result.status)},
      {"reason", to_string(result.reason)},
      {"path_source", to_string(result.path_source)},
      {"speed_source", to_string(result.speed_source)},
      {"path_qp_status", to_string(result.path_qp_status)},
      {"speed_qp_status", to_string(result.speed_qp_status)},
      {"replanned", result.replanned},
      {"start", {{"s_m", result.start.s}, {"s_dot_mps", result.start.s_dot},
                 {"s_ddot_mps2", result.start.s_ddot}, {"l_m", result.start.l},
                 {"dl", result.start.dl}, {"ddl_per_m", result.start.ddl}}},
      {"timings", timings_json(result.ms)},
      {"samples_total", result.samples_total},
      {"samples_kept", result.samples_kept},
      {"st_samples_total", result.st_samples_total},
      {"st_samples_kept", result.st_samples_kept},
      {"dp_edges", result.dp_edges},
      {"road", {{"l_lb_m", scenario.road.l_lb()}, {"l_ub_m", scenario.road.l_ub()},
                {"lane_lines_m", scenario.road.lane_lines()}}},
      {"ego", {{"length_m", scenario.ego.length}, {"width_m", scenario.ego.width}}},
  };
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& o : d.obstacles) {
    obstacles.push_back({{"id", o.id}, {"kind", to_string(o.kind)}, {"s_m", o.s}, {"l_m", o.l},
                         {"heading_rad", o.heading}, {"length_m", o.length}, {"width_m", o.width},
                         {"s_dot_mps", o.s_dot}, {"l_dot_mps", o.l_dot}, {"dynamic", o.dynamic}});
  }
  cycle["obstacles"] = obstacles;
  if (Status st = write("cycle.json", cycle.dump(2) + "\n"); !st) return st;

  if (Status st = write("path.csv", lateral_table(d.path, &line).text()); !st) return st;
  if (!d.dp_path.empty()) {
    LateralPath dp;
    const double ds = scenario.params.path_qp.ds;
    for (double s = d.dp_path.knot_s.front(); s <= d.dp_path.end_s() + 1e-9; s += ds) {
      dp.s.push_back(s);
      dp.l.push_back(d.dp_path.eval(s, 0));
      dp.dl.push_back(d.dp_path.eval(s, 1));
      dp.ddl.push_back(d.dp_path.eval(s, 2));
    }
    if (Status st = write("dp_path.csv", lateral_table(dp, nullptr).text()); !st) return st;
    CsvTable knots({"station", "l"});
    for (std::size_t i = 0; i < d.dp_path.knot_s.size(); ++i) {
      knots.add(d.dp_path.knot_s[i]).add(d.dp_path.knot_l[i]);
      knots.end_row();
    }
    if (Status st = write("dp_knots.csv", knots.text()); !st) return st;
  }
  {
    CsvTable csv({"station", "l_min", "l_max"});
    for (int i = 0; i < d.corridor.size(); ++i) {
      csv.add(d.corridor.s[static_cast<std::size_t>(i)])
          .add(d.corridor.l_min[static_cast<std::size_t>(i)])
          .add(d.corridor.l_max[static_cast<std::size_t>(i)]);
      csv.end_row();
    }
    if (Status st = write("corridor.csv", csv.text()); !st) return st;
  }
  {
    CsvTable csv({"station", "ref", "weight"});
    for (std::size_t i = 0; i < d.guide.ref.size() && i < d.corridor.s.size(); ++i) {
      csv.add(d.corridor.s[i]).add(d.guide.ref[i]).add(d.guide.weight[i]);
      csv.end_row();
    }
    if (Status st = write("guide.csv", csv.text()); !st) return st;
    if (!d.guide.rrt_path.empty()) {
      CsvTable rrt({"s", "l"});
      for (const Vec2& p : d.guide.rrt_path) {
        rrt.add(p.x).add(p.y);
        rrt.end_row();
      }
      if (Status st = write("rrt_path.csv", rrt.text()); !st) return st;
    }
  }
  if (d.grid) {
    CsvTable csv({"s", "l", "t", "u", "state"});
    for (const SlSample& p : d.grid->samples()) {
      csv.add(p.s).add(p.l).add(p.t).add(p.u).add(to_string(p.state));
      csv.end_row();
    }
    if (Status st = write("samples.csv", csv.text()); !st) return st;
  }
  if (d.field) {
    CsvTable csv({"s", "l", "u"});
    const double s0 = result.start.s;
    const double horizon = scenario.params.sampling.horizon;
    const TimeMapping time{s0, std::max(result.start.s_dot, 0.0), scenario.params.st.horizon,
                           scenario.params.planner.time_speed_min};
    for (double s = s0 - 10.0; s <= s0 + horizon + 1e-9; s += 0.5) {
      for (double l = scenario.road.l_lb(); l <= scenario.road.l_ub() + 1e-9; l += 0.1) {
        csv.add(s).add(l).add(d.field->u_apf(s, l, time.at(s)));
        csv.end_row();
      }
    }
    if (Status st = write("field.csv", csv.text()); !st) return st;
  }
  {
    CsvTable csv({"id", "t", "s_lo", "s_hi"});
    for (const StBoundary& b : d.st_graph.boundaries) {
      for (std::size_t k = 0; k < b.t.size(); ++k) {
        if (!b.occupied[k]) continue;
        csv.add(b.id).add(b.t[k]).add(b.s_lo[k]).add(b.s_hi[k]);
        csv.end_row();
      }
    }
    if (Status st = write("st_graph.csv", csv.text()); !st) return st;
  }
  if (d.st_grid) {
    CsvTable csv({"t", "s", "u", "state"});
    for (const StSample& p : d.st_grid->samples()) {
      csv.add(p.t).add(p.s).add(p.u).add(to_string(p.state));
      csv.end_row();
    }
    if (Status st = write("st_samples.csv", csv.text()); !st) return st;
  }
  {
    CsvTable csv({"t", "s", "v", "a", "source"});
    auto add_profile = [&csv](const SpeedProfile& p, const char* source) {
      for (int k = 0; k < p.size(); ++k) {
        const auto i = static_cast<std::size_t>(k);
        csv.add(p.t[i]).add(p.s[i]).add(p.v[i]).add(p.a[i]).add(source);
        csv.end_row();
      }
    };
    add_profile(d.dp_speed.profile, "dp");
    add_profile(d.qp_speed, "qp");
    if (Status st = write("speed.csv", csv.text()); !st) return st;
  }
  CsvTable traj({"t", "x", "y", "heading", "kappa", "v", "a", "s", "l"});
  for (const TrajectoryPoint& p : result.trajectory.points) {
    traj.add(p.t).add(p.x).add(p.y).add(p.heading).add(p.kappa).add(p.v).add(p.a).add(p.s).add(p.l);
    traj.end_row();
  }
  return write("trajectory.csv", traj.text());
}

}  // namespace apfplan
