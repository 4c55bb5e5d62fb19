#include "core/path/pedestrian_cyclist_gap.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

void keep_pedestrian_cyclist_gap(Corridor& corridor,
                                 const std::vector<PredictedObstacle>& obstacles, const DpPath& dp,
                                 const CorridorSpec& spec, double gap_min, double gap_want) {
  const std::size_t n = corridor.s.size();
  if (n == 0 || dp.empty()) return;
  const double want = std::max(gap_want, gap_min);
  const bool any = std::any_of(obstacles.begin(), obstacles.end(), [](const PredictedObstacle& ob) {
    return is_vulnerable(ob.kind) && !ob.crossing;
  });
  if (!any) return;  // nothing to keep a gap to
  std::vector<double> half_s_ego(n), half_l_ego(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double heading = std::atan(dp.eval(corridor.s[i], 1));
    const double c = std::cos(heading), sn = std::abs(std::sin(heading));
    half_s_ego[i] = 0.5 * spec.ego_length * c + 0.5 * spec.ego_width * sn;
    half_l_ego[i] = 0.5 * spec.ego_length * sn + 0.5 * spec.ego_width * c;
  }
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    const PredictedObstacle& ob = obstacles[j];
    if (!is_vulnerable(ob.kind) || ob.crossing) continue;
    // The obstacle's box along and across the road at each station's time.
    std::vector<double> cs(n), cl(n), hs(n), hl(n);
    int side = j < corridor.side.size() ? corridor.side[j] : 0;
    double nearest = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = ob.dynamic ? spec.time.at(corridor.s[i]) : 0.0;
      const OrientedBox box = ob.sl_box(t, 0.0);
      cs[i] = box.cx;
      cl[i] = box.cy;
      box_half_extents(box, hs[i], hl[i]);
      const double along = std::abs(corridor.s[i] - cs[i]);
      if (corridor.side.size() > j && corridor.side[j] != 0) continue;
      if (nearest < 0.0 || along < nearest) {
        nearest = along;
        side = dp.eval(corridor.s[i]) >= cl[i] ? 1 : -1;
      }
    }
    if (side == 0) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(corridor.s[i] - cs[i]) > hs[i] + half_s_ego[i]) continue;
      // The gap kept: want, but never more than halfway from gap_min to all the room, so
      // the corridor keeps half the spare room as width for the QP.
      if (side > 0) {
        const double touch = cl[i] + hl[i] + half_l_ego[i];  // l_min at which the sides touch
        const double room = corridor.l_max[i] - touch;
        if (room < gap_min) continue;
        corridor.l_min[i] =
            std::max(corridor.l_min[i], touch + std::min(want, 0.5 * (room + gap_min)));
      } else {
        const double touch = cl[i] - hl[i] - half_l_ego[i];
        const double room = touch - corridor.l_min[i];
        if (room < gap_min) continue;
        corridor.l_max[i] =
            std::min(corridor.l_max[i], touch - std::min(want, 0.5 * (room + gap_min)));
      }
    }
  }
}

}  // namespace apfplan
