// apfplan benchmark: CommonRoad folders x guide lines, judged as CommonRoad judges a solution
// (core/benchmark/benchmark.h holds the logic; this file parses, prints and exits).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/benchmark/benchmark.h"
#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/experiment/manifest.h"
#include "core/params/registry.h"

namespace apfplan::cli {

const char* const kBenchmarkHelp =
    "usage: apfplan benchmark DIR_OR_FILE... --out DIR [--jobs N] [--guides LIST]\n"
    "                         [--set KEY=VALUE]... [--shard I/N] [--recursive] [--dry-run]\n"
    "       apfplan benchmark --merge SHARD_DIR... --out DIR\n\n"
    "Runs every CommonRoad file given (a folder: its *.xml files; with --recursive also those\n"
    "in its subfolders) with each guide line, closed loop (adaptive sampling), and\n"
    "judges each run as CommonRoad does: solved = the goal reached inside its time interval, no\n"
    "collision with anything, the ego inside the drivable area at every step, and kinematically\n"
    "feasible for the KS model of vehicle 2, all on the solution: the states up to the first\n"
    "step in the goal, as CommonRoad's reference planner submits them (the whole run when the\n"
    "goal is missed). Past a map's last lanelet nothing is drivable. A file the importer\n"
    "refuses is a row with its one-line refusal, not an error. Writes into DIR:\n"
    "  benchmark.md   per guide: files solved / imported / given, goal reached, at-fault and\n"
    "      not-at-fault runs, feasible and ok share, plan times; then per file and guide:\n"
    "      imported or the refusal, solved, goal reached (and when), when the solution ends,\n"
    "      collision steps (the solution's) and events (the whole run's), at-fault and\n"
    "      not-at-fault collisions, rear contacts, drivable-area share,\n"
    "      feasible (or the first limit broken), least TTC, ok cycles and share, the reasons of\n"
    "      the non-ok cycles, plan median and p99 [ms], wall time\n"
    "  benchmark.csv (per file and guide), benchmark_summary.csv (per guide),\n"
    "  benchmark_reasons.csv / .md (per file, guide and reason: non-ok cycles)\n"
    "  benchmark.json  the rows at full precision (what --merge reads), manifest.json\n"
    "  runs/<file stem>/<guide>/ego.csv, obstacles.csv, summary.json, solution.xml\n"
    "      (solution.xml: the solution's states as a CommonRoad KS2 solution, ready to submit;\n"
    "      tools/solution_check.py DIR judges them again apart from the tool)\n"
    "Files are taken in sorted path order; two inputs with the same file stem are refused.\n"
    "Results do not depend on --jobs or --shard: only the plan-time and wall-time columns\n"
    "change. When stderr is a terminal a progress bar shows files and runs done and the ETA;\n"
    "otherwise one line per finished file goes to stderr. At the end the per-guide table\n"
    "goes to stdout.\n\n"
    "  --guides LIST     comma-separated: traditional,dp,rrt,apf (default: all four;\n"
    "                    --variants, its older name, is read the same)\n"
    "  --set KEY=VALUE   override a registered parameter for every file (repeatable; apfplan\n"
    "                    params lists them), e.g. --set simulation.duration=5\n"
    "  --jobs N          parallel runs (default: the number of hardware threads)\n"
    "  --shard I/N       run only the files whose position in the sorted list is I-1 modulo N\n"
    "                    (1 <= I <= N), e.g. one task of tools/benchmark-slurm.sbatch\n"
    "  --recursive       search folders below their top level too\n"
    "  --dry-run         print the files of this shard, one per line, and exit without running\n"
    "                    (--out is not needed)\n"
    "  --merge           the positional arguments are output folders of shards of one\n"
    "                    benchmark (same files, guides and --set); their rows are joined,\n"
    "                    each file once, and the tables of the whole set written into DIR\n"
    "  --out DIR         output folder\n\n"
    "SIGINT or SIGTERM: the runs in flight finish and are written, no further run starts, no\n"
    "tables are written; exit 128 + signal (130, 143).\n\n"
    "Exit codes: 0 ran (whatever the importer refused), 1 a file could not be written, 2 bad\n"
    "arguments (no .xml file, a file not ending in .xml, a bad --set) or a shard that is not\n"
    "one of this benchmark, 130 / 143 interrupted.\n";

namespace {

namespace fs = std::filesystem;
using namespace apfplan::benchmark;

struct Invocation {
  BenchmarkSpec spec;
  BenchmarkRecord head;  ///< shard and files_total; the rest comes from the run
  std::vector<std::string> command;
};

/// The inputs, the shard's files and the options, or nullopt after one line on stderr.
std::optional<Invocation> parse_invocation(const Args& args, const std::vector<std::string>& argv) {
  auto fail = [](const std::string& message) {
    std::cerr << "apfplan benchmark: " << message << "\n";
    return std::nullopt;
  };
  Invocation inv;
  auto guides = parse_guides(args.value("guides").value_or("all"));
  if (!guides) return fail(guides.error().message);
  Params defaults = default_params();
  for (const std::string& o : args.values("set")) {
    if (Status st = apply_override(defaults, o); !st)
      return fail("--set " + o + ": " + st.error().message);
  }
  if (const auto s = args.value("shard")) {
    auto shard = sweep::parse_shard(*s);
    if (!shard) return fail(shard.error().message);
    inv.head.shard = *shard;
  }
  const std::optional<int> jobs = jobs_option(args.value("jobs"), "benchmark");
  if (!jobs) return std::nullopt;
  auto files = collect_files(args.positional(), args.flag("recursive"));
  if (!files) return fail(files.error().message);
  inv.head.files_total = files->size();
  inv.spec = {shard_files(*files, inv.head.shard), *guides, args.values("set"), *jobs,
              args.value("out").value_or(""),      {}};
  inv.command = {"apfplan", "benchmark"};
  inv.command.insert(inv.command.end(), argv.begin(), argv.end());
  return inv;
}

void print_progress(const BenchmarkProgress& p, bool tty) {
  if (!tty) {
    if (!p.file_rows) return;
    const auto& rows = *p.file_rows;
    std::string solved_by;
    for (const BenchmarkRow& r : rows)
      solved_by += r.solved ? (solved_by.empty() ? "" : ", ") + r.guide : "";
    std::fprintf(stderr, "benchmark %zu/%zu: %s\n", p.files_done, p.files_total,
                 !rows.front().imported() ? rows.front().refusal.c_str()
                                          : (rows.front().file + ": solved by " +
                                             (solved_by.empty() ? "none" : solved_by))
                                                .c_str());
    return;
  }
  constexpr int kWidth = 30;
  const double share =
      p.runs_total ? static_cast<double>(p.runs_done) / static_cast<double>(p.runs_total) : 1.0;
  const int filled = static_cast<int>(share * kWidth);
  const double eta = share > 0.0 ? p.elapsed_s * (1.0 - share) / share : -1.0;
  std::fprintf(stderr, "\rbenchmark [%s%s] %zu/%zu files, %zu/%zu runs, %zu refused, %s, ETA %s   ",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), p.files_done,
               p.files_total, p.runs_done, p.runs_total, p.refused,
               duration_text(p.elapsed_s).c_str(), duration_text(eta).c_str());
  if (p.runs_done == p.runs_total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

/// benchmark.* and manifest.json into `out`, the per-guide table on stdout; the exit code.
int finish(const fs::path& out, const BenchmarkRecord& record, nlohmann::json manifest) {
  manifest["benchmark"] = {
      {"guides", record.guides},
      {"overrides", record.overrides},
      {"shard", std::to_string(record.shard.index) + "/" + std::to_string(record.shard.count)},
      {"files_total", record.files_total},
      {"rows", record.rows.size()}};
  Status st = write_benchmark(out, record);
  if (st) st = write_file_atomic(out / "manifest.json", manifest.dump(2) + "\n");
  if (!st) {
    std::cerr << "apfplan benchmark: " << st.error().message << "\n";
    return kExitFailure;
  }
  std::cout << guides_table(record).markdown() << "\n" << (out / "benchmark.md").string() << "\n";
  return kExitOk;
}

int merge_shards(const Args& args, const std::vector<std::string>& argv) {
  // What the shards ran with is in their records; an option here would be silently ignored.
  for (const char* option : {"jobs", "guides", "set", "shard"}) {
    if (args.value(option)) {
      std::cerr << "apfplan benchmark: --merge takes SHARD_DIR... and --out only (got --" << option
                << ")\n";
      return kExitUsage;
    }
  }
  if (args.flag("recursive") || args.flag("dry-run")) {
    std::cerr << "apfplan benchmark: --merge takes SHARD_DIR... and --out only\n";
    return kExitUsage;
  }
  std::vector<fs::path> dirs(args.positional().begin(), args.positional().end());
  std::vector<std::string> notes;
  auto merged = merge_records(dirs, &notes);
  if (!merged) {
    std::cerr << "apfplan benchmark: --merge: " << merged.error().message << "\n";
    return kExitUsage;
  }
  for (const std::string& n : notes)
    std::cerr << "apfplan benchmark: --merge: warning: " << n << "\n";
  std::vector<std::string> command = {"apfplan", "benchmark"};
  command.insert(command.end(), argv.begin(), argv.end());
  return finish(*args.value("out"), *merged, manifest_header(command, utc_now_iso8601(), 1));
}

/// Runs the shard's files and writes the tables; the exit code.
int run_files(Invocation& inv) {
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  inv.spec.progress = [tty](const BenchmarkProgress& p) { print_progress(p, tty); };
  if (tty) {  // the bar from the start: a first run may take a while
    BenchmarkProgress none;
    none.files_total = inv.spec.files.size();
    none.runs_total = none.files_total * inv.spec.guides.size();
    print_progress(none, tty);
  }
  const std::string start = utc_now_iso8601();
  install_interrupt_handlers();
  BenchmarkResult result = benchmark::run_benchmark(inv.spec);
  if (result.interrupted) {
    std::cerr << (tty ? "\n" : "") << "apfplan benchmark: interrupted by "
              << signal_name(interrupt_signal())
              << "; the finished runs' folders are complete, no tables written\n";
    return interrupted_exit_code(interrupt_signal());
  }
  result.record.shard = inv.head.shard;
  result.record.files_total = inv.head.files_total;
  int rc = finish(inv.spec.out, result.record, manifest_header(inv.command, start, inv.spec.jobs));
  if (!result.written) {
    std::cerr << "apfplan benchmark: " << result.written.error().message << "\n";
    rc = kExitFailure;
  }
  return rc;
}

}  // namespace

int run_benchmark(const std::vector<std::string>& argv) {
  Args args({"out", "jobs", "guides", "set", "shard"}, {"recursive", "merge", "dry-run"});
  if (!args.parse(argv)) {
    std::cerr << "apfplan benchmark: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().empty() || (!args.value("out") && !args.flag("dry-run"))) {
    std::cerr << "apfplan benchmark: need at least one DIR_OR_FILE (or SHARD_DIR with --merge) and "
                 "--out DIR (apfplan benchmark --help)\n";
    return kExitUsage;
  }
  if (args.flag("merge")) return merge_shards(args, argv);
  std::optional<Invocation> inv = parse_invocation(args, argv);
  if (!inv) return kExitUsage;
  if (args.flag("dry-run")) {
    for (const std::string& f : inv->spec.files) std::cout << f << "\n";
    return kExitOk;
  }
  return run_files(*inv);
}

}  // namespace apfplan::cli
