#include "core/experiment/run_experiment.h"

#include <nlohmann/json.hpp>
#include <utility>

#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/commonroad/solution.h"
#include "core/experiment/manifest.h"
#include "core/experiment/run_files.h"
#include "core/experiment/tables.h"

namespace apfplan {
namespace {

std::vector<RunJob> run_list(const RunExperimentSpec& spec) {
  std::vector<RunJob> list;
  for (const Scenario& s : spec.scenarios) {
    for (const Guide v : spec.guides) {
      for (const SamplingMode m : spec.sampling) list.push_back({&s, v, m});
    }
  }
  return list;
}

// The runs' files that failed, and each run's CommonRoad solution when asked for.
void check_runs(const RunExperimentSpec& spec, ExperimentResult& result) {
  for (const RunOutcome& o : result.outcomes) {
    if (!o.written) result.errors.push_back(o.written.error().message);
    if (spec.solutions && o.written) {
      const auto dir = spec.out / o.job.scenario->name /
                       guide_folder(to_string(o.job.guide), to_string(o.job.sampling));
      const auto steps = static_cast<std::size_t>(o.metrics.solution.steps);
      if (Status st = write_solution(dir, *o.job.scenario, steps); !st) {
        result.errors.push_back(st.error().message);
      }
    }
  }
}

void write_tables(const RunExperimentSpec& spec, ExperimentResult& result) {
  std::vector<RunMetrics> metrics;
  for (const RunOutcome& o : result.outcomes) metrics.push_back(o.metrics);
  const Params& p0 = spec.scenarios.front().params;
  for (const auto& [name, table] :
       {std::pair{std::string("runs"), runs_table(metrics)},
        std::pair{std::string("clearance"),
                  clearance_table(metrics, p0.safety.gap_min, p0.safety.gap_max)},
        std::pair{std::string("safety"), safety_table(metrics)},
        std::pair{std::string("collisions"), collisions_table(metrics)}}) {
    if (Status st = write_table(spec.out / "tables", name, table); !st) {
      result.errors.push_back(st.error().message);
    }
  }
}

}  // namespace

ExperimentResult run_experiment(const RunExperimentSpec& spec) {
  ExperimentResult result;
  const std::string start = utc_now_iso8601();
  // Each scenario file is copied next to its runs, so figures and re-runs need nothing else.
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i) {
    Status st = write_file_atomic(spec.out / spec.scenarios[i].name / "scenario.json",
                                  spec.scenario_texts[i]);
    if (!st) {
      result.errors.push_back(st.error().message);
      return result;
    }
  }
  const std::vector<RunJob> list = run_list(spec);
  result.outcomes = run_jobs(list, spec.jobs, spec.out, [&](const RunOutcome& o, int done) {
    if (spec.progress) spec.progress(o, done, list.size());
  });
  if (interrupt_signal() != 0) {
    result.interrupted = true;
    return result;
  }
  check_runs(spec, result);
  write_tables(spec, result);
  std::vector<const Scenario*> scenarios;
  for (const Scenario& s : spec.scenarios) scenarios.push_back(&s);
  const auto manifest = make_manifest(scenarios, result.outcomes, spec.command, start, spec.jobs);
  if (Status st = write_file_atomic(spec.out / "manifest.json", manifest.dump(2) + "\n"); !st) {
    result.errors.push_back(st.error().message);
  }
  return result;
}

}  // namespace apfplan
