// The benchmark's tables: per file and guide, per guide, and the reasons of non-ok cycles.
#include <algorithm>
#include <cmath>

#include "core/benchmark/benchmark.h"
#include "core/eval/metrics.h"
#include "core/planner/planner.h"

namespace apfplan::benchmark {

namespace {

std::string yes_no(bool b) { return b ? "yes" : "no"; }

/// A share as a percentage; one that is not whole never reads "100.0 %" (solved asks for 1).
std::string share_cell(double share) {
  const std::string text = percent(share, 1);
  return share < 1.0 && text == "100.0 %" ? "99.9 %" : text;
}

std::string share_of(std::size_t count, std::size_t of) {
  return of == 0 ? "-" : share_cell(static_cast<double>(count) / static_cast<double>(of));
}

std::string feasible_cell(const BenchmarkRow& r) {
  if (!r.feasibility.checked) return "not checked";
  if (r.feasibility.feasible) return "yes";
  if (!r.feasibility.first) return "no";
  const FeasibilityViolation& v = *r.feasibility.first;
  return "no (" + v.what + " " + fixed(v.value, 3) + ", limit " + fixed(v.limit, 3) + ", at " +
         fixed(v.t, 2) + " s)";
}

/// "qp_infeasible 12, rrt_unsolved 3": most severe reason first (PlanReason's order).
std::string reasons_cell(const std::map<std::string, int>& reasons) {
  std::string out;
  for (const PlanReason reason : kAllPlanReasons) {
    const auto it = reasons.find(std::string(to_string(reason)));
    if (it == reasons.end()) continue;
    out += (out.empty() ? "" : ", ") + it->first + " " + std::to_string(it->second);
  }
  return out.empty() ? "-" : out;
}

std::vector<std::string> run_cells(const BenchmarkRow& r) {
  const SolvedEvidence& e = r.evidence;
  return {yes_no(r.solved),
          yes_no(e.goal_reached),
          e.goal_reached ? fixed(e.goal_reached_time, 2) : "-",
          fixed(e.goal_t_from, 2) + "-" + fixed(e.goal_t_to, 2),
          fixed(e.solution_t_end, 2),
          std::to_string(e.collision_steps),
          std::to_string(r.collision_events),
          std::to_string(r.at_fault_collisions),
          std::to_string(r.collision_events - r.at_fault_collisions),
          std::to_string(r.rear_contacts),
          share_cell(e.drivable_area_share),
          feasible_cell(r),
          fixed(r.ttc_min_s, 2),
          std::to_string(r.ok_cycles),
          std::to_string(r.cycles),
          share_of(static_cast<std::size_t>(r.ok_cycles), static_cast<std::size_t>(r.cycles)),
          reasons_cell(r.non_ok_reasons),
          r.non_finite.empty() ? "yes" : r.non_finite,
          fixed(r.plan_median_ms, 3),
          fixed(r.plan_p99_ms, 3),
          fixed(r.wall_s, 2)};
}

const std::vector<std::string>& files_columns() {
  static const std::vector<std::string> columns = {"file",
                                                   "guide",
                                                   "imported",
                                                   "import warnings",
                                                   "solved",
                                                   "goal reached",
                                                   "goal reached at [s]",
                                                   "goal interval [s]",
                                                   "solution ends at [s]",
                                                   "collision steps",
                                                   "collision events",
                                                   "at-fault collisions",
                                                   "not-at-fault collisions",
                                                   "rear contacts",
                                                   "drivable area [%]",
                                                   "feasible",
                                                   "TTC min [s]",
                                                   "ok cycles",
                                                   "cycles",
                                                   "ok share [%]",
                                                   "non-ok reasons [cycles]",
                                                   "finite",
                                                   "plan median [ms]",
                                                   "plan p99 [ms]",
                                                   "wall [s]"};
  return columns;
}

double median_of(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  return quantile(std::move(values), 0.5);
}

}  // namespace

bool is_timing_column(const std::string& column) {
  return column.ends_with("[ms]") || column == "wall [s]";
}

Table files_table(const std::vector<BenchmarkRow>& rows) {
  Table t{
      .title = "Per file and guide",
      .note =
          "Solved (CommonRoad's meaning): the goal reached inside its time interval, no "
          "collision step, the ego inside the drivable area at every step, and feasible "
          "for the KS model of vehicle 2 (KS2), all judged on the solution: the states "
          "up to the first step in the goal, as solution.xml holds them (the whole run "
          "when the goal is not reached; reading 59). Collision steps, drivable area and "
          "feasible are the solution's; collision events, contacts, TTC and cycles are "
          "the whole run's, to the goal's last time step. A file the importer refuses is one row "
          "per guide with the refusal. Not-at-fault collisions: rear contacts (a "
          "recorded car that does not react to the ego closed on it from behind), a "
          "moving obstacle meeting the side of an ego keeping its lane, or any contact "
          "while the ego stands. TTC min: least time to collision (- : never within "
          "eval.ttc_horizon). Plan times are over the run's cycles.",
      .columns = files_columns(),
      .rows = {}};
  for (const BenchmarkRow& r : rows) {
    std::vector<std::string> cells = {r.file, r.guide, r.imported() ? "yes" : r.refusal,
                                      std::to_string(r.import_warnings)};
    if (r.imported()) {
      const auto run = run_cells(r);
      cells.insert(cells.end(), run.begin(), run.end());
    } else {
      cells.resize(t.columns.size(), "-");
    }
    t.rows.push_back(std::move(cells));
  }
  return t;
}

Table guides_table(const BenchmarkRecord& record) {
  Table t{.title = "Per guide",
          .note =
              "Files solved / imported / given, over the files of this table. At-fault runs: "
              "with at least one at-fault collision; not-at-fault runs: with collisions, none "
              "at fault. Feasible and ok share over the imported runs (ok share: ok cycles / "
              "cycles, pooled). Non-finite runs: with a NaN or infinity in their records or "
              "summary. Plan median and p99: the median over the imported runs of each run's "
              "median and p99; p99 max: the largest run's p99.",
          .columns = {"guide", "files solved", "files imported", "files given", "goal reached",
                      "at-fault runs", "not-at-fault runs", "non-finite runs", "feasible [%]",
                      "ok share [%]", "plan median [ms]", "plan p99 [ms]", "plan p99 max [ms]",
                      "wall [s]"},
          .rows = {}};
  for (const std::string& guide : record.guides) {
    std::size_t given = 0, imported = 0, solved_n = 0, goal = 0, at_fault = 0, not_at_fault = 0,
                non_finite = 0, feasible = 0, ok = 0, cycles = 0;
    std::vector<double> medians, p99s;
    double wall = 0.0;
    for (const BenchmarkRow& r : record.rows) {
      if (r.guide != guide) continue;
      ++given;
      if (!r.imported()) continue;
      ++imported;
      solved_n += r.solved;
      goal += r.evidence.goal_reached;
      at_fault += r.at_fault_collisions > 0;
      not_at_fault += r.collision_events > 0 && r.at_fault_collisions == 0;
      non_finite += !r.non_finite.empty();
      feasible += r.feasibility.checked && r.feasibility.feasible;
      ok += static_cast<std::size_t>(r.ok_cycles);
      cycles += static_cast<std::size_t>(r.cycles);
      medians.push_back(r.plan_median_ms);
      p99s.push_back(r.plan_p99_ms);
      wall += r.wall_s;
    }
    t.rows.push_back({guide, std::to_string(solved_n), std::to_string(imported),
                      std::to_string(given), std::to_string(goal), std::to_string(at_fault),
                      std::to_string(not_at_fault), std::to_string(non_finite),
                      share_of(feasible, imported), share_of(ok, cycles),
                      fixed(median_of(medians), 3), fixed(median_of(p99s), 3),
                      fixed(p99s.empty() ? kNaN : *std::max_element(p99s.begin(), p99s.end()), 3),
                      fixed(wall, 1)});
  }
  return t;
}

Table reasons_table(const std::vector<BenchmarkRow>& rows) {
  Table t{.title = "Reasons of the non-ok cycles",
          .note =
              "ego.csv's reason column counted per run (PlanReason, most severe first); the "
              "share is of the run's cycles.",
          .columns = {"file", "guide", "reason", "cycles", "share of cycles [%]"},
          .rows = {}};
  for (const BenchmarkRow& r : rows) {
    for (const PlanReason reason : kAllPlanReasons) {
      const auto it = r.non_ok_reasons.find(std::string(to_string(reason)));
      if (it == r.non_ok_reasons.end()) continue;
      t.rows.push_back(
          {r.file, r.guide, it->first, std::to_string(it->second),
           share_of(static_cast<std::size_t>(it->second), static_cast<std::size_t>(r.cycles))});
    }
  }
  return t;
}

}  // namespace apfplan::benchmark
