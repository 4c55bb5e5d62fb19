// map_end_barriers (reading 61): standing barriers across a map's road just before its end, one
// per lane, only for a goal without an area.
#include "core/planner/map_end.h"

#include <gtest/gtest.h>

namespace apfplan {
namespace {

struct Road {
  RoadSpec spec;
  ReferenceLine line;
};

// 300 m along x, two lanes 3.5 m wide; the right one ends (no width) from s = 250 m.
Road two_lanes() {
  Road r;
  r.spec.segments = {{300.0, 0.0, 0.0}};
  r.spec.lanes_left = 1;
  r.spec.lanes_right = 0;
  r.spec.lane_edges = {{0.0, {-1.75, 1.75, 5.25}}, {250.0, {1.75, 1.75, 5.25}}, {300.0, {1.75, 1.75, 5.25}}};
  r.line = ReferenceLine::build(r.spec.origin, r.spec.segments).value();
  return r;
}

GoalSpec time_only() {
  GoalSpec g;
  g.t_from = 10.0;
  g.t_to = 12.0;
  return g;
}

TEST(MapEnd, AMapsRoadEndsInBarriersAcrossItsLanesWhenTheGoalHasNoArea) {
  Road r = two_lanes();
  EXPECT_TRUE(map_end_barriers(r.spec, r.line, time_only()).empty());  // a written road runs on
  r.spec.ends = true;
  const auto barriers = map_end_barriers(r.spec, r.line, time_only());
  ASSERT_EQ(barriers.size(), 1u);  // the right lane has ended before the road does
  const PredictedObstacle& b = barriers.front();
  EXPECT_EQ(b.kind, ObstacleKind::kBarrier);
  EXPECT_FALSE(b.dynamic);
  EXPECT_DOUBLE_EQ(b.s + 0.5 * b.length, 300.0);  // its far side at the road's end
  EXPECT_DOUBLE_EQ(b.l, 3.5);
  EXPECT_DOUBLE_EQ(b.width, 3.5);
  EXPECT_DOUBLE_EQ(b.s_at(5.0), b.s);  // it stands

  GoalSpec with_area = time_only();
  GoalArea area;
  area.polygon = {{200.0, 0.0}, {210.0, 0.0}, {210.0, 3.5}, {200.0, 3.5}};
  with_area.areas.push_back(area);
  EXPECT_TRUE(map_end_barriers(r.spec, r.line, with_area).empty());  // the solution ends in it
  EXPECT_TRUE(map_end_barriers(r.spec, r.line, std::nullopt).empty());
}

}  // namespace
}  // namespace apfplan
