#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/experiment/batch.h"
#include "core/field/sampling_grid.h"
#include "core/path/guide_line.h"
#include "core/scenario/scenario.h"

namespace apfplan::cli {

/// Loads a scenario and applies --set KEY=VALUE overrides on top of its own parameters, then
/// re-checks the cross-parameter rules. Errors are one line naming the file or the override.
/// A path ending in .xml is CommonRoad input: imported in memory (core/commonroad/importer.h)
/// with its planning problem `planning_problem` (empty: the first); its warnings go to
/// stderr, and json_text (optional) receives the imported document (else the file's text).
Result<Scenario> load_with_overrides(const std::string& path,
                                     const std::vector<std::string>& overrides,
                                     const std::string& planning_problem = "",
                                     std::string* json_text = nullptr);

/// "traditional,dp" -> kinds; "all" or empty -> all four. Error names the bad entry.
Result<std::vector<Guide>> parse_guides(const std::string& text);

/// "adaptive,uniform" -> modes; "both" -> both. Error names the bad entry.
Result<std::vector<SamplingMode>> parse_sampling(const std::string& text);

/// A non-negative number from an option value, or an error naming the option.
Result<double> parse_number(const std::string& option, const std::string& text);

/// The --jobs value of `command` (default_jobs() when absent): a positive integer up to 4096,
/// else one line on stderr ("apfplan COMMAND: --jobs: expected a positive integer, got 'X'")
/// and nullopt.
std::optional<int> jobs_option(const std::optional<std::string>& value, const std::string& command);

/// A duration for progress lines: "M:SS", "H:MM:SS" from an hour on, "?" when negative or
/// not finite [s].
std::string duration_text(double seconds);

/// After run_jobs: when SIGINT or SIGTERM stopped it, prints one line on stderr ("apfplan
/// COMMAND: interrupted by SIGINT after K of N runs; ...") and returns the exit code 128 +
/// signal, so the caller writes nothing more; 0 when the batch ran to the end.
int report_interrupt(const std::string& command, const std::vector<RunOutcome>& outcomes);

/// A batch of closed-loop runs as `apfplan COMMAND` drives it, and how it ended.
struct Batch {
  std::vector<RunOutcome> outcomes;
  int exit_code = 0;  ///< 0, or 128 + signal when SIGINT or SIGTERM stopped it
};

/// Installs the SIGINT / SIGTERM handlers and runs `jobs` on `threads` threads into `out`
/// (run_jobs). While stderr is a terminal, `print_progress(outcome, done)` rewrites the
/// progress line after each finished run, and a newline ends the last one. When a signal
/// stopped the batch, report_interrupt's line (after a newline on a terminal) and its exit
/// code: the caller then writes nothing more.
Batch run_batch(const std::string& command, const std::vector<RunJob>& jobs, int threads,
                const std::filesystem::path& out,
                const std::function<void(const RunOutcome&, int done)>& print_progress);

}  // namespace apfplan::cli
