#pragma once

// Helpers for the integration tests: load a shipped scenario, run it closed-loop.
#include <gtest/gtest.h>

#include <string>

#include "core/eval/metrics.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan::testing {

inline Scenario shipped(const std::string& name) {
  auto s = load_scenario(std::string(APFPLAN_SOURCE_DIR) + "/scenarios/" + name + ".json");
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return std::move(s).value();
}

inline SimulationResult simulate(const Scenario& s, GuideKind guide,
                                 SamplingMode sampling = SamplingMode::kAdaptive) {
  PlannerConfig config;
  config.guide = guide;
  config.sampling = sampling;
  return Simulator(s, s.params, config).run();
}

inline const ClearanceMetrics& clearance_of(const RunMetrics& m, const std::string& id) {
  for (const auto& c : m.obstacles) {
    if (c.id == id) return c;
  }
  ADD_FAILURE() << "no obstacle " << id;
  static const ClearanceMetrics none;
  return none;
}

}  // namespace apfplan::testing
