#include "core/sweep/tuner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sqlite3.h>

#include "core/common/interrupt.h"
#include "core/suite/suite_spec.h"
#include "core/sweep/spec_json.h"
#include "core/sweep/sweep_runner.h"

namespace apfplan::sweep {

namespace {

constexpr double kUnitTolerance = 1e-4;  // of u in [0, 1]: far below any parameter's effect

double to_unit(const TuneParam& p, double v) {
  const double u = p.scale == ValueScale::kLog ? std::log(v / p.from) / std::log(p.to / p.from)
                                               : (v - p.from) / (p.to - p.from);
  return std::clamp(u, 0.0, 1.0);
}

// Kept to 10 significant digits (round_significant), so that the start value maps back to
// itself through exp(log(.)).
double from_unit(const TuneParam& p, double u) {
  const double v = map_unit(std::clamp(u, 0.0, 1.0), p.from, p.to, p.scale);
  if (p.spec->type == ParamType::kInteger) return std::clamp(std::round(v), p.from, p.to);
  return std::clamp(round_significant(v, 10), p.from, p.to);
}

nlopt::algorithm nlopt_algorithm(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::kBobyqa:
      return nlopt::LN_BOBYQA;
    case TuneAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
    case TuneAlgorithm::kNelderMead:
      return nlopt::LN_NELDERMEAD;
  }
  return nlopt::LN_BOBYQA;
}

struct Objective {
  const std::function<double(const std::vector<double>&)>* f;
  OptimizeResult* best;
  bool any = false;
};

double nlopt_objective(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  auto* o = static_cast<Objective*>(data);
  const double f = (*o->f)(x);
  ++o->best->evaluations;
  if (!o->any || f > o->best->f) {
    o->any = true;
    o->best->f = f;
    o->best->x = x;
  }
  return f;
}

Status record_evaluation(const SweepDb& db, int index, double objective, const std::string& values,
                         const std::string& run_ids) {
  sqlite3_stmt* stmt = nullptr;
  const char* sql = "INSERT OR REPLACE INTO evaluations VALUES (?, ?, ?, ?)";
  if (sqlite3_prepare_v2(db.handle(), sql, -1, &stmt, nullptr) != SQLITE_OK) {
    return Error{db.path().string() + ": " + sqlite3_errmsg(db.handle())};
  }
  sqlite3_bind_int(stmt, 1, index);
  sqlite3_bind_double(stmt, 2, objective);
  sqlite3_bind_text(stmt, 3, values.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 4, run_ids.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) return Error{db.path().string() + ": " + sqlite3_errmsg(db.handle())};
  return {};
}

}  // namespace


double scenario_objective(const std::map<std::string, double>& metrics, bool collided_or_failed,
                          const TuneWeights& w, TuneObjective objective) {
  const auto get = [&](const char* name) {
    const auto it = metrics.find(name);
    return it == metrics.end() || !std::isfinite(it->second) ? 0.0 : it->second;
  };
  const char* const share =
      objective == TuneObjective::kBandEq4 ? "band_eq4.in_share" : "summary.in_band_share";
  return w.in_band * get(share) -
         w.yaw_rate_rms * get("smoothness.yaw_rate_rms_radps") -
         (collided_or_failed ? w.collision : 0.0);
}

Result<OptimizeResult> maximize(TuneAlgorithm algorithm,
                                const std::function<double(const std::vector<double>&)>& f,
                                const std::vector<double>& lower, const std::vector<double>& upper,
                                const std::vector<double>& start, int max_evaluations,
                                std::vector<double> initial_step, double x_tolerance) {
  const std::size_t n = start.size();
  OptimizeResult best;
  Objective objective{&f, &best};
  try {
    nlopt::srand(1);  // none of the three draws random numbers; this keeps it so if one did
    nlopt::opt opt(nlopt_algorithm(algorithm), static_cast<unsigned>(n));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_max_objective(nlopt_objective, &objective);
    opt.set_maxeval(max_evaluations);
    opt.set_xtol_abs(std::vector<double>(n, x_tolerance));
    opt.set_initial_step(initial_step);
    std::vector<double> x = start;
    double fx = 0.0;
    const nlopt::result r = opt.optimize(x, fx);
    best.stop_reason = nlopt_result_to_string(static_cast<nlopt_result>(r));
  } catch (const nlopt::roundoff_limited&) {
    best.stop_reason = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    best.stop_reason = "FORCED_STOP";
  } catch (const std::exception& e) {
    if (!objective.any) return Error{std::string("NLopt: ") + e.what()};
    best.stop_reason = std::string("FAILURE (") + e.what() + ")";
  }
  if (!objective.any) return Error{"NLopt stopped before evaluating the objective"};
  return best;
}

Result<std::vector<Scenario>> tune_scenarios(const TuneSpec& spec, int jobs) {
  if (!spec.suite) return load_scenarios(spec.scenarios, spec.source_path);
  auto suite = load_suite(*spec.suite);
  if (!suite) return spec_json::make_error(spec.source_path, "/suite", suite.error().message);
  if (suite->role == SuiteRole::kTest) {
    return spec_json::make_error(
        spec.source_path, "/suite",
        suite->source_path + " is a test suite (role test): tuning on it would fit the "
                             "held-out scenarios; tune on a training suite");
  }
  auto scenarios = suite_scenarios(*suite, jobs);
  if (!scenarios) return spec_json::make_error(spec.source_path, "/suite", scenarios.error().message);
  return scenarios;
}

DbInfo tune_db_info(const TuneSpec& spec, std::optional<std::size_t> scenario_count) {
  return spec_db_info("tune", spec,
                      static_cast<std::size_t>(spec.max_evaluations) *
                          scenario_count.value_or(spec.scenarios.size()),
                      tune_columns(spec));
}

std::vector<const ParamSpec*> tune_columns(const TuneSpec& spec) {
  std::vector<const ParamSpec*> out;
  for (const TuneParam& p : spec.params) out.push_back(p.spec);
  return out;
}

namespace {

Status create_evaluations_table(SweepDb& db) {
  return db.exec(
      "CREATE TABLE IF NOT EXISTS evaluations (evaluation INTEGER PRIMARY KEY, objective "
      "REAL NOT NULL, parameters TEXT NOT NULL, run_ids TEXT NOT NULL);");
}

// The optimiser's start in [0, 1]^n: each parameter's start value, else the first scenario's
// value clamped into its range.
std::vector<double> unit_start(const TuneSpec& spec, const Params& first_scenario) {
  const std::size_t n = spec.params.size();
  std::vector<double> start(n);
  for (std::size_t j = 0; j < n; ++j) {
    const TuneParam& p = spec.params[j];
    const double v0 = p.start ? *p.start : std::clamp(p.spec->get(first_scenario), p.from, p.to);
    start[j] = to_unit(p, v0);
  }
  return start;
}

// Appends the runs of evaluation e (one per scenario, at e.values) to the plan, their ids to
// e.run_ids; returns their indices into plan.runs.
std::vector<std::size_t> add_evaluation_runs(const TuneSpec& spec, SweepPlan& plan,
                                             TuneEvaluation& e) {
  std::vector<std::size_t> indices;
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
    SweepRun run;
    run.index = static_cast<std::size_t>(e.index) * plan.scenarios.size() + s;
    run.scenario = s;
    run.guide = spec.guide;
    run.sampling = spec.sampling;
    run.seed = spec.seed ? *spec.seed : plan.scenarios[s].params.simulation.seed;
    run.values = e.values;
    run.id = run_id(plan.scenarios[s].sha256, run.guide, run.sampling, run.seed, plan.params,
                    run.values);
    e.run_ids.push_back(run.id);
    indices.push_back(plan.runs.size());
    plan.runs.push_back(std::move(run));
  }
  return indices;
}

// The evaluation's objective: the mean of scenario_objective over its runs.
Result<double> mean_objective(const TuneSpec& spec, const SweepDb& db,
                              const std::vector<std::string>& run_ids) {
  double sum = 0.0;
  for (const std::string& id : run_ids) {
    auto metrics = db.metrics_of(id);
    if (!metrics) return metrics.error();
    // A run without metrics failed; collision_steps > 0 means it touched an obstacle.
    const auto c = metrics->find("collision_steps");
    const bool bad = metrics->empty() || (c != metrics->end() && c->second > 0.0);
    sum += scenario_objective(*metrics, bad, spec.weights, spec.objective);
  }
  return sum / static_cast<double>(run_ids.size());
}

// The evaluations table's parameters column: {"name": value} of the tuned parameters.
std::string values_json(const TuneSpec& spec, const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t j = 0; j < spec.params.size(); ++j) {
    out[std::string(spec.params[j].spec->name)] = values[j];
  }
  return out.dump();
}

// The first of the evaluations with the greatest objective.
std::size_t best_evaluation(const std::vector<TuneEvaluation>& evaluations) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < evaluations.size(); ++i) {
    if (evaluations[i].objective > evaluations[best].objective) best = i;
  }
  return best;
}

// TuneResult::planner_block: the evaluation's values by registry group and field.
nlohmann::json planner_block(const TuneSpec& spec, const TuneEvaluation& best) {
  nlohmann::json planner = nlohmann::json::object();
  for (std::size_t j = 0; j < spec.params.size(); ++j) {
    const ParamSpec& p = *spec.params[j].spec;
    nlohmann::json value = best.values[j];
    if (p.type == ParamType::kInteger) value = std::llround(best.values[j]);
    planner[std::string(p.group())][std::string(p.field())] = value;
  }
  return {{"planner", planner}};
}

}  // namespace

Result<TuneResult> run_tune(const TuneSpec& spec, SweepDb& db, int jobs,
                            const std::function<void(const TuneEvaluation&)>& on_evaluation) {
  SweepPlan plan;
  auto scenarios = tune_scenarios(spec, jobs);
  if (!scenarios) return scenarios.error();
  plan.scenarios = std::move(scenarios).value();
  plan.params = tune_columns(spec);
  if (Status st = create_evaluations_table(db); !st) return st.error();

  const std::size_t n = spec.params.size();
  const std::vector<double> start = unit_start(spec, plan.scenarios.front().params);
  const std::vector<double> lower(n, 0.0), upper(n, 1.0);

  TuneResult result;
  Status failure;  // a database error: stops the optimiser (forced_stop) and is returned
  const auto evaluate = [&](const std::vector<double>& u) -> double {
    if (!failure) throw nlopt::forced_stop();
    TuneEvaluation e;
    e.index = static_cast<int>(result.evaluations.size());
    for (std::size_t j = 0; j < n; ++j) e.values.push_back(from_unit(spec.params[j], u[j]));
    const std::vector<std::size_t> indices = add_evaluation_runs(spec, plan, e);
    RunnerOptions options;
    options.jobs = jobs;
    const RunnerResult ran = run_sweep_plan(plan, indices, db, options);
    if (!ran.written) {
      failure = ran.written;
      throw nlopt::forced_stop();
    }
    if (const int sig = interrupt_signal()) {
      // The runs that finished are recorded; the same command replays them and continues.
      failure = Error{std::string("interrupted by ") + signal_name(sig) +
                      "; the finished runs are recorded, rerun the same command to continue"};
      throw nlopt::forced_stop();
    }
    e.ran = ran.progress.done - ran.progress.skipped;
    const Result<double> objective = mean_objective(spec, db, e.run_ids);
    if (!objective) {
      failure = objective.error();
      throw nlopt::forced_stop();
    }
    e.objective = *objective;
    if (Status st = record_evaluation(db, e.index, e.objective, values_json(spec, e.values),
                                      nlohmann::json(e.run_ids).dump());
        !st) {
      failure = st;
      throw nlopt::forced_stop();
    }
    if (on_evaluation) on_evaluation(e);
    result.evaluations.push_back(std::move(e));
    return result.evaluations.back().objective;
  };

  auto optimum = maximize(spec.algorithm, evaluate, lower, upper, start, spec.max_evaluations,
                          std::vector<double>(n, spec.initial_step), kUnitTolerance);
  if (!failure) return failure.error();
  if (!optimum) return optimum.error();
  result.stop_reason = optimum->stop_reason;
  result.best = best_evaluation(result.evaluations);
  result.planner_block = planner_block(spec, result.evaluations.at(result.best));
  return result;
}

}  // namespace apfplan::sweep
