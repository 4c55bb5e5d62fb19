#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>

#include "app/args.h"
#include "app/commands.h"
#include "core/experiment/batch.h"
#include "core/stress/random_scenario.h"
#include "core/stress/stress_report.h"
#include "core/stress/stress_runner.h"

namespace apfplan::cli {

const char* const kStressHelp =
    "usage: apfplan stress --out DIR [--count N] [--seed S] [--jobs N] [--duration T]\n\n"
    "A random-scenario stress test. Generates N valid apfplan.scenario/1 documents from seed S\n"
    "(straight and curved roads of arcs and clothoids, 1-7 lanes of 2.8-4.0 m, ego and obstacle\n"
    "speeds 0-25 m/s, 0-8 obstacles of every kind and motion, about one in ten blocked, ideal\n"
    "or kinematic-bicycle tracking), each a function of (S, index, T) only; a document the\n"
    "loader rejects, or whose start is an inevitable collision (the brake test: the ego\n"
    "holding its speed and lane for 1 s, then braking at vehicle.a_emergency, still has an\n"
    "at-fault collision with an obstacle's scripted motion), is redrawn from a derived seed\n"
    "(at most 20 attempts; both kinds of redraw are counted). Runs each scenario closed-loop\n"
    "for T s with the four guide lines (traditional, dp, rrt, apf) and adaptive sampling, and\n"
    "checks every run for a crash (an exception, or malformed records) and for NaN or infinity\n"
    "in its records (ego.csv, obstacles.csv) and summary (summary.json; undefined metrics,\n"
    "written as null, excepted). Writes:\n"
    "  DIR/stress.md    what was run, the generator's statistics, the table per guide line\n"
    "                   (runs, crashes, non-finite, collisions, at-fault collisions and\n"
    "                   those with a standing obstacle, planning cycles by status, mean\n"
    "                   progress) and the failing scenarios\n"
    "  DIR/stress.csv   the table per guide line\n"
    "  DIR/failures/<crash|non_finite|collision|at_fault>/<scenario>.json   each failing\n"
    "                   scenario, as a file apfplan run replays (DIR/failures/ is replaced);\n"
    "                   at_fault: a collision that is the ego's fault, classified at its\n"
    "                   first contact as nuPlan's no_ego_at_fault_collisions does (the\n"
    "                   obstacle stands, the ego's front hits it, or it meets the ego's side\n"
    "                   while the ego is not inside one lane)\n"
    "and prints the table on stdout. The results do not depend on --jobs.\n\n"
    "  --out DIR        output folder (required)\n"
    "  --count N        scenarios (default 100)\n"
    "  --seed S         seed of the scenario set, 0 to 2^64 - 1 (default 1)\n"
    "  --jobs N         parallel scenarios (default: the number of hardware threads)\n"
    "  --duration T     simulated seconds per run, 0.1 to 3600 (default 20)\n\n"
    "Exit codes: 0 no crash and no non-finite value (collisions are reported, not failures),\n"
    "1 a crash, a non-finite value, a scenario the generator could not make, or a file that\n"
    "could not be written, 2 bad arguments.\n";

namespace {

template <class T>
bool parse_integer(const std::string& text, T& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

// --count, --seed, --jobs and --duration, or nullopt after one line on stderr.
std::optional<stress::StressOptions> parse_stress_options(const Args& args) {
  stress::StressOptions options;
  options.jobs = default_jobs();
  if (auto v = args.value("count"); v && (!parse_integer(*v, options.count) || options.count < 1)) {
    std::cerr << "apfplan stress: --count: expected a positive integer, got '" << *v << "'\n";
    return std::nullopt;
  }
  if (auto v = args.value("seed"); v && !parse_integer(*v, options.seed)) {
    std::cerr << "apfplan stress: --seed: expected an integer 0 to 2^64 - 1, got '" << *v << "'\n";
    return std::nullopt;
  }
  if (auto v = args.value("jobs"); v && (!parse_integer(*v, options.jobs) || options.jobs < 1)) {
    std::cerr << "apfplan stress: --jobs: expected a positive integer, got '" << *v << "'\n";
    return std::nullopt;
  }
  if (auto v = args.value("duration")) {
    const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), options.duration_s);
    if (ec != std::errc() || ptr != v->data() + v->size() || !(options.duration_s >= 0.1) ||
        !(options.duration_s <= 3600.0)) {
      std::cerr << "apfplan stress: --duration: expected seconds in [0.1, 3600], got '" << *v
                << "'\n";
      return std::nullopt;
    }
  }
  return options;
}

// The stress table, where each kind of failure was kept, and the verdict, on stdout.
void print_stress_summary(const stress::StressResult& result, const std::filesystem::path& out) {
  std::cout << stress::stress_table(result).markdown();
  const Table failures = stress::failures_table(result);
  for (const stress::FailureKind kind : stress::kAllFailureKinds) {
    int n = 0;
    for (const auto& row : failures.rows) n += row[1] == to_string(kind);
    if (n > 0) {
      std::cout << "\n"
                << to_string(kind) << ": " << n << " scenario" << (n == 1 ? "" : "s") << " in "
                << (out / "failures" / std::string(to_string(kind))).string() << "/";
    }
  }
  for (const auto& row : failures.rows) {
    if (row[1] == "generator") std::cout << "\ngenerator failure: " << row[3];
  }
  std::cout << "\n"
            << (out / "stress.md").string() << ": "
            << (stress::passed(result) ? "passed" : "FAILED") << "\n";
}

}  // namespace

int run_stress(const std::vector<std::string>& argv) {
  Args args({"out", "count", "seed", "jobs", "duration"}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan stress: " << args.error() << "\n";
    return kExitUsage;
  }
  if (!args.positional().empty() || !args.value("out")) {
    std::cerr << "apfplan stress: need --out DIR and no other arguments (apfplan stress --help)\n";
    return kExitUsage;
  }
  const std::optional<stress::StressOptions> options = parse_stress_options(args);
  if (!options) return kExitUsage;
  const std::filesystem::path out = *args.value("out");
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  const int count = options->count;
  const stress::StressResult result = stress::run_stress(*options, [&](int done) {
    if (!tty) return;
    std::fprintf(stderr, "\r%d/%d scenarios done   ", done, count);
    if (done == count) std::fprintf(stderr, "\n");
  });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int rc = stress::passed(result) ? kExitOk : kExitFailure;
  if (Status st = stress::write_stress_outputs(result, out); !st) {
    std::cerr << "apfplan stress: " << st.error().message << "\n";
    rc = kExitFailure;
  }
  print_stress_summary(result, out);
  std::fprintf(stderr, "%d scenarios x 4 guide lines in %.1f s with %d jobs\n", options->count,
               wall_s, options->jobs);
  return rc;
}

}  // namespace apfplan::cli
