#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <optional>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/common/interrupt.h"
#include "core/experiment/timing_study.h"
#include "core/reproduce/paper_reproduction.h"
#include "core/suite/suite_spec.h"

namespace apfplan::cli {

const char* const kReproduceHelp =
    "usage: apfplan reproduce [--out DIR] [--scenarios DIR] [--jobs N] [--timing-repeats N]\n"
    "                         [--suite FILE|none] [--set KEY=VALUE]...\n\n"
    "Reproduces the paper's comparison (Gao et al. 2026, Section 4): paper_static and\n"
    "paper_dynamic from the scenarios folder, each with the four guide lines (traditional, dp,\n"
    "rrt, apf) with adaptive sampling, and again with uniform sampling (the paper's\n"
    "computation-time comparison): 16 closed-loop runs. Then the timing, on one thread whatever\n"
    "--jobs says: every run's planning inputs replayed through a fresh planner N times\n"
    "(--timing-repeats, interleaved), and the sampling-density experiment: the improved-APF\n"
    "run's inputs re-planned on a dense SL and ST grid (eval.density_*) with adaptive and with\n"
    "uniform sampling, N times. Then the held-out test suite (--suite, an apfplan.suite/1 file\n"
    "of role test; default <scenarios>/suites/test.json): its generated scenarios with the four\n"
    "guide lines, as `apfplan evaluate` runs them, for the generalisation table and the\n"
    "paper_vs_ours row that asks whether the APF's band holds where nobody tuned it.\n"
    "Writes into DIR (default results/paper):\n"
    "  <scenario>/<guide>[-uniform]/  ego.csv, obstacles.csv, summary.json of each run\n"
    "  cycles/<scenario>/<guide>[-uniform]/  the layers of one planning cycle (the first at\n"
    "      which obs_1, resp. obs_3, is 20 m ahead of the ego) for figures\n"
    "  tables/  clearance, smoothness, timing, sampling_density, gains and paper_vs_ours (.md\n"
    "      and .csv), and the runs and clearance tables of `apfplan run`; with a suite\n"
    "      generalisation_test.md, .csv and generalisation_test_passes.csv (apfplan evaluate's)\n"
    "  figures/  the paper's figures (see apfplan render --help)\n"
    "  manifest.json  what ran, with what parameters, on what machine\n\n"
    "  --out DIR        output folder (default results/paper)\n"
    "  --scenarios DIR  folder holding paper_static.json and paper_dynamic.json (default "
    "scenarios)\n"
    "  --jobs N         parallel closed-loop runs (default: the number of hardware threads);\n"
    "                   the timing always runs on one thread\n"
    "  --timing-repeats N  timed replays per configuration (default 5; a timing verdict needs\n"
    "                   at least 5); 0 skips the timing and the density experiment (their\n"
    "                   cells read '-' and their verdicts 'no data')\n"
    "  --suite FILE|none  the held-out suite (default <scenarios>/suites/test.json; a training\n"
    "                   suite is refused); none skips it (its paper_vs_ours row reads 'no data')\n"
    "  --set KEY=VALUE  override a registered parameter for both scenarios and the suite's\n"
    "                   (repeatable)\n\n"
    "Every number in the tables is computed from the runs; only the paper's own values in\n"
    "paper_vs_ours are typed in, beside ours. Each paper_vs_ours verdict is yes, no, 'no\n"
    "difference measured' (a time difference inside the margin of the repeats: their spread,\n"
    "at least eval.time_margin_min) or 'no data'. Results other than times do not depend on\n"
    "--jobs.\n\n"
    "SIGINT or SIGTERM: the runs in flight finish and are written, no further run starts (during\n"
    "the timing: the replay in flight finishes), no tables, figures or manifest are written;\n"
    "exit 128 + signal (130, 143) with a one-line message. A second signal ends the process at\n"
    "once.\n\n"
    "Exit codes: 0 written, 1 a file could not be written, 2 bad arguments or scenarios,\n"
    "130 / 143 interrupted.\n";

namespace {

// The timed replays per configuration (--timing-repeats), or nullopt after one line on stderr.
std::optional<int> timing_repeats(const Args& args) {
  int repeats = kMinTimingRepeats;
  if (auto r = args.value("timing-repeats")) {
    auto n = parse_number("timing-repeats", *r);
    if (!n || *n != static_cast<int>(*n) || (*n > 0 && *n < kMinTimingRepeats) || *n > 1000) {
      std::cerr << "apfplan reproduce: --timing-repeats: expected 0 (no timing) or an integer in ["
                << kMinTimingRepeats << ", 1000], got '" << *r << "'\n";
      return std::nullopt;
    }
    repeats = static_cast<int>(*n);
  }
  return repeats;
}

// The held-out suite (--suite; none: no suite), a test suite only; false after one line on
// stderr.
bool load_test_suite(const Args& args, const std::filesystem::path& dir,
                     std::optional<sweep::SuiteSpec>& suite) {
  const std::string path = args.value("suite").value_or((dir / "suites" / "test.json").string());
  if (path == "none") return true;
  auto loaded = sweep::load_suite(path);
  if (!loaded) {
    std::cerr << loaded.error().message << "\n";
    return false;
  }
  if (loaded->role != sweep::SuiteRole::kTest) {
    std::cerr << "apfplan reproduce: " << path
              << ": /role: must be \"test\" (a suite the parameters were tuned on cannot show "
                 "that the band generalises; got \""
              << to_string(loaded->role) << "\")\n";
    return false;
  }
  suite = std::move(loaded).value();
  return true;
}

// The reproduction's spec from the arguments, or nullopt after one line on stderr.
std::optional<ReproductionSpec> parse_reproduce(const Args& args,
                                                const std::vector<std::string>& argv) {
  ReproductionSpec spec;
  const std::optional<int> jobs = jobs_option(args.value("jobs"), "reproduce");
  const std::optional<int> repeats = jobs ? timing_repeats(args) : std::nullopt;
  if (!repeats) return std::nullopt;
  spec.jobs = *jobs;
  spec.timing_repeats = *repeats;
  spec.out = args.value("out").value_or("results/paper");
  const std::filesystem::path dir = args.value("scenarios").value_or("scenarios");
  for (const PaperScenario& ps : kPaperScenarios) {
    auto s = load_with_overrides((dir / ps.file).string(), args.values("set"));
    if (!s) {
      std::cerr << s.error().message << "\n";
      return std::nullopt;
    }
    spec.scenarios.push_back(std::move(s).value());
  }
  if (!load_test_suite(args, dir, spec.suite)) return std::nullopt;
  spec.overrides = args.values("set");
  spec.command = {"apfplan", "reproduce"};
  spec.command.insert(spec.command.end(), argv.begin(), argv.end());
  return spec;
}

}  // namespace

int run_reproduce(const std::vector<std::string>& argv) {
  Args args({"out", "scenarios", "jobs", "timing-repeats", "suite", "set"}, {});
  if (!args.parse(argv) || !args.positional().empty()) {
    std::cerr << "apfplan reproduce: "
              << (args.error().empty() ? "takes no positional arguments" : args.error()) << "\n";
    return kExitUsage;
  }
  std::optional<ReproductionSpec> spec = parse_reproduce(args, argv);
  if (!spec) return kExitUsage;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  spec->stage = [tty](const std::string& line) {
    if (tty) std::fprintf(stderr, "%s\n", line.c_str());
  };
  spec->progress = [tty](const RunOutcome& o, int done, std::size_t total) {
    if (!tty) return;
    std::fprintf(stderr, "\rreproduce: %d/%zu runs (last: %s %s %s)      ", done, total,
                 o.job.scenario->name.c_str(), std::string(to_string(o.job.guide)).c_str(),
                 std::string(to_string(o.job.sampling)).c_str());
    if (static_cast<std::size_t>(done) == total) std::fprintf(stderr, "\n");
  };
  install_interrupt_handlers();
  const ReproductionResult result = reproduce_paper(*spec);
  for (const std::string& e : result.errors) std::cerr << "apfplan reproduce: " << e << "\n";
  if (result.interrupt_signal != 0) {
    if (!result.interrupt_message.empty()) {
      std::cerr << "apfplan reproduce: " << result.interrupt_message << "\n";
      return interrupted_exit_code(result.interrupt_signal);
    }
    const int rc = report_interrupt("reproduce", result.outcomes);
    if (tty) std::fprintf(stderr, "\n");
    return rc;
  }
  if (result.stopped) return kExitFailure;
  std::cout << result.paper_vs_ours_markdown << "\nwritten to " << spec->out.string() << " ("
            << result.figures << " figures)\n";
  return result.errors.empty() ? kExitOk : kExitFailure;
}

}  // namespace apfplan::cli
