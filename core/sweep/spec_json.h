#pragma once

// Reading helpers of the sweep and tune file parsers for what only those files hold: scenario
// entries, parameter values and scales (the helpers they share with suite files are in
// core/experiment/spec_json.h).

#include <cstddef>
#include <filesystem>
#include <vector>

#include "core/experiment/spec_json.h"
#include "core/params/registry.h"
#include "core/scenario/json_reader.h"
#include "core/sweep/sweep_spec.h"

namespace apfplan::sweep::spec_json {

/// A non-empty array of scenario paths or globs, relative to base_dir (see sweep_spec.h).
std::vector<ScenarioEntry> read_scenario_entries(const scenario_json::JsonReader& r,
                                                 const std::filesystem::path& base_dir);

/// A value of a registered parameter: a choice's name (its index is returned) or a number in
/// the registry's range (integral for integer parameters).
double read_param_value(const scenario_json::JsonReader& r, const ParamSpec& spec);

/// "linear" (default when absent) or "log" at key "scale" of r.
ValueScale read_scale(const scenario_json::JsonReader& r);

/// Position of a parameter in param_registry() (the order of columns and run ids).
std::size_t registry_index(const ParamSpec* spec);

}  // namespace apfplan::sweep::spec_json
