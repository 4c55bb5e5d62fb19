#include <iostream>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/experiment/cycle_files.h"
#include "core/sim/simulator.h"

namespace apfplan::cli {

const char* const kPlanHelp =
    "usage: apfplan plan SCENARIO --out DIR [--guide V] [--sampling MODE] [--at T]\n"
    "                    [--set KEY=VALUE]...\n\n"
    "Runs one planning cycle and writes its layers into DIR: the QP path, the DP path and its\n"
    "knots, the corridor, the guide line (and the RRT tree path), the SL samples kept and\n"
    "dropped with their potential, the field on a fine grid, the ST graph and ST samples, the\n"
    "DP and QP speed profiles, the trajectory, and cycle.json with status and stage timings.\n"
    "Column units are listed in README.md (\"Output files\").\n\n"
    "  --guide V        guide line: traditional | dp | rrt | apf (default apf; --variant,\n"
    "                   its older name, is read the same)\n"
    "  --sampling MODE  adaptive (default) | uniform\n"
    "  --at T           the cycle at simulation time T [s] of the closed loop (default 0: the\n"
    "                   scenario's initial state)\n"
    "  --set KEY=VALUE  override a registered parameter (apfplan params lists them)\n"
    "  --out DIR        output folder (created; files are replaced whole)\n\n"
    "Exit codes: 0 written, 2 bad arguments or scenario.\n";

int run_plan(const std::vector<std::string>& argv) {
  Args args({"out", "guide", "sampling", "at", "set"}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan plan: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1 || !args.value("out")) {
    std::cerr << "apfplan plan: need exactly one SCENARIO and --out DIR (apfplan plan --help)\n";
    return kExitUsage;
  }
  auto guides = parse_guides(args.value("guide").value_or("apf"));
  auto sampling = parse_sampling(args.value("sampling").value_or("adaptive"));
  Result<double> at = parse_number("at", args.value("at").value_or("0"));
  for (const Error* e : {guides ? nullptr : &guides.error(), sampling ? nullptr : &sampling.error(),
                         at ? nullptr : &at.error()}) {
    if (e) {
      std::cerr << "apfplan plan: " << e->message << "\n";
      return kExitUsage;
    }
  }
  if (guides->size() != 1 || sampling->size() != 1) {
    std::cerr << "apfplan plan: --guide and --sampling take one value each\n";
    return kExitUsage;
  }
  auto scenario = load_with_overrides(args.positional()[0], args.values("set"));
  if (!scenario) {
    std::cerr << scenario.error().message << "\n";
    return kExitUsage;
  }
  PlannerConfig config;
  config.guide = guides->front();
  config.sampling = sampling->front();
  config.keep_debug = true;
  Simulator sim(*scenario, scenario->params, config);
  PlanningInput input;
  const PlanningResult result = sim.run_until(*at, input);
  if (Status st = write_cycle_files(*args.value("out"), *scenario, result, input); !st) {
    std::cerr << "apfplan plan: " << st.error().message << "\n";
    return kExitFailure;
  }
  std::cout << scenario->name << " t=" << input.time << " s " << to_string(config.guide) << " "
            << to_string(config.sampling) << ": " << to_string(result.status) << " "
            << to_string(result.reason) << " (path "
            << to_string(result.path_source) << ", speed " << to_string(result.speed_source)
            << "), " << result.samples_kept << "/" << result.samples_total << " SL samples kept, "
            << result.ms.total << " ms -> " << *args.value("out") << "\n";
  return kExitOk;
}

}  // namespace apfplan::cli
