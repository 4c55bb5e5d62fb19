// Known tracks (core/field/known_track.h, planner.known_tracks): a recorded obstacle's states
// in the Frenet frame, against closed forms on a straight road and on a circle, and the
// prediction along them (core/field/prediction.h).
#include "core/field/known_track.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/field/prediction.h"
#include "core/geometry/frenet.h"

namespace apfplan {
namespace {

ReferenceLine track_line(double curvature) {
  auto line = ReferenceLine::build({}, {RoadSegmentSpec{400.0, curvature, curvature}});
  EXPECT_TRUE(line.ok());
  return std::move(line).value();
}

// A car changing lanes on a straight road along x: x = 10 + 15 t, y = t^2 / 2, its heading
// along its velocity (15, t) and its speed |(15, t)|, recorded every `dt` from 0 to 2 s.
std::vector<TrajectoryState> lane_change(double dt) {
  std::vector<TrajectoryState> states;
  for (int k = 0; k * dt <= 2.0 + 1e-9; ++k) {
    const double t = k * dt;
    states.push_back({t, 10.0 + 15.0 * t, 0.5 * t * t, std::atan2(t, 15.0), std::hypot(15.0, t)});
  }
  return states;
}

TEST(FrenetTrack, OnAStraightRoadFollowsTheRecordedStatesAndTheirVelocity) {
  const ReferenceLine line = track_line(0.0);
  const FrenetTrack track(lane_change(0.1), line);
  for (const double t : {0.0, 0.1, 0.55, 1.23, 2.0}) {
    const TrackPose p = track.at(t);
    EXPECT_NEAR(p.s, 10.0 + 15.0 * t, 1e-9) << t;  // linear in t: exact between states
    // Linear between states: within h^2 / 8 times the second derivative (1 m/s^2).
    EXPECT_NEAR(p.l, 0.5 * t * t, 0.1 * 0.1 / 8.0 + 1e-12) << t;
    EXPECT_NEAR(p.heading, std::atan2(t, 15.0), 1e-4) << t;
    EXPECT_NEAR(p.s_dot, 15.0, 1e-9) << t;
    EXPECT_NEAR(p.l_dot, t, 1e-9) << t;
  }
  // Before the first state: the first; after the last: on at the last state's velocity.
  EXPECT_NEAR(track.at(-1.0).s, 10.0, 1e-9);
  const TrackPose after = track.at(3.0);
  EXPECT_NEAR(after.s, 40.0 + 15.0, 1e-9);
  EXPECT_NEAR(after.l, 2.0 + 2.0 * 1.0, 1e-9);
}

TEST(FrenetTrack, UnevenTimesAreInterpolatedAsEvenOnes) {
  const ReferenceLine line = track_line(0.0);
  std::vector<TrajectoryState> uneven;
  for (const double t : {0.0, 0.1, 0.3, 0.6, 1.0}) {
    uneven.push_back({t, 10.0 + 15.0 * t, 0.5 * t * t, std::atan2(t, 15.0), std::hypot(15.0, t)});
  }
  const FrenetTrack track(uneven, line);
  // Between 0.3 and 0.6: the chord of l = t^2 / 2.
  const double f = (0.45 - 0.3) / 0.3;
  EXPECT_NEAR(track.at(0.45).l, 0.045 + f * (0.18 - 0.045), 1e-12);
  EXPECT_NEAR(track.at(0.45).s, 10.0 + 15.0 * 0.45, 1e-9);
}

TEST(FrenetTrack, OnACircleACarInItsLaneKeepsItsOffsetAndSdotIsVOverOneMinusKappaL) {
  const double kappa = 0.01, l = 3.5, v = 12.0;
  const ReferenceLine line = track_line(kappa);
  // A car 3.5 m left of the line, in its lane at 12 m/s: along the circle of radius R - l.
  const double radius = 1.0 / kappa - l, omega = v / radius;
  std::vector<TrajectoryState> states;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    const double phi = 0.5 + omega * t;  // from s = 50 m: inside the arc, off its end
    // The circle of the line has its centre at (0, 1/kappa) and starts at the origin.
    states.push_back({t, radius * std::sin(phi), 1.0 / kappa - radius * std::cos(phi), phi, v});
  }
  const FrenetTrack track(states, line);
  for (const double t : {0.0, 0.75, 2.0}) {
    const TrackPose p = track.at(t);
    EXPECT_NEAR(p.l, l, 1e-6) << t;
    EXPECT_NEAR(p.s, (0.5 + omega * t) / kappa, 1e-6) << t;
    EXPECT_NEAR(p.heading, 0.0, 1e-9) << t;
    EXPECT_NEAR(p.s_dot, v / (1.0 - kappa * l), 1e-9) << t;
  }
}

TEST(Prediction, AnObstacleWithAKnownTrackIsPredictedAlongItAndExactlyWhereItIsNow) {
  const ReferenceLine line = track_line(0.0);
  KnownTracks tracks;
  tracks.emplace("o", std::make_shared<const FrenetTrack>(lane_change(0.1), line));
  // Measured at t = 0.5 a little off the track (the simulator interpolates in x, y).
  ObstacleState o;
  o.id = "o";
  o.length = 4.8;
  o.width = 1.9;
  o.mass = 1500.0;
  o.x = 10.0 + 15.0 * 0.5 + 0.02;
  o.y = 0.125 + 0.01;
  o.heading = std::atan2(0.5, 15.0);
  o.speed = std::hypot(15.0, 0.5);
  ObstacleState other = o;
  other.id = "p";  // no track: constant Frenet velocity
  PredictionSpec spec;
  spec.behind = 20.0;
  spec.ahead = 200.0;
  spec.horizon = 8.0;
  spec.moving_speed = 0.1;
  spec.crossing_speed = 0.5;
  spec.tracks = &tracks;
  spec.time = 0.5;
  const auto predicted = predict_obstacles({o, other}, line, 0.0, spec);
  ASSERT_EQ(predicted.size(), 2u);
  const PredictedObstacle& tracked = predicted[0];
  const PredictedObstacle& plain = predicted[1];
  ASSERT_TRUE(tracked.track);
  ASSERT_FALSE(plain.track);
  EXPECT_DOUBLE_EQ(tracked.s_at(0.0), tracked.s);
  EXPECT_DOUBLE_EQ(tracked.l_at(0.0), tracked.l);
  EXPECT_NEAR(tracked.heading_at(0.0), tracked.heading, 1e-12);
  // One second on: where the track is at t = 1.5, shifted by the measured offset.
  EXPECT_NEAR(tracked.s_at(1.0), 10.0 + 15.0 * 1.5 + 0.02, 1e-9);
  EXPECT_NEAR(tracked.l_at(1.0), 0.5 * 1.5 * 1.5 + 0.01, 0.1 * 0.1 / 8.0 + 1e-9);
  EXPECT_NEAR(tracked.heading_at(1.0), std::atan2(1.5, 15.0), 1e-4);
  EXPECT_NEAR(tracked.sl_box(1.0, 0.0).heading, tracked.heading_at(1.0), 1e-12);
  EXPECT_NEAR(tracked.s_dot_at(1.0), 15.0, 1e-9);
  // The constant-velocity prediction from the same state: a straight line at l_dot = 0.5.
  EXPECT_NEAR(plain.l_at(1.0), plain.l + 0.5, 1e-9);
  EXPECT_NEAR(plain.sl_box(1.0, 0.0).heading, plain.heading, 1e-12);
  EXPECT_GT(tracked.l_at(1.0) - plain.l_at(1.0), 0.3);  // the track curves on into the lane
}

TEST(FrenetTrack, SRangeHoldsEverySAlongTheWindow) {
  // A car that brakes to a stop and backs up a little (s goes up, then down), recorded every
  // 0.1 s for 3 s: over windows that start before, inside and after the recording, the range
  // holds s_at at 2,000 times inside the window and is attained at one of them.
  const ReferenceLine line = track_line(0.0);
  std::vector<TrajectoryState> states;
  for (int k = 0; k <= 30; ++k) {
    const double t = 0.1 * k;
    const double x = 10.0 + 8.0 * t - 2.0 * t * t;  // furthest at t = 2
    const double v = 8.0 - 4.0 * t;
    states.push_back({t, x, 0.0, v >= 0.0 ? 0.0 : 3.141592653589793, std::abs(v)});
  }
  const FrenetTrack track(states, line);
  for (const auto& [from, to] : std::vector<std::pair<double, double>>{{-1.0, 0.5},
                                                                       {0.0, 3.0},
                                                                       {0.37, 1.93},
                                                                       {1.5, 2.5},
                                                                       {2.9, 6.0},
                                                                       {-2.0, 8.0},
                                                                       {1.0, 1.0}}) {
    double lo = 0.0, hi = 0.0;
    track.s_range(from, to, lo, hi);
    double seen_lo = 1e300, seen_hi = -1e300;
    for (int k = 0; k <= 2000; ++k) {
      const double s = track.s_at(from + (to - from) * k / 2000.0);
      seen_lo = std::min(seen_lo, s);
      seen_hi = std::max(seen_hi, s);
    }
    EXPECT_LE(lo, seen_lo + 1e-12) << from << " " << to;
    EXPECT_GE(hi, seen_hi - 1e-12) << from << " " << to;
    // Attained at the window's ends or at a state inside it (all on the dense grid: within its
    // spacing times the speed, 8 m/s).
    EXPECT_NEAR(lo, seen_lo, 8.0 * (to - from) / 2000.0 + 1e-9) << from << " " << to;
    EXPECT_NEAR(hi, seen_hi, 8.0 * (to - from) / 2000.0 + 1e-9) << from << " " << to;
  }
}

}  // namespace
}  // namespace apfplan
