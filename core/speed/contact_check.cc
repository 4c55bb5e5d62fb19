#include "core/speed/contact_check.h"

#include <limits>

#include "core/path/path_fallbacks.h"

namespace apfplan {

ContactCheckSpec contact_check_spec(const Params& p, const EgoSpec& ego, const RoadSpec* road) {
  ContactCheckSpec spec;
  spec.ego_length = ego.length;
  spec.ego_width = ego.width;
  spec.road = road;
  spec.st = p.st;
  spec.speed_qp = p.speed_qp;
  spec.vehicle = p.vehicle;
  spec.safety = p.safety;
  spec.hold_length = p.planner.hold_length;
  spec.stopped_speed = p.eval.stopped_speed;
  return spec;
}

ContactCheckOutput check_contact(const ContactCheckSpec& spec, const ContactCheckInput& in,
                                 SpeedProfile& profile, LateralPath& path) {
  // Beyond the end of a free path the next cycles' paths go around what lies there (as for
  // the ST graph); before a blockage, or along a stop without a path, they do not.
  const auto contact_spec = [&spec](double s_max) {
    return ContactSpec{spec.ego_length,
                       spec.ego_width,
                       s_max,
                       spec.st.dt,
                       spec.safety.pass_gap_min,
                       spec.road,
                       spec.safety.side_contact_horizon};
  };
  const auto stop = [&spec, &in](double a_min, double jerk_max) {
    return stop_profile(in.start, a_min, jerk_max, spec.st.horizon, spec.st.dt);
  };
  const ContactSpec contact = contact_spec(in.s_max);
  const std::vector<PredictedObstacle>& obstacles = *in.obstacles;
  ContactCheckOutput out;
  if (predicted_contact(profile, path, obstacles, contact)) {
    if (!in.stopping) {
      SpeedProfile calm = stop(spec.speed_qp.a_min, spec.speed_qp.jerk_max);
      if (!predicted_contact(calm, path, obstacles, contact)) {
        profile = std::move(calm);
        out.contact_stop = true;
      }
    }
    if (!out.contact_stop) {
      profile = stop(spec.vehicle.a_emergency, spec.vehicle.jerk_emergency);
      out.emergency = true;
      // An emergency stop whose path still leads into the contact (a lane change towards what
      // stands in the other lane) brakes holding the lateral offset instead, when that stays
      // clear: braking hard is safer straight than in the middle of a swerve.
      if (predicted_contact(profile, path, obstacles, contact)) {
        LateralPath straight = hold_lane(in.start.s, in.l, spec.hold_length);
        if (!predicted_contact(profile, straight, obstacles,
                               contact_spec(std::numeric_limits<double>::infinity()))) {
          path = std::move(straight);
          out.held = true;
        }
      }
    }
    out.stopped = true;
  }
  // An emergency stop, once begun, brakes to a standstill (as an AEB latches): a later cycle
  // whose profile stops anyway does not ease back towards speed_qp.a_min, which would lengthen
  // the stop it was started for (our choice, after stress_1_0737: a pedestrian who stepped
  // in and stood was touched at 0.1 m/s once the comfortable stop took over).
  const bool stops = !profile.v.empty() && profile.v.back() <= spec.stopped_speed;
  if (!out.emergency && in.previous_emergency && stops && in.start.v > 0.0) {
    profile = stop(spec.vehicle.a_emergency, spec.vehicle.jerk_emergency);
    out.emergency = true;
  }
  return out;
}

}  // namespace apfplan
