#include "core/planner/map_end.h"

#include <string>

namespace apfplan {

std::vector<PredictedObstacle> map_end_barriers(const RoadSpec& road, const ReferenceLine& line,
                                                const std::optional<GoalSpec>& goal) {
  std::vector<PredictedObstacle> out;
  if (!road.ends || !goal || !goal->areas.empty()) return out;
  const double s_end = line.length();
  const std::vector<double> edges = road.edges_at(s_end);
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    const double width = edges[k + 1] - edges[k];
    if (width <= 0.0) continue;  // a lane that has ended before the road does
    PredictedObstacle b;
    b.id = "map_end:" + std::to_string(k);
    b.kind = ObstacleKind::kBarrier;
    b.length = kMapEndDepth;
    b.width = width;
    b.mass = 1000.0;  // an imported construction zone's (its field's mass factor)
    b.s = s_end - 0.5 * kMapEndDepth;
    b.l = 0.5 * (edges[k] + edges[k + 1]);
    out.push_back(b);
  }
  return out;
}

}  // namespace apfplan
