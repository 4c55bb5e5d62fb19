// Eq. 4 and the safe band built on it (core/field/safety_margin.h), against the paper's
// numbers: the one place these closed forms are checked.
#include "core/field/safety_margin.h"

#include <gtest/gtest.h>

namespace apfplan {
namespace {

TEST(Eq4Margin, IsThePapersFormulaInKilometresPerHour) {
  EXPECT_NEAR(eq4_margin(40.0 / 3.6), 0.94, 1e-12);
  EXPECT_NEAR(eq4_margin(35.0 / 3.6), 0.915, 1e-12);  // PAPER.md: "0.915 m there"
  EXPECT_NEAR(eq4_margin(14.0), 0.94 + (50.4 - 40.0) / 200.0, 1e-12);
  EXPECT_NEAR(eq4_margin(-3.0), eq4_margin(0.0), 1e-12);  // no speed below 0
}

TEST(Eq4Margin, Eq4SpeedIsItsInverseAndZeroBelowTheStandingMargin) {
  for (const double v : {0.5, 9.0, 13.9, 30.0})
    EXPECT_NEAR(eq4_speed(eq4_margin(v)), v, 1e-12) << v;
  EXPECT_EQ(eq4_speed(eq4_margin(0.0) - 0.1), 0.0);
}

TEST(SafeBand, IsEq4BelowAndGapMaxAboveUntilItWouldBeNarrowerThanItsWidth) {
  const SafeBand slow = safe_band(10.0, 1.5, 0.3);
  EXPECT_DOUBLE_EQ(slow.lo, eq4_margin(10.0));
  EXPECT_DOUBLE_EQ(slow.hi, 1.5);
  const SafeBand fast = safe_band(60.0, 1.5, 0.3);  // e = 1.72 m > gap_max
  EXPECT_DOUBLE_EQ(fast.hi, fast.lo + 0.3);
}

}  // namespace
}  // namespace apfplan
