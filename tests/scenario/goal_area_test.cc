// GoalArea::contains against shapes whose answer is known: CommonRoad writes a polygon closed by
// repeating its first point (DEU_LocationALower-11_10_T-1's goal is such a box), and a repeated
// point must not count as an edge that every point lies on.
#include <gtest/gtest.h>

#include <random>

#include "core/scenario/scenario.h"

namespace apfplan {
namespace {

// The goal box of DEU_LocationALower-11_10_T-1, as the file gives it (five points, closed).
GoalArea closed_box() {
  GoalArea a;
  a.name = "polygon";
  a.polygon = {{214.71, -20.88}, {221.46, -20.88}, {221.46, -24.86}, {214.71, -24.86}, {214.71, -20.88}};
  return a;
}

TEST(GoalArea, AClosedPolygonHoldsOnlyWhatIsInsideIt) {
  const GoalArea box = closed_box();
  EXPECT_FALSE(box.contains(71.395, -22.5));  // the file's initial position, 143 m before it
  EXPECT_FALSE(box.contains(204.23, -22.87));
  EXPECT_TRUE(box.contains(218.0, -22.5));
  EXPECT_TRUE(box.contains(214.71, -22.0));  // on an edge
  EXPECT_TRUE(box.contains(214.71, -20.88));  // the repeated corner itself
}

TEST(GoalArea, TheRepeatedPointChangesNoAnswer) {
  GoalArea open = closed_box();
  open.polygon.pop_back();
  const GoalArea closed = closed_box();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(210.0, 226.0), y(-28.0, -18.0);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const double px = x(rng), py = y(rng);
    const bool expected = px >= 214.71 && px <= 221.46 && py >= -24.86 && py <= -20.88;
    EXPECT_EQ(closed.contains(px, py), expected) << px << ", " << py;
    EXPECT_EQ(open.contains(px, py), expected) << px << ", " << py;
    inside += expected;
  }
  EXPECT_GT(inside, 200);  // both answers were drawn
  EXPECT_LT(inside, 1800);
}

}  // namespace
}  // namespace apfplan
