// How the stages' outputs fill a cycle's PlanningResult: their timings, counts, statuses and
// sources, and the debug products a figure draws.
#include "core/planner/planner.h"

namespace apfplan {

void note_path_stage(const PathStageOutput& path, PlanningResult& out) {
  out.ms.sampling += path.sampling_ms;
  out.ms.dp_path += path.dp_path_ms;
  out.ms.corridor += path.corridor_ms;
  out.ms.guide += path.guide_ms;
  out.ms.qp_path += path.qp_path_ms;
  out.samples_total = path.samples_total;
  out.samples_kept = path.samples_kept;
  out.dp_edges = path.dp_edges;
  out.path_qp_status = path.qp_status;
  out.path_source = path.source;
}

void note_speed_stage(const SpeedStageOutput& speed, PlanningResult& out) {
  out.ms.st_graph += speed.st_graph_ms;
  out.ms.dp_speed += speed.dp_speed_ms;
  out.ms.qp_speed += speed.qp_speed_ms;
  out.st_samples_total = speed.st_samples_total;
  out.st_samples_kept = speed.st_samples_kept;
  out.speed_qp_status = speed.qp_status;
  out.speed_source = speed.source;
}

std::shared_ptr<PlanningDebug> planning_debug(const std::vector<PredictedObstacle>& predicted,
                                              PathStageOutput& path, SpeedStageOutput& speed,
                                              SpeedSource speed_source) {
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
  if (speed_source == SpeedSource::kQp) debug->qp_speed = speed.profile;
  debug->field.emplace(std::move(path.field));
  return debug;
}

}  // namespace apfplan
