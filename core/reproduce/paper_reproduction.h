#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/experiment/batch.h"
#include "core/scenario/scenario.h"
#include "core/suite/suite_spec.h"

namespace apfplan {

/// The paper's two scenarios, and the obstacle whose approach picks the cycle drawn in the
/// figures (the first at which it is 20 m ahead of the ego).
struct PaperScenario {
  const char* file;
  const char* key_obstacle;
};
inline constexpr PaperScenario kPaperScenarios[] = {{"paper_static.json", "obs_1"},
                                                    {"paper_dynamic.json", "obs_3"}};

/// `apfplan reproduce` as a plain function (its --help says what it runs and writes).
struct ReproductionSpec {
  std::vector<Scenario> scenarios;        ///< kPaperScenarios, in that order
  std::optional<sweep::SuiteSpec> suite;  ///< the held-out test suite (none: skipped)
  std::vector<std::string> overrides;     ///< --set, for the suite's scenarios
  int jobs = 1;                           ///< closed-loop runs in parallel
  int timing_repeats = 0;                 ///< timed replays per configuration (0: no timing)
  std::filesystem::path out;
  std::vector<std::string> command;  ///< the command line, for the manifest
  /// A line saying which stage starts (the timing, the density experiment, the suite).
  std::function<void(const std::string& line)> stage;
  /// Called after each closed-loop run (serialised), with the number done and the total.
  std::function<void(const RunOutcome&, int done, std::size_t total)> progress;
};

struct ReproductionResult {
  /// What could not be written, one line each. With `stopped` the reproduction ended there
  /// (a scenario copy or the suite's evaluation failed); else it went on past them.
  std::vector<std::string> errors;
  bool stopped = false;
  /// A SIGINT or SIGTERM: its number (0: none), the closed loop's outcomes so far, and, when it
  /// came after the runs, the one line that says what was left unwritten.
  int interrupt_signal = 0;
  std::vector<RunOutcome> outcomes;
  std::string interrupt_message;
  std::string paper_vs_ours_markdown;  ///< the verdict table, as tables/paper_vs_ours.md
  std::size_t figures = 0;             ///< figures written
};

/// Runs the reproduction into spec.out: the 16 closed-loop runs, one planning cycle per
/// scenario and guide line for the figures, the timing replays and the density experiment on
/// this thread alone, the test suite, the paper's tables and verdicts, the manifest, figures.
ReproductionResult reproduce_paper(const ReproductionSpec& spec);

}  // namespace apfplan
