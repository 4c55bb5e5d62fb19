#pragma once

// Helpers for the integration tests: run a shipped scenario (tests/common) closed-loop.
#include <gtest/gtest.h>

#include <string>

#include "core/eval/metrics.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"
#include "tests/common/shipped_scenario.h"

namespace apfplan::testing {

inline SimulationResult simulate(const Scenario& s, Guide guide,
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
