#pragma once

// Derivative-free tuning of planner parameters (NLopt), `apfplan.tune/1` files:
//
//   {
//     "schema": "apfplan.tune/1",
//     "name": "apf_band",
//     "description": "...",                                   optional
//     "scenarios": ["../paper_static.json"],                  as in sweep files (globs)
//     "variant": "apf",                                       one guide line
//     "sampling": "adaptive",                                 optional (default adaptive)
//     "seed": 1,                                              optional (default: each
//                                                             scenario's own)
//     "algorithm": "bobyqa",                                  bobyqa | cobyla | neldermead
//     "max_evaluations": 40,
//     "initial_step": 0.1,                                    optional, fraction of each range
//     "parameters": {
//       "path_qp.w10_base": {"from": 0.1, "to": 5, "start": 0.5, "scale": "log"},
//       "apf.d0": {}                                          {}: the registry's range
//     },
//     "weights": {"in_band": 1.0, "yaw_rate_rms": 1.0, "collision": 10.0}   optional
//   }
//
// Bounds are the registry range of each parameter or the narrower [from, to] given (checked
// to lie inside it); "start" defaults to the first scenario's value, clamped into the
// bounds. simulation.* parameters and choice parameters cannot be tuned. The optimiser works
// in unit coordinates u in [0, 1]^n (u -> from + u (to - from), or geometrically with
// "scale": "log"), so that the initial step and the tolerance (1e-4 in u) mean the same for
// every parameter; integer parameters are rounded.
//
// The objective, maximised, is the mean over the scenarios of
//   J_s = w_band B_s - w_yaw Y_s - w_collision C_s
// with B_s the mean in-band share of the lateral gap over the obstacles the ego passed
// (summary.in_band_share; 0 when it passed none), Y_s the yaw-rate RMS [rad/s] and C_s = 1
// when the ego touched an obstacle (or the run failed), else 0.
//
// Every evaluation runs its scenarios (in parallel) as runs of the same schema as a sweep,
// in DIR/sweep.sqlite, and is listed in an extra table
//   evaluations(evaluation INTEGER PRIMARY KEY, objective REAL, parameters TEXT (JSON),
//               run_ids TEXT (JSON))
// Runs already in the database are not run again: NLopt's local algorithms are
// deterministic given the start point (nlopt::srand is seeded anyway), so a rerun replays
// the same evaluations from the database and continues where a killed one stopped.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/sweep/sweep_db.h"
#include "core/sweep/sweep_spec.h"

namespace apfplan::sweep {

inline constexpr std::string_view kTuneSchema = "apfplan.tune/1";

enum class TuneAlgorithm { kBobyqa, kCobyla, kNelderMead };
std::string_view to_string(TuneAlgorithm algorithm);

struct TuneParam {
  const ParamSpec* spec = nullptr;
  double from = 0.0, to = 0.0;
  std::optional<double> start;
  ValueScale scale = ValueScale::kLinear;
};

struct TuneWeights {
  double in_band = 1.0;       ///< per unit of in-band share
  double yaw_rate_rms = 1.0;  ///< per rad/s
  double collision = 10.0;    ///< per scenario with a collision
};

struct TuneSpec {
  std::string name, description, source_path, sha256, text;
  std::vector<ScenarioEntry> scenarios;
  GuideKind variant = GuideKind::kApf;
  SamplingMode sampling = SamplingMode::kAdaptive;
  std::optional<int> seed;
  TuneAlgorithm algorithm = TuneAlgorithm::kBobyqa;
  int max_evaluations = 0;
  double initial_step = 0.1;
  std::vector<TuneParam> params;  ///< registry order
  TuneWeights weights;
};

Result<TuneSpec> load_tune(const std::filesystem::path& path);
Result<TuneSpec> parse_tune(std::string_view text, std::string_view source,
                            const std::filesystem::path& base_dir);

/// J_s of one run from its metrics (flatten_metrics names) and status.
double scenario_objective(const std::map<std::string, double>& metrics, bool collided_or_failed,
                          const TuneWeights& weights);

/// NLopt on a box: maximises f over lower <= x <= upper from `start`, at most max_evaluations
/// calls, initial step `initial_step` (per coordinate), stopping when a step changes every
/// coordinate by less than x_tolerance. Returns the best point seen (the first of equals).
struct OptimizeResult {
  std::vector<double> x;
  double f = 0.0;
  int evaluations = 0;
  std::string stop_reason;  ///< NLopt's result ("MAXEVAL_REACHED", "XTOL_REACHED", ...)
};
Result<OptimizeResult> maximize(TuneAlgorithm algorithm,
                                const std::function<double(const std::vector<double>&)>& f,
                                const std::vector<double>& lower, const std::vector<double>& upper,
                                const std::vector<double>& start, int max_evaluations,
                                std::vector<double> initial_step, double x_tolerance);

struct TuneEvaluation {
  int index = 0;
  std::vector<double> values;  ///< per TuneSpec::params
  double objective = 0.0;
  std::vector<std::string> run_ids;
  std::size_t ran = 0;  ///< runs simulated now (the others came from the database)
};

struct TuneResult {
  std::vector<TuneEvaluation> evaluations;
  std::size_t best = 0;  ///< into evaluations
  std::string stop_reason;
  /// {"planner": {"group": {"field": value}}} with the best values of the tuned parameters.
  nlohmann::json planner_block;
};

/// The database description of a tune (kind "tune").
DbInfo tune_db_info(const TuneSpec& spec);
/// The tuned parameters (the runs table's parameter columns).
std::vector<const ParamSpec*> tune_columns(const TuneSpec& spec);

/// Loads the scenarios and optimises. `on_evaluation` (optional) sees each evaluation when it
/// is done. Errors: scenarios that do not load, a database that cannot be written.
Result<TuneResult> run_tune(const TuneSpec& spec, SweepDb& db, int jobs,
                            const std::function<void(const TuneEvaluation&)>& on_evaluation = {});

}  // namespace apfplan::sweep
