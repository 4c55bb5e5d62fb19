#include "core/stress/stress_report.h"

#include <algorithm>
#include <string_view>

#include "core/common/file_io.h"
#include "core/stress/random_scenario.h"

namespace apfplan::stress {

namespace {

// A Markdown table cell: one line, no column separator, not too long.
std::string cell(std::string text) {
  std::replace(text.begin(), text.end(), '|', '/');
  std::replace(text.begin(), text.end(), '\n', ' ');
  constexpr std::size_t kMax = 200;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

std::string count_of(int n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

// The runs of a scenario that failed in `kind`, and a line on what went wrong.
std::pair<std::string, std::string> failing_runs(const ScenarioCheck& s, FailureKind kind) {
  std::string guides, detail;
  for (const RunCheck& run : s.runs) {
    if (!has_failure(run, kind)) continue;
    const std::string name(to_string(run.guide));
    guides += (guides.empty() ? "" : ", ") + name;
    if (kind == FailureKind::kCollision) {
      detail += (detail.empty() ? "" : ", ") + name + " " + std::to_string(run.collision_steps) +
                " steps";
    } else if (kind == FailureKind::kAtFault) {
      detail += (detail.empty() ? "" : "; ") + name + ": " + run.at_fault;
    } else if (detail.empty()) {
      detail = name + ": " + (kind == FailureKind::kCrash ? run.crash : run.non_finite);
    }
  }
  return {guides, detail};
}

}  // namespace

std::vector<GuideTally> tally(const StressResult& result) {
  std::vector<GuideTally> out;
  for (const Guide kind : kAllGuides) out.push_back({std::string(to_string(kind))});
  out.push_back({"all"});
  for (const ScenarioCheck& s : result.scenarios) {
    for (std::size_t v = 0; v < s.runs.size(); ++v) {
      const RunCheck& run = s.runs[v];
      for (GuideTally* t : {&out[v], &out.back()}) {
        ++t->runs;
        t->crashes += has_failure(run, FailureKind::kCrash);
        t->non_finite += has_failure(run, FailureKind::kNonFinite);
        t->collision_runs += has_failure(run, FailureKind::kCollision);
        t->collision_steps += run.collision_steps;
        t->at_fault_runs += has_failure(run, FailureKind::kAtFault);
        t->at_fault_static_runs += run.crash.empty() && run.at_fault_static_collisions > 0;
        t->cycles_ok += run.status_ok;
        t->cycles_fallback += run.status_fallback;
        t->cycles_stop += run.status_stop;
        t->cycles_emergency += run.status_emergency;
        t->progress_sum_m += run.progress_m;
      }
    }
  }
  return out;
}

bool passed(const StressResult& result) {
  const bool generated =
      std::all_of(result.scenarios.begin(), result.scenarios.end(),
                  [](const ScenarioCheck& s) { return s.generator_error.empty(); });
  const GuideTally all = tally(result).back();
  return generated && all.crashes == 0 && all.non_finite == 0;
}

Table stress_table(const StressResult& result) {
  Table t;
  t.title = "Runs per guide line";
  t.note =
      "Crash: the run threw or returned malformed records. Non-finite: a NaN or infinity in "
      "its records (ego.csv, obstacles.csv) or summary (summary.json), undefined metrics "
      "(null) excepted. Collisions: runs with at least one collision step (reported, not a "
      "failure). At fault: runs with at least one collision that is the ego's fault, "
      "classified at its first contact as nuPlan's no_ego_at_fault_collisions does (the "
      "obstacle stands; or the ego's front hits it; or it meets the ego's side while the ego "
      "is not inside one lane), of which static: with a standing obstacle. Cycles: planning "
      "cycles by status, over all runs (emergency: braking at vehicle.a_emergency).";
  t.columns = {"guide",
               "runs",
               "crashes [runs]",
               "non-finite [runs]",
               "collisions [runs]",
               "collision steps [steps]",
               "at fault [runs]",
               "at fault, static [runs]",
               "ok [cycles]",
               "fallback [cycles]",
               "stop [cycles]",
               "emergency [cycles]",
               "ok share [%]",
               "progress mean [m]"};
  for (const GuideTally& v : tally(result)) {
    const long long cycles = v.cycles_ok + v.cycles_fallback + v.cycles_stop + v.cycles_emergency;
    t.rows.push_back(
        {v.guide, std::to_string(v.runs), std::to_string(v.crashes), std::to_string(v.non_finite),
         std::to_string(v.collision_runs), std::to_string(v.collision_steps),
         std::to_string(v.at_fault_runs), std::to_string(v.at_fault_static_runs),
         std::to_string(v.cycles_ok), std::to_string(v.cycles_fallback),
         std::to_string(v.cycles_stop), std::to_string(v.cycles_emergency),
         fixed(cycles > 0 ? 100.0 * static_cast<double>(v.cycles_ok) / static_cast<double>(cycles)
                          : kNaN,
               1),
         fixed(v.runs > 0 ? v.progress_sum_m / v.runs : kNaN, 1)});
  }
  return t;
}

Table failures_table(const StressResult& result) {
  Table t;
  t.title = "Failing scenarios";
  t.note =
      "Replay one with `apfplan run FILE --out DIR --guides GUIDE` (the file holds the "
      "duration and seed of the stress run).";
  t.columns = {"scenario", "failure", "guides", "detail", "file"};
  for (const ScenarioCheck& s : result.scenarios) {
    if (!s.generator_error.empty()) {
      t.rows.push_back({s.name, "generator", "-", cell(s.generator_error), "-"});
      continue;
    }
    for (const FailureKind kind : kAllFailureKinds) {
      const auto [guides, detail] = failing_runs(s, kind);
      if (guides.empty()) continue;
      t.rows.push_back({s.name, std::string(to_string(kind)), guides, cell(detail),
                        failure_file(kind, s.name).string()});
    }
  }
  return t;
}

std::filesystem::path failure_file(FailureKind kind, const std::string& scenario) {
  return std::filesystem::path("failures") / std::string(to_string(kind)) / (scenario + ".json");
}

std::string stress_markdown(const StressResult& result) {
  const StressOptions& o = result.options;
  int curved = 0, blocked = 0, single_lane = 0, first_try = 0, rejections = 0, generator = 0;
  int inevitable = 0, inevitable_scenarios = 0;
  int obstacles = 0, most_obstacles = 0;
  std::array<int, 5> kinds{};
  std::array<int, 4> motions{};
  for (const ScenarioCheck& s : result.scenarios) {
    if (!s.generator_error.empty()) {
      ++generator;
      rejections += kMaxAttempts;
      continue;
    }
    curved += s.curved;
    blocked += s.blocked;
    single_lane += s.lanes == 1;
    first_try += s.attempt == 0;
    rejections += s.attempt - s.inevitable;
    inevitable += s.inevitable;
    inevitable_scenarios += s.inevitable > 0;
    int n = 0;
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      kinds[k] += s.kinds[k];
      n += s.kinds[k];
    }
    for (std::size_t k = 0; k < motions.size(); ++k) motions[k] += s.motions[k];
    obstacles += n;
    most_obstacles = std::max(most_obstacles, n);
  }
  const int count = static_cast<int>(result.scenarios.size());
  std::string md = "# Stress test\n\n";
  md += count_of(count, "random scenario", "random scenarios") + " (seed " +
        std::to_string(o.seed) + "), each run closed-loop for " + fixed(o.duration_s, 1) +
        " s with the four guide lines and adaptive sampling: " +
        count_of(tally(result).back().runs, "run", "runs") + ".\n\n";
  md += "Scenarios: " + std::to_string(curved) + " curved and " +
        std::to_string(count - generator - curved) + " straight roads, " +
        std::to_string(single_lane) + " of one lane, " + std::to_string(blocked) +
        " blocked (static obstacles across the band leave no gap as wide as the ego); " +
        std::to_string(obstacles) + " obstacles, at most " + std::to_string(most_obstacles) +
        " in one scenario: ";
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    md += std::string(to_string(static_cast<ObstacleKind>(k))) + " " + std::to_string(kinds[k]) +
          ", ";
  }
  for (std::size_t k = 0; k < motions.size(); ++k) {
    md += std::string(to_string(static_cast<MotionKind>(k))) + " " + std::to_string(motions[k]) +
          (k + 1 < motions.size() ? ", " : ".\n\n");
  }
  md += "Generator: " + std::to_string(count - generator - first_try) + " of " +
        std::to_string(count) + " scenarios redrawn on the first try: " +
        std::to_string(rejections) + " documents rejected by the loader, and " +
        std::to_string(inevitable) + " (in " + std::to_string(inevitable_scenarios) +
        " scenarios) that start in an inevitable collision (the brake test: the ego holding its "
        "speed and lane for 1 s, then braking at vehicle.a_emergency, still has an at-fault "
        "collision with an obstacle's scripted motion); " + std::to_string(generator) +
        " scenarios with no document accepted in " + std::to_string(kMaxAttempts) +
        " attempts.\n\n";
  const GuideTally all = tally(result).back();
  md += "Result: " + std::string(passed(result) ? "passed" : "FAILED") + " (" +
        count_of(all.crashes, "crash", "crashes") + ", " + count_of(all.non_finite, "run", "runs") +
        " with non-finite values, " +
        count_of(generator, "generator failure", "generator failures") +
        "; collisions are reported, not failures). At-fault collisions: " +
        count_of(all.at_fault_runs, "run", "runs") + ", " +
        std::to_string(all.at_fault_static_runs) + " of them with a standing obstacle.\n\n";
  md += stress_table(result).markdown() + "\n";
  const Table failures = failures_table(result);
  if (failures.rows.empty()) {
    md += "## " + failures.title + "\n\nNone.\n";
  } else {
    md += failures.markdown();
  }
  return md;
}

Status write_stress_outputs(const StressResult& result, const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::remove_all(out / "failures", ec);
  if (ec)
    return Error{(out / "failures").string() + ": cannot remove the old failures: " + ec.message()};
  for (const ScenarioCheck& s : result.scenarios) {
    for (const FailureKind kind : kAllFailureKinds) {
      if (failing_runs(s, kind).first.empty()) continue;
      if (Status st = write_file_atomic(out / failure_file(kind, s.name), s.document); !st)
        return st;
    }
  }
  if (Status st = write_file_atomic(out / "stress.csv", stress_table(result).csv()); !st) return st;
  return write_file_atomic(out / "stress.md", stress_markdown(result));
}

}  // namespace apfplan::stress
