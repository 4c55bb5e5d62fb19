// libFuzzer target of the apfplan.sweep/1, apfplan.tune/1 and apfplan.suite/1 loaders
// (tools/fuzz.sh): the same bytes go to parse_sweep, parse_tune and parse_suite, with relative
// scenario entries taken from the shipped sweeps' folder (scenarios/sweeps), so that the shipped
// sweep files and their mutations resolve. Neither may crash or trip ASan/UBSan/LSan; an error is
// one line naming the source and a JSON pointer (invariants.h); an accepted file keeps the promises
// of sweep_spec.h and tuner.h (lists non-empty and without repeats, values finite and inside the
// registry's ranges, parameters in registry order); a small sweep is also expanded, which
// loads its scenarios and must give the promised number of runs, each with valid parameters.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>

#include "core/suite/suite_spec.h"
#include "core/sweep/spec_json.h"
#include "core/sweep/sweep_spec.h"
#include "core/sweep/tuner.h"
#include "fuzz/invariants.h"

namespace {

namespace fs = std::filesystem;
namespace sweep = apfplan::sweep;
using apfplan::fuzz::require;
using apfplan::fuzz::within;

constexpr std::string_view kSweepSource = "fuzz_sweep.json";
constexpr std::string_view kTuneSource = "fuzz_tune.json";
constexpr std::string_view kSuiteSource = "fuzz_suite.json";
// Expanding loads every scenario and builds every run: kept to small sweeps for speed.
constexpr double kMaxExpandedRuns = 256;

const fs::path& scenarios_dir() {
  static const fs::path dir = fs::path(APFPLAN_SOURCE_DIR) / "scenarios";
  return dir;
}
const fs::path& base_dir() {
  static const fs::path dir = scenarios_dir() / "sweeps";
  return dir;
}

// Scenario entries may name any path; the fuzzer is kept to scenarios/ (small files, a short
// glob), since "/*/*/*/*" would walk the whole file system. The strict loader rejects every
// document nlohmann does not parse, so those need no look.
bool entries_stay_in_scenarios(std::string_view text) {
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return true;
  const auto it = doc.find("scenarios");
  if (it == doc.end() || !it->is_array()) return true;
  const std::string inside = scenarios_dir().lexically_normal().string() + "/";
  for (const auto& entry : *it) {
    if (!entry.is_string()) continue;
    const std::string& s = entry.get_ref<const std::string&>();
    if (s.find('\0') != std::string::npos) return false;
    const std::string path = (base_dir() / s).lexically_normal().string();
    if (!path.starts_with(inside)) return false;
  }
  return true;
}

bool is_name(const std::string& text) { return sweep::spec_json::is_name(text); }

template <class T>
bool all_distinct(const std::vector<T>& values) {
  const std::set<T> distinct(values.begin(), values.end());
  return distinct.size() == values.size();
}

bool in_registry_order(const std::vector<const apfplan::ParamSpec*>& specs) {
  for (std::size_t i = 1; i < specs.size(); ++i) {
    if (!(sweep::spec_json::registry_index(specs[i - 1]) <
          sweep::spec_json::registry_index(specs[i]))) {
      return false;
    }
  }
  return true;
}

// A value as the registry takes it: inside the range, integral for integer parameters, an
// index of a choice.
void check_value(const apfplan::ParamSpec& spec, double v) {
  const std::string what = std::string(spec.name) + " = " + std::to_string(v);
  require(within(v, spec.min_value, spec.max_value), "swept value outside the registry's range",
          what);
  if (spec.type != apfplan::ParamType::kReal) {
    require(v == std::floor(v), "integer or choice value not integral", what);
  }
}

// Non-empty, and a file matched twice (by a glob and a path, say) is used once.
void check_entries(const std::vector<sweep::ScenarioEntry>& entries) {
  require(!entries.empty(), "no scenario entries");
  std::set<fs::path> files;
  for (const auto& e : entries) {
    require(!e.path.empty(), "empty scenario path");
    require(files.insert(fs::absolute(e.path).lexically_normal()).second,
            "a scenario file listed twice", e.path.string());
  }
}

double check_sweep(const sweep::SweepSpec& spec) {
  require(is_name(spec.name), "sweep name not 1-64 of [A-Za-z0-9_-]", spec.name);
  require(spec.source_path == kSweepSource, "source_path is not the source given");
  require(apfplan::fuzz::is_hex(spec.sha256, 64), "sha256 not 64 hex digits");
  check_entries(spec.scenarios);
  require(!spec.guides.empty() && all_distinct(spec.guides), "guides empty or repeated");
  require(!spec.sampling.empty() && all_distinct(spec.sampling), "sampling empty or repeated");
  require(all_distinct(spec.seeds), "repeated seeds");
  for (const int seed : spec.seeds) require(seed >= 0, "negative seed");

  std::vector<const apfplan::ParamSpec*> specs;
  bool any_drawn = false;
  double runs =
      static_cast<double>(spec.scenarios.size() * spec.guides.size() * spec.sampling.size() *
                          std::max<std::size_t>(1, spec.seeds.size()));
  for (const sweep::SweepParam& p : spec.params) {
    require(p.spec != nullptr, "parameter without a registry entry");
    require(p.spec->name != "simulation.seed", "simulation.seed among the parameters");
    specs.push_back(p.spec);
    if (p.drawn) {
      any_drawn = true;
      require(p.values.empty(), "drawn parameter with listed values", p.spec->name);
    } else {
      require(!p.values.empty(), "swept parameter without values", p.spec->name);
      require(all_distinct(p.values), "repeated values of a parameter", p.spec->name);
      runs *= static_cast<double>(p.values.size());
    }
    for (const double v : p.values) check_value(*p.spec, v);
    if (p.drawn) {
      check_value(*p.spec, p.from);
      check_value(*p.spec, p.to);
      require(p.from < p.to, "drawn range with from >= to", p.spec->name);
    }
    if (p.scale == sweep::ValueScale::kLog) {
      require(p.from > 0.0, "log scale from a value <= 0", p.spec->name);
    }
  }
  require(in_registry_order(specs), "parameters not in registry order, or repeated");
  require(any_drawn == spec.draw.has_value(), "a draw without drawn parameters, or the reverse");
  if (spec.draw) {
    require(spec.draw->samples >= 1, "draw without samples");
    runs *= static_cast<double>(spec.draw->samples);
  }
  require(runs <= static_cast<double>(sweep::kMaxRuns), "more runs than kMaxRuns accepted");
  return runs;
}

void check_plan(const sweep::SweepSpec& spec, const sweep::SweepPlan& plan, double runs) {
  require(static_cast<double>(plan.runs.size()) == runs,
          "expansion does not have the promised number of runs",
          std::to_string(plan.runs.size()) + " != " + std::to_string(runs));
  require(plan.params.size() == spec.params.size(), "plan parameters differ from the spec's");
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const sweep::SweepRun& run = plan.runs[i];
    require(run.index == i, "run index is not its position");
    require(apfplan::fuzz::is_hex(run.id, 16), "run id not 16 hex digits", run.id);
    require(run.scenario < plan.scenarios.size(), "run of a scenario that is not loaded");
    require(run.values.size() == plan.params.size(), "run values do not match the parameters");
    for (std::size_t j = 0; j < run.values.size(); ++j) check_value(*plan.params[j], run.values[j]);
    const auto scenario = sweep::run_scenario(plan, run);
    require(scenario.ok(), "run_scenario fails for a run of the expansion",
            scenario.ok() ? "" : scenario.error().message);
    apfplan::fuzz::check_params_valid(scenario->params, "run " + std::to_string(i));
  }
}

void check_tune(const sweep::TuneSpec& spec) {
  require(is_name(spec.name), "tune name not 1-64 of [A-Za-z0-9_-]", spec.name);
  require(spec.source_path == kTuneSource, "source_path is not the source given");
  if (spec.suite) {
    require(spec.scenarios.empty(), "both a suite and scenario entries");
    require(!spec.suite->empty(), "empty suite path");
  } else {
    check_entries(spec.scenarios);
  }
  require(spec.max_evaluations >= 1 && spec.max_evaluations <= 100000,
          "max_evaluations not in [1, 100000]");
  require(within(spec.initial_step, 0.0, 1.0) && spec.initial_step > 0.0,
          "initial_step not in (0, 1]");
  if (spec.seed) require(*spec.seed >= 0, "negative seed");
  require(!spec.params.empty(), "nothing to tune");
  std::vector<const apfplan::ParamSpec*> specs;
  for (const sweep::TuneParam& p : spec.params) {
    require(p.spec != nullptr, "tuned parameter without a registry entry");
    specs.push_back(p.spec);
    require(p.spec->group() != "simulation", "simulation parameter tuned", p.spec->name);
    require(p.spec->type != apfplan::ParamType::kChoice, "choice parameter tuned", p.spec->name);
    check_value(*p.spec, p.from);
    check_value(*p.spec, p.to);
    require(p.from < p.to, "tune range with from >= to", p.spec->name);
    if (p.scale == sweep::ValueScale::kLog) {
      require(p.from > 0.0, "log scale from a value <= 0", p.spec->name);
    }
    if (p.start) {
      require(within(*p.start, p.from, p.to), "start outside [from, to]", p.spec->name);
    }
  }
  require(in_registry_order(specs), "tuned parameters not in registry order, or repeated");
  const sweep::TuneWeights& w = spec.weights;
  require(within(w.in_band, 0.0, 1e9) && within(w.yaw_rate_rms, 0.0, 1e9) &&
              within(w.collision, 0.0, 1e9),
          "weight not in [0, 1e9]");
}

// What suite_spec.h promises of an accepted suite file.
void check_suite(const sweep::SuiteSpec& spec) {
  require(is_name(spec.name), "suite name not 1-64 of [A-Za-z0-9_-]", spec.name);
  require(spec.source_path == kSuiteSource, "source_path is not the source given");
  require(apfplan::fuzz::is_hex(spec.sha256, 64), "sha256 not 64 hex digits");
  require(spec.generator == "passing", "unknown generator accepted", spec.generator);
  require(spec.seed >= 0, "negative suite seed");
  require(spec.count >= 1 && spec.count <= 100000, "suite count outside 1..100000");
  require(within(spec.duration_s, 5.0, 120.0), "suite duration outside 5..120 s");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // load_sweep and load_tune refuse larger files before parsing.
  if (size > sweep::kMaxSpecBytes) return -1;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!entries_stay_in_scenarios(text)) return -1;

  const auto spec = sweep::parse_sweep(text, kSweepSource, base_dir());
  if (spec) {
    const double runs = check_sweep(*spec);
    if (runs <= kMaxExpandedRuns) {
      const auto plan = sweep::expand_sweep(*spec);
      if (plan) {
        check_plan(*spec, *plan, runs);
      } else {
        apfplan::fuzz::check_error(plan.error(), kSweepSource);
      }
    }
  } else {
    apfplan::fuzz::check_error(spec.error(), kSweepSource);
  }

  const auto tune = sweep::parse_tune(text, kTuneSource, base_dir());
  if (tune) {
    check_tune(*tune);
  } else {
    apfplan::fuzz::check_error(tune.error(), kTuneSource);
  }

  const auto suite = sweep::parse_suite(text, kSuiteSource);
  if (suite) {
    check_suite(*suite);
  } else {
    apfplan::fuzz::check_error(suite.error(), kSuiteSource);
  }
  return 0;
}
