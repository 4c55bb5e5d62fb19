#include <iostream>

#include "app/args.h"
#include "app/cli_util.h"
#include "app/commands.h"
#include "core/render/paper_figures.h"

namespace apfplan::cli {

const char* const kRenderHelp =
    "usage: apfplan render RUN_DIR [--only NAME] [--width W] [--height H] [--scale S]\n\n"
    "Draws the paper's figures from the files of a run folder (apfplan run, reproduce; the\n"
    "cycle figures from RUN_DIR/cycles/<scenario>/<guide>[-uniform]/ as apfplan plan writes\n"
    "them) into RUN_DIR/figures/, one PNG each, and prints the path of each one written. Per\n"
    "scenario: xy_, heading_, gap_<scenario>_<obstacle>, plan_time_, longitudinal_, speed_;\n"
    "with cycles: sl_sampling_, st_sampling_, cycle_<scenario>_<folder>, speed_st_. A figure\n"
    "whose files are missing is skipped and listed on stderr.\n\n"
    "  --only NAME   only the figures whose file name contains NAME\n"
    "  --width W     image width [px] (default 1600)\n"
    "  --height H    image height [px] (default 900)\n"
    "  --scale S     fonts, lines and margins (default 1; 2 for a 3200 x 1800 print)\n\n"
    "Exit codes: 0 written, 1 a PNG could not be written, 2 bad arguments or no run folder.\n";

namespace {

bool read_size(const Args& args, const char* name, int& out) {
  const auto text = args.value(name);
  if (!text) return true;
  auto v = parse_number(name, *text);
  if (!v || *v != static_cast<int>(*v)) {
    std::cerr << "apfplan render: --" << name << ": expected a whole number of pixels, got '"
              << *text << "'\n";
    return false;
  }
  out = static_cast<int>(*v);
  return true;
}

}  // namespace

namespace {

// Renders, prints written paths to stdout and skipped figures to stderr; the exit code.
int render_figures(const std::string& run_dir, const render::RenderOptions& options,
                   const std::string& only) {
  // A folder that is not a run is bad input (2); a render error after that is a failure (1).
  const bool is_run = !render::scenario_folders(run_dir).empty();
  auto report = render::render_run(run_dir, options, only);
  if (!report) {
    std::cerr << "apfplan render: " << report.error().message << "\n";
    return is_run && render::check_options(options).ok() ? kExitFailure : kExitUsage;
  }
  for (const std::string& path : report->written) std::cout << path << "\n";
  for (const std::string& skipped : report->skipped) std::cerr << "skipped " << skipped << "\n";
  return kExitOk;
}

}  // namespace

int run_render(const std::vector<std::string>& argv) {
  Args args({"only", "width", "height", "scale"}, {});
  if (!args.parse(argv)) {
    std::cerr << "apfplan render: " << args.error() << "\n";
    return kExitUsage;
  }
  if (args.positional().size() != 1) {
    std::cerr << "apfplan render: need exactly one RUN_DIR (apfplan render --help)\n";
    return kExitUsage;
  }
  render::RenderOptions options;
  if (!read_size(args, "width", options.width) || !read_size(args, "height", options.height)) {
    return kExitUsage;
  }
  if (const auto s = args.value("scale")) {
    auto v = parse_number("scale", *s);
    if (!v) {
      std::cerr << "apfplan render: " << v.error().message << "\n";
      return kExitUsage;
    }
    options.scale = *v;
  }
  return render_figures(args.positional()[0], options, args.value("only").value_or(""));
}

}  // namespace apfplan::cli
