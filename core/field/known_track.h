#pragma once

// A recorded obstacle's known future in the Frenet frame, for planner.known_tracks: a
// CommonRoad file's dynamic obstacle comes with its trajectory, which CommonRoad's format
// calls known behaviour (a TrajectoryPrediction), as opposed to set-based or probabilistic
// predictions of unknown behaviour.

#include <vector>

#include "core/geometry/reference_line.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// Where a tracked obstacle is at one time, in the Frenet frame of the line.
struct TrackPose {
  double s = 0.0, l = 0.0;          ///< footprint centre [m]
  double heading = 0.0;             ///< relative to the road tangent [rad]
  double s_dot = 0.0, l_dot = 0.0;  ///< Frenet velocity [m/s]
};

/// The recorded states projected onto the reference line once (so that a cycle's prediction
/// costs no projections); between two states linear in s, l, the relative heading (the
/// shorter turn) and the Frenet velocity; after the last state it goes on at the last state's
/// Frenet velocity (the constant-velocity prediction of what the recording no longer says).
class FrenetTrack {
 public:
  /// `states`: at least one, times increasing (ObstacleSpec::trajectory).
  FrenetTrack(const std::vector<TrajectoryState>& states, const ReferenceLine& line);

  /// The pose at scenario time t; before the first state, the first state's.
  TrackPose at(double t) const;
  /// at(t).s and at(t).l alone (the same arithmetic: the hot loops of the field and the ST
  /// graph ask for one of them at a time).
  double s_at(double t) const;
  /// The last recorded state's time [s].
  double t_end() const { return t_.back(); }
  double l_at(double t) const;
  /// The least and the largest s_at(t) over t in [t_from, t_to] (t_from <= t_to): s_at is
  /// linear between the states and beyond the last, so they are among its values at the two
  /// ends and at the states between (up to the rounding of the interpolation).
  void s_range(double t_from, double t_to, double& lo, double& hi) const;

 private:
  /// The interval [k, k + 1] holding t (t_ strictly inside the track) and the fraction f.
  void locate(double t, std::size_t& k, double& f) const;
  /// One of the pose's positions (value) with its rate beyond the last state.
  double component(double t, double TrackPose::*value, double TrackPose::*rate) const;

  std::vector<double> t_;
  std::vector<TrackPose> poses_;
  double dt_ = 0.0;  ///< the states' spacing when uniform (a CommonRoad file's), else 0
};

}  // namespace apfplan
