#pragma once

// Sweep files (`apfplan.sweep/1`) and their expansion into runs.
//
//   {
//     "schema": "apfplan.sweep/1",
//     "name": "nightly",                          1-64 of [A-Za-z0-9_-]
//     "description": "...",                       optional
//     "scenarios": ["../paper_*.json", "../s_curve.json"],
//     "guides": ["apf", "traditional"],         or "all"; default ["apf"]
//     "sampling": ["adaptive"],                   or "both"; default ["adaptive"]
//     "seeds": [1, 2, 3],                         or {"from": 1, "to": 10}; default: each
//                                                 scenario's own simulation.seed
//     "parameters": {
//       "apf.d0": [30, 40, 50],                            a list of values
//       "path_qp.w10_gain": {"from": 5, "to": 40, "steps": 8, "scale": "log"},  a range
//       "dp_path.w5": {"from": 0.1, "to": 2.0},            drawn (needs "draw")
//       "simulation.duration": [8]                         one value: a fixed override
//     },
//     "draw": {"method": "latin_hypercube", "samples": 20, "seed": 7}   or "uniform"
//   }
//
// Scenario entries are paths relative to the sweep file's folder; an entry with * ? or [ is
// a glob (sorted; it must match at least one file). A file matched twice is used once.
// Parameters are registry names (apfplan params); values are checked against the registry
// ranges, choice parameters take a list of their names, integer ones integral values.
// simulation.seed is swept with "seeds", not "parameters". "scale" is "linear" (default) or
// "log" (from, to > 0). A range's values are from + k (to - from) / (steps - 1) (or evenly in
// log10), integer parameters rounded. A drawn parameter takes coordinate j of each point of
// the draw (unit_design over the drawn parameters in registry order, so adding a list
// parameter does not change the draw) mapped onto [from, to], rounded to 10 significant
// digits (integers to the nearest integer).
//
// The runs are the Cartesian product scenarios x guides x sampling x seeds x (the values
// of every list or range parameter) x (the draw's samples, when some parameter is drawn), in
// that order (the first listed factor varies slowest; parameters in registry order). Each
// run gets the scenario's parameters with the seed and the swept values applied on top, and
// check_params must hold for every one of them.
//
// Errors are one line, "SWEEP_FILE: JSON_POINTER: what was wrong (got ...)", with the same
// strict JSON rules as scenario files (no duplicate or unknown keys, depth, size).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/field/sampling_grid.h"
#include "core/params/registry.h"
#include "core/path/guide_line.h"
#include "core/scenario/scenario.h"
#include "core/sweep/sweep_design.h"

namespace apfplan::sweep {

inline constexpr std::string_view kSweepSchema = "apfplan.sweep/1";
/// A sweep expanding to more runs than this is rejected (a typo in "steps", most likely).
inline constexpr std::size_t kMaxRuns = 2'000'000;

/// One swept parameter.
struct SweepParam {
  const ParamSpec* spec = nullptr;
  bool drawn = false;          ///< a {"from", "to"} without steps: taken from the draw
  std::vector<double> values;  ///< list or range (choices: the index of each name)
  double from = 0.0, to = 0.0;  ///< ranges and draws
  ValueScale scale = ValueScale::kLinear;
};

struct DrawSpec {
  DrawMethod method = DrawMethod::kLatinHypercube;
  std::size_t samples = 0;
  std::uint64_t seed = 0;
};

/// A scenario file of a sweep and the /scenarios entry that named it (a glob names several).
struct ScenarioEntry {
  std::filesystem::path path;
  std::size_t entry = 0;
};

/// A parsed sweep file (scenarios resolved to paths, not yet loaded).
struct SweepSpec {
  std::string name, description;
  std::string source_path;  ///< as given
  std::string sha256;       ///< of the file's bytes
  std::string text;         ///< the file's bytes (stored in the results database)
  std::vector<ScenarioEntry> scenarios;
  std::vector<Guide> guides;
  std::vector<SamplingMode> sampling;
  std::vector<int> seeds;   ///< empty: each scenario's own simulation.seed
  std::vector<SweepParam> params;  ///< registry order
  std::optional<DrawSpec> draw;
};

Result<SweepSpec> load_sweep(const std::filesystem::path& path);
/// As load_sweep from text; `source` names it in errors and relative scenario paths are taken
/// from `base_dir`.
Result<SweepSpec> parse_sweep(std::string_view text, std::string_view source,
                              const std::filesystem::path& base_dir);

/// One run of an expansion: which scenario, guide, sampling and seed, and one value per
/// swept parameter (SweepPlan::params order; a choice's index).
struct SweepRun {
  std::size_t index = 0;     ///< position in the expansion
  std::string id;            ///< run_id()
  std::size_t scenario = 0;  ///< into SweepPlan::scenarios
  Guide guide = Guide::kApf;
  SamplingMode sampling = SamplingMode::kAdaptive;
  int seed = 0;
  std::vector<double> values;
};

/// What the runner needs: the loaded scenarios, the swept parameters (the runs table's
/// parameter columns, registry order) and the runs.
struct SweepPlan {
  std::vector<Scenario> scenarios;
  std::vector<const ParamSpec*> params;
  std::vector<SweepRun> runs;
};

/// Loads scenario files (of a sweep or tune file `source`), checking that no two have the same
/// content or the same name; errors name `source` and the /scenarios entry.
Result<std::vector<Scenario>> load_scenarios(const std::vector<ScenarioEntry>& entries,
                                             std::string_view source);

/// Loads the scenarios and lists every run (with its id), checking each run's parameters.
/// Errors name the sweep file and the pointer of the entry at fault.
Result<SweepPlan> expand_sweep(const SweepSpec& spec);

/// A parameter value as it enters run ids: a choice's name, an integer's digits, otherwise
/// the shortest text that reads back as the same double (std::to_chars).
std::string canonical_value(const ParamSpec& spec, double value);

/// The first 16 hex digits of the sha256 of
///   "apfplan.run/1\nscenario_sha256=H\nvariant=V\nsampling=S\nseed=N\n" + "NAME=VALUE\n"...
/// with one NAME=VALUE line per swept parameter in registry order (canonical_value). Equal
/// for the same scenario bytes, guide, sampling, seed and parameter values, whatever sweep
/// or tune file asked for the run and wherever it sits in an expansion.
std::string run_id(std::string_view scenario_sha256, Guide guide, SamplingMode sampling, int seed,
                   const std::vector<const ParamSpec*>& params, const std::vector<double>& values);

/// The scenario of one run: a copy of the plan's scenario with simulation.seed and the swept
/// values set (they were checked by expand_sweep, so this cannot fail for its runs).
Result<Scenario> run_scenario(const SweepPlan& plan, const SweepRun& run);

/// --shard I/N: the runs whose expansion index is I - 1 modulo N (1 <= I <= N). Index-based so
/// that shards differ in size by at most one run; the same sweep file always splits the same.
struct Shard {
  std::size_t index = 1, count = 1;
  bool contains(std::size_t run_index) const { return run_index % count == index - 1; }
};
/// "I/N" with 1 <= I <= N, else an error naming the expected form.
Result<Shard> parse_shard(std::string_view text);

}  // namespace apfplan::sweep
