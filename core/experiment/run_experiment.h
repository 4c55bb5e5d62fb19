#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/experiment/batch.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// `apfplan run` as a plain function: every scenario x guide line x sampling mode closed loop.
struct RunExperimentSpec {
  std::vector<Scenario> scenarios;
  std::vector<std::string> scenario_texts;  ///< what each scenario folder's scenario.json holds
  std::vector<Guide> guides;
  std::vector<SamplingMode> sampling;
  int jobs = 1;
  bool solutions = false;  ///< solution.xml beside each run (every scenario from CommonRoad)
  std::filesystem::path out;
  std::vector<std::string> command;  ///< the command line, for the manifest
  /// Called after each finished run (serialised), with the number done and the total.
  std::function<void(const RunOutcome&, int done, std::size_t total)> progress;
};

struct ExperimentResult {
  std::vector<RunOutcome> outcomes;  ///< in job order: scenario, guide line, sampling mode
  /// What could not be written, one line each (the experiment goes on past them).
  std::vector<std::string> errors;
  /// A SIGINT or SIGTERM stopped the batch: the finished runs' folders are complete and
  /// nothing after the runs (tables, manifest) was written.
  bool interrupted = false;
};

/// Writes into spec.out: <scenario>/scenario.json, <scenario>/<guide folder>/ego.csv,
/// obstacles.csv, summary.json (and solution.xml when spec.solutions), tables/runs, clearance,
/// safety and collisions (.csv and .md) over all runs, and manifest.json. A scenario.json that
/// cannot be written stops it before any run (errors holds why, outcomes is empty).
ExperimentResult run_experiment(const RunExperimentSpec& spec);

}  // namespace apfplan
