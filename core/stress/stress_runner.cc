#include "core/stress/stress_runner.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/eval/metrics.h"
#include "core/experiment/batch.h"
#include "core/experiment/tables.h"
#include "core/stress/finite_check.h"
#include "core/stress/random_scenario.h"

namespace apfplan::stress {

namespace {

// The crash of a run that returned: records that are not one per step (and obstacle).
std::string malformed_records(const Scenario& scenario, const SimulationResult& result) {
  const double dt = scenario.params.simulation.dt;
  const auto steps =
      static_cast<std::size_t>(std::lround(scenario.params.simulation.duration / dt));
  const std::size_t expected_ego = steps + 1;
  const std::size_t expected_obstacles = expected_ego * scenario.obstacles.size();
  if (result.ego.size() != expected_ego) {
    return "the run returned " + std::to_string(result.ego.size()) + " ego records, expected " +
           std::to_string(expected_ego);
  }
  if (result.obstacles.size() != expected_obstacles) {
    return "the run returned " + std::to_string(result.obstacles.size()) +
           " obstacle records, expected " + std::to_string(expected_obstacles);
  }
  return {};
}

RunCheck check_run(const Scenario& scenario, Guide guide) {
  RunCheck check;
  check.guide = guide;
  try {
    SimulationResult records;
    const RunOutcome outcome = run_one({&scenario, guide, SamplingMode::kAdaptive}, {}, &records);
    check.crash = malformed_records(scenario, records);
    if (!check.crash.empty()) return check;
    const RunMetrics& m = outcome.metrics;
    check.collision_steps = m.collision_steps;
    check.status_ok = m.status_ok;
    check.status_fallback = m.status_fallback;
    check.status_stop = m.status_stop;
    check.status_emergency = m.status_emergency;
    check.progress_m = m.progress;
    check.collision_events = m.safety.collision_events;
    check.at_fault_collisions = m.safety.at_fault_collisions;
    check.at_fault_static_collisions = m.safety.at_fault_static_collisions;
    for (const CollisionEvent& c : m.safety.collisions) {
      if (!c.at_fault) continue;
      check.at_fault += (check.at_fault.empty() ? "" : ", ") + c.obstacle + " " +
                        std::string(to_string(c.contact)) + " " + fixed(c.t_start, 1) + " s";
    }
    auto bad = find_non_finite(records);
    if (!bad) bad = find_non_finite(metrics_to_json(m));
    if (bad) check.non_finite = *bad;
  } catch (const std::exception& e) {
    check.crash = std::string("exception: ") + e.what();
  } catch (...) {
    check.crash = "exception of unknown type";
  }
  return check;
}

void describe_scenario(const Scenario& scenario, ScenarioCheck& out) {
  out.curved = std::any_of(
      scenario.road.segments.begin(), scenario.road.segments.end(),
      [](const RoadSegmentSpec& seg) { return seg.curvature != 0.0 || seg.curvature_end != 0.0; });
  out.blocked = is_blocked(scenario);
  out.lanes = 1 + scenario.road.lanes_left + scenario.road.lanes_right;
  for (const ObstacleSpec& obs : scenario.obstacles) {
    ++out.kinds[static_cast<std::size_t>(obs.kind)];
    ++out.motions[static_cast<std::size_t>(obs.motion)];
  }
}

ScenarioCheck check_scenario(const StressOptions& options, int index) {
  ScenarioCheck out;
  out.name = scenario_name(options.seed, index);
  try {
    auto generated = generate_scenario(options.seed, index, options.duration_s);
    if (!generated) {
      out.generator_error = generated.error().message;
      return out;
    }
    out.attempt = generated->attempt;
    out.inevitable = generated->inevitable;
    const Scenario& scenario = generated->scenario;
    describe_scenario(scenario, out);
    bool failed = false;
    for (const Guide guide : kAllGuides) {
      out.runs.push_back(check_run(scenario, guide));
      for (const FailureKind kind : kAllFailureKinds)
        failed = failed || has_failure(out.runs.back(), kind);
    }
    if (failed) out.document = std::move(generated->document);
  } catch (const std::exception& e) {
    out.generator_error = out.name + ": exception while generating: " + e.what();
  } catch (...) {
    out.generator_error = out.name + ": exception of unknown type while generating";
  }
  return out;
}

}  // namespace

std::string_view to_string(FailureKind kind) {
  switch (kind) {
    case FailureKind::kCrash:
      return "crash";
    case FailureKind::kNonFinite:
      return "non_finite";
    case FailureKind::kCollision:
      return "collision";
    case FailureKind::kAtFault:
      return "at_fault";
  }
  return "unknown";
}

bool has_failure(const RunCheck& run, FailureKind kind) {
  switch (kind) {
    case FailureKind::kCrash:
      return !run.crash.empty();
    case FailureKind::kNonFinite:
      return run.crash.empty() && !run.non_finite.empty();
    case FailureKind::kCollision:
      return run.crash.empty() && run.collision_steps > 0;
    case FailureKind::kAtFault:
      return run.crash.empty() && run.at_fault_collisions > 0;
  }
  return false;
}

StressResult run_stress(const StressOptions& options,
                        const std::function<void(int done)>& progress) {
  StressResult result;
  result.options = options;
  result.scenarios.resize(static_cast<std::size_t>(std::max(options.count, 0)));
  std::mutex progress_mutex;
  int done = 0;
  parallel_for(result.scenarios.size(), options.jobs, [&](std::size_t i) {
    result.scenarios[i] = check_scenario(options, static_cast<int>(i));
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(++done);
    }
  });
  return result;
}

}  // namespace apfplan::stress
