#include "core/speed/contact.h"

#include <cmath>

#include "core/geometry/box.h"
#include "core/scenario/scenario.h"

namespace apfplan {

std::optional<double> predicted_contact(const SpeedProfile& profile, const LateralPath& path,
                                        const std::vector<PredictedObstacle>& obstacles,
                                        const ContactSpec& spec) {
  if (profile.empty() || path.empty() || obstacles.empty() || !(spec.dt > 0.0)) {
    return std::nullopt;
  }
  const double t_end = profile.t.back();
  const int steps = static_cast<int>(std::floor(t_end / spec.dt + 1e-9));
  const double ego_reach = 0.5 * std::hypot(spec.ego_length, spec.ego_width);
  for (int k = 1; k <= steps; ++k) {
    const double t = spec.dt * k;
    const double s = profile.eval(t);
    if (s > spec.s_max) break;
    const double v = profile.eval(t, 1);
    const OrientedBox ego{s, path.eval(s), std::atan(path.eval(s, 1)), spec.ego_length,
                          spec.ego_width};
    for (const PredictedObstacle& ob : obstacles) {
      const double s_ob = ob.s_at(t);
      if (!(s_ob > s) || !(v > ob.s_dot)) continue;
      const double grow = is_vulnerable(ob.kind) ? spec.vru_margin : 0.0;
      if (s_ob - s > ego_reach + 0.5 * std::hypot(ob.length, ob.width) + grow) continue;
      if (boxes_intersect(ego, ob.sl_box(t, grow))) return t;
    }
  }
  return std::nullopt;
}

}  // namespace apfplan
