#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/experiment/batch.h"
#include "core/experiment/cycle_files.h"
#include "core/experiment/manifest.h"
#include "core/experiment/paper_tables.h"
#include "core/experiment/run_files.h"
#include "core/experiment/tables.h"
#include "core/experiment/timing_study.h"
#include "core/render/paper_figures.h"
#include "core/sim/simulator.h"
#include "core/suite/evaluate.h"
#include "core/sweep/suite_spec.h"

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
    "  <scenario>/<variant>[-uniform]/  ego.csv, obstacles.csv, summary.json of each run\n"
    "  cycles/<scenario>/<variant>[-uniform]/  the layers of one planning cycle (the first at\n"
    "      which obs_1, resp. obs_3, is 20 m ahead of the ego) for figures\n"
    "  tables/  clearance, smoothness, timing, sampling_density, gains and paper_vs_ours (.md\n"
    "      and .csv), and the runs and clearance tables of `apfplan run`; with a suite\n"
    "      generalisation_test.md, .csv and generalisation_test_passes.csv (apfplan evaluate's)\n"
    "  figures/  the paper's figures (see apfplan render --help)\n"
    "  manifest.json  what ran, with what parameters, on what machine\n\n"
    "  --out DIR        output folder (default results/paper)\n"
    "  --scenarios DIR  folder holding paper_static.json and paper_dynamic.json (default scenarios)\n"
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

// The paper scenarios and the obstacle whose approach picks the cycle drawn in the figures.
struct PaperScenario {
  const char* file;
  const char* key_obstacle;
};
constexpr PaperScenario kPaperScenarios[] = {{"paper_static.json", "obs_1"},
                                             {"paper_dynamic.json", "obs_3"}};
constexpr double kCycleDistance = 20.0;  // [m] the key obstacle this far ahead

// The first time in a run's records at which the obstacle's centre is within `distance`
// ahead of the ego's; 0 when never.
double time_obstacle_ahead(const std::filesystem::path& run_dir, const std::string& id,
                           double distance) {
  auto ego_text = read_file(run_dir / "ego.csv", 64u << 20);
  auto obs_text = read_file(run_dir / "obstacles.csv", 256u << 20);
  if (!ego_text || !obs_text) return 0.0;
  const CsvData ego = parse_csv(*ego_text), obs = parse_csv(*obs_text);
  const auto ego_t = ego.numbers("t"), ego_s = ego.numbers("s");
  const int c_id = obs.column("id");
  const auto obs_t = obs.numbers("t"), obs_s = obs.numbers("s");
  for (std::size_t k = 0; k < obs.rows.size(); ++k) {
    if (c_id < 0 || obs.rows[k][static_cast<std::size_t>(c_id)] != id) continue;
    for (std::size_t i = 0; i < ego_t.size(); ++i) {
      if (std::abs(ego_t[i] - obs_t[k]) > 1e-9) continue;
      if (obs_s[k] - ego_s[i] <= distance) return obs_t[k];
    }
  }
  return 0.0;
}

// What the timing replays: every closed-loop run's own inputs through a planner like its own.
std::vector<ReplayJob> timing_jobs(const std::vector<RunOutcome>& outcomes) {
  std::vector<ReplayJob> jobs;
  for (const RunOutcome& o : outcomes) {
    PlannerConfig config;
    config.guide = o.job.variant;
    config.sampling = o.job.sampling;
    jobs.push_back({o.job.scenario, o.job.scenario->params, config, &o.inputs});
  }
  return jobs;
}

// The density experiment: the inputs of each scenario's improved-APF run with adaptive
// sampling (the calibrated grid), re-planned on the dense grid with both sampling modes, so
// that both plan exactly the same inputs.
std::vector<ReplayJob> density_jobs(const std::vector<RunOutcome>& outcomes) {
  std::vector<ReplayJob> jobs;
  for (const RunOutcome& o : outcomes) {
    if (o.job.variant != GuideKind::kApf || o.job.sampling != SamplingMode::kAdaptive) continue;
    for (const SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
      PlannerConfig config;
      config.guide = GuideKind::kApf;
      config.sampling = m;
      jobs.push_back({o.job.scenario, density_params(o.job.scenario->params), config, &o.inputs});
    }
  }
  return jobs;
}

}  // namespace

int run_reproduce(const std::vector<std::string>& argv) {
  Args args({"out", "scenarios", "jobs", "timing-repeats", "suite", "set"}, {});
  if (!args.parse(argv) || !args.positional().empty()) {
    std::cerr << "apfplan reproduce: "
              << (args.error().empty() ? "takes no positional arguments" : args.error()) << "\n";
    return kExitUsage;
  }
  const std::optional<int> jobs_arg = jobs_option(args.value("jobs"), "reproduce");
  if (!jobs_arg) return kExitUsage;
  const int jobs = *jobs_arg;
  int repeats = kMinTimingRepeats;
  if (auto r = args.value("timing-repeats")) {
    auto n = parse_number("timing-repeats", *r);
    if (!n || *n != static_cast<int>(*n) || (*n > 0 && *n < kMinTimingRepeats) || *n > 1000) {
      std::cerr << "apfplan reproduce: --timing-repeats: expected 0 (no timing) or an integer in ["
                << kMinTimingRepeats << ", 1000], got '" << *r << "'\n";
      return kExitUsage;
    }
    repeats = static_cast<int>(*n);
  }
  const std::filesystem::path out = args.value("out").value_or("results/paper");
  const std::filesystem::path dir = args.value("scenarios").value_or("scenarios");
  std::vector<Scenario> scenarios;
  for (const PaperScenario& ps : kPaperScenarios) {
    auto s = load_with_overrides((dir / ps.file).string(), args.values("set"));
    if (!s) {
      std::cerr << s.error().message << "\n";
      return kExitUsage;
    }
    scenarios.push_back(std::move(s).value());
  }
  std::optional<sweep::SuiteSpec> suite;
  if (const std::string path = args.value("suite").value_or((dir / "suites" / "test.json").string());
      path != "none") {
    auto loaded = sweep::load_suite(path);
    if (!loaded) {
      std::cerr << loaded.error().message << "\n";
      return kExitUsage;
    }
    if (loaded->role != sweep::SuiteRole::kTest) {
      std::cerr << "apfplan reproduce: " << path
                << ": /role: must be \"test\" (a suite the parameters were tuned on cannot show "
                   "that the band generalises; got \""
                << to_string(loaded->role) << "\")\n";
      return kExitUsage;
    }
    suite = std::move(loaded).value();
  }
  const std::string start = utc_now_iso8601();
  for (const Scenario& s : scenarios) {
    auto bytes = read_file(s.source_path, kMaxScenarioBytes);
    Status st = bytes ? write_file_atomic(out / s.name / "scenario.json", *bytes) : Status(bytes.error());
    if (!st) {
      std::cerr << "apfplan reproduce: " << st.error().message << "\n";
      return kExitFailure;
    }
  }

  // ---- 2 scenarios x 4 variants x {adaptive, uniform}
  std::vector<RunJob> list;
  std::vector<const Scenario*> ptrs;
  for (const Scenario& s : scenarios) {
    ptrs.push_back(&s);
    for (const SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
      for (const GuideKind v : kAllGuideKinds) list.push_back({&s, v, m, repeats > 0});
    }
  }
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const Batch batch = run_batch("reproduce", list, jobs, out, [&](const RunOutcome& o, int done) {
    std::fprintf(stderr, "\rreproduce: %d/%zu runs (last: %s %s %s)      ", done, list.size(),
                 o.job.scenario->name.c_str(), std::string(to_string(o.job.variant)).c_str(),
                 std::string(to_string(o.job.sampling)).c_str());
  });
  if (batch.exit_code != 0) return batch.exit_code;
  const std::vector<RunOutcome>& outcomes = batch.outcomes;
  int rc = kExitOk;
  std::vector<RunMetrics> metrics;
  for (const RunOutcome& o : outcomes) {
    if (!o.written) {
      std::cerr << "apfplan reproduce: " << o.written.error().message << "\n";
      rc = kExitFailure;
    }
    metrics.push_back(o.metrics);
  }

  // ---- one planning cycle per scenario and variant, for the figures
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    const Scenario& s = scenarios[k];
    const double t = time_obstacle_ahead(out / s.name / "apf", kPaperScenarios[k].key_obstacle,
                                         kCycleDistance);
    std::vector<std::pair<GuideKind, SamplingMode>> cycles;
    for (const GuideKind v : kAllGuideKinds) cycles.emplace_back(v, SamplingMode::kAdaptive);
    cycles.emplace_back(GuideKind::kApf, SamplingMode::kUniform);
    for (const auto& [v, m] : cycles) {
      PlannerConfig config;
      config.guide = v;
      config.sampling = m;
      Simulator sim(s, s.params, config);
      PlanningInput input;
      const PlanningResult plan = sim.run_until(t, input);
      const auto cdir = out / "cycles" / s.name / variant_folder(to_string(v), to_string(m));
      if (Status st = write_cycle_files(cdir, s, plan, input); !st) {
        std::cerr << "apfplan reproduce: " << st.error().message << "\n";
        rc = kExitFailure;
      }
    }
  }

  // ---- timing, on this thread alone: the runs' inputs replayed, and the density experiment
  const Params& p0 = scenarios.front().params;
  PaperEvidence evidence;
  evidence.runs = metrics;
  evidence.gap_min = p0.safety.gap_min;
  evidence.gap_max = p0.safety.gap_max;
  evidence.time_margin_min = p0.eval.time_margin_min;
  evidence.density_grid = density_grid_text(p0);
  if (repeats > 0) {
    if (tty) std::fprintf(stderr, "reproduce: timing (%d repeats, one job)...\n", repeats);
    evidence.timing = time_replays(timing_jobs(outcomes), repeats);
    if (!interrupted()) {
      if (tty) std::fprintf(stderr, "reproduce: sampling-density experiment (%s)...\n",
                            evidence.density_grid.c_str());
      evidence.density = time_replays(density_jobs(outcomes), repeats);
    }
    if (const int sig = interrupt_signal()) {
      std::cerr << "apfplan reproduce: interrupted by " << signal_name(sig)
                << " during the timing; the runs' folders are complete, no tables or manifest "
                   "written\n";
      return interrupted_exit_code(sig);
    }
  }

  // ---- the held-out suite, as `apfplan evaluate` runs it (results do not depend on --jobs)
  if (suite) {
    if (tty) std::fprintf(stderr, "reproduce: test suite %s (%d scenarios x 4 variants)...\n",
                          suite->name.c_str(), suite->count);
    auto evaluation = suite::write_suite_tables(*suite, args.values("set"), out / "tables",
                                                "generalisation_test", jobs, out / "figures");
    if (const int sig = interrupt_signal()) {
      std::cerr << "apfplan reproduce: interrupted by " << signal_name(sig)
                << " during the test suite; the runs' folders are complete, no paper_vs_ours or "
                   "manifest written\n";
      return interrupted_exit_code(sig);
    }
    if (!evaluation) {
      std::cerr << "apfplan reproduce: " << evaluation.error().message << "\n";
      return kExitFailure;
    }
    evidence.generalisation = evaluation->aggregates;
    evidence.generalisation_suite = apfplan::suite::suite_title(*suite);
  }

  // ---- tables
  const double lo = evidence.gap_min, hi = evidence.gap_max;
  const std::vector<std::pair<std::string, Table>> tables = {
      {"clearance", paper_clearance_table(metrics, lo, hi)},
      {"smoothness", paper_smoothness_table(metrics)},
      {"timing", paper_timing_table(metrics, evidence.timing, evidence.time_margin_min)},
      {"sampling_density", paper_sampling_density_table(evidence.density, evidence.density_grid,
                                                        evidence.time_margin_min)},
      {"gains", paper_gains_table(metrics)},
      {"paper_vs_ours", paper_vs_ours_table(evidence)},
      {"runs", runs_table(metrics)},
      {"clearance_all", clearance_table(metrics, lo, hi)},
  };
  for (const auto& [name, table] : tables) {
    if (Status st = write_table(out / "tables", name, table); !st) {
      std::cerr << "apfplan reproduce: " << st.error().message << "\n";
      rc = kExitFailure;
    }
  }
  std::vector<std::string> command = {"apfplan", "reproduce"};
  command.insert(command.end(), argv.begin(), argv.end());
  nlohmann::json manifest = make_manifest(ptrs, outcomes, command, start, jobs);
  manifest["timing"] = {{"jobs", 1},
                        {"repeats", repeats},
                        {"density_grid", evidence.density_grid},
                        {"margin_min", evidence.time_margin_min}};
  if (suite) {
    manifest["test_suite"] = {{"path", suite->source_path}, {"sha256", suite->sha256},
                              {"seed", suite->seed}, {"count", suite->count}};
  }
  if (Status st = write_file_atomic(out / "manifest.json", manifest.dump(2) + "\n"); !st) {
    std::cerr << "apfplan reproduce: " << st.error().message << "\n";
    rc = kExitFailure;
  }
  // ---- figures, from the files just written (as `apfplan render` draws them)
  auto figures = render::render_run(out, render::RenderOptions{});
  if (!figures) {
    std::cerr << "apfplan reproduce: " << figures.error().message << "\n";
    rc = kExitFailure;
  }
  std::cout << tables[5].second.markdown() << "\nwritten to " << out.string() << " ("
            << (figures ? figures->written.size() : 0) << " figures)\n";
  return rc;
}

}  // namespace apfplan::cli
