#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/box.h"
#include "core/geometry/polynomial.h"

namespace apfplan {
namespace {

TEST(QuinticPolynomial, MeetsBothEndStatesExactly) {
  const QuinticPolynomial p(0.4, -0.1, 0.02, 3.5, 0.0, 0.0, 12.0);
  EXPECT_NEAR(p.eval(0.0, 0), 0.4, 1e-12);
  EXPECT_NEAR(p.eval(0.0, 1), -0.1, 1e-12);
  EXPECT_NEAR(p.eval(0.0, 2), 0.02, 1e-12);
  EXPECT_NEAR(p.eval(12.0, 0), 3.5, 1e-12);
  EXPECT_NEAR(p.eval(12.0, 1), 0.0, 1e-12);
  EXPECT_NEAR(p.eval(12.0, 2), 0.0, 1e-12);
}

TEST(QuinticPolynomial, DerivativesMatchFiniteDifferences) {
  const QuinticPolynomial p(1.0, 0.3, -0.2, -2.0, 0.1, 0.05, 7.0);
  const double h = 1e-5;
  for (double t = 0.5; t < 7.0; t += 1.1) {
    for (int order = 1; order <= 3; ++order) {
      const double fd = (p.eval(t + h, order - 1) - p.eval(t - h, order - 1)) / (2 * h);
      EXPECT_NEAR(p.eval(t, order), fd, 1e-6);
    }
  }
}

TEST(OrientedBox, DistanceOfAxisAlignedBoxesIsTheGap) {
  const OrientedBox a{0, 0, 0, 4, 2};
  const OrientedBox b{10, 0, 0, 4, 2};  // 6 m between the facing sides
  EXPECT_NEAR(box_distance(a, b), 6.0, 1e-12);
  const OrientedBox c{0, 3.5, 0, 4, 2};  // 1.5 m lateral gap
  EXPECT_NEAR(box_distance(a, c), 1.5, 1e-12);
  const OrientedBox d{5, 4, 0, 4, 2};  // corner to corner: (1, 2)
  EXPECT_NEAR(box_distance(a, d), std::sqrt(5.0), 1e-12);
}

TEST(OrientedBox, RotatedBoxesIntersectOrNot) {
  const OrientedBox a{0, 0, 0, 4, 2};
  OrientedBox b{3.2, 0, 0.7, 4, 2};
  EXPECT_TRUE(boxes_intersect(a, b));
  EXPECT_EQ(box_distance(a, b), 0.0);
  // A box rotated 45 degrees whose corner points at a's side, 0.5 m away.
  const double half_diag = std::sqrt(2.0);  // of a 2 x 2 square
  b = OrientedBox{0, 1.0 + 0.5 + half_diag, std::atan(1.0), 2, 2};
  EXPECT_FALSE(boxes_intersect(a, b));
  EXPECT_NEAR(box_distance(a, b), 0.5, 1e-12);
}

TEST(OrientedBox, SymmetricInItsArguments) {
  const OrientedBox a{1, 2, 0.3, 4.8, 1.9};
  const OrientedBox b{7, -1, -1.1, 0.6, 0.6};
  EXPECT_DOUBLE_EQ(box_distance(a, b), box_distance(b, a));
  EXPECT_EQ(boxes_intersect(a, b), boxes_intersect(b, a));
}

}  // namespace
}  // namespace apfplan
