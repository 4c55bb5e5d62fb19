// Whether paper_dynamic's "overtakes obs_6 within 20 s" is out of reach of any planner that
// yields to obs_3 as issue 15's readings ask, or only of ours: an upper bound on the ego's
// station at t = 20 s, computed from the scenario file and the parameters, not simulated.
//
// The bound relaxes the planner's problem, so no planner keeping the premises beats it: the
// ego drives along l = const inside its lane, never faster than its target speed, with
// acceleration in [speed_qp.a_min, speed_qp.a_max] and no jerk limit; it knows the
// pedestrian's motion exactly, but only from the moment it starts to walk (it stands still
// before); and its centre stays behind the pedestrian's conflict zone (the box grown by
// W_e/2 + st.buffer, the ego's half length ahead of it) until safety.crossing_time_gap after
// the pedestrian has left the ego's line, as the ST graph holds it (core/speed/st_graph.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/scenario/scenario.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

using testing::shipped;

// The farthest station at t_end from (s0, v_ref at t = 0) under those premises: cruise at
// v_ref until t_brake >= t_known, brake at a_min until t_low, accelerate at a_max (capped at
// v_ref) onwards; s(t_clear) <= s_zone. Searched over (t_brake, t_low) on a grid of `step`.
double farthest_station(double s0, double v_ref, double a_min, double a_max, double t_known,
                        double t_clear, double s_zone, double t_end, double step) {
  // Distance and speed after accelerating at a_max from v for a time d, capped at v_ref.
  const auto accelerate = [&](double v, double d, double& v_out) {
    const double to_cap = std::max(0.0, (v_ref - v) / a_max);
    if (d <= to_cap) {
      v_out = v + a_max * d;
      return v * d + 0.5 * a_max * d * d;
    }
    v_out = v_ref;
    return v * to_cap + 0.5 * a_max * to_cap * to_cap + v_ref * (d - to_cap);
  };
  double best = -1.0;
  for (double t_brake = t_known; t_brake <= t_clear + 1e-9; t_brake += step) {
    for (double t_low = t_brake; t_low <= t_clear + 1e-9; t_low += step) {
      const double braking = t_low - t_brake;
      const double v_low = v_ref + a_min * braking;
      if (v_low < 0.0) break;
      double v_clear = 0.0;
      const double s_clear = s0 + v_ref * t_brake + v_ref * braking + 0.5 * a_min * braking * braking +
                             accelerate(v_low, t_clear - t_low, v_clear);
      if (s_clear > s_zone) continue;
      double v_end = 0.0;
      best = std::max(best, s_clear + accelerate(v_clear, t_end - t_clear, v_end));
    }
  }
  return best;
}

TEST(PaperDynamicBound, Obs6CanBeOvertakenWithin20sByAPlannerThatYieldsToObs3) {
  const Scenario sc = shipped("paper_dynamic");
  const Params& p = sc.params;
  const auto find = [&sc](const char* id) {
    return *std::find_if(sc.obstacles.begin(), sc.obstacles.end(),
                         [id](const ObstacleSpec& o) { return o.id == id; });
  };
  const ObstacleSpec ped = find("obs_3"), slow = find("obs_6");
  ASSERT_NEAR(ped.heading, 0.5 * std::numbers::pi, 1e-3);  // walks towards +l
  ASSERT_EQ(slow.motion, MotionKind::kLaneFollow);
  const double half_w = 0.5 * sc.ego.width, half_len = 0.5 * sc.ego.length;
  // The conflict zone's half extents and the time it clears for an ego at lateral offset l.
  const double zone_half_l = 0.5 * ped.width + half_w + p.st.buffer;
  const double zone_half_s = 0.5 * ped.length + half_w + p.st.buffer;
  const double s_zone = ped.s - zone_half_s - half_len;
  const auto clear_time = [&](double l) {
    return ped.start_time + (l + zone_half_l - ped.l) / ped.speed + p.safety.crossing_time_gap;
  };
  const double t_end = p.simulation.duration;
  // Overtaken (core/eval/metrics.cc): the ego's rear beyond obs_6's front at the last step.
  const double s_needed = slow.s + slow.speed * t_end + 0.5 * slow.length + half_len;
  const double v_ref = sc.ego.target_speed;
  const auto bound = [&](double l) {
    return farthest_station(sc.ego.s, v_ref, p.speed_qp.a_min, p.speed_qp.a_max, ped.start_time,
                            clear_time(l), s_zone, t_end, 0.01);
  };
  // At the lane centre, and at the in-lane offset where the zone clears first: both leave
  // room for the overtake, so the shipped run's "not overtaken" is our planner's, not a
  // consequence of the readings. The margin is printed for docs/safety.md.
  const double l_right = -0.5 * sc.road.lane_width + half_w;
  for (const double l : {0.0, l_right}) {
    const double s_max = bound(l);
    std::printf("paper_dynamic bound at l = %.2f m: zone clears at %.2f s, s(20 s) <= %.1f m, "
                "overtaking obs_6 needs %.1f m\n",
                l, clear_time(l), s_max, s_needed);
    EXPECT_GT(s_max, s_needed) << "l = " << l;
  }
  // The search itself: with the pedestrian never leaving (no clear time within the run) the
  // ego can at best stop at the zone, far short of obs_6.
  EXPECT_LE(farthest_station(sc.ego.s, v_ref, p.speed_qp.a_min, p.speed_qp.a_max, ped.start_time,
                             t_end, s_zone, t_end, 0.01),
            s_zone + 1e-9);
}

}  // namespace
}  // namespace apfplan
