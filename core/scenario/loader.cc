// The strict apfplan.scenario/1 loader (DESIGN.md "Scenario format"). Each block of the
// document has its own reader function (loader_detail.h); they throw scenario_json::InputError
// at the offending value, and parse_scenario turns that into the one-line Error. This file
// reads the parameters and the document; the road, the vehicles and the goal have their files.

#include <algorithm>
#include <new>
#include <string>

#include "core/common/file_io.h"
#include "core/params/registry.h"
#include "core/scenario/json_reader.h"
#include "core/scenario/loader_detail.h"
#include "core/scenario/scenario.h"

namespace apfplan {

namespace loader_detail {

namespace {

constexpr std::string_view kSchema = "apfplan.scenario/1";

bool is_name_char(char c, bool allow_dot) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || (allow_dot && c == '.');
}

}  // namespace

bool is_name(std::string_view text, bool allow_dot) {
  return !text.empty() && text.size() <= kMaxNameLength &&
         std::all_of(text.begin(), text.end(), [&](char c) { return is_name_char(c, allow_dot); });
}

namespace {

// ---- parameters

std::string param_names(std::string_view group, bool fields) {
  std::string out;
  std::string_view last;
  for (const auto& spec : param_registry()) {
    if (fields ? spec.group() != group : (spec.group() == last || spec.group() == "simulation")) {
      continue;
    }
    last = spec.group();
    if (!out.empty()) out += ", ";
    out += fields ? spec.field() : spec.group();
  }
  return out;
}

// A registered parameter from a JSON value: choices by name, the others as numbers (a bool is
// not a number); the registry checks the range.
void apply_param(const JsonReader& value, const ParamSpec& spec, Params& params) {
  Status status;
  if (spec.type == ParamType::kChoice) {
    const bool known = value.is_string() &&
                       std::find(spec.choices.begin(), spec.choices.end(),
                                 value.json().get_ref<const std::string&>()) != spec.choices.end();
    if (!known) {
      std::string names;
      for (const auto& c : spec.choices) names += (names.empty() ? "" : " | ") + std::string(c);
      value.fail("must be one of " + names + " (got " + scenario_json::describe(value.json()) +
                 ")");
    }
    status = set_param_text(params, spec.name, value.string());
  } else {
    status = set_param(params, spec.name, value.finite_number());
  }
  if (!status) {
    // The registry's message starts with the parameter's name; the pointer says it already.
    std::string message = status.error().message;
    const std::string prefix = std::string(spec.name) + ": ";
    if (message.starts_with(prefix)) message.erase(0, prefix.size());
    value.fail(message);
  }
}

void read_simulation(const JsonReader& r, Params& params) {
  r.expect_object();
  for (const auto& key : r.keys()) {
    const ParamSpec* spec = find_param("simulation." + key);
    if (spec == nullptr) {
      r.fail_at(key, "unknown key (expected one of " + param_names("simulation", true) + ")");
    }
    apply_param(r.required(key), *spec, params);
  }
}

void read_planner(const JsonReader& r, Params& params) {
  r.expect_object();
  for (const auto& group : r.keys()) {
    if (group == "simulation") {
      r.fail_at(group, "simulation parameters belong in /simulation, not in /planner");
    }
    const std::string fields = param_names(group, true);
    if (fields.empty()) {
      r.fail_at(group, "unknown parameter group (expected one of " + param_names("", false) + ")");
    }
    const JsonReader block = r.required(group);
    block.expect_object();
    for (const auto& field : block.keys()) {
      const std::string name = group + "." + field;
      const ParamSpec* spec = find_param(name);
      if (spec == nullptr) {
        block.fail_at(field, "unknown parameter '" + name + "' (expected one of " + fields + ")");
      }
      apply_param(block.required(field), *spec, params);
    }
  }
}

// check_params names the first parameter involved; point at its override if the document has
// one, else at the nearest enclosing block that exists.
void check_cross_params(const JsonReader& root, const Params& params) {
  const Status status = check_params(params);
  if (status) return;
  std::string message = status.error().message;
  const auto colon = message.find(": ");
  const std::string name = colon == std::string::npos ? "" : message.substr(0, colon);
  if (colon != std::string::npos) message.erase(0, colon + 2);
  const auto dot = name.find('.');
  const std::string group = name.substr(0, dot);
  const std::string field = dot == std::string::npos ? "" : name.substr(dot + 1);
  JsonReader at = root;
  const bool simulation = group == "simulation";
  if (const auto block = root.optional(simulation ? "simulation" : "planner")) {
    at = *block;
    if (const auto g = simulation ? block : block->optional(group); g && g->json().is_object()) {
      at = *g;
      if (const auto f = g->optional(field)) at = *f;
    }
  }
  at.fail(message);
}

// ---- the document

void check_schema(const JsonReader& root) {
  const JsonReader schema = root.required("schema");
  if (!schema.is_string() || schema.string() != kSchema) {
    schema.fail("must be \"" + std::string(kSchema) + "\" (got " +
                scenario_json::describe(schema.json()) + ")");
  }
}

Scenario read_scenario(const JsonReader& root) {
  root.expect_object();
  check_schema(root);  // before the keys: another schema has other keys
  root.check_keys({"schema", "name", "description", "road", "ego", "obstacles", "goal",
                   "commonroad", "simulation", "planner"});
  Scenario scenario;
  const JsonReader name = root.required("name");
  scenario.name = name.string();
  if (!is_name(scenario.name, false)) {
    name.fail("must be 1-64 characters of A-Z a-z 0-9 _ - (it names a results folder) (got " +
              scenario_json::describe(name.json()) + ")");
  }
  scenario.description = root.optional_string("description", "");

  const JsonReader road = root.required("road");
  scenario.road = read_road(road, scenario.reference_line);

  const JsonReader ego = root.required("ego");
  scenario.ego = read_ego(ego, scenario.reference_line);
  check_lane_fits_ego(road, scenario.road, scenario.ego);
  check_ego_in_band(ego, scenario.road, scenario.ego);
  if (const auto obstacles = root.optional("obstacles")) {
    scenario.obstacles = read_obstacles(*obstacles, scenario.reference_line, scenario.ego);
  }

  if (const auto goal = root.optional("goal")) scenario.goal = read_goal(*goal);
  if (const auto commonroad = root.optional("commonroad")) {
    scenario.commonroad = read_commonroad(*commonroad);
  }

  scenario.params = default_params();
  if (const auto simulation = root.optional("simulation")) {
    read_simulation(*simulation, scenario.params);
  }
  if (const auto planner = root.optional("planner")) read_planner(*planner, scenario.params);
  check_cross_params(root, scenario.params);
  return scenario;
}

Error make_error(std::string_view source, std::string_view pointer, std::string_view message) {
  // The path is kept whole (callers match on it); the rest is capped.
  return Error{scenario_json::sanitize(source, 4096) + ": " +
               scenario_json::sanitize(std::string(pointer) + ": " + std::string(message), 300)};
}

}  // namespace

}  // namespace loader_detail

Result<Scenario> parse_scenario(std::string_view text, std::string_view source) {
  try {
    const nlohmann::json document = scenario_json::parse_strict(text);
    Scenario scenario = loader_detail::read_scenario(scenario_json::JsonReader(document, "/"));
    scenario.source_path = std::string(source);
    scenario.sha256 = sha256_hex(text);
    return scenario;
  } catch (const scenario_json::InputError& e) {
    return loader_detail::make_error(source, e.pointer, e.message);
  } catch (const std::bad_alloc&) {
    return loader_detail::make_error(source, "/", "out of memory while loading the scenario");
  } catch (const std::exception& e) {
    return loader_detail::make_error(source, "/",
                                     std::string("internal error while loading: ") + e.what());
  }
}

Result<Scenario> load_scenario(const std::filesystem::path& path) {
  const std::string source = path.string();
  auto text = read_file(path, kMaxScenarioBytes);
  if (!text) {
    // read_file says "PATH: reason"; the reason concerns the whole document.
    std::string reason = text.error().message;
    if (reason.starts_with(source + ": ")) reason.erase(0, source.size() + 2);
    return loader_detail::make_error(source, "/", reason);
  }
  return parse_scenario(*text, source);
}

}  // namespace apfplan
