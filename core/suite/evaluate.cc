#include "core/suite/evaluate.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "core/common/build_info.h"
#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/common/interrupt.h"
#include "core/experiment/manifest.h"
#include "core/experiment/run_files.h"
#include "core/params/registry.h"
#include "core/render/generalisation_figures.h"

namespace apfplan::suite {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxTableBytes = 256u << 20;

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

std::vector<std::string> guide_names(const EvaluateOptions& options) {
  std::vector<std::string> out;
  for (const Guide v : options.guides) out.emplace_back(to_string(v));
  return out;
}

std::vector<std::string> sampling_names(const EvaluateOptions& options) {
  std::vector<std::string> out;
  for (const SamplingMode m : options.sampling) out.emplace_back(to_string(m));
  return out;
}

// The figures' series: the counted passing steps and passes of each guide folder, in the
// order the aggregates list the guides.
struct FigureData {
  std::vector<render::GuideGapSteps> steps;
  std::vector<render::GuideGapPoints> points;
  double margin_lo_m = kNaN;
};

FigureData figure_data(const Evaluation& e) {
  FigureData d;
  std::map<std::string, std::size_t> index;
  for (const GroupAggregate& a : e.aggregates) {
    if (a.group != "all") continue;
    index[a.guide] = d.steps.size();
    d.steps.push_back({a.guide, {}, {}});
    d.points.push_back({a.guide, {}, {}, a.fit});
  }
  for (const RunOutcome& o : e.outcomes) {
    const auto it = index.find(guide_folder(to_string(o.job.guide), to_string(o.job.sampling)));
    if (it == index.end()) continue;
    render::GuideGapSteps& s = d.steps[it->second];
    for (const ClearanceMetrics& c : o.metrics.obstacles) {
      if (!c.pass.counted()) continue;
      s.gap_m.insert(s.gap_m.end(), c.pass.step_gap_m.begin(), c.pass.step_gap_m.end());
      s.margin_m.insert(s.margin_m.end(), c.pass.step_margin_m.begin(), c.pass.step_margin_m.end());
      for (const double m : c.pass.step_margin_m) {
        d.margin_lo_m = std::isnan(d.margin_lo_m) ? m : std::min(d.margin_lo_m, m);
      }
    }
  }
  // The scatter from the rows as read back (the points the slope was fitted to).
  for (const PassRow& r : e.rows) {
    const auto it = index.find(r.guide);
    if (it == index.end() || r.filter != to_string(PassFilter::kCounted)) continue;
    if (!std::isfinite(r.lane_centre_gap_m) || !std::isfinite(r.gap_mean_m)) continue;
    d.points[it->second].lane_centre_gap_m.push_back(r.lane_centre_gap_m);
    d.points[it->second].mean_gap_m.push_back(r.gap_mean_m);
  }
  if (std::isnan(d.margin_lo_m)) d.margin_lo_m = default_params().safety.gap_min;
  return d;
}

nlohmann::json manifest(const sweep::SuiteSpec& suite,
                        const std::vector<stress::GeneratedScenario>& scenarios,
                        const EvaluateOptions& options, const std::vector<std::string>& overrides,
                        const Evaluation& e, const std::vector<std::string>& command_line,
                        const std::string& start_time_utc) {
  nlohmann::json sc = nlohmann::json::array();
  for (const auto& g : scenarios) {
    const Scenario& s = g.scenario;
    sc.push_back({{"name", s.name},
                  {"path", s.source_path},
                  {"sha256", s.sha256},
                  {"attempt", g.attempt},
                  {"seed", s.params.simulation.seed},
                  {"params_changed_from_defaults", params_diff_json(s.params, default_params())}});
  }
  nlohmann::json m = manifest_header(command_line, start_time_utc, options.jobs);
  const nlohmann::json rest = {{"suite",
                                {{"path", suite.source_path},
                                 {"sha256", suite.sha256},
                                 {"name", suite.name},
                                 {"generator", suite.generator},
                                 {"seed", suite.seed},
                                 {"count", suite.count},
                                 {"duration_s", suite.duration_s},
                                 {"role", to_string(suite.role)}}},
                               {"guides", guide_names(options)},
                               {"sampling", sampling_names(options)},
                               {"overrides", overrides},
                               {"default_params", params_to_json(default_params())},
                               {"scenarios", sc},
                               {"runs", run_walls(e.outcomes)}};
  m.update(rest);
  return m;
}

// A passes file's guide folder back to its job: "apf-uniform" -> apf, uniform.
bool parse_folder(const std::string& folder, Guide& guide, SamplingMode& sampling) {
  const auto dash = folder.find('-');
  const auto kind = parse_guide(folder.substr(0, dash));
  if (!kind) return false;
  guide = *kind;
  if (dash == std::string::npos) {
    sampling = SamplingMode::kAdaptive;
    return true;
  }
  if (folder.substr(dash + 1) != "uniform") return false;
  sampling = SamplingMode::kUniform;
  return true;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    out.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace

Status apply_overrides(std::vector<stress::GeneratedScenario>& scenarios,
                       const std::vector<std::string>& overrides) {
  for (auto& g : scenarios) {
    if (Status st = apply_overrides(g.scenario.params, overrides); !st) {
      // A rule broken by the result names the scenario; a bad override is the same for all.
      const bool rule = st.error().message.starts_with("--set: ");
      return Error{st.error().message + (rule ? " (scenario " + g.name + ")" : "")};
    }
  }
  return {};
}

Evaluation evaluate(const std::vector<stress::GeneratedScenario>& scenarios,
                    const EvaluateOptions& options) {
  Evaluation e;
  std::vector<RunJob> jobs;
  for (const auto& g : scenarios) {
    for (const Guide v : options.guides) {
      for (const SamplingMode m : options.sampling) jobs.push_back({&g.scenario, v, m});
    }
  }
  if (!options.runs_dir.empty()) {
    for (const auto& g : scenarios) {
      Status st = write_file_atomic(options.runs_dir / g.name / "scenario.json", g.document);
      if (!st && e.written) e.written = st;
    }
  }
  const int total = static_cast<int>(jobs.size());
  e.outcomes = run_jobs(jobs, options.jobs, options.runs_dir, [&](const RunOutcome& o, int done) {
    if (options.progress) options.progress(o, done, total);
  });
  if (interrupted()) {
    e.interrupted = true;
    return e;
  }
  std::vector<PassRow> rows;
  for (const RunOutcome& o : e.outcomes) {
    if (!o.written && e.written) e.written = o.written;
    const auto more = pass_rows(*o.job.scenario, o.metrics);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  // The aggregate is that of the rows as the passes file holds them, so that the file alone
  // reproduces it.
  e.passes_csv = pass_rows_csv(rows);
  auto back = parse_pass_rows(e.passes_csv, "generalisation_passes.csv");
  e.rows = back ? std::move(back).value() : rows;
  e.aggregates = aggregate_passes(e.rows);
  return e;
}

std::string evaluation_heading(const sweep::SuiteSpec& suite,
                               const std::vector<stress::GeneratedScenario>& scenarios,
                               const EvaluateOptions& options,
                               const std::vector<std::string>& overrides) {
  int curved = 0, lanes2 = 0, lanes3 = 0;
  std::map<std::string, int> groups;
  int crossing = 0;
  for (const auto& g : scenarios) {
    const Scenario& s = g.scenario;
    bool bent = false;
    for (const auto& seg : s.road.segments)
      bent = bent || seg.curvature != 0.0 || seg.curvature_end != 0.0;
    curved += bent;
    const int lanes = 1 + s.road.lanes_left + s.road.lanes_right;
    lanes2 += lanes == 2;
    lanes3 += lanes == 3;
    for (const ObstacleSpec& o : s.obstacles) {
      if (o.motion == MotionKind::kConstantVelocity) {
        ++crossing;
      } else {
        ++groups[std::string(to_string(obstacle_group(o)))];
      }
    }
  }
  std::string obstacles;
  for (const ObstacleGroup g : kAllObstacleGroups) {
    const auto it = groups.find(std::string(to_string(g)));
    if (it == groups.end()) continue;
    obstacles += (obstacles.empty() ? "" : ", ") + it->first + " " + std::to_string(it->second);
  }
  const int n = static_cast<int>(scenarios.size());
  return "# Generalisation over the suite " + suite.name + "\n\n" + "Suite `" + suite.source_path +
         "` (sha256 " + suite.sha256 + ", role " + std::string(to_string(suite.role)) +
         "): generator `" + suite.generator + "`, seed " + std::to_string(suite.seed) + ", " +
         std::to_string(n) + " scenarios of " + fixed(suite.duration_s, 1) + " s. Guides " +
         join(guide_names(options), ", ") + "; sampling " + join(sampling_names(options), ", ") +
         "; overrides: " + (overrides.empty() ? "none" : "`" + join(overrides, "`, `") + "`") +
         ".\n\n" + "The scenarios: " + std::to_string(n - curved) + " straight and " +
         std::to_string(curved) + " curved roads, " + std::to_string(lanes2) + " of 2 lanes and " +
         std::to_string(lanes3) + " of 3; obstacles to pass: " + obstacles + "; crossing " +
         "pedestrians and cyclists: " + std::to_string(crossing) + ".\n";
}

std::string suite_title(const sweep::SuiteSpec& suite) {
  return suite.name + ", seed " + std::to_string(suite.seed) + ", " + std::to_string(suite.count) +
         " scenarios";
}

Status write_evaluation_figures(const fs::path& dir, const std::string& base,
                                const std::string& suite_name, const Evaluation& e,
                                double gap_max_m) {
  const FigureData d = figure_data(e);
  const render::RenderOptions ro;
  if (Status st = render::gap_distribution_figure(suite_name, d.steps, gap_max_m, ro)
                      .save_png(dir / (base + "_gap_distribution.png"));
      !st) {
    return st;
  }
  return render::gap_vs_lane_centre_figure(suite_name, d.points, d.margin_lo_m, gap_max_m, ro)
      .save_png(dir / (base + "_gap_vs_lane_centre_gap.png"));
}

Status write_evaluation(const fs::path& out, const sweep::SuiteSpec& suite,
                        const std::vector<stress::GeneratedScenario>& scenarios,
                        const EvaluateOptions& options, const std::vector<std::string>& overrides,
                        const Evaluation& e, const std::vector<std::string>& command_line,
                        const std::string& start_time_utc) {
  const Params params = scenarios.empty() ? default_params() : scenarios.front().scenario.params;
  const double gap_max = params.safety.gap_max, crossing = params.planner.crossing_speed;
  const std::string md = generalisation_markdown(
      evaluation_heading(suite, scenarios, options, overrides), e.aggregates, gap_max, crossing);
  if (Status st = write_file_atomic(out / "generalisation.md", md); !st) return st;
  if (Status st =
          write_file_atomic(out / "generalisation.csv", generalisation_table(e.aggregates).csv());
      !st) {
    return st;
  }
  if (Status st = write_file_atomic(out / "generalisation_passes.csv", e.passes_csv); !st) {
    return st;
  }
  if (Status st = write_evaluation_figures(out / "figures", "generalisation", suite.name, e, gap_max);
      !st) {
    return st;
  }
  return write_file_atomic(
      out / "manifest.json",
      manifest(suite, scenarios, options, overrides, e, command_line, start_time_utc).dump(2) +
          "\n");
}

Result<Evaluation> write_suite_tables(const sweep::SuiteSpec& suite,
                                      const std::vector<std::string>& overrides,
                                      const fs::path& tables_dir, const std::string& base,
                                      int jobs, const fs::path& figures_dir) {
  auto scenarios = sweep::generate_suite(suite, jobs);
  if (!scenarios) return scenarios.error();
  if (Status st = apply_overrides(*scenarios, overrides); !st) return st.error();
  EvaluateOptions options;
  options.jobs = jobs;
  Evaluation e = evaluate(*scenarios, options);
  if (e.interrupted) {
    return Error{"interrupted by " + std::string(signal_name(interrupt_signal())) +
                 " while evaluating " + suite.source_path};
  }
  const Params params = scenarios->empty() ? default_params() : scenarios->front().scenario.params;
  const std::string md =
      generalisation_markdown(evaluation_heading(suite, *scenarios, options, overrides),
                              e.aggregates, params.safety.gap_max, params.planner.crossing_speed);
  if (Status st = write_file_atomic(tables_dir / (base + ".md"), md); !st) return st.error();
  if (Status st =
          write_file_atomic(tables_dir / (base + ".csv"), generalisation_table(e.aggregates).csv());
      !st) {
    return st.error();
  }
  if (Status st = write_file_atomic(tables_dir / (base + "_passes.csv"), e.passes_csv); !st) {
    return st.error();
  }
  if (!figures_dir.empty()) {
    if (Status st = write_evaluation_figures(figures_dir, base, suite.name, e,
                                             params.safety.gap_max);
        !st) {
      return st.error();
    }
  }
  return e;
}

namespace {

// The committed aggregate table against the one its committed passes give, cell by cell.
void compare_aggregate(const std::string& table_text, const std::vector<PassRow>& committed,
                       const fs::path& table_path, SuiteTablesCheck& check) {
  const CsvData want = parse_csv(table_text);
  const CsvData got = parse_csv(generalisation_table(aggregate_passes(committed)).csv());
  if (want.header != got.header) {
    check.mismatches.push_back(table_path.string() + ": the header differs from the table's");
    return;
  }
  if (want.rows.size() != got.rows.size()) {
    check.mismatches.push_back(table_path.string() + ": " + std::to_string(want.rows.size()) +
                               " rows, the passes give " + std::to_string(got.rows.size()));
    return;
  }
  for (std::size_t i = 0; i < want.rows.size(); ++i) {
    for (std::size_t c = 0; c < want.header.size() && c < want.rows[i].size(); ++c) {
      ++check.cells_compared;
      if (c < got.rows[i].size() && want.rows[i][c] == got.rows[i][c]) continue;
      check.mismatches.push_back(
          table_path.string() + ": row " + std::to_string(i + 2) + " (" + want.rows[i][0] + " / " +
          want.rows[i][1] + ") column '" + want.header[c] + "': committed " + want.rows[i][c] +
          ", recomputed from the passes " + (c < got.rows[i].size() ? got.rows[i][c] : "(none)"));
    }
  }
}

// The guide lines and sampling modes of the committed passes, in their usual order.
Result<EvaluateOptions> committed_options(const std::vector<PassRow>& committed,
                                          const fs::path& passes_path, int jobs) {
  EvaluateOptions options;
  options.jobs = jobs;
  options.guides.clear();
  options.sampling.clear();
  for (const PassRow& r : committed) {
    Guide v{};
    SamplingMode m{};
    if (!parse_folder(r.guide, v, m)) {
      return Error{passes_path.string() + ": unknown guide folder '" + r.guide + "'"};
    }
    if (std::find(options.guides.begin(), options.guides.end(), v) == options.guides.end()) {
      options.guides.push_back(v);
    }
    if (std::find(options.sampling.begin(), options.sampling.end(), m) == options.sampling.end()) {
      options.sampling.push_back(m);
    }
  }
  std::sort(options.guides.begin(), options.guides.end(), [](Guide a, Guide b) {
    const auto pos = [](Guide k) {
      return std::find(std::begin(kAllGuides), std::end(kAllGuides), k) - std::begin(kAllGuides);
    };
    return pos(a) < pos(b);
  });
  std::sort(options.sampling.begin(), options.sampling.end(), [](SamplingMode a, SamplingMode b) {
    return a == SamplingMode::kAdaptive && b == SamplingMode::kUniform;
  });
  return options;
}

// The committed pass rows of the re-run scenarios against the fresh run's, line by line
// (scenario-major in both: the passes file lists runs in job order).
void compare_rerun(const std::vector<PassRow>& subset, const std::string& fresh_csv,
                   const fs::path& passes_path, int first_k, SuiteTablesCheck& check) {
  const auto want_lines = lines_of(pass_rows_csv(subset));
  const auto got_lines = lines_of(fresh_csv);
  check.rows_rerun = static_cast<int>(want_lines.size()) - 1;
  if (want_lines.size() != got_lines.size()) {
    check.mismatches.push_back(passes_path.string() + ": the first " + std::to_string(first_k) +
                               " scenarios have " + std::to_string(want_lines.size() - 1) +
                               " committed rows, a fresh run gives " +
                               std::to_string(got_lines.size() - 1));
  }
  for (std::size_t i = 1; i < std::min(want_lines.size(), got_lines.size()); ++i) {
    if (want_lines[i] == got_lines[i]) continue;
    check.mismatches.push_back(passes_path.string() + ": committed row '" + want_lines[i] +
                               "', a fresh run gives '" + got_lines[i] + "'");
  }
}

}  // namespace

Result<SuiteTablesCheck> check_suite_tables(const sweep::SuiteSpec& suite,
                                            const std::vector<std::string>& overrides,
                                            const fs::path& tables_dir, const std::string& base,
                                            int first_k, int jobs) {
  const fs::path passes_path = tables_dir / (base + "_passes.csv");
  const fs::path table_path = tables_dir / (base + ".csv");
  auto passes_text = read_file(passes_path, kMaxTableBytes);
  if (!passes_text) return passes_text.error();
  auto table_text = read_file(table_path, kMaxTableBytes);
  if (!table_text) return table_text.error();
  auto committed = parse_pass_rows(*passes_text, passes_path.string());
  if (!committed) return committed.error();
  SuiteTablesCheck check;
  compare_aggregate(*table_text, *committed, table_path, check);
  // The first K scenarios, re-run with the committed guides.
  auto options = committed_options(*committed, passes_path, jobs);
  if (!options) return options.error();
  auto scenarios = sweep::generate_suite(suite, jobs, 0, first_k);
  if (!scenarios) return scenarios.error();
  if (Status st = apply_overrides(*scenarios, overrides); !st) return st.error();
  const Evaluation fresh = evaluate(*scenarios, *options);
  if (fresh.interrupted) return Error{"interrupted while re-running " + suite.source_path};
  std::set<std::string> names;
  for (const auto& g : *scenarios) names.insert(g.name);
  std::vector<PassRow> subset;
  for (const PassRow& r : *committed) {
    if (names.count(r.scenario) > 0) subset.push_back(r);
  }
  compare_rerun(subset, fresh.passes_csv, passes_path, first_k, check);
  return check;
}

}  // namespace apfplan::suite
