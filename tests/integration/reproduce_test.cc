// The committed reproduction (results/paper/tables) must be what the code computes now:
// re-run `apfplan reproduce` and compare every non-timing cell of every table.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/run_binary.h"
#include "../common/workload.h"
#include "core/common/csv.h"
#include "core/suite/evaluate.h"

namespace apfplan {
namespace {

using testing::kSourceDir;
using testing::run_apfplan;
using testing::slurp;
using testing::TempDir;

// A column that holds a measured time (or a figure derived from one).
bool timing_column(const std::string& name) {
  return name.find("[ms]") != std::string::npos || name.find("plan mean reduction") != std::string::npos ||
         name.find("DP path reduction") != std::string::npos;
}

// A paper_vs_ours row about time.
bool timing_row(const std::vector<std::string>& row) {
  return !row.empty() && (row[0].find("time") != std::string::npos);
}

TEST(Reproduce, CommittedTablesEqualAFreshReproduction) {
  const auto committed = kSourceDir / "results" / "paper" / "tables";
  ASSERT_TRUE(std::filesystem::exists(committed)) << "run tools/reproduce.sh and commit results/paper";
  const TempDir dir;
  const auto r = run_apfplan({"reproduce", "--out", (dir.path() / "paper").string(), "--scenarios",
                              (kSourceDir / "scenarios").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(committed)) {
    if (entry.path().extension() != ".csv") continue;
    const CsvData want = parse_csv(slurp(entry.path()));
    const CsvData got = parse_csv(slurp(dir.path() / "paper" / "tables" / entry.path().filename()));
    const std::string table = entry.path().filename().string();
    ASSERT_EQ(want.header, got.header) << table;
    ASSERT_EQ(want.rows.size(), got.rows.size()) << table;
    for (std::size_t i = 0; i < want.rows.size(); ++i) {
      if (table == "paper_vs_ours.csv" && timing_row(want.rows[i])) continue;
      for (std::size_t c = 0; c < want.header.size(); ++c) {
        if (timing_column(want.header[c])) continue;
        EXPECT_EQ(want.rows[i][c], got.rows[i][c]) << table << " row " << i << " column " << want.header[c];
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
  for (const char* f : {"xy_paper_static.png", "gap_paper_static_obs_1.png", "sl_sampling_paper_static.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "paper" / "figures" / f)) << f;
  }
}

// The generalisation table of the test suite (issue 14), once the reproduction commits it
// (tables/generalisation_test.{md,csv} and generalisation_test_passes.csv, written by
// suite::write_suite_tables): the first K scenarios are re-run and their pass rows compared
// with the committed ones cell by cell, and the whole aggregate is recomputed from the
// committed passes file, without running all 300 scenarios.
TEST(Reproduce, CommittedGeneralisationTableMatchesTheCodeOnItsFirstScenarios) {
  const auto tables = kSourceDir / "results" / "paper" / "tables";
  if (!std::filesystem::exists(tables / "generalisation_test_passes.csv")) {
    GTEST_SKIP() << "results/paper/tables/generalisation_test_passes.csv is not committed yet "
                    "(apfplan reproduce does not write it yet)";
  }
  auto suite = sweep::load_suite(kSourceDir / "scenarios" / "suites" / "test.json");
  ASSERT_TRUE(suite) << suite.error().message;
  const int k = testing::workload(8, 2);
  auto check = suite::check_suite_tables(*suite, {}, tables, "generalisation_test", k, 2);
  ASSERT_TRUE(check) << check.error().message;
  EXPECT_GT(check->rows_rerun, 0);
  EXPECT_GT(check->cells_compared, 100);
  for (const std::string& m : check->mismatches) ADD_FAILURE() << m;
}

}  // namespace
}  // namespace apfplan
