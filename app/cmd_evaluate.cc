#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <variant>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/common/interrupt.h"
#include "core/experiment/manifest.h"
#include "core/suite/evaluate.h"

namespace apfplan::cli {

const char* const kEvaluateHelp =
    "usage: apfplan evaluate SUITE.json --out DIR [--jobs N] [--guides LIST]\n"
    "                        [--sampling LIST] [--set KEY=VALUE]... [--keep-runs]\n\n"
    "Generates the scenarios of an apfplan.suite/1 file (generator, seed, count, duration;\n"
    "each scenario the same bytes on every machine), runs each closed-loop with each guide\n"
    "and sampling mode, measures every obstacle pass against the safe band of Eq. 4 (e(v) =\n"
    "0.94 + (3.6 v - 40)/200 m to safety.gap_max) and writes:\n"
    "  DIR/generalisation.md         the definitions, then per guide and per guide x\n"
    "      obstacle group: counted passes (the road has room for the band), the shares of\n"
    "      their passing steps in band / below / above, windows >= 80 % in band, least gaps,\n"
    "      steps below e - 0.05 m, runs with a collision, yaw-rate RMS, progress, and the slope\n"
    "      of a pass's mean gap against its lane-centre gap\n"
    "  DIR/generalisation.csv        the same table\n"
    "  DIR/generalisation_passes.csv one row per scenario x guide x obstacle with every\n"
    "      number the table is computed from (the table is a function of this file alone)\n"
    "  DIR/figures/generalisation_gap_distribution.png, generalisation_gap_vs_lane_centre_gap.png\n"
    "  DIR/manifest.json             version, git revision, build, CPU, command line, the suite\n"
    "      (path, sha256), each scenario's name, sha256 and parameters, each run's wall time\n"
    "  DIR/runs/<scenario>/          with --keep-runs: scenario.json (replayable with apfplan\n"
    "      run) and <guide>/ego.csv, obstacles.csv, summary.json of each run\n"
    "Every file is written to a temporary name and renamed. Results do not depend on --jobs\n"
    "(only the manifest's wall times do).\n\n"
    "  --guides LIST     comma-separated: traditional,dp,rrt,apf (default: all four;\n"
    "                    --variants, its older name, is read the same)\n"
    "  --sampling LIST   adaptive (default), uniform, or adaptive,uniform (= both)\n"
    "  --set KEY=VALUE   override a registered parameter for every scenario (repeatable)\n"
    "  --jobs N          parallel runs (default: the number of hardware threads)\n"
    "  --keep-runs       also write each run's files under DIR/runs/\n"
    "  --out DIR         output folder\n\n"
    "SIGINT or SIGTERM: the runs in flight finish (and, with --keep-runs, are written), no\n"
    "further run starts, no table, figure or manifest is written; exit 128 + signal (130,\n"
    "143) with a one-line message. A second signal ends the process at once.\n\n"
    "Exit codes: 0 written, 1 a file could not be written or the generator failed, 2 bad\n"
    "arguments or a bad suite file, 130 / 143 interrupted.\n";

namespace {

// The guide lines, sampling modes and jobs of the arguments, or nullopt after one line on
// stderr.
std::optional<suite::EvaluateOptions> parse_evaluate_options(const Args& args) {
  suite::EvaluateOptions options;
  auto guides = parse_guides(args.value("guides").value_or("all"));
  auto sampling = parse_sampling(args.value("sampling").value_or("adaptive"));
  if (!guides || !sampling) {
    std::cerr << "apfplan evaluate: " << (!guides ? guides.error() : sampling.error()).message
              << "\n";
    return std::nullopt;
  }
  options.guides = *guides;
  options.sampling = *sampling;
  const std::optional<int> jobs = jobs_option(args.value("jobs"), "evaluate");
  if (!jobs) return std::nullopt;
  options.jobs = *jobs;
  return options;
}

using Generated = std::vector<stress::GeneratedScenario>;

// The suite's generated scenarios with the --set overrides; the exit code when they fail.
std::variant<Generated, int> suite_scenarios(const sweep::SuiteSpec& spec, int jobs,
                                             const std::vector<std::string>& overrides) {
  auto scenarios = sweep::generate_suite(spec, jobs);
  if (!scenarios) {
    std::cerr << "apfplan evaluate: " << scenarios.error().message << "\n";
    return kExitFailure;
  }
  if (Status st = suite::apply_overrides(*scenarios, overrides); !st) {
    std::cerr << "apfplan evaluate: " << st.error().message << "\n";
    return kExitUsage;
  }
  return std::move(scenarios).value();
}

// The progress line on a terminal, rewritten after each run.
void print_evaluate_progress(const RunOutcome& o, int done, int total) {
  std::fprintf(stderr, "\r%d/%d runs done (last: %s %s %s)   ", done, total,
               o.job.scenario->name.c_str(), std::string(to_string(o.job.guide)).c_str(),
               std::string(to_string(o.job.sampling)).c_str());
  if (done == total) std::fprintf(stderr, "\n");
}

// The per-guide rows of the generalisation table on stdout, the count and wall time on stderr.
void print_evaluate_summary(const suite::Evaluation& e, const std::filesystem::path& out,
                   std::size_t scenarios, const suite::EvaluateOptions& options, double wall_s) {
  Table guides_only = generalisation_table(e.aggregates);
  guides_only.rows.erase(std::remove_if(guides_only.rows.begin(), guides_only.rows.end(),
                                        [](const auto& row) { return row[1] != "all"; }),
                         guides_only.rows.end());
  std::cout << guides_only.markdown() << "\nwritten to " << out.string() << "\n";
  std::fprintf(stderr,
               "%zu scenarios x %zu guide(s) x %zu sampling mode(s) in %.1f s with %d jobs\n",
               scenarios, options.guides.size(), options.sampling.size(), wall_s, options.jobs);
}

}  // namespace

int run_evaluate(const std::vector<std::string>& argv) {
  Args args({"out", "guides", "sampling", "set", "jobs"}, {"keep-runs"});
  if (!args.parse(argv)) {
    std::cerr << "apfplan evaluate: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1 || !args.value("out")) {
    std::cerr << "apfplan evaluate: need one SUITE.json and --out DIR (apfplan evaluate --help)\n";
    return kExitUsage;
  }
  std::optional<suite::EvaluateOptions> options = parse_evaluate_options(args);
  if (!options) return kExitUsage;
  auto spec = sweep::load_suite(args.positional().front());
  if (!spec) {
    std::cerr << spec.error().message << "\n";
    return kExitUsage;
  }
  const std::string start = utc_now_iso8601();
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> overrides = args.values("set");
  auto generated = suite_scenarios(*spec, options->jobs, overrides);
  if (const int* rc = std::get_if<int>(&generated)) return *rc;
  const auto& scenarios = std::get<Generated>(generated);
  const std::filesystem::path out = *args.value("out");
  if (args.flag("keep-runs")) options->runs_dir = out / "runs";
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty) options->progress = print_evaluate_progress;
  install_interrupt_handlers();
  const suite::Evaluation e = suite::evaluate(scenarios, *options);
  if (const int rc = report_interrupt("evaluate", e.outcomes)) {
    if (tty) std::fprintf(stderr, "\n");
    return rc;
  }
  const int rc = e.written ? kExitOk : kExitFailure;
  if (!e.written) std::cerr << "apfplan evaluate: " << e.written.error().message << "\n";
  std::vector<std::string> command = {"apfplan", "evaluate"};
  command.insert(command.end(), argv.begin(), argv.end());
  if (Status st =
          suite::write_evaluation(out, *spec, scenarios, *options, overrides, e, command, start);
      !st) {
    std::cerr << "apfplan evaluate: " << st.error().message << "\n";
    return kExitFailure;
  }
  print_evaluate_summary(e, out, scenarios.size(), *options,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return rc;
}

}  // namespace apfplan::cli
