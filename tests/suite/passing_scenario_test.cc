// The passing profile of the generator (core/suite/passing_scenario.h): deterministic from
// (seed, index), accepted by the loader, and covering the distribution it promises, with the
// spacing rules checked on the ego's nominal timeline recomputed from the documents.
#include "core/suite/passing_scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace apfplan::stress {
namespace {

constexpr double kPassingDuration = 14.0;

TEST(PassingGenerator, SameSeedAndIndexGiveTheSameBytes) {
  for (int index = 0; index < 30; ++index) {
    const std::string a = passing_scenario_json(5, index, 0, kPassingDuration).dump(2);
    EXPECT_EQ(a, passing_scenario_json(5, index, 0, kPassingDuration).dump(2)) << index;
    auto ga = generate_passing_scenario(5, index, kPassingDuration);
    auto gb = generate_passing_scenario(5, index, kPassingDuration);
    ASSERT_TRUE(ga && gb);
    EXPECT_EQ(ga->document, gb->document);
    EXPECT_EQ(ga->scenario.sha256, gb->scenario.sha256);
  }
  std::set<std::string> documents;
  for (const std::uint64_t seed : {1ull, 2ull, 18446744073709551615ull}) {
    for (int index = 0; index < 10; ++index) {
      auto doc = passing_scenario_json(seed, index, 0, kPassingDuration);
      doc.erase("name");
      doc.erase("description");
      documents.insert(doc.dump());
    }
  }
  EXPECT_EQ(documents.size(), 30u);
  EXPECT_EQ(passing_scenario_name(3, 12), "passing_3_0012");
  EXPECT_EQ(passing_scenario_json(3, 12, 0, 9.5)["simulation"]["duration"], 9.5);
}

TEST(PassingGenerator, TheLoaderAcceptsEveryFirstDraw) {
  for (int index = 0; index < 1000; ++index) {
    const std::string text = passing_scenario_json(9, index, 0, kPassingDuration).dump(2);
    const auto parsed = parse_scenario(text, "draw.json");
    ASSERT_TRUE(parsed.ok()) << index << ": " << parsed.error().message;
  }
  // Short and long runs too.
  for (const double duration : {5.0, 8.0, 30.0, 120.0}) {
    for (int index = 0; index < 50; ++index) {
      auto g = generate_passing_scenario(9, index, duration);
      ASSERT_TRUE(g.ok()) << g.error().message;
      EXPECT_EQ(g->attempt, 0);
    }
  }
}

// Where the ego, at its start speed, overlaps an obstacle that moves along the road.
struct Window {
  double start, end;
};
Window nominal_window(const Scenario& s, const ObstacleSpec& o) {
  const double closing = s.ego.speed - o.speed;
  const double half = 0.5 * (s.ego.length + o.length);
  return {(o.s - s.ego.s - half) / closing, (o.s - s.ego.s + half) / closing};
}

TEST(PassingGenerator, FourHundredDrawsCoverTheDistributionAndKeepTheSpacingRules) {
  std::map<std::string, int> groups;  // car, truck, truck_moving, cyclist, cyclist_static, ...
  std::map<int, int> counts;
  int curved = 0, straight = 0, clothoids = 0, crossing = 0, one_left = 0, two_left = 0;
  int crossing_pedestrians = 0, crossing_cyclists = 0, from_right = 0;
  double w_lo = 10, w_hi = 0, v_lo = 100, v_hi = 0, offset_lo = 10, offset_hi = -10;
  constexpr int kDraws = 400;
  for (int index = 0; index < kDraws; ++index) {
    auto g = generate_passing_scenario(21, index, kPassingDuration);
    ASSERT_TRUE(g.ok()) << g.error().message;
    const Scenario& s = g->scenario;
    SCOPED_TRACE(s.name);
    bool bent = false;
    for (const RoadSegmentSpec& seg : s.road.segments) {
      EXPECT_LE(std::abs(seg.curvature), 0.005 + 1e-9);
      EXPECT_LE(std::abs(seg.curvature_end), 0.005 + 1e-9);
      bent = bent || seg.curvature != 0.0 || seg.curvature_end != 0.0;
      clothoids += seg.curvature != seg.curvature_end;
    }
    // Continuous curvature: each segment starts where the last ended.
    for (std::size_t i = 1; i < s.road.segments.size(); ++i) {
      EXPECT_DOUBLE_EQ(s.road.segments[i].curvature, s.road.segments[i - 1].curvature_end);
    }
    (bent ? curved : straight) += 1;
    EXPECT_EQ(s.road.lanes_right, 0);
    EXPECT_GE(s.road.lanes_left, 1);
    EXPECT_LE(s.road.lanes_left, 2);
    (s.road.lanes_left == 1 ? one_left : two_left) += 1;
    EXPECT_GE(s.road.lane_width, 3.25);
    EXPECT_LE(s.road.lane_width, 3.75);
    w_lo = std::min(w_lo, s.road.lane_width);
    w_hi = std::max(w_hi, s.road.lane_width);
    EXPECT_GE(s.ego.speed, 6.0);
    EXPECT_LE(s.ego.speed, 14.0);
    EXPECT_EQ(s.ego.target_speed, s.ego.speed);
    EXPECT_EQ(s.ego.l, 0.0);
    v_lo = std::min(v_lo, s.ego.speed);
    v_hi = std::max(v_hi, s.ego.speed);
    EXPECT_GE(s.reference_line.length(), s.ego.s + s.ego.speed * kPassingDuration + 80.0);

    std::vector<Window> windows;
    int passes = 0;
    for (const ObstacleSpec& o : s.obstacles) {
      if (o.motion == MotionKind::kConstantVelocity) {
        ++crossing;
        (o.kind == ObstacleKind::kPedestrian ? crossing_pedestrians : crossing_cyclists) += 1;
        from_right += o.l < 0.0;
        EXPECT_NEAR(std::abs(o.heading), 1.5708, 1e-9);
        EXPECT_TRUE(o.l < s.road.l_lb() - 0.99 || o.l > s.road.l_ub() + 0.99) << o.l;
        // When it starts, the ego (at its start speed) can still stop at 8 m/s^2 after 0.3 s
        // short of its path.
        const double v = s.ego.speed;
        const double front = s.ego.s + v * o.start_time + 0.5 * s.ego.length;
        EXPECT_GE(o.s - 0.5 * o.width - front, 0.3 * v + v * v / 16.0 + 2.9) << o.id;
        EXPECT_GT(o.start_time, 0.0);
        EXPECT_LE(o.start_time + (o.s - 0.5 * o.width - front) / v, 0.9 * kPassingDuration + 1.0 + 1e-3)
            << "reached within the run";
        continue;
      }
      ++passes;
      const double w = s.road.lane_width;
      if (o.kind == ObstacleKind::kBicycle) {
        groups[o.motion == MotionKind::kStatic ? "cyclist_static" : "cyclist"]++;
        EXPECT_GE(o.l, -0.5 * w + 0.4 - 1e-3);
        EXPECT_LE(o.l, -0.5 * w + 0.8 + 1e-3);
        if (o.motion != MotionKind::kStatic) {
          EXPECT_GE(o.speed, 2.0);
          EXPECT_LE(o.speed, std::min(6.0, 0.6 * s.ego.speed) + 1e-3);
        }
      } else if (o.kind == ObstacleKind::kTruck) {
        groups[o.motion == MotionKind::kStatic ? "truck" : "truck_moving"]++;
        EXPECT_EQ(o.length, 10.0);
        EXPECT_GE(o.l, -0.6);
        EXPECT_LE(o.l, 0.6);
        offset_lo = std::min(offset_lo, o.l);
        offset_hi = std::max(offset_hi, o.l);
      } else if (o.kind == ObstacleKind::kVehicle && o.motion == MotionKind::kStatic) {
        groups["car"]++;
        EXPECT_GE(o.l, -0.6);
        EXPECT_LE(o.l, 0.6);
        offset_lo = std::min(offset_lo, o.l);
        offset_hi = std::max(offset_hi, o.l);
      } else {
        ASSERT_EQ(o.kind, ObstacleKind::kVehicle);
        ASSERT_EQ(o.motion, MotionKind::kLaneFollow);
        groups["slow_car"]++;
        EXPECT_LE(o.speed, 0.5 * s.ego.speed + 1e-3);  // well below the ego's speed
        EXPECT_GE(std::abs(o.l), 0.0);
        EXPECT_LE(std::abs(o.l), 0.3);
      }
      // Far enough ahead to brake to its speed at 3 m/s^2 (5 m to spare, 1 mm of rounding).
      const double closing = s.ego.speed - o.speed;
      const double gap0 = o.s - s.ego.s - 0.5 * (s.ego.length + o.length);
      EXPECT_GE(gap0, closing * closing / 6.0 + 5.0 - 2e-3) << o.id;
      windows.push_back(nominal_window(s, o));
    }
    ASSERT_GE(passes, 1);
    ASSERT_LE(passes, 3);
    counts[passes]++;
    // Separate events, all within 90 % of the run (the first may be a fallback car at the
    // earliest start, which fits any duration of this test).
    std::sort(windows.begin(), windows.end(),
              [](const Window& a, const Window& b) { return a.start < b.start; });
    EXPECT_GE(windows.front().start, 2.0 - 1e-3);
    for (std::size_t i = 0; i < windows.size(); ++i) {
      EXPECT_LE(windows[i].end, 0.9 * kPassingDuration + 1e-3);
      if (i > 0) {
        EXPECT_GE(windows[i].start - windows[i - 1].end, 2.0 - 1e-3);
      }
    }
  }
  EXPECT_GT(curved, kDraws / 2);
  EXPECT_GT(straight, kDraws / 4);
  EXPECT_GT(clothoids, kDraws / 2);
  EXPECT_GT(one_left, kDraws / 4);
  EXPECT_GT(two_left, kDraws / 4);
  EXPECT_LT(w_lo, 3.3);
  EXPECT_GT(w_hi, 3.7);
  EXPECT_LT(v_lo, 6.5);
  EXPECT_GT(v_hi, 13.5);
  EXPECT_LT(offset_lo, -0.5);
  EXPECT_GT(offset_hi, 0.5);
  for (const char* g : {"car", "truck", "truck_moving", "cyclist", "cyclist_static", "slow_car"}) {
    EXPECT_GE(groups[g], 15) << g;
  }
  EXPECT_GE(counts[1], 40);
  EXPECT_GE(counts[2], 40);
  EXPECT_GE(counts[3], 20);
  // 20 % with a crossing pedestrian or cyclist (binomial: 80 +- 8 of 400).
  EXPECT_GE(crossing, 55);
  EXPECT_LE(crossing, 105);
  EXPECT_GT(crossing_pedestrians, 0);
  EXPECT_GT(crossing_cyclists, 0);
  EXPECT_GT(from_right, 0);
  EXPECT_LT(from_right, crossing);
}

}  // namespace
}  // namespace apfplan::stress
