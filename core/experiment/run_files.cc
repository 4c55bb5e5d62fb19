#include "core/experiment/run_files.h"

#include "core/common/file_io.h"

namespace apfplan {

CsvTable ego_table(const SimulationResult& result) {
  CsvTable csv({"t",
                "x",
                "y",
                "heading",
                "speed",
                "accel",
                "curvature",
                "s",
                "l",
                "steer",
                "status",
                "reason",
                "path_source",
                "speed_source",
                "replanned",
                "lane",
                "l_ref",
                "plan_ms",
                "predict_ms",
                "sampling_ms",
                "dp_path_ms",
                "corridor_ms",
                "guide_ms",
                "qp_path_ms",
                "st_graph_ms",
                "dp_speed_ms",
                "qp_speed_ms",
                "samples_total",
                "samples_kept",
                "st_samples_total",
                "st_samples_kept"});
  for (const EgoRecord& r : result.ego) {
    csv.add(r.t).add(r.x).add(r.y).add(r.heading).add(r.speed).add(r.accel).add(r.curvature);
    csv.add(r.s).add(r.l).add(r.steer);
    csv.add(to_string(r.status))
        .add(to_string(r.reason))
        .add(to_string(r.path_source))
        .add(to_string(r.speed_source));
    csv.add(r.replanned ? 1 : 0);
    csv.add(r.lane.aborted ? "abort" : r.lane.changing ? "change" : "keep").add(r.lane.l_ref);
    csv.add(r.ms.total)
        .add(r.ms.predict)
        .add(r.ms.sampling)
        .add(r.ms.dp_path)
        .add(r.ms.corridor)
        .add(r.ms.guide);
    csv.add(r.ms.qp_path).add(r.ms.st_graph).add(r.ms.dp_speed).add(r.ms.qp_speed);
    csv.add(r.samples_total).add(r.samples_kept).add(r.st_samples_total).add(r.st_samples_kept);
    csv.end_row();
  }
  return csv;
}

CsvTable obstacle_table(const SimulationResult& result) {
  CsvTable csv({"t", "id", "kind", "x", "y", "heading", "speed", "length", "width", "s", "l",
                "overlap", "lateral_gap", "distance", "present"});
  for (const ObstacleRecord& o : result.obstacles) {
    if (!o.present) {
      // An absent obstacle's row says only that it is absent (no position, no measure).
      const std::string_view none;
      csv.add(o.t).add(o.id).add(to_string(o.kind)).add(none).add(none).add(none).add(none);
      csv.add(o.length).add(o.width).add(none).add(none).add(0).add(none).add(none).add(0);
      csv.end_row();
      continue;
    }
    csv.add(o.t).add(o.id).add(to_string(o.kind)).add(o.x).add(o.y).add(o.heading).add(o.speed);
    csv.add(o.length).add(o.width).add(o.s).add(o.l).add(o.overlap ? 1 : 0);
    if (o.overlap) {
      csv.add(o.lateral_gap);
    } else {
      csv.add(std::string_view());
    }
    csv.add(o.distance).add(1);
    csv.end_row();
  }
  return csv;
}

Status write_run_csv(const std::filesystem::path& dir, const SimulationResult& result) {
  if (Status st = write_file_atomic(dir / "ego.csv", ego_table(result).text()); !st) return st;
  return write_file_atomic(dir / "obstacles.csv", obstacle_table(result).text());
}

std::string guide_folder(std::string_view guide, std::string_view sampling) {
  std::string out(guide);
  if (sampling == "uniform") out += "-uniform";
  return out;
}

}  // namespace apfplan
