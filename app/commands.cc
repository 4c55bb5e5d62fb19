#include "app/commands.h"

namespace apfplan::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"validate", "check scenario files against apfplan.scenario/1", kValidateHelp, run_validate},
      {"params", "list every parameter: name, unit, default, range, doc", kParamsHelp, run_params},
  };
  return table;
}

}  // namespace apfplan::cli
