#include "core/field/predicted_obstacle.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

double PredictedObstacle::speed() const { return std::hypot(s_dot, l_dot); }

void PredictedObstacle::s_range(double t_from, double t_to, double& lo, double& hi) const {
  if (track) {
    track->s_range(track_time + t_from, track_time + t_to, lo, hi);
    lo += track_ds;
    hi += track_ds;
    return;
  }
  lo = std::min(s_at(t_from), s_at(t_to));
  hi = std::max(s_at(t_from), s_at(t_to));
}

OrientedBox PredictedObstacle::sl_box(double t, double inflate) const {
  if (track) {
    const TrackPose p = track->at(track_time + t);
    return OrientedBox{p.s + track_ds, p.l + track_dl, p.heading + track_dheading,
                       length + 2.0 * inflate, width + 2.0 * inflate};
  }
  return OrientedBox{s_at(t), l_at(t), heading, length + 2.0 * inflate, width + 2.0 * inflate};
}

double point_box_distance(const BoxFrame& frame, double s, double l) {
  // In the box frame the distance to an axis-aligned rectangle is the norm of the excess.
  const OrientedBox& box = frame.box;
  const double c = frame.cos_h, sn = frame.sin_h;
  const double ds = s - box.cx, dl = l - box.cy;
  const double u = std::abs(ds * c + dl * sn) - 0.5 * box.length;
  const double v = std::abs(-ds * sn + dl * c) - 0.5 * box.width;
  const double eu = std::max(u, 0.0), ev = std::max(v, 0.0);
  return std::sqrt(eu * eu + ev * ev);
}

void box_half_extents(const BoxFrame& frame, double& half_s, double& half_l) {
  const OrientedBox& box = frame.box;
  const double c = std::abs(frame.cos_h), sn = std::abs(frame.sin_h);
  half_s = 0.5 * (box.length * c + box.width * sn);
  half_l = 0.5 * (box.length * sn + box.width * c);
}

}  // namespace apfplan
