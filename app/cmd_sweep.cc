// apfplan sweep, merge, export, sweep-report and tune: parameter sweeps at scale (core/sweep/).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <variant>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/experiment/batch.h"
#include "core/sweep/sweep_db.h"
#include "core/sweep/sweep_report.h"
#include "core/sweep/sweep_runner.h"
#include "core/sweep/sweep_spec.h"
#include "core/sweep/tuner.h"

namespace apfplan::cli {

namespace fs = std::filesystem;
using namespace apfplan::sweep;

const char* const kSweepHelp =
    "usage: apfplan sweep SWEEP.json --out DIR [--jobs N] [--shard I/N] [--verbose]\n"
    "                     [--dry-run]\n\n"
    "Runs every run of a sweep file (apfplan.sweep/1: scenarios or globs, guides, sampling\n"
    "modes, seeds, and registry parameters as value lists, {\"from\", \"to\", \"steps\"} ranges\n"
    "or a seeded uniform / latin_hypercube draw; see the README) and records each in\n"
    "DIR/sweep.sqlite (SQLite):\n"
    "  sweep    what the database holds: the sweep file's path, sha256 and text, the number of\n"
    "           runs of the expansion, the swept parameters, apfplan version and git revision\n"
    "  runs     run_id, run_index, scenario, scenario_sha256, guide, sampling, seed, one\n"
    "           column per swept parameter, status (ok | collision | error), error, wall_s,\n"
    "           finished_utc\n"
    "  metrics  run_id, metric, value: every summary metric of the run (summary.json\n"
    "           flattened, e.g. obstacles.obs_1.gap_min_m), plus summary.gap_min_m,\n"
    "           summary.in_band_share and summary.obstacles_passed over the passed obstacles\n"
    "The run id is a hash of the scenario file's content, guide, sampling, seed and the\n"
    "swept values, so the same run has the same id in every sweep and on every machine.\n\n"
    "Runs go on N worker threads; one writer thread commits each finished run in its own\n"
    "transaction (WAL, synchronous=FULL). Rerunning the same command skips the runs already\n"
    "in the database, so a sweep that was killed (even with kill -9) continues where it\n"
    "stopped, losing at most the runs that were in flight. DIR must belong to this sweep file:\n"
    "a database of another one is refused. Results do not depend on --jobs or --shard.\n\n"
    "  --out DIR      results folder (DIR/sweep.sqlite)\n"
    "  --jobs N       worker threads (default: the number of hardware threads)\n"
    "  --shard I/N    run only the runs whose index is I-1 modulo N (1 <= I <= N), e.g. as\n"
    "                 one task of a cluster array job; merge the shards with apfplan merge\n"
    "  --verbose      print a line per committed run on stdout (run id, status, scenario,\n"
    "                 guide, sampling, wall time)\n"
    "  --dry-run      print the runs of this shard (index, run id, scenario, guide,\n"
    "                 sampling, seed, parameter values) and exit without running\n\n"
    "When stderr is a terminal, a progress line shows done / total, failures (collisions and\n"
    "errors), runs/s and the ETA. At the end a summary line goes to stdout.\n\n"
    "SIGINT or SIGTERM: the runs in flight finish and are committed, no further run starts;\n"
    "exit 128 + signal (130, 143) with a one-line message; the same command continues. A\n"
    "second signal ends the process at once (still resumable, as after kill -9).\n\n"
    "Exit codes: 0 every run of the shard is recorded and none has status error, 1 a run\n"
    "failed with an error or the database could not be written, 2 bad arguments, a bad\n"
    "sweep file (one line: FILE: JSON_POINTER: error) or a database of another sweep,\n"
    "130 / 143 interrupted.\n";

const char* const kMergeHelp =
    "usage: apfplan merge OUT.sqlite SHARD.sqlite...\n\n"
    "Merges the databases of the shards of one sweep (apfplan sweep --shard I/N) into\n"
    "OUT.sqlite, which is created when absent (an existing one must hold the same sweep).\n"
    "Any argument may be a results folder instead (DIR/sweep.sqlite). Every input must hold\n"
    "the same sweep file (same sha256). A run present in several inputs is kept once, from\n"
    "the first file that has it (OUT's own runs first), with its metrics. The merge of all\n"
    "shards holds the same runs and metrics as the unsharded sweep.\n\n"
    "Exit codes: 0 merged, 1 the output could not be written, 2 bad arguments or an input\n"
    "that is missing, not a results database, or of another sweep.\n";

const char* const kExportHelp =
    "usage: apfplan export DIR --csv [--out CSV_DIR]\n\n"
    "Writes the tables of DIR/sweep.sqlite (DIR may also be the .sqlite file) as CSV into\n"
    "CSV_DIR (default DIR): sweep.csv (key, value), runs.csv (one row per run, by run_index),\n"
    "metrics.csv (run_id, metric, value; long format) and, for a tune, evaluations.csv.\n"
    "Reals are printed shortest-exact (they read back as the same double); an undefined\n"
    "metric (e.g. the gap to an obstacle never passed) is an empty cell.\n\n"
    "Exit codes: 0 written, 1 a file could not be written, 2 bad arguments or no database.\n";

const char* const kSweepReportHelp =
    "usage: apfplan sweep-report DIR [--out REPORT_DIR] [--top N] [--no-figures]\n\n"
    "Summarises DIR/sweep.sqlite (of a sweep or a tune) into REPORT_DIR (default\n"
    "DIR/report): report.md with, for the least lateral gap, the in-band share, the yaw-rate\n"
    "RMS and the median planning time, the N best and N worst runs (default 5); for each\n"
    "factor with more than one value (guide, sampling, each swept parameter) the mean of\n"
    "the four per value (parameters with more than 12 values, as from a random draw, in 6\n"
    "bins) and the spread of those means; and the runs that collided or failed. Figures\n"
    "(PNG): each metric against each swept parameter (effect_PARAM.png) and heat maps of the\n"
    "mean in-band share and least gap over pairs of swept parameters\n"
    "(heatmap_A__B.png, the first 6 pairs).\n\n"
    "  --out REPORT_DIR  where report.md and the figures go\n"
    "  --top N           best and worst runs listed per metric (default 5)\n"
    "  --no-figures      write report.md only\n\n"
    "Exit codes: 0 written, 1 a file could not be written, 2 bad arguments or no database.\n";

const char* const kTuneHelp =
    "usage: apfplan tune TUNE.json --out DIR [--jobs N]\n\n"
    "Tunes planner parameters with NLopt's derivative-free local optimisers (apfplan.tune/1\n"
    "file: scenarios, or a suite file of role train whose generated scenarios are tuned, one\n"
    "guide, the parameters with optional bounds inside their registry ranges, the algorithm\n"
    "bobyqa | cobyla | neldermead, max_evaluations, the objective and weights; see the\n"
    "README). Maximises the mean over the scenarios of\n"
    "  w_in_band * in-band share - w_yaw_rate_rms * yaw-rate RMS [rad/s] - w_collision * C\n"
    "(C = 1 when the ego touched an obstacle). The in-band share is, with \"objective\":\n"
    "\"in_band\" (the default), that of the lateral gap in [safety.gap_min, gap_max] averaged\n"
    "over the passed obstacles (0 if none was passed); with \"band_eq4\", that of the counted\n"
    "passing steps against the band of Eq. 4 [e(v), gap_max], pooled (0 if no pass is\n"
    "counted; see apfplan evaluate --help). Every evaluation runs its scenarios on\n"
    "N threads and records them in DIR/sweep.sqlite like sweep runs, plus a row in the\n"
    "evaluations table (objective, values, run ids). Deterministic: rerunning the command\n"
    "replays the same evaluations from the database and continues where it stopped.\n\n"
    "Writes DIR/best_planner.json, the best values as a \"planner\" override block ready to\n"
    "paste into a scenario, and DIR/tune_summary.json (objective, evaluations, NLopt's stop\n"
    "reason). Prints the block on stdout and a line per evaluation on stderr.\n\n"
    "  --out DIR   results folder\n"
    "  --jobs N    threads per evaluation (default: the number of hardware threads)\n\n"
    "SIGINT or SIGTERM: the runs in flight finish and are recorded, the optimiser\n"
    "stops, nothing else is written; exit 128 + signal (130, 143); the same command replays\n"
    "the recorded evaluations and continues.\n\n"
    "Exit codes: 0 done, 1 a run failed with an error or a file could not be written, 2 bad\n"
    "arguments, a bad tune file or a database of another tune, 130 / 143 interrupted.\n";

namespace {

Result<int> parse_jobs(const Args& args) {
  const auto j = args.value("jobs");
  if (!j) return default_jobs();
  auto n = parse_number("jobs", *j);
  if (!n || *n < 1 || *n != std::floor(*n) || *n > 4096) {
    return Error{"--jobs: expected a positive integer, got '" + *j + "'"};
  }
  return static_cast<int>(*n);
}

void print_progress(const std::string& name, const SweepProgress& p) {
  const double rate = p.runs_per_s();
  const double eta = rate > 0.0 ? static_cast<double>(p.total - p.done) / rate : -1.0;
  std::fprintf(stderr, "\rsweep %s: %zu/%zu done, %zu failed, %.2f runs/s, ETA %s   ",
               name.c_str(), p.done, p.total, p.collisions + p.errors, rate,
               p.done == p.total ? "0:00" : duration_text(eta).c_str());
  std::fflush(stderr);
}

}  // namespace

namespace {

// A sweep file expanded, with the indices of this shard's runs.
struct SweepInvocation {
  SweepSpec spec;
  SweepPlan plan;
  Shard shard;
  std::vector<std::size_t> indices;
  int jobs = 1;
};

// The sweep of the arguments, or nullopt after one line on stderr.
std::optional<SweepInvocation> parse_sweep(const Args& args) {
  SweepInvocation inv;
  auto jobs = parse_jobs(args);
  if (!jobs) {
    std::cerr << "apfplan sweep: " << jobs.error().message << "\n";
    return std::nullopt;
  }
  inv.jobs = *jobs;
  if (const auto s = args.value("shard")) {
    auto parsed = parse_shard(*s);
    if (!parsed) {
      std::cerr << "apfplan sweep: " << parsed.error().message << "\n";
      return std::nullopt;
    }
    inv.shard = *parsed;
  }
  auto spec = load_sweep(args.positional().front());
  auto plan = spec ? expand_sweep(*spec) : Result<SweepPlan>(spec.error());
  if (!plan) {
    std::cerr << plan.error().message << "\n";
    return std::nullopt;
  }
  inv.spec = std::move(spec).value();
  inv.plan = std::move(plan).value();
  for (const SweepRun& run : inv.plan.runs) {
    if (inv.shard.contains(run.index)) inv.indices.push_back(run.index);
  }
  return inv;
}

// --dry-run: the runs of this shard, one line each.
void print_runs(const SweepInvocation& inv) {
  const SweepPlan& plan = inv.plan;
  std::cout << "index\trun_id\tscenario\tguide\tsampling\tseed";
  for (const ParamSpec* p : plan.params) std::cout << "\t" << p->name;
  std::cout << "\n";
  for (const std::size_t i : inv.indices) {
    const SweepRun& r = plan.runs[i];
    std::cout << r.index << "\t" << r.id << "\t" << plan.scenarios[r.scenario].name << "\t"
              << to_string(r.guide) << "\t" << to_string(r.sampling) << "\t" << r.seed;
    for (std::size_t j = 0; j < plan.params.size(); ++j) {
      std::cout << "\t" << canonical_value(*plan.params[j], r.values[j]);
    }
    std::cout << "\n";
  }
}

// The sweep's database, warning about runs the expansion no longer has; the exit code on
// failure.
std::variant<SweepDb, int> open_sweep_db(const SweepInvocation& inv, const fs::path& db_file) {
  auto db = SweepDb::open_for_writing(
      db_file, spec_db_info("sweep", inv.spec, inv.plan.runs.size(), inv.plan.params),
      inv.plan.params);
  if (!db) {
    std::cerr << "apfplan sweep: " << db.error().message << "\n";
    return db.error().message.find("holds the results of") != std::string::npos ||
                   db.error().message.find("not an apfplan results database") != std::string::npos
               ? kExitUsage
               : kExitFailure;
  }
  // Runs of this sweep file whose id is not in the expansion: a scenario file changed since.
  if (auto recorded = db->run_ids()) {
    std::set<std::string> ids;
    for (const SweepRun& r : inv.plan.runs) ids.insert(r.id);
    const auto stale = static_cast<std::size_t>(std::count_if(
        recorded->begin(), recorded->end(), [&](const std::string& id) { return !ids.count(id); }));
    if (stale > 0) {
      std::cerr << "apfplan sweep: warning: " << db_file.string() << " holds " << stale
                << " run(s) that are not in this expansion (a scenario file changed since they "
                   "ran?); they are kept, and reports include them\n";
    }
  }
  return std::move(db).value();
}

// After each committed run: with --verbose its line on stdout, on a terminal the progress.
std::function<void(const RunRecord&, const SweepProgress&)> commit_printer(std::string name,
                                                                           bool verbose, bool tty) {
  return [name = std::move(name), verbose, tty](const RunRecord& r, const SweepProgress& p) {
    if (verbose) {
      std::printf("%s %s %s %s %s %.2f s\n", r.run_id.c_str(),
                  std::string(to_string(r.status)).c_str(), r.scenario.c_str(), r.guide.c_str(),
                  r.sampling.c_str(), r.wall_s);
      std::fflush(stdout);
    }
    if (tty) print_progress(name, p);
  };
}

// The summary line on stdout and the exit code, once the runs are done.
int report_sweep(const SweepInvocation& inv, SweepDb& db, const RunnerResult& result,
                 const fs::path& db_file) {
  const SweepProgress& p = result.progress;
  // Errors recorded by an earlier invocation count too: the sweep is not clean until they
  // are removed from the database and rerun.
  std::size_t errors_before = 0;
  if (auto errors = db.runs_with_status("error")) {
    for (const std::size_t i : *errors) errors_before += inv.shard.contains(i) ? 1 : 0;
  }
  std::printf(
      "sweep %s: %zu runs (shard %zu/%zu of %zu), %zu already recorded, %zu run now (%zu ok, "
      "%zu collision, %zu error) in %.1f s, %.2f runs/s -> %s\n",
      inv.spec.name.c_str(), p.total, inv.shard.index, inv.shard.count, inv.plan.runs.size(),
      p.skipped, p.done - p.skipped, p.ok, p.collisions, p.errors, p.elapsed_s, p.runs_per_s(),
      db_file.c_str());
  if (!result.written) {
    std::cerr << "apfplan sweep: " << result.written.error().message << "\n";
    return kExitFailure;
  }
  if (errors_before > 0) {
    std::cerr << "apfplan sweep: " << errors_before
              << " run(s) of this shard have status error (see the runs table's error column)\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int run_sweep(const std::vector<std::string>& argv) {
  Args args({"out", "jobs", "shard"}, {"verbose", "dry-run"});
  if (!args.parse(argv)) {
    std::cerr << "apfplan sweep: " << args.error() << "\n";
    return kExitUsage;
  }
  const bool dry_run = args.flag("dry-run");
  if (args.positional().size() != 1 || (!args.value("out") && !dry_run)) {
    std::cerr << "apfplan sweep: need one SWEEP.json and --out DIR (apfplan sweep --help)\n";
    return kExitUsage;
  }
  std::optional<SweepInvocation> inv = parse_sweep(args);
  if (!inv) return kExitUsage;
  if (dry_run) {
    print_runs(*inv);
    return kExitOk;
  }
  const fs::path db_file = fs::path(*args.value("out")) / kDbFileName;
  auto opened = open_sweep_db(*inv, db_file);
  if (const int* rc = std::get_if<int>(&opened)) return *rc;
  SweepDb& db = std::get<SweepDb>(opened);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  RunnerOptions options;
  options.jobs = inv->jobs;
  options.on_commit = commit_printer(inv->spec.name, args.flag("verbose"), tty);
  const std::string& name = inv->spec.name;
  if (tty) {
    SweepProgress p0;
    p0.total = inv->indices.size();
    print_progress(name, p0);
  }
  install_interrupt_handlers();
  const RunnerResult result = run_sweep_plan(inv->plan, inv->indices, db, options);
  if (tty) std::fprintf(stderr, "\n");
  if (const int sig = interrupt_signal()) {
    const SweepProgress& q = result.progress;
    std::cerr << "apfplan sweep: interrupted by " << signal_name(sig) << " after "
              << q.done - q.skipped << " of " << q.total - q.skipped
              << " runs; each finished run is committed, rerun the same command to continue\n";
    return interrupted_exit_code(sig);
  }
  return report_sweep(*inv, db, result, db_file);
}

int run_merge(const std::vector<std::string>& argv) {
  Args args({}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan merge: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() < 2) {
    std::cerr << "apfplan merge: need OUT.sqlite and at least one SHARD.sqlite (apfplan merge "
                 "--help)\n";
    return kExitUsage;
  }
  std::vector<fs::path> inputs(args.positional().begin() + 1, args.positional().end());
  if (Status st = check_mergeable(args.positional().front(), inputs); !st) {
    std::cerr << "apfplan merge: " << st.error().message << "\n";
    return kExitUsage;
  }
  auto stats = merge_databases(args.positional().front(), inputs);
  if (!stats) {
    std::cerr << "apfplan merge: " << stats.error().message << "\n";
    return kExitFailure;
  }
  std::printf("merged %zu database(s) into %s: %zu runs added, %zu duplicates kept once\n",
              inputs.size(), database_path(args.positional().front()).c_str(), stats->runs_added,
              stats->runs_duplicate);
  return kExitOk;
}

int run_export(const std::vector<std::string>& argv) {
  Args args({"out"}, {"csv"});
  if (!args.parse(argv)) {
    std::cerr << "apfplan export: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1 || !args.flag("csv")) {
    std::cerr << "apfplan export: need one DIR and --csv (apfplan export --help)\n";
    return kExitUsage;
  }
  const fs::path in = args.positional().front();
  auto db = SweepDb::open_existing(database_path(in));
  if (!db) {
    std::cerr << "apfplan export: " << db.error().message << "\n";
    return kExitUsage;
  }
  std::error_code ec;
  const fs::path out = args.value("out") ? fs::path(*args.value("out"))
                       : fs::is_directory(in, ec) ? in
                                                  : in.parent_path();
  auto files = export_csv(*db, out);
  if (!files) {
    std::cerr << "apfplan export: " << files.error().message << "\n";
    return kExitFailure;
  }
  for (const auto& f : *files) std::cout << f.string() << "\n";
  return kExitOk;
}

int run_sweep_report(const std::vector<std::string>& argv) {
  Args args({"out", "top"}, {"no-figures"});
  if (!args.parse(argv)) {
    std::cerr << "apfplan sweep-report: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1) {
    std::cerr << "apfplan sweep-report: need one DIR (apfplan sweep-report --help)\n";
    return kExitUsage;
  }
  std::size_t top = 5;
  if (const auto t = args.value("top")) {
    auto n = parse_number("top", *t);
    if (!n || *n < 1 || *n != std::floor(*n) || *n > 1000) {
      std::cerr << "apfplan sweep-report: --top: expected a positive integer, got '" << *t
                << "'\n";
      return kExitUsage;
    }
    top = static_cast<std::size_t>(*n);
  }
  const fs::path in = args.positional().front();
  auto db = SweepDb::open_existing(database_path(in));
  if (!db) {
    std::cerr << "apfplan sweep-report: " << db.error().message << "\n";
    return kExitUsage;
  }
  std::vector<std::string> wanted;
  for (const ReportMetric& m : report_metrics()) wanted.push_back(m.name);
  auto results = read_results(*db, &wanted);
  if (!results) {
    std::cerr << "apfplan sweep-report: " << results.error().message << "\n";
    return kExitFailure;
  }
  std::error_code ec;
  const fs::path base = fs::is_directory(in, ec) ? in : in.parent_path();
  const fs::path out = args.value("out") ? fs::path(*args.value("out")) : base / "report";
  auto files = write_report(*results, out, top, !args.flag("no-figures"));
  if (!files) {
    std::cerr << "apfplan sweep-report: " << files.error().message << "\n";
    return kExitFailure;
  }
  std::cout << files->markdown.string() << "\n";
  for (const auto& f : files->figures) std::cout << f.string() << "\n";
  return kExitOk;
}

namespace {

// One line per evaluation on stderr.
void print_evaluation(const TuneSpec& spec, const TuneEvaluation& e) {
  std::fprintf(stderr, "tune %s: evaluation %d: objective %.6f (", spec.name.c_str(), e.index + 1,
               e.objective);
  for (std::size_t j = 0; j < e.values.size(); ++j) {
    std::fprintf(stderr, "%s%s=%s", j == 0 ? "" : ", ",
                 std::string(spec.params[j].spec->name).c_str(),
                 canonical_value(*spec.params[j].spec, e.values[j]).c_str());
  }
  std::fprintf(stderr, ")%s\n", e.ran == 0 ? " [from the database]" : "");
}

// best_planner.json and tune_summary.json, the block on stdout; the exit code.
int write_tune_results(const TuneSpec& spec, const TuneResult& result, SweepDb& db,
                       const fs::path& out) {
  const TuneEvaluation& best = result.evaluations.at(result.best);
  nlohmann::json summary = {
      {"tune", spec.name},
      {"source", spec.source_path},
      {"sha256", spec.sha256},
      {"algorithm", std::string(to_string(spec.algorithm))},
      {"evaluations", result.evaluations.size()},
      {"stop_reason", result.stop_reason},
      {"best_evaluation", best.index + 1},
      {"best_objective", best.objective},
      {"best_run_ids", best.run_ids},
      {"planner", result.planner_block["planner"]},
  };
  const std::string block = result.planner_block.dump(2) + "\n";
  Status st = write_file_atomic(out / "best_planner.json", block);
  if (st) st = write_file_atomic(out / "tune_summary.json", summary.dump(2) + "\n");
  std::cout << block;
  std::fprintf(stderr, "tune %s: best objective %.6f at evaluation %d of %zu (%s)\n",
               spec.name.c_str(), best.objective, best.index + 1, result.evaluations.size(),
               result.stop_reason.c_str());
  if (!st) {
    std::cerr << "apfplan tune: " << st.error().message << "\n";
    return kExitFailure;
  }
  // An evaluation whose run failed with an error counted as a collision; say so.
  if (auto errors = db.runs_with_status("error"); errors && !errors->empty()) {
    std::cerr << "apfplan tune: " << errors->size()
              << " run(s) failed with an error (see the runs table's error column); they "
                 "counted as collisions\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

int run_tune(const std::vector<std::string>& argv) {
  Args args({"out", "jobs"}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan tune: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1 || !args.value("out")) {
    std::cerr << "apfplan tune: need one TUNE.json and --out DIR (apfplan tune --help)\n";
    return kExitUsage;
  }
  auto jobs = parse_jobs(args);
  if (!jobs) {
    std::cerr << "apfplan tune: " << jobs.error().message << "\n";
    return kExitUsage;
  }
  auto spec = load_tune(args.positional().front());
  // Load the scenarios first, so that a bad one is a usage error before any database exists.
  auto scenarios =
      spec ? tune_scenarios(*spec, *jobs) : Result<std::vector<Scenario>>(spec.error());
  if (!scenarios) {
    std::cerr << scenarios.error().message << "\n";
    return kExitUsage;
  }
  const fs::path out = *args.value("out");
  auto db = SweepDb::open_for_writing(out / kDbFileName, tune_db_info(*spec, scenarios->size()),
                                      tune_columns(*spec));
  if (!db) {
    std::cerr << "apfplan tune: " << db.error().message << "\n";
    return db.error().message.find("holds the results of") != std::string::npos ? kExitUsage
                                                                                 : kExitFailure;
  }
  install_interrupt_handlers();
  auto result = sweep::run_tune(*spec, *db, *jobs,
                                [&](const TuneEvaluation& e) { print_evaluation(*spec, e); });
  if (!result) {
    std::cerr << "apfplan tune: " << result.error().message << "\n";
    return interrupted() ? interrupted_exit_code(interrupt_signal()) : kExitFailure;
  }
  return write_tune_results(*spec, *result, *db, out);
}

}  // namespace apfplan::cli
