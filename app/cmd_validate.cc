#include <iostream>

#include "app/args.h"
#include "app/commands.h"
#include "core/commonroad/importer.h"
#include "core/scenario/scenario.h"

namespace apfplan::cli {

const char* const kValidateHelp =
    "usage: apfplan validate FILE...\n\n"
    "Loads each scenario file (apfplan.scenario/1) with every check a run makes: JSON syntax,\n"
    "no unknown or duplicate keys, types, ranges and units, road geometry (a regular Frenet\n"
    "frame across the drivable band), unique obstacle ids, no obstacle overlapping the ego at\n"
    "t = 0, waypoints, and planner overrides against the parameter registry.\n\n"
    "Prints 'ok NAME' on stdout for each valid file and one line 'FILE: JSON_POINTER: error'\n"
    "on stderr for each invalid one. A FILE ending in .xml is a CommonRoad scenario: it is\n"
    "imported as `apfplan import` does (its first planning problem) and checked the same way;\n"
    "its errors name the XML element ('FILE: ELEMENT_PATH: error').\n\n"
    "Exit codes: 0 all files valid, 2 any file invalid or no file given.\n";

int run_validate(const std::vector<std::string>& argv) {
  Args args({}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan validate: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().empty()) {
    std::cerr << "apfplan validate: no scenario file given (usage: apfplan validate FILE...)\n";
    return kExitUsage;
  }
  int rc = kExitOk;
  for (const auto& file : args.positional()) {
    auto scenario = is_commonroad_path(file) ? load_commonroad(file) : load_scenario(file);
    if (scenario) {
      std::cout << "ok " << scenario->name << "\n";
    } else {
      std::cerr << scenario.error().message << "\n";
      rc = kExitUsage;
    }
  }
  return rc;
}

}  // namespace apfplan::cli
