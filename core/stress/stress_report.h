#pragma once

// What `apfplan stress` reports: a table per guide line (stress.md, stress.csv), the failing
// scenarios as replayable files under failures/<kind>/, and whether the stress test passed.

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/experiment/tables.h"
#include "core/stress/stress_runner.h"

namespace apfplan::stress {

/// The runs of one guide line, summed over the scenarios.
struct GuideTally {
  std::string guide;
  int runs = 0;
  int crashes = 0;         ///< runs that threw or returned malformed records
  int non_finite = 0;      ///< runs with a NaN or infinity in their records or summary
  int collision_runs = 0;  ///< runs with collision steps > 0
  long long collision_steps = 0;
  int at_fault_runs = 0;         ///< runs with an at-fault collision (safety_metrics.h)
  int at_fault_static_runs = 0;  ///< runs with an at-fault collision with a standing obstacle
  long long cycles_ok = 0, cycles_fallback = 0, cycles_stop = 0, cycles_emergency = 0;
  double progress_sum_m = 0.0;
};

/// One tally per guide line (kAllGuides order), then "all".
std::vector<GuideTally> tally(const StressResult& result);

/// Passed: no generator failure, no crash, no non-finite value (collisions are reported only).
bool passed(const StressResult& result);

/// The per-guide table; no timing, so it does not depend on the machine or --jobs.
Table stress_table(const StressResult& result);
/// One row per failing scenario and kind: the guides, what went wrong, the replay file.
Table failures_table(const StressResult& result);

/// failures/<kind>/<scenario>.json relative to the output folder.
std::filesystem::path failure_file(FailureKind kind, const std::string& scenario);

/// stress.md: what was run, the generator's statistics, the table, the failures.
std::string stress_markdown(const StressResult& result);

/// Replaces out/failures/ with the failing scenarios' files and writes stress.md and
/// stress.csv (each atomically).
Status write_stress_outputs(const StressResult& result, const std::filesystem::path& out);

}  // namespace apfplan::stress
