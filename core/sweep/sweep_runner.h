#pragma once

// Runs the runs of a plan on a thread pool and records them through one writer thread.
//
// Each worker takes the next run, copies its scenario, simulates it alone on its thread
// (execute_run) and hands the record to the writer, which commits it to the database in one
// transaction; the database is touched by the writer thread only. A run's metrics depend on
// nothing but the run, so the results do not depend on the number of threads, the order in
// which runs finish, sharding or resuming.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/sweep/run_record.h"
#include "core/sweep/sweep_db.h"
#include "core/sweep/sweep_spec.h"

namespace apfplan::sweep {

/// Counts of one invocation, for the progress line.
struct SweepProgress {
  std::size_t total = 0;    ///< runs asked for (after sharding)
  std::size_t skipped = 0;  ///< already in the database before this invocation
  std::size_t done = 0;     ///< skipped + committed now
  std::size_t ok = 0, collisions = 0, errors = 0;  ///< of the runs committed now
  double elapsed_s = 0.0;   ///< since the first run started
  /// Runs committed per second so far in this invocation (0 before the first).
  double runs_per_s() const {
    return elapsed_s > 0.0 ? static_cast<double>(done - skipped) / elapsed_s : 0.0;
  }
};

struct RunnerOptions {
  int jobs = 1;  ///< worker threads (>= 1)
  /// Called on the writer thread after each commit, in commit order.
  std::function<void(const RunRecord&, const SweepProgress&)> on_commit;
};

struct RunnerResult {
  SweepProgress progress;
  Status written;  ///< the first database error (the runner stops starting runs after it)
};

/// Runs plan.runs[i] for each i in `indices` whose id `db` does not hold yet, skipping the
/// others. Blocks until every started run is committed.
RunnerResult run_sweep_plan(const SweepPlan& plan, const std::vector<std::size_t>& indices,
                            SweepDb& db, const RunnerOptions& options);

}  // namespace apfplan::sweep
