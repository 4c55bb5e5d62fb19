#pragma once

// Shared by the planner tests: a shipped scenario by name.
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
