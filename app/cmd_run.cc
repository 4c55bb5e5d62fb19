#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/common/interrupt.h"
#include "core/eval/feasibility.h"
#include "core/experiment/run_experiment.h"
#include "core/experiment/tables.h"
#include "core/render/paper_figures.h"

namespace apfplan::cli {

const char* const kRunHelp =
    "usage: apfplan run SCENARIO... --out DIR [--guides LIST] [--sampling LIST]\n"
    "                   [--set KEY=VALUE]... [--jobs N] [--render]\n"
    "                   [--planning-problem ID] [--commonroad-solution]\n\n"
    "Simulates each scenario closed-loop (simulation.duration at simulation.dt) with each\n"
    "guide line and sampling mode, and writes:\n"
    "  DIR/<scenario>/scenario.json  a copy of the scenario file (for a CommonRoad file, the\n"
    "      imported scenario)\n"
    "  DIR/<scenario>/<guide>/ego.csv, obstacles.csv, summary.json  (uniform sampling:\n"
    "      folder <guide>-uniform)\n"
    "  DIR/tables/runs, clearance, safety, collisions (.csv and .md)   all runs side by\n"
    "      side; safety: at-fault collisions, least time to collision, drivable-area and\n"
    "      speed-limit compliance; collisions: every collision event and its class\n"
    "  DIR/manifest.json   version, git revision, build, CPU, command line, start time,\n"
    "      scenario paths and sha256, the full resolved parameters and seeds\n"
    "A SCENARIO ending in .xml is a CommonRoad file (2018b or 2020a), imported in memory as\n"
    "`apfplan import` does; its summary.json says whether the planning problem's goal was\n"
    "reached (goal_reached, goal_reached_time_s) and whether the ego's states are feasible\n"
    "for CommonRoad's KS model of vehicle 2 (feasibility; a run that reaches the goal but is\n"
    "not feasible has not solved the problem). Its \"solution\" block judges the states up to\n"
    "the first step in the goal, the ones solution.xml holds (the whole run when the goal is\n"
    "not reached).\n"
    "Every file is written to a temporary name and renamed, so an interrupted run leaves no\n"
    "half-written file. Results do not depend on --jobs.\n\n"
    "  --guides LIST     comma-separated: traditional,dp,rrt,apf (default: all four;\n"
    "                    --variants, its older name, is read the same)\n"
    "  --sampling LIST   adaptive (default), uniform, or adaptive,uniform (= both)\n"
    "  --set KEY=VALUE   override a registered parameter for every scenario (repeatable;\n"
    "                    apfplan params lists them)\n"
    "  --jobs N          parallel runs (default: the number of hardware threads)\n"
    "  --render          then draw the figures into DIR/figures/ (as apfplan render DIR)\n"
    "  --planning-problem ID  for CommonRoad files: the planning problem (default: the first)\n"
    "  --commonroad-solution  also write DIR/<scenario>/<guide>/solution.xml for each run of\n"
    "                    a scenario from CommonRoad: the ego's states as a CommonRoad solution\n"
    "                    (KS states x, y, steering angle, velocity, orientation, time step;\n"
    "                    benchmark id KS2:SM1:<scenario id>:<version>)\n"
    "  --out DIR         output folder\n\n"
    "SIGINT or SIGTERM: the runs in flight finish and are written, no further run starts, no\n"
    "tables or manifest are written; exit 128 + signal (130, 143) with a one-line message. A\n"
    "second signal ends the process at once.\n\n"
    "Exit codes: 0 all runs written, 1 a file could not be written, 2 bad arguments or input,\n"
    "130 / 143 interrupted.\n";

namespace {

struct LoadedScenarios {
  std::vector<Scenario> scenarios;
  std::vector<std::string> texts;  // what scenario.json of each scenario folder holds
};

// Every SCENARIO argument with the --set overrides, no two with one name (their output folders
// would clash), each from CommonRoad when --commonroad-solution asks for solutions; nullopt
// after one line on stderr.
std::optional<LoadedScenarios> load_scenarios(const Args& args) {
  LoadedScenarios loaded;
  std::set<std::string> names;
  for (const std::string& path : args.positional()) {
    std::string text;
    auto s = load_with_overrides(path, args.values("set"), args.value("planning-problem").value_or(""),
                                 &text);
    if (!s) {
      std::cerr << s.error().message << "\n";
      return std::nullopt;
    }
    if (!names.insert(s->name).second) {
      std::cerr << path << ": /name: '" << s->name
                << "' is the name of another scenario of this run (output folders would clash)\n";
      return std::nullopt;
    }
    loaded.scenarios.push_back(std::move(s).value());
    loaded.texts.push_back(std::move(text));
  }
  for (const Scenario& s : loaded.scenarios) {
    if (args.flag("commonroad-solution") && !s.commonroad) {
      std::cerr << s.source_path
                << ": /: --commonroad-solution needs CommonRoad input (an .xml "
                   "file, or a scenario from apfplan import, with a /commonroad block)\n";
      return std::nullopt;
    }
  }
  return loaded;
}

// The experiment's spec from the arguments, or nullopt after one line on stderr.
std::optional<RunExperimentSpec> parse_run(const Args& args, const std::vector<std::string>& argv) {
  auto guides = parse_guides(args.value("guides").value_or("all"));
  auto sampling = parse_sampling(args.value("sampling").value_or("adaptive"));
  if (!guides || !sampling) {
    std::cerr << "apfplan run: " << (!guides ? guides.error() : sampling.error()).message << "\n";
    return std::nullopt;
  }
  const std::optional<int> jobs = jobs_option(args.value("jobs"), "run");
  if (!jobs) return std::nullopt;
  std::optional<LoadedScenarios> loaded = load_scenarios(args);
  if (!loaded) return std::nullopt;
  RunExperimentSpec spec;
  spec.scenarios = std::move(loaded->scenarios);
  spec.scenario_texts = std::move(loaded->texts);
  spec.guides = *guides;
  spec.sampling = *sampling;
  spec.jobs = *jobs;
  spec.solutions = args.flag("commonroad-solution");
  spec.out = *args.value("out");
  spec.command = {"apfplan", "run"};
  spec.command.insert(spec.command.end(), argv.begin(), argv.end());
  return spec;
}

// One line per run on stdout.
void print_run_line(const RunOutcome& o) {
  const RunMetrics& m = o.metrics;
  std::cout << m.scenario << " " << m.guide << " " << m.sampling << ": progress "
            << fixed(m.progress, 1) << " m, collisions " << m.collision_steps << " steps ("
            << m.safety.at_fault_collisions << " of " << m.safety.collision_events
            << " events at fault), ok/fallback/stop/emergency " << m.status_ok << "/"
            << m.status_fallback << "/" << m.status_stop << "/" << m.status_emergency
            << ", plan median " << fixed(m.timing.plan_median, 2) << " ms"
            << (m.goal_reached < 0 ? ""
                : m.goal_reached   ? ", goal reached"
                                   : ", goal not reached");
  if (o.job.scenario->commonroad) std::cout << ", " << ks2_verdict(m.solution.feasibility);
  std::cout << "\n";
}

// --render: the figures of the folder just written; the exit code.
int render_run_figures(const std::filesystem::path& out) {
  auto figures = render::render_run(out, {});
  if (!figures) {
    std::cerr << "apfplan run: " << figures.error().message << "\n";
    return kExitFailure;
  }
  for (const std::string& path : figures->written) std::cout << path << "\n";
  for (const std::string& skipped : figures->skipped) std::cerr << "skipped " << skipped << "\n";
  return kExitOk;
}

}  // namespace

int run_run(const std::vector<std::string>& argv) {
  Args args({"out", "guides", "sampling", "set", "jobs", "planning-problem"},
            {"render", "commonroad-solution"});
  if (!args.parse(argv)) {
    std::cerr << "apfplan run: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().empty() || !args.value("out")) {
    std::cerr << "apfplan run: need at least one SCENARIO and --out DIR (apfplan run --help)\n";
    return kExitUsage;
  }
  std::optional<RunExperimentSpec> spec = parse_run(args, argv);
  if (!spec) return kExitUsage;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  spec->progress = [tty](const RunOutcome& o, int done, std::size_t total) {
    if (!tty) return;
    std::fprintf(stderr, "\r%d/%zu runs done (last: %s %s %s, %.1f s)   ", done, total,
                 o.job.scenario->name.c_str(), std::string(to_string(o.job.guide)).c_str(),
                 std::string(to_string(o.job.sampling)).c_str(), o.wall_s);
    if (static_cast<std::size_t>(done) == total) std::fprintf(stderr, "\n");
  };
  install_interrupt_handlers();
  const ExperimentResult result = run_experiment(*spec);
  if (result.interrupted) {
    const int rc = report_interrupt("run", result.outcomes);
    if (tty) std::fprintf(stderr, "\n");
    return rc;
  }
  for (const std::string& e : result.errors) std::cerr << "apfplan run: " << e << "\n";
  if (result.outcomes.empty() && !result.errors.empty()) return kExitFailure;
  for (const RunOutcome& o : result.outcomes) print_run_line(o);
  int rc = result.errors.empty() ? kExitOk : kExitFailure;
  if (args.flag("render") && render_run_figures(spec->out) != kExitOk) rc = kExitFailure;
  return rc;
}

}  // namespace apfplan::cli
