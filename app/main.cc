// apfplan: headless batch evaluation of the improved-APF Frenet planner (see README.md).
#include <iostream>
#include <string>
#include <vector>

#include "app/args.h"
#include "app/commands.h"
#include "core/common/build_info.h"

namespace {

void print_usage(std::ostream& out) {
  out << "usage: apfplan COMMAND [ARGS...]\n"
         "       apfplan COMMAND --help\n"
         "       apfplan --version\n\n"
         "Frenet-frame trajectory planning with an improved artificial potential field\n"
         "(Gao et al., J. Jilin Univ. Eng. Tech. Ed., 2026): run, compare and reproduce.\n\n"
         "commands:\n";
  for (const auto& command : apfplan::cli::commands()) {
    std::string name(command.name);
    name.resize(14, ' ');
    out << "  " << name << command.summary << "\n";
  }
  out << "\nExit codes: 0 success, 1 a run or check failed, 2 bad arguments or input, 130 / 143\n"
         "run, reproduce, evaluate, sweep or tune stopped by SIGINT / SIGTERM after the runs in\n"
         "flight.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    print_usage(std::cerr);
    return apfplan::cli::kExitUsage;
  }
  const std::string& first = args.front();
  if (first == "--help" || first == "-h" || first == "help") {
    print_usage(std::cout);
    return apfplan::cli::kExitOk;
  }
  if (first == "--version") {
    const auto& info = apfplan::build_info();
    std::cout << "apfplan " << info.version << " (git " << info.git_revision << ", "
              << info.build_type << ", " << info.compiler << ")\n";
    return apfplan::cli::kExitOk;
  }
  for (const auto& command : apfplan::cli::commands()) {
    if (command.name == first) {
      std::vector<std::string> rest(args.begin() + 1, args.end());
      for (const auto& a : rest) {
        if (a == "--help" || a == "-h") {
          std::cout << command.help;
          return apfplan::cli::kExitOk;
        }
        if (a == "--") break;
      }
      return command.run(rest);
    }
  }
  std::cerr << "apfplan: unknown command '" << first << "' (apfplan --help lists them)\n";
  return apfplan::cli::kExitUsage;
}
