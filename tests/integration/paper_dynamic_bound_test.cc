// Whether paper_dynamic's "overtakes obs_6 within 20 s" is within reach of a planner that
// yields to obs_3 as issue 15's readings ask: the farthest station at t = 20 s, computed from
// the scenario file and the parameters, not simulated with our planner.
//
// The premises relax the planner's problem: the ego drives along l = const, never faster than
// its target speed, with acceleration in [speed_qp.a_min, speed_qp.a_max] and, in the
// jerk-limited search, |jerk| <= speed_qp.jerk_max (the speed QP's limits); it knows the
// pedestrian's motion exactly from a given time on (it stands still before it starts to walk);
// and its centre stays behind the pedestrian's ST region as core/speed/st_graph.cc builds it:
// the pedestrian's box grown by W_e/2 + max(st.buffer, safety.pass_gap_min) while the ego's
// line is inside it, and its conflict zone (the box grown by W_e/2 + st.buffer) until
// safety.crossing_time_gap after it has left the ego's line, each lower edge moved back by
// half the ego's length. The ego's station only grows, so it is enough that it is behind
// each edge at the time that edge goes.
//
// Without a jerk limit the farthest profile brakes at a_min at once and accelerates at a_max
// (farthest_station, a search over the two switching times). With the jerk limit the search
// is over the same bang-bang family with jerk-limited switches (farthest_station_jerk): it
// gives profiles that exist, so it is a lower bound of the relaxed problem's optimum that the
// family's structure (the time-optimal controls under jerk and acceleration limits are
// bang-bang) makes tight, not a proof. The two searches agree as the jerk limit grows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/eval/metrics.h"
#include "core/scenario/scenario.h"
#include "integration_util.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan {
namespace {

using testing::shipped;
using testing::simulate;

// A station the ego's centre may not pass before a time.
struct Edge {
  double t_until = 0.0;  // [s]
  double s_max = 0.0;    // [m]
};

struct Start {
  double s = 0.0;      // [m]
  double v_ref = 0.0;  // the start speed and the cap [m/s]
  double a_min = 0.0, a_max = 0.0;  // [m/s^2]
  double t_known = 0.0;  // the ego may react from here on [s]
  double t_end = 0.0;    // [s]
};

// Without a jerk limit: cruise at v_ref until t_brake >= t_known, brake at a_min until t_low,
// accelerate at a_max (capped at v_ref) onwards; s(t_clear) <= s_zone. Searched over
// (t_brake, t_low) on a grid of `step`.
double farthest_station(const Start& st, double t_clear, double s_zone, double step) {
  const double v_ref = st.v_ref, a_max = st.a_max, a_min = st.a_min;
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
  for (double t_brake = st.t_known; t_brake <= t_clear + 1e-9; t_brake += step) {
    for (double t_low = t_brake; t_low <= t_clear + 1e-9; t_low += step) {
      const double braking = t_low - t_brake;
      const double v_low = v_ref + a_min * braking;
      if (v_low < 0.0) break;
      double v_clear = 0.0;
      const double s_clear = st.s + v_ref * t_brake + v_ref * braking +
                             0.5 * a_min * braking * braking +
                             accelerate(v_low, t_clear - t_low, v_clear);
      if (s_clear > s_zone) continue;
      double v_end = 0.0;
      best = std::max(best, s_clear + accelerate(v_clear, st.t_end - t_clear, v_end));
    }
  }
  return best;
}

// One jerk-limited bang-bang profile, integrated every h: cruise until t_brake, ramp to a_low
// at -jerk, hold it for t_hold, ramp to a_max at +jerk, and ramp back to 0 so as to arrive at
// v_ref. Its station at t_end, or -1 when it passes an edge too early.
double jerk_profile(const Start& st, const std::vector<Edge>& edges, double jerk, double t_brake,
                    double a_low, double t_hold, double h) {
  double s = st.s, v = st.v_ref, a = 0.0, held = 0.0;
  int phase = 0;  // 0 cruise, 1 to a_low and hold, 2 to a_max, 3 to 0 at v_ref
  const int steps = static_cast<int>(std::lround(st.t_end / h));
  for (int k = 0; k < steps; ++k) {
    const double t = h * k;
    if (phase == 0 && t >= t_brake - 1e-9) phase = 1;
    if (phase == 1 && a <= a_low + 1e-9) {
      held += h;
      if (held > t_hold + 1e-9) phase = 2;
    }
    if (phase == 2 && a > 0.0 && v + a * a / (2.0 * jerk) >= st.v_ref - 1e-9) phase = 3;
    const double target = phase == 1 ? a_low : phase == 2 ? st.a_max : 0.0;
    a += std::clamp(target - a, -jerk * h, jerk * h);
    if (v <= 0.0 && a < 0.0) a = 0.0;
    const double v_next = std::clamp(v + a * h, 0.0, st.v_ref);
    s += 0.5 * (v + v_next) * h;
    v = v_next;
    for (const Edge& e : edges) {
      if (t + h <= e.t_until + 1e-9 && s > e.s_max) return -1.0;
    }
  }
  return s;
}

// The family's best: for each braking time and lowest acceleration on a grid, the shortest
// hold that keeps behind every edge (a longer hold only lowers the station at every later
// time), by bisection.
double farthest_station_jerk(const Start& st, const std::vector<Edge>& edges, double jerk) {
  constexpr double kStep = 0.01;  // [s] the profiles' integration step
  double best = -1.0;
  for (double t_brake = st.t_known; t_brake <= st.t_known + 1.0 + 1e-9; t_brake += 0.02) {
    for (double a_low = st.a_min; a_low <= -0.5 + 1e-9; a_low += 0.1) {
      double lo = 0.0, hi = st.t_end;  // infeasible below lo (unless 0 is feasible), feasible at hi
      if (jerk_profile(st, edges, jerk, t_brake, a_low, hi, kStep) < 0.0) continue;
      if (jerk_profile(st, edges, jerk, t_brake, a_low, lo, kStep) >= 0.0) {
        hi = lo;
      } else {
        while (hi - lo > 1e-3) {
          const double mid = 0.5 * (lo + hi);
          (jerk_profile(st, edges, jerk, t_brake, a_low, mid, kStep) >= 0.0 ? hi : lo) = mid;
        }
      }
      best = std::max(best, jerk_profile(st, edges, jerk, t_brake, a_low, hi, kStep));
    }
  }
  return best;
}

struct PaperDynamic {
  Scenario sc = shipped("paper_dynamic");
  ObstacleSpec ped, slow;
  double half_len = 0.0, half_w = 0.0;

  PaperDynamic() {
    const auto find = [this](const char* id) {
      return *std::find_if(sc.obstacles.begin(), sc.obstacles.end(),
                           [id](const ObstacleSpec& o) { return o.id == id; });
    };
    ped = find("obs_3");
    slow = find("obs_6");
    half_len = 0.5 * sc.ego.length;
    half_w = 0.5 * sc.ego.width;
  }
  // Overtaken (core/eval/metrics.cc): the ego's rear beyond obs_6's front at the last step.
  double s_needed() const {
    return slow.s + slow.speed * sc.params.simulation.duration + 0.5 * slow.length + half_len;
  }
  Start start(double t_known) const {
    const Params& p = sc.params;
    return Start{.s = sc.ego.s,
                 .v_ref = sc.ego.target_speed,
                 .a_min = p.speed_qp.a_min,
                 .a_max = p.speed_qp.a_max,
                 .t_known = t_known,
                 .t_end = p.simulation.duration};
  }
  // The region's two edges for an ego line at l: grown by `margin` while the pedestrian is on
  // it, and the conflict zone held for the post-encroachment time after it has left.
  Edge edge(double l, double margin, double hold) const {
    // Walking towards +l (heading pi/2): its length lies along l, its width along s.
    const double half_l = 0.5 * ped.length + half_w + margin;
    const double half_s = 0.5 * ped.width + half_w + margin;
    return Edge{.t_until = ped.start_time + (l + half_l - ped.l) / ped.speed + hold,
                .s_max = ped.s - half_s - half_len};
  }
  std::vector<Edge> edges(double l) const {
    const Params& p = sc.params;
    return {edge(l, std::max(p.st.buffer, p.safety.pass_gap_min), 0.0),
            edge(l, p.st.buffer, p.safety.crossing_time_gap)};
  }
};

TEST(PaperDynamicBound, TheJerkFreeSearchesAgreeAndAStayingPedestrianStopsTheEgoAtTheZone) {
  const PaperDynamic pd;
  ASSERT_NEAR(pd.ped.heading, 0.5 * std::numbers::pi, 1e-3);  // walks towards +l
  ASSERT_EQ(pd.slow.motion, MotionKind::kLaneFollow);
  const Start st = pd.start(pd.ped.start_time);
  const Edge zone = pd.edges(0.0).back();
  // Against the closed-form search: with a jerk limit far above the acceleration limits the
  // jerk-limited family's best is the jerk-free one's (the ramps take 2-4 ms).
  const double free = farthest_station(st, zone.t_until, zone.s_max, 0.01);
  const double stiff = farthest_station_jerk(st, {zone}, 1000.0);
  EXPECT_NEAR(stiff, free, 0.3);
  // A jerk limit only takes distance away.
  EXPECT_LE(farthest_station_jerk(st, {zone}, pd.sc.params.speed_qp.jerk_max), free + 1e-9);
  // With the pedestrian never leaving, the ego can at best stop at the zone.
  EXPECT_LE(farthest_station(st, st.t_end, zone.s_max, 0.01), zone.s_max + 1e-9);
  EXPECT_LE(farthest_station_jerk(st, {Edge{st.t_end, zone.s_max}}, 1000.0), zone.s_max + 1e-9);
}

// At the lane centre the overtake needs the ego to brake at the jerk limit from the very
// cycle the pedestrian starts to walk, and then it has about a metre to spare; reacting one
// cycle later, the best profile found falls short of obs_6. Passing behind the pedestrian (the lane's
// right edge, the side it comes from) clears its region earlier and leaves metres. The
// numbers are printed for docs/safety.md.
TEST(PaperDynamicBound, AtTheLaneCentreTheOvertakeNeedsBrakingAtTheJerkLimitFromTheFirstCycle) {
  const PaperDynamic pd;
  const Params& p = pd.sc.params;
  const double needed = pd.s_needed();
  const double jerk = p.speed_qp.jerk_max;
  const double l_right = -0.5 * pd.sc.road.lane_width + pd.half_w;
  const double t0 = pd.ped.start_time, t1 = pd.ped.start_time + p.simulation.dt;
  const auto report = [&](double l, double t_known) {
    const Start st = pd.start(t_known);
    const Edge zone = pd.edges(l).back();
    const double without = farthest_station(st, zone.t_until, zone.s_max, 0.01);
    const double with = farthest_station_jerk(st, pd.edges(l), jerk);
    std::printf("paper_dynamic, ego line l = %.2f m, reacting at %.1f s: zone clears at %.2f s; "
                "s(20 s) <= %.1f m without a jerk limit, %.2f m with |jerk| <= %.0f m/s^3; "
                "overtaking obs_6 needs %.2f m\n",
                l, t_known, zone.t_until, without, with, jerk, needed);
    return with;
  };
  EXPECT_LT(report(0.0, t1), needed);
  EXPECT_LT(report(0.0, t0), needed + 1.5);  // about 1 m to spare
  EXPECT_GT(report(l_right, t1), needed + 3.0);
}

// The shipped planner's run stays below what the search allows on its own line: the search
// bounds it (a planner beating it would show the family is not the optimum).
TEST(PaperDynamicBound, TheShippedImprovedApfRunStaysBelowTheSearchOnItsOwnLine) {
  const PaperDynamic pd;
  const SimulationResult r = simulate(pd.sc, GuideKind::kApf);
  ASSERT_FALSE(r.ego.empty());
  // The ego's lateral offset where it meets the zone: the nearest line of any step before it.
  const double s_zone = pd.edges(0.0).back().s_max;
  double l_min = 1e9;
  for (const EgoRecord& e : r.ego) {
    if (e.s <= s_zone + 1.0) l_min = std::min(l_min, e.l);
  }
  const double bound = farthest_station_jerk(pd.start(pd.ped.start_time), pd.edges(l_min),
                                             pd.sc.params.speed_qp.jerk_max);
  std::printf("shipped improved APF: s(20 s) = %.2f m at l >= %.2f m; the search allows %.2f m\n",
              r.ego.back().s, l_min, bound);
  EXPECT_LE(r.ego.back().s, bound);
}

}  // namespace
}  // namespace apfplan
