#pragma once

// `apfplan evaluate`: a suite's generated scenarios (core/suite/suite_spec.h) x guide-line
// guides x sampling modes, closed loop through run_jobs (so the results do not depend on the
// job count), measured against the band of Eq. 4 pass by pass (core/eval/passes.h) and
// aggregated into the generalisation table (core/experiment/generalisation.h). Also the hooks for
// `apfplan reproduce`: the same tables under tables/, and the check the Reproduce test runs
// against committed ones without re-running the whole suite.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/experiment/batch.h"
#include "core/experiment/generalisation.h"
#include "core/suite/suite_spec.h"

namespace apfplan::suite {

/// Applies --set KEY=VALUE overrides to every scenario and re-checks the parameters; the
/// error is one line naming the override.
Status apply_overrides(std::vector<stress::GeneratedScenario>& scenarios,
                       const std::vector<std::string>& overrides);

struct EvaluateOptions {
  std::vector<Guide> guides{std::begin(kAllGuides), std::end(kAllGuides)};
  std::vector<SamplingMode> sampling{SamplingMode::kAdaptive};
  int jobs = 1;
  /// Not empty: each run's ego.csv, obstacles.csv and summary.json go to
  /// runs_dir/<scenario>/<guide folder>/, and each scenario document to
  /// runs_dir/<scenario>/scenario.json.
  std::filesystem::path runs_dir;
  /// Called from the workers, serialised, after each run.
  std::function<void(const RunOutcome&, int done, int total)> progress;
};

struct Evaluation {
  std::vector<RunOutcome> outcomes;        ///< scenario-major, then guide, then sampling
  std::string passes_csv;                  ///< generalisation_passes.csv
  std::vector<PassRow> rows;               ///< as read back from passes_csv
  std::vector<GroupAggregate> aggregates;  ///< aggregate_passes(rows)
  bool interrupted = false;  ///< SIGINT / SIGTERM: outcomes incomplete, nothing aggregated
  Status written;            ///< the first per-run file that could not be written
};

/// Runs the scenarios (the generated ones, with their documents for runs_dir) and aggregates.
Evaluation evaluate(const std::vector<stress::GeneratedScenario>& scenarios,
                    const EvaluateOptions& options);

/// How paper_vs_ours names a suite: "<name>, seed <seed>, <count> scenarios".
std::string suite_title(const sweep::SuiteSpec& suite);

/// The head of generalisation.md: the suite, what ran, and what the scenarios hold.
std::string evaluation_heading(const sweep::SuiteSpec& suite,
                               const std::vector<stress::GeneratedScenario>& scenarios,
                               const EvaluateOptions& options,
                               const std::vector<std::string>& overrides);

/// The output folder of `apfplan evaluate`: generalisation.md, generalisation.csv,
/// generalisation_passes.csv, manifest.json and figures/generalisation_gap_distribution.png,
/// figures/generalisation_gap_vs_lane_centre_gap.png. Every file whole or not at all.
Status write_evaluation(const std::filesystem::path& out, const sweep::SuiteSpec& suite,
                        const std::vector<stress::GeneratedScenario>& scenarios,
                        const EvaluateOptions& options, const std::vector<std::string>& overrides,
                        const Evaluation& evaluation, const std::vector<std::string>& command_line,
                        const std::string& start_time_utc);

/// The two figures of an evaluation: dir/<base>_gap_distribution.png and
/// dir/<base>_gap_vs_lane_centre_gap.png.
Status write_evaluation_figures(const std::filesystem::path& dir, const std::string& base,
                                const std::string& suite_name, const Evaluation& evaluation,
                                double gap_max_m);

/// For `apfplan reproduce`: evaluates the suite with the four guide lines and adaptive
/// sampling (with `overrides`) on `jobs` threads and writes tables_dir/<base>.md, <base>.csv
/// and <base>_passes.csv (e.g. base "generalisation_test"), and with a figures_dir its two
/// figures there. An error for a suite the generator cannot make, a bad override, an
/// interruption (interrupted() tells) or a file not written.
Result<Evaluation> write_suite_tables(const sweep::SuiteSpec& suite,
                                      const std::vector<std::string>& overrides,
                                      const std::filesystem::path& tables_dir,
                                      const std::string& base, int jobs,
                                      const std::filesystem::path& figures_dir = {});

/// What check_suite_tables found.
struct SuiteTablesCheck {
  int rows_rerun = 0;                   ///< committed pass rows compared with a fresh run
  int cells_compared = 0;               ///< aggregate cells recomputed from the committed passes
  std::vector<std::string> mismatches;  ///< one line each; empty when everything agrees
};

/// The Reproduce test's check of committed suite tables without running the whole suite:
/// re-runs the first `first_k` scenarios with the guides of the committed passes file and
/// compares their rows with the committed ones, cell by cell; and recomputes the aggregate from
/// the committed passes file and compares it with the committed <base>.csv. An error when the
/// files cannot be read or parsed.
Result<SuiteTablesCheck> check_suite_tables(const sweep::SuiteSpec& suite,
                                            const std::vector<std::string>& overrides,
                                            const std::filesystem::path& tables_dir,
                                            const std::string& base, int first_k, int jobs);

}  // namespace apfplan::suite
