// The fallback paths of a cycle (core/path/path_fallbacks.h).
#include "core/path/path_fallbacks.h"

#include <gtest/gtest.h>

namespace apfplan {
namespace {

LateralPath last_path() {  // l = 0.1 s on [0, 20] m, stations every 2 m
  LateralPath p;
  for (int i = 0; i <= 10; ++i) {
    p.s.push_back(2.0 * i);
    p.l.push_back(0.2 * i);
    p.dl.push_back(0.1);
    p.ddl.push_back(0.0);
  }
  return p;
}

TEST(PathFallbacks, HoldLaneKeepsTheLateralOffset) {
  const LateralPath p = hold_lane(5.0, 1.2, 3.0);
  ASSERT_EQ(p.s.size(), 2u);
  EXPECT_EQ(p.s.front(), 5.0);
  EXPECT_EQ(p.s.back(), 8.0);
  EXPECT_EQ(p.eval(6.0), 1.2);
  EXPECT_EQ(p.eval(6.0, 1), 0.0);
}

TEST(PathFallbacks, RestOfStartsAtTheStartAndFollowsTheLastPathBeyondIt) {
  const LateralPath rest = rest_of(last_path(), 5.0, 0.52, 0.1, 0.0, 0.1);
  ASSERT_FALSE(rest.empty());
  EXPECT_EQ(rest.s.front(), 5.0);
  EXPECT_EQ(rest.l.front(), 0.52);  // the start itself, then the last path's stations
  EXPECT_EQ(rest.s[1], 6.0);
  EXPECT_NEAR(rest.l[1], 0.6, 1e-12);
  EXPECT_EQ(rest.s.back(), 20.0);
}

TEST(PathFallbacks, RestOfIsEmptyOffThePathOrPastItsEnd) {
  EXPECT_TRUE(rest_of(last_path(), 5.0, 0.8, 0.0, 0.0, 0.1).empty());   // 0.3 m beside it
  EXPECT_TRUE(rest_of(last_path(), 20.0, 2.0, 0.0, 0.0, 0.1).empty());  // at its end
  EXPECT_TRUE(rest_of(last_path(), -1.0, 0.0, 0.0, 0.0, 0.1).empty());  // before it
  EXPECT_TRUE(rest_of(LateralPath{}, 5.0, 0.5, 0.0, 0.0, 0.1).empty());
}

TEST(PathFallbacks, ExtendPathContinuesStraightAtTheLastOffset) {
  const LateralPath p = extend_path(last_path(), 30.0, 2.5);
  EXPECT_EQ(p.s.size(), 11u + 4u);  // 22.5, 25, 27.5, 30
  EXPECT_NEAR(p.s.back(), 30.0, 1e-9);
  EXPECT_EQ(p.l.back(), 2.0);
  EXPECT_EQ(p.dl.back(), 0.0);
  EXPECT_TRUE(extend_path(LateralPath{}, 30.0, 2.5).empty());
}

}  // namespace
}  // namespace apfplan
