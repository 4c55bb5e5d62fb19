#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "core/field/known_track.h"
#include "core/geometry/box.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// An obstacle as one planning cycle sees it: its current state in the Frenet frame of the
/// reference line and a constant-velocity prediction, or its known track. Reading (DESIGN.md says
/// "constant velocity along their heading"): the prediction is made in the Frenet frame (s_dot and
/// l_dot constant), which is the same as the Cartesian one on a straight road and keeps a car that
/// follows a curved lane in its lane instead of sending it off the road tangent.
struct PredictedObstacle {
  std::string id;
  ObstacleKind kind = ObstacleKind::kVehicle;
  double length = 0.0, width = 0.0;  ///< [m]
  double mass = 0.0;                 ///< [kg]
  double s = 0.0, l = 0.0;           ///< footprint centre at the cycle's t = 0 [m]
  double heading = 0.0;              ///< relative to the road tangent [rad]
  double s_dot = 0.0, l_dot = 0.0;   ///< Frenet velocity [m/s]
  double s_ddot = 0.0, l_ddot = 0.0; ///< Frenet acceleration [m/s^2] (for U_dyn's a term only)
  bool dynamic = false;              ///< moving: U_dyn acts instead of U_rep
  /// Crossing the road (|l_dot| above planner.crossing_speed): the path stages leave it to the
  /// speed planner, which yields to it on the ST graph; its field still counts. Dodging a
  /// crossing pedestrian sideways would steer into where it is going, at a time that assumes
  /// the ego keeps its speed.
  bool crossing = false;
  /// Followed, never passed (planner.goal_follow): a car ahead in the kept lane that a goal area
  /// there lies behind. The path stages do not see it (nor its field); the speed planner
  /// follows it.
  bool followed = false;

  /// The obstacle's known future (planner.known_tracks, a recorded obstacle), or none: then it
  /// moves at constant Frenet velocity from (s, l) and keeps its heading. Along a track the
  /// pose is the track's at track_time + t, shifted by the current state's offset from the
  /// track at track_time (so that it is exact at t = 0).
  std::shared_ptr<const FrenetTrack> track;
  double track_time = 0.0;  ///< the cycle's t = 0 on the track's clock (scenario time) [s]
  double track_ds = 0.0, track_dl = 0.0, track_dheading = 0.0;

  double s_at(double t) const {
    return track ? track->s_at(track_time + t) + track_ds : s + s_dot * t;
  }
  double l_at(double t) const {
    return track ? track->l_at(track_time + t) + track_dl : l + l_dot * t;
  }
  double heading_at(double t) const {
    return track ? track->at(track_time + t).heading + track_dheading : heading;
  }
  double s_dot_at(double t) const { return track ? track->at(track_time + t).s_dot : s_dot; }
  double speed() const;
  /// The least and the largest s_at(t) over t in [t_from, t_to] (t_from <= t_to) [m].
  void s_range(double t_from, double t_to, double& lo, double& hi) const;

  /// The footprint in the SL plane at time t (heading_at(t)), grown by `inflate` on every side.
  OrientedBox sl_box(double t, double inflate) const;
};

/// A box with the cosine and sine of its heading, computed once for the many point tests
/// against it (or given: a predicted obstacle's heading is the same at every time).
struct BoxFrame {
  explicit BoxFrame(const OrientedBox& b)
      : box(b), cos_h(std::cos(b.heading)), sin_h(std::sin(b.heading)) {}
  BoxFrame(const OrientedBox& b, double cos_heading, double sin_heading)
      : box(b), cos_h(cos_heading), sin_h(sin_heading) {}
  OrientedBox box;
  double cos_h, sin_h;
};

/// Distance in the SL plane from (s, l) to the box; 0 inside.
double point_box_distance(const BoxFrame& frame, double s, double l);
inline double point_box_distance(const OrientedBox& box, double s, double l) {
  return point_box_distance(BoxFrame(box), s, l);
}

/// Half of the box's extent along s and along l (its axis-aligned bounding box).
void box_half_extents(const BoxFrame& frame, double& half_s, double& half_l);
inline void box_half_extents(const OrientedBox& box, double& half_s, double& half_l) {
  box_half_extents(BoxFrame(box), half_s, half_l);
}

}  // namespace apfplan
