#pragma once

// A scenario of scenarios/ by name, for the tests of any stage that can load scenarios.
#include <gtest/gtest.h>

#include <string>

#include "core/scenario/scenario.h"

namespace apfplan::testing {

inline Scenario shipped(const std::string& name) {
  auto s = load_scenario(std::string(APFPLAN_SOURCE_DIR) + "/scenarios/" + name + ".json");
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return std::move(s).value();
}

}  // namespace apfplan::testing
