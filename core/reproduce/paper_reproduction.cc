#include "core/reproduce/paper_reproduction.h"

#include <nlohmann/json.hpp>
#include <utility>

#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/experiment/cycle_files.h"
#include "core/experiment/manifest.h"
#include "core/experiment/paper_tables.h"
#include "core/experiment/run_files.h"
#include "core/experiment/tables.h"
#include "core/experiment/timing_study.h"
#include "core/render/paper_figures.h"
#include "core/sim/simulator.h"
#include "core/suite/evaluate.h"

namespace apfplan {
namespace {

constexpr double kCycleDistance = 20.0;  // [m] the key obstacle this far ahead

// The first time in a run's records at which the obstacle's centre is within `distance`
// ahead of the ego's; 0 when never.
double time_obstacle_ahead(const std::filesystem::path& run_dir, const std::string& id,
                           double distance) {
  auto ego_text = read_file(run_dir / "ego.csv", 64u << 20);
  auto obs_text = read_file(run_dir / "obstacles.csv", 256u << 20);
  if (!ego_text || !obs_text) return 0.0;
  const CsvData ego = parse_csv(*ego_text), obs = parse_csv(*obs_text);
  const auto ego_t = ego.numbers("t"), ego_s = ego.numbers("s");
  const int c_id = obs.column("id");
  const auto obs_t = obs.numbers("t"), obs_s = obs.numbers("s");
  for (std::size_t k = 0; k < obs.rows.size(); ++k) {
    if (c_id < 0 || obs.rows[k][static_cast<std::size_t>(c_id)] != id) continue;
    for (std::size_t i = 0; i < ego_t.size(); ++i) {
      if (std::abs(ego_t[i] - obs_t[k]) > 1e-9) continue;
      if (obs_s[k] - ego_s[i] <= distance) return obs_t[k];
    }
  }
  return 0.0;
}

// What the timing replays: every closed-loop run's own inputs through a planner like its own.
std::vector<ReplayJob> timing_jobs(const std::vector<RunOutcome>& outcomes) {
  std::vector<ReplayJob> jobs;
  for (const RunOutcome& o : outcomes) {
    PlannerConfig config;
    config.guide = o.job.guide;
    config.sampling = o.job.sampling;
    jobs.push_back({o.job.scenario, o.job.scenario->params, config, &o.inputs});
  }
  return jobs;
}

// The density experiment: the inputs of each scenario's improved-APF run with adaptive
// sampling (the calibrated grid), re-planned on the dense grid with both sampling modes, so
// that both plan exactly the same inputs.
std::vector<ReplayJob> density_jobs(const std::vector<RunOutcome>& outcomes) {
  std::vector<ReplayJob> jobs;
  for (const RunOutcome& o : outcomes) {
    if (o.job.guide != Guide::kApf || o.job.sampling != SamplingMode::kAdaptive) continue;
    for (const SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
      PlannerConfig config;
      config.guide = Guide::kApf;
      config.sampling = m;
      jobs.push_back({o.job.scenario, density_params(o.job.scenario->params), config, &o.inputs});
    }
  }
  return jobs;
}

// Each scenario file copied beside its runs; false after the error.
bool copy_scenarios(const ReproductionSpec& spec, ReproductionResult& result) {
  for (const Scenario& s : spec.scenarios) {
    auto bytes = read_file(s.source_path, kMaxScenarioBytes);
    Status st = bytes ? write_file_atomic(spec.out / s.name / "scenario.json", *bytes)
                      : Status(bytes.error());
    if (!st) {
      result.errors.push_back(st.error().message);
      result.stopped = true;
      return false;
    }
  }
  return true;
}

// 2 scenarios x 4 guide lines x {adaptive, uniform}, closed loop.
std::vector<RunJob> closed_loop_jobs(const ReproductionSpec& spec) {
  std::vector<RunJob> list;
  for (const Scenario& s : spec.scenarios) {
    for (const SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
      for (const Guide v : kAllGuides) list.push_back({&s, v, m, spec.timing_repeats > 0});
    }
  }
  return list;
}

// One planning cycle per scenario and guide line (and the improved APF's uniform one), for
// the figures.
void write_figure_cycles(const ReproductionSpec& spec, ReproductionResult& result) {
  for (std::size_t k = 0; k < spec.scenarios.size(); ++k) {
    const Scenario& s = spec.scenarios[k];
    const double t = time_obstacle_ahead(spec.out / s.name / "apf", kPaperScenarios[k].key_obstacle,
                                         kCycleDistance);
    std::vector<std::pair<Guide, SamplingMode>> cycles;
    for (const Guide v : kAllGuides) cycles.emplace_back(v, SamplingMode::kAdaptive);
    cycles.emplace_back(Guide::kApf, SamplingMode::kUniform);
    for (const auto& [v, m] : cycles) {
      PlannerConfig config;
      config.guide = v;
      config.sampling = m;
      Simulator sim(s, s.params, config);
      PlanningInput input;
      const PlanningResult plan = sim.run_until(t, input);
      const auto cdir = spec.out / "cycles" / s.name / guide_folder(to_string(v), to_string(m));
      if (Status st = write_cycle_files(cdir, s, plan, input); !st) {
        result.errors.push_back(st.error().message);
      }
    }
  }
}

void say(const ReproductionSpec& spec, const std::string& line) {
  if (spec.stage) spec.stage(line);
}

// The timing, on this thread alone: the runs' inputs replayed, and the density experiment.
// false when a signal stopped it.
bool time_runs(const ReproductionSpec& spec, PaperEvidence& evidence, ReproductionResult& result) {
  if (spec.timing_repeats <= 0) return true;
  say(spec, "reproduce: timing (" + std::to_string(spec.timing_repeats) + " repeats, one job)...");
  evidence.timing = time_replays(timing_jobs(result.outcomes), spec.timing_repeats);
  if (!interrupted()) {
    say(spec, "reproduce: sampling-density experiment (" + evidence.density_grid + ")...");
    evidence.density = time_replays(density_jobs(result.outcomes), spec.timing_repeats);
  }
  if (const int sig = interrupt_signal()) {
    result.interrupt_signal = sig;
    result.interrupt_message = "interrupted by " + std::string(signal_name(sig)) +
                               " during the timing; the runs' folders are complete, no tables or "
                               "manifest written";
    return false;
  }
  return true;
}

// The held-out suite, as `apfplan evaluate` runs it (results do not depend on --jobs); false
// when it was interrupted or failed.
bool evaluate_suite(const ReproductionSpec& spec, PaperEvidence& evidence,
                    ReproductionResult& result) {
  if (!spec.suite) return true;
  say(spec, "reproduce: test suite " + spec.suite->name + " (" + std::to_string(spec.suite->count) +
                " scenarios x 4 guides)...");
  auto evaluation =
      suite::write_suite_tables(*spec.suite, spec.overrides, spec.out / "tables",
                                "generalisation_test", spec.jobs, spec.out / "figures");
  if (const int sig = interrupt_signal()) {
    result.interrupt_signal = sig;
    result.interrupt_message = "interrupted by " + std::string(signal_name(sig)) +
                               " during the test suite; the runs' folders are complete, no "
                               "paper_vs_ours or manifest written";
    return false;
  }
  if (!evaluation) {
    result.errors.push_back(evaluation.error().message);
    result.stopped = true;
    return false;
  }
  evidence.generalisation = evaluation->aggregates;
  evidence.generalisation_suite = apfplan::suite::suite_title(*spec.suite);
  return true;
}

// The paper's tables and verdicts and the runs' tables; the verdict table's markdown.
std::string write_paper_tables(const ReproductionSpec& spec, const std::vector<RunMetrics>& metrics,
                               const PaperEvidence& evidence, ReproductionResult& result) {
  const double lo = evidence.gap_min, hi = evidence.gap_max;
  const std::vector<std::pair<std::string, Table>> tables = {
      {"clearance", paper_clearance_table(metrics, lo, hi)},
      {"smoothness", paper_smoothness_table(metrics)},
      {"timing", paper_timing_table(metrics, evidence.timing, evidence.time_margin_min)},
      {"sampling_density", paper_sampling_density_table(evidence.density, evidence.density_grid,
                                                        evidence.time_margin_min)},
      {"gains", paper_gains_table(metrics)},
      {"paper_vs_ours", paper_vs_ours_table(evidence)},
      {"runs", runs_table(metrics)},
      {"clearance_all", clearance_table(metrics, lo, hi)},
  };
  for (const auto& [name, table] : tables) {
    if (Status st = write_table(spec.out / "tables", name, table); !st) {
      result.errors.push_back(st.error().message);
    }
  }
  return tables[5].second.markdown();
}

void write_manifest(const ReproductionSpec& spec, const std::string& start,
                    const PaperEvidence& evidence, ReproductionResult& result) {
  std::vector<const Scenario*> ptrs;
  for (const Scenario& s : spec.scenarios) ptrs.push_back(&s);
  nlohmann::json manifest = make_manifest(ptrs, result.outcomes, spec.command, start, spec.jobs);
  manifest["timing"] = {{"jobs", 1},
                        {"repeats", spec.timing_repeats},
                        {"density_grid", evidence.density_grid},
                        {"margin_min", evidence.time_margin_min}};
  if (spec.suite) {
    manifest["test_suite"] = {{"path", spec.suite->source_path},
                              {"sha256", spec.suite->sha256},
                              {"seed", spec.suite->seed},
                              {"count", spec.suite->count}};
  }
  if (Status st = write_file_atomic(spec.out / "manifest.json", manifest.dump(2) + "\n"); !st) {
    result.errors.push_back(st.error().message);
  }
}

}  // namespace

ReproductionResult reproduce_paper(const ReproductionSpec& spec) {
  ReproductionResult result;
  const std::string start = utc_now_iso8601();
  if (!copy_scenarios(spec, result)) return result;
  const std::vector<RunJob> list = closed_loop_jobs(spec);
  result.outcomes = run_jobs(list, spec.jobs, spec.out, [&](const RunOutcome& o, int done) {
    if (spec.progress) spec.progress(o, done, list.size());
  });
  if ((result.interrupt_signal = interrupt_signal()) != 0) return result;
  std::vector<RunMetrics> metrics;
  for (const RunOutcome& o : result.outcomes) {
    if (!o.written) result.errors.push_back(o.written.error().message);
    metrics.push_back(o.metrics);
  }
  write_figure_cycles(spec, result);
  const Params& p0 = spec.scenarios.front().params;
  PaperEvidence evidence;
  evidence.runs = metrics;
  evidence.gap_min = p0.safety.gap_min;
  evidence.gap_max = p0.safety.gap_max;
  evidence.time_margin_min = p0.eval.time_margin_min;
  evidence.density_grid = density_grid_text(p0);
  if (!time_runs(spec, evidence, result) || !evaluate_suite(spec, evidence, result)) return result;
  result.paper_vs_ours_markdown = write_paper_tables(spec, metrics, evidence, result);
  write_manifest(spec, start, evidence, result);
  // Figures, from the files just written (as `apfplan render` draws them).
  auto figures = render::render_run(spec.out, render::RenderOptions{});
  if (!figures) {
    result.errors.push_back(figures.error().message);
  } else {
    result.figures = figures->written.size();
  }
  return result;
}

}  // namespace apfplan
