#pragma once

// `apfplan stress`: N generated scenarios (random_scenario.h) x the four guide lines, each
// closed-loop with adaptive sampling through run_one, on a thread pool. Every run is checked
// for crashes (an exception, or malformed records) and for NaN / infinity in its records and
// summary (finite_check.h); collisions and planner status counts are tallied.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/path/guide_line.h"
#include "core/scenario/scenario.h"

namespace apfplan::stress {

struct StressOptions {
  int count = 100;           ///< scenarios
  std::uint64_t seed = 1;    ///< of the scenario set
  int jobs = 1;              ///< worker threads (the results do not depend on it)
  double duration_s = 20.0;  ///< simulated time per run [s]
};

/// One closed-loop run of one generated scenario with one guide line.
struct RunCheck {
  Guide guide = Guide::kApf;
  std::string crash;       ///< non-empty: what went wrong (an exception, malformed records)
  std::string non_finite;  ///< non-empty: where the first NaN or infinity is
  int collision_steps = 0;
  int status_ok = 0, status_fallback = 0, status_stop = 0, status_emergency = 0;  ///< planning cycles
  double progress_m = 0.0;
  int collision_events = 0;            ///< safety_metrics.h
  int at_fault_collisions = 0;         ///< at-fault collision events
  int at_fault_static_collisions = 0;  ///< ... of which with a standing obstacle
  std::string at_fault;                ///< the at-fault events: "obs_2 front 3.4 s, ..."
};

/// What can go wrong in a run. A crashed run has no records to check, so it counts as a crash
/// only; a run can be both non-finite and in a collision; an at-fault collision
/// (safety_metrics.h) is also a collision.
enum class FailureKind { kCrash, kNonFinite, kCollision, kAtFault };
inline constexpr FailureKind kAllFailureKinds[] = {FailureKind::kCrash, FailureKind::kNonFinite,
                                                   FailureKind::kCollision, FailureKind::kAtFault};
/// "crash", "non_finite", "collision", "at_fault": the failure folders' names.
std::string_view to_string(FailureKind kind);
bool has_failure(const RunCheck& run, FailureKind kind);

/// One generated scenario and its runs.
struct ScenarioCheck {
  std::string name;
  int attempt = 0;              ///< the accepted attempt = attempts redrawn before it
  int inevitable = 0;           ///< of those, refused by the brake test (core/stress/brake_test.h)
  std::string generator_error;  ///< non-empty: no attempt was accepted (and no runs)
  std::string document;         ///< the scenario file; kept only when a run failed
  bool curved = false, blocked = false;
  int lanes = 0;
  std::array<int, 5> kinds{};    ///< obstacles per ObstacleKind
  std::array<int, 4> motions{};  ///< obstacles per MotionKind
  std::vector<RunCheck> runs;    ///< one per guide line, in kAllGuides order
};

struct StressResult {
  StressOptions options;
  std::vector<ScenarioCheck> scenarios;  ///< in index order
};

/// Generates and runs the scenarios; progress (optional) is called from the workers,
/// serialised, after each scenario with the number done. Never throws for a run's sake.
StressResult run_stress(const StressOptions& options,
                        const std::function<void(int done)>& progress = {});

}  // namespace apfplan::stress
