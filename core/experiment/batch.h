#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/eval/metrics.h"
#include "core/field/sampling_grid.h"
#include "core/path/guide_line.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan {

/// One closed-loop run: a scenario with its resolved parameters, a guide line and a sampling
/// mode.
struct RunJob {
  const Scenario* scenario = nullptr;
  Guide guide = Guide::kApf;
  SamplingMode sampling = SamplingMode::kAdaptive;
  bool keep_inputs = false;  ///< keep the planner's input of every step (for timed replays)
};

struct RunOutcome {
  RunJob job;
  RunMetrics metrics;
  double wall_s = 0.0;                ///< wall time of the simulation [s]
  Status written;                     ///< writing its files (ok when nothing was to be written)
  bool completed = false;             ///< false for a job run_jobs did not start (interrupted)
  std::vector<PlanningInput> inputs;  ///< every step's planning input, when job.keep_inputs
};

/// Runs one job on the calling thread and, when out_dir is not empty, writes its files (as
/// run_jobs does). `records` (optional) receives the simulator's records, for checks that need
/// more than the metrics.
RunOutcome run_one(const RunJob& job, const std::filesystem::path& out_dir,
                   SimulationResult* records = nullptr);

/// Runs the jobs on `threads` worker threads (each job alone on one thread, so the results do
/// not depend on the thread count) and, when out_dir is not empty, writes each run's ego.csv,
/// obstacles.csv and summary.json into out_dir/<scenario>/<guide folder>/. Outcomes are in
/// job order. `progress` (optional) is called from the workers, serialised, after each job.
/// After a SIGINT or SIGTERM (core/common/interrupt.h) the workers start no further job: the
/// jobs in flight finish and are written, the others come back with completed = false.
std::vector<RunOutcome> run_jobs(
    const std::vector<RunJob>& jobs, int threads, const std::filesystem::path& out_dir,
    const std::function<void(const RunOutcome&, int done)>& progress = {});

/// Calls body(i) for every i in [0, count) on `threads` worker threads (the calling thread is
/// one of them), each index once, and returns when all are done. body must not throw.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

/// The number of hardware threads (at least 1).
int default_jobs();

}  // namespace apfplan
