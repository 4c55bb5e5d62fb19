// The stress report's at-fault counts on a constructed result: which runs count per guide line
// (a crashed run never does), the table cells, the failures table, and the replay files under
// failures/at_fault/ (only for scenarios with an at-fault run).
#include "core/stress/stress_report.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/csv.h"
#include "tests/common/run_binary.h"

namespace apfplan::stress {
namespace {

RunCheck run(Guide guide, int collision_steps, int at_fault, int at_fault_static) {
  RunCheck r;
  r.guide = guide;
  r.collision_steps = collision_steps;
  r.collision_events = at_fault + (collision_steps > 0 ? 1 : 0);
  r.at_fault_collisions = at_fault;
  r.at_fault_static_collisions = at_fault_static;
  if (at_fault > 0) r.at_fault = "obs front 1.0 s";
  r.status_ok = 10;
  return r;
}

ScenarioCheck scenario(const std::string& name, std::vector<RunCheck> runs) {
  ScenarioCheck s;
  s.name = name;
  s.lanes = 2;
  s.document = "{\"name\": \"" + name + "\"}\n";
  s.runs = std::move(runs);
  return s;
}

StressResult constructed() {
  using G = Guide;
  StressResult r;
  r.options.count = 3;
  // a: traditional and apf at fault (apf with a standing obstacle), dp rear-ended only.
  r.scenarios.push_back(
      scenario("stress_9_0000", {run(G::kTraditional, 4, 1, 0), run(G::kDp, 3, 0, 0),
                                 run(G::kRrt, 0, 0, 0), run(G::kApf, 5, 2, 1)}));
  // b: no collision; c: rrt at fault twice with standing obstacles, apf crashed (its counts
  // must not count).
  r.scenarios.push_back(
      scenario("stress_9_0001", {run(G::kTraditional, 0, 0, 0), run(G::kDp, 0, 0, 0),
                                 run(G::kRrt, 0, 0, 0), run(G::kApf, 0, 0, 0)}));
  RunCheck crashed = run(G::kApf, 2, 1, 1);
  crashed.crash = "exception: constructed";
  r.scenarios.push_back(scenario(
      "stress_9_0002",
      {run(G::kTraditional, 0, 0, 0), run(G::kDp, 0, 0, 0), run(G::kRrt, 7, 2, 2), crashed}));
  return r;
}

TEST(StressReport, AtFaultRunsArePerGuideLineAndExcludeCrashedRuns) {
  const std::vector<GuideTally> t = tally(constructed());
  ASSERT_EQ(t.size(), 5u);
  // traditional, dp, rrt, apf, all
  const int at_fault[] = {1, 0, 1, 1, 3}, at_fault_static[] = {0, 0, 1, 1, 2},
            collisions[] = {1, 1, 1, 1, 4};
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].at_fault_runs, at_fault[i]) << t[i].guide;
    EXPECT_EQ(t[i].at_fault_static_runs, at_fault_static[i]) << t[i].guide;
    EXPECT_EQ(t[i].collision_runs, collisions[i]) << t[i].guide;
  }
  EXPECT_EQ(t.back().crashes, 1);

  const CsvData table = parse_csv(stress_table(constructed()).csv());
  const int af = table.column("at fault [runs]"), st = table.column("at fault, static [runs]");
  ASSERT_GE(af, 0);
  ASSERT_GE(st, 0);
  EXPECT_EQ(table.rows[4][static_cast<std::size_t>(af)], "3");
  EXPECT_EQ(table.rows[4][static_cast<std::size_t>(st)], "2");
  EXPECT_EQ(table.rows[2][static_cast<std::size_t>(af)], "1");
}

TEST(StressReport, AtFaultScenariosAreListedAndWrittenForReplay) {
  const StressResult result = constructed();
  const Table failures = failures_table(result);
  std::vector<std::vector<std::string>> at_fault_rows;
  for (const auto& row : failures.rows) {
    if (row[1] == "at_fault") at_fault_rows.push_back(row);
  }
  ASSERT_EQ(at_fault_rows.size(), 2u);
  EXPECT_EQ(at_fault_rows[0][0], "stress_9_0000");
  EXPECT_EQ(at_fault_rows[0][2], "traditional, apf");
  EXPECT_EQ(at_fault_rows[0][4], "failures/at_fault/stress_9_0000.json");
  EXPECT_EQ(at_fault_rows[1][0], "stress_9_0002");
  EXPECT_EQ(at_fault_rows[1][2], "rrt");  // apf crashed there: a crash, not an at-fault run

  const testing::TempDir dir;
  ASSERT_TRUE(write_stress_outputs(result, dir.path()).ok());
  const auto folder = dir.path() / "failures" / "at_fault";
  EXPECT_TRUE(std::filesystem::exists(folder / "stress_9_0000.json"));
  EXPECT_EQ(testing::slurp(folder / "stress_9_0000.json"), result.scenarios[0].document);
  EXPECT_TRUE(std::filesystem::exists(folder / "stress_9_0002.json"));
  EXPECT_FALSE(std::filesystem::exists(folder / "stress_9_0001.json"));
  const std::string md = testing::slurp(dir.path() / "stress.md");
  EXPECT_NE(md.find("At-fault collisions: 3 runs, 2 of them with a standing obstacle."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| at fault [runs] | at fault, static [runs] |"), std::string::npos);
}

}  // namespace
}  // namespace apfplan::stress
