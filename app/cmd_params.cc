#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/args.h"
#include "app/commands.h"
#include "core/params/registry.h"

namespace apfplan::cli {

const char* const kParamsHelp =
    "usage: apfplan params [--json]\n\n"
    "Prints the parameter registry: every planner, field, sampling, solver, safety and\n"
    "simulation parameter with its unit, default, valid range (inclusive) and a doc line.\n"
    "These names are what scenario 'planner' blocks, --set KEY=VALUE and sweep files use.\n\n"
    "  --json   one JSON array of {name, unit, type, default, min, max, choices, doc}\n";

namespace {

std::string range_of(const ParamSpec& spec) {
  if (spec.type == ParamType::kChoice) {
    std::string out;
    for (const auto& c : spec.choices) {
      if (!out.empty()) out += '|';
      out.append(c.data(), c.size());
    }
    return out;
  }
  Params p = default_params();
  spec.set(p, spec.min_value);
  std::string lo = format_param(spec, p);
  spec.set(p, spec.max_value);
  std::string out = "[";
  out += lo;
  out += ", ";
  out += format_param(spec, p);
  out += ']';
  return out;
}

// The registry as JSON rows: name, unit, doc, type, default and range or choices.
nlohmann::json registry_json(const Params& defaults) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& spec : param_registry()) {
    nlohmann::json row = {{"name", spec.name}, {"unit", spec.unit}, {"doc", spec.doc}};
    switch (spec.type) {
      case ParamType::kReal:
        row["type"] = "real";
        row["default"] = spec.default_value;
        row["min"] = spec.min_value;
        row["max"] = spec.max_value;
        break;
      case ParamType::kInteger:
        row["type"] = "integer";
        row["default"] = static_cast<long long>(spec.default_value);
        row["min"] = static_cast<long long>(spec.min_value);
        row["max"] = static_cast<long long>(spec.max_value);
        break;
      case ParamType::kChoice:
        row["type"] = "choice";
        row["default"] = format_param(spec, defaults);
        row["choices"] = nlohmann::json::array();
        for (const auto& c : spec.choices) row["choices"].push_back(std::string(c));
        break;
    }
    out.push_back(row);
  }
  return out;
}

// The registry as an aligned text table on stdout.
void print_registry(const Params& defaults) {
  std::size_t w_name = 4, w_unit = 4, w_def = 7, w_range = 5;
  for (const auto& spec : param_registry()) {
    w_name = std::max(w_name, spec.name.size());
    w_unit = std::max(w_unit, spec.unit.size());
    w_def = std::max(w_def, format_param(spec, defaults).size());
    w_range = std::max(w_range, range_of(spec).size());
  }
  auto pad = [](std::string s, std::size_t w) {
    s.resize(std::max(w, s.size()), ' ');
    return s;
  };
  std::cout << pad("name", w_name) << "  " << pad("unit", w_unit) << "  " << pad("default", w_def)
            << "  " << pad("range", w_range) << "  doc\n";
  for (const auto& spec : param_registry()) {
    std::cout << pad(std::string(spec.name), w_name) << "  " << pad(std::string(spec.unit), w_unit)
              << "  " << pad(format_param(spec, defaults), w_def) << "  "
              << pad(range_of(spec), w_range) << "  " << spec.doc << "\n";
  }
}

}  // namespace

int run_params(const std::vector<std::string>& argv) {
  Args args({}, {"json"});
  if (!args.parse(argv) || !args.positional().empty()) {
    std::cerr << "apfplan params: "
              << (args.error().empty() ? "takes no positional arguments" : args.error()) << "\n";
    return kExitUsage;
  }
  const Params defaults = default_params();
  if (args.flag("json")) {
    std::cout << registry_json(defaults).dump(2) << "\n";
  } else {
    print_registry(defaults);
  }
  return kExitOk;
}

}  // namespace apfplan::cli
