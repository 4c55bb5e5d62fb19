// `apfplan evaluate` as a user runs it, on a tiny suite: the files it writes, the table a
// function of the passes file alone, --jobs 1 == --jobs 2 byte for byte (apart from the
// manifest's timing), --keep-runs, bad suites and arguments (exit 2, one line, nothing
// written), SIGINT; and the reproduce hooks (write_suite_tables, check_suite_tables) on tables
// written here, untouched and tampered with.
#include "core/suite/evaluate.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/common/csv.h"
#include "tests/common/run_binary.h"
#include "tests/common/workload.h"

namespace apfplan::suite {
namespace {

using apfplan::testing::run_apfplan;
using apfplan::testing::RunResult;
using apfplan::testing::slurp;
using apfplan::testing::TempDir;
namespace fs = std::filesystem;

// Three scenarios of 6 s (one with a crossing cyclist), four guides: 12 short runs.
constexpr const char* kTinySuite =
    R"({"schema": "apfplan.suite/1", "name": "tiny", "description": "three short scenarios",
        "generator": "passing", "seed": 3, "count": 3, "duration": 6})";

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

using apfplan::testing::lines_of;

class EvaluateCli : public ::testing::Test {
 protected:
  void SetUp() override { write(dir_.path() / "tiny.json", kTinySuite); }
  fs::path suite() const { return dir_.path() / "tiny.json"; }
  TempDir dir_;
};

TEST_F(EvaluateCli, WritesTheTablesPassesFiguresAndManifestTheSameForOneAndTwoJobs) {
  const fs::path a = dir_.path() / "a", b = dir_.path() / "b";
  const RunResult ra =
      run_apfplan({"evaluate", suite().string(), "--out", a.string(), "--jobs", "1"});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  const RunResult rb = run_apfplan({"evaluate", suite().string(), "--out", b.string(), "--jobs=2"});
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  for (const char* f : {"generalisation.md", "generalisation.csv", "generalisation_passes.csv",
                        "figures/generalisation_gap_distribution.png",
                        "figures/generalisation_gap_vs_lane_centre_gap.png"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs between --jobs 1 and --jobs 2";
  }
  EXPECT_FALSE(fs::exists(a / "runs"));  // only with --keep-runs
  // The manifest: the same but for what measures the machine or the invocation.
  auto ma = nlohmann::json::parse(slurp(a / "manifest.json"));
  auto mb = nlohmann::json::parse(slurp(b / "manifest.json"));
  EXPECT_EQ(ma["suite"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(ma["scenarios"].size(), 3u);
  EXPECT_EQ(ma["runs"].size(), 12u);
  for (auto* m : {&ma, &mb}) {
    for (auto& r : (*m)["runs"]) r.erase("wall_s");
    for (const char* k : {"start_time_utc", "jobs", "command_line"}) m->erase(k);
  }
  EXPECT_EQ(ma, mb);
  // 12 runs, each scenario with at least one obstacle: every run is in the passes file.
  const std::string passes = slurp(a / "generalisation_passes.csv");
  auto rows = parse_pass_rows(passes, "passes");
  ASSERT_TRUE(rows) << rows.error().message;
  std::set<std::pair<std::string, std::string>> runs;
  for (const PassRow& r : *rows) runs.insert({r.scenario, r.guide});
  EXPECT_EQ(runs.size(), 12u);
  // The table is a function of the passes file.
  EXPECT_EQ(slurp(a / "generalisation.csv"), generalisation_table(aggregate_passes(*rows)).csv());
  const std::string md = slurp(a / "generalisation.md");
  EXPECT_NE(md.find("# Generalisation over the suite tiny"), std::string::npos);
  EXPECT_NE(md.find("Definitions"), std::string::npos);
  EXPECT_NE(md.find("| apf | all | 3 |"), std::string::npos) << md;
  EXPECT_NE(ra.out.find("| traditional | all |"), std::string::npos) << ra.out;
}

TEST_F(EvaluateCli, KeepRunsWritesReplayableScenariosAndTheRunsFiles) {
  const fs::path out = dir_.path() / "out";
  const RunResult r = run_apfplan({"evaluate", suite().string(), "--out", out.string(), "--jobs",
                                   "2", "--guides", "apf,dp", "--keep-runs"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path run = out / "runs" / "passing_3_0000";
  EXPECT_TRUE(fs::exists(run / "apf" / "summary.json"));
  EXPECT_TRUE(fs::exists(run / "dp" / "obstacles.csv"));
  EXPECT_FALSE(fs::exists(run / "rrt"));
  const RunResult v = run_apfplan({"validate", (run / "scenario.json").string()});
  EXPECT_EQ(v.exit_code, 0) << v.err;
  // The summaries carry the per-obstacle pass fields.
  const auto summary = nlohmann::json::parse(slurp(run / "apf" / "summary.json"));
  ASSERT_FALSE(summary["obstacles"].empty());
  EXPECT_TRUE(summary["obstacles"][0].contains("band_eq4_in_share"));
  EXPECT_TRUE(summary["obstacles"][0].contains("lane_centre_gap_m"));
  EXPECT_TRUE(summary.contains("band_eq4"));
  const std::string md = slurp(out / "generalisation.md");
  EXPECT_EQ(md.find("| rrt |"), std::string::npos);
}

TEST_F(EvaluateCli, BadSuitesAndArgumentsExit2WithOneLineAndWriteNothing) {
  const std::string head = R"({"schema": "apfplan.suite/1", "name": "bad", "generator": "passing")";
  const std::vector<std::pair<std::string, std::string>> suites = {
      {head + R"(, "seed": 1, "count": 3, "duration": 10, "extra": 1})", "/extra"},
      {head + R"(, "seed": 1, "count": -3, "duration": 10})", "/count"},
      {head + R"(, "seed": 1, "count": 3, "duration": "ten"})", "/duration"},
      {head + R"(, "seed": 1, "count": 3})", "/"},
      {R"({"schema": "apfplan.suite/2"})", "/schema"},
  };
  const fs::path bad = dir_.path() / "bad.json";
  for (const auto& [text, pointer] : suites) {
    write(bad, text);
    const fs::path out = dir_.path() / "never";
    const RunResult r = run_apfplan({"evaluate", bad.string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind(bad.string() + ": " + pointer + ": ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(out)) << text;
  }
  const std::string x = (dir_.path() / "x").string();
  const std::vector<std::vector<std::string>> args = {
      {"evaluate", suite().string()},
      {"evaluate", "--out", x},
      {"evaluate", suite().string(), "--out", x, "--jobs", "0"},
      {"evaluate", suite().string(), "--out", x, "--guides", "apf,magic"},
      {"evaluate", suite().string(), "--out", x, "--sampling", "sometimes"},
      {"evaluate", suite().string(), "--out", x, "--set", "apf.d0=1000"},
      {"evaluate", suite().string(), "--out", x, "--set", "no.such=1"},
      {"evaluate", suite().string(), "--out", x, "--bogus"},
      {"evaluate", (dir_.path() / "missing.json").string(), "--out", "x"},
  };
  for (const auto& a : args) {
    const RunResult r = run_apfplan(a);
    EXPECT_EQ(r.exit_code, 2) << a.back() << "\n" << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  }
  EXPECT_FALSE(fs::exists(x));
}

TEST_F(EvaluateCli, SigintStopsAfterTheRunsInFlightAndWritesNoTable) {
  // A suite long enough that the signal arrives while runs are in flight.
  write(dir_.path() / "long.json",
        R"({"schema": "apfplan.suite/1", "name": "long", "generator": "passing", "seed": 4,
            "count": 40, "duration": 14})");
  const fs::path out = dir_.path() / "out", logs = dir_.path();
  const pid_t pid =
      apfplan::testing::spawn_apfplan({"evaluate", (dir_.path() / "long.json").string(), "--out",
                                       out.string(), "--jobs", "2", "--keep-runs"},
                                      logs / "stdout", logs / "stderr");
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (!fs::exists(out / "runs" / "passing_4_0000" / "traditional" / "summary.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGINT);
  const RunResult r = apfplan::testing::wait_process(pid, logs / "stdout", logs / "stderr");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.err.find("apfplan evaluate: interrupted by SIGINT after"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "generalisation.md"));
  EXPECT_FALSE(fs::exists(out / "generalisation_passes.csv"));
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
}

// ---- the reproduce hooks

std::string replace_cell(const std::string& csv, std::size_t row, const std::string& column,
                         const std::string& value) {
  CsvData d = parse_csv(csv);
  const int c = d.column(column);
  EXPECT_GE(c, 0) << column;
  d.rows.at(row).at(static_cast<std::size_t>(c)) = value;
  CsvTable t(d.header);
  for (const auto& r : d.rows) {
    for (const auto& cell : r) t.add(std::string_view(cell));
    t.end_row();
  }
  return t.text();
}

TEST(ReproduceHooks, CheckSuiteTablesPassesOnFreshTablesAndCatchesTampering) {
  const TempDir dir;
  auto suite = sweep::parse_suite(kTinySuite, (dir.path() / "tiny.json").string());
  ASSERT_TRUE(suite) << suite.error().message;
  const fs::path tables = dir.path() / "tables";
  auto written = write_suite_tables(*suite, {}, tables, "generalisation_test", 2);
  ASSERT_TRUE(written) << written.error().message;
  for (const char* f :
       {"generalisation_test.md", "generalisation_test.csv", "generalisation_test_passes.csv"}) {
    EXPECT_TRUE(fs::exists(tables / f)) << f;
  }
  const int k = apfplan::testing::workload(2, 1);
  auto check = check_suite_tables(*suite, {}, tables, "generalisation_test", k, 2);
  ASSERT_TRUE(check) << check.error().message;
  EXPECT_TRUE(check->mismatches.empty()) << check->mismatches.front();
  EXPECT_GT(check->rows_rerun, 0);
  EXPECT_GT(check->cells_compared, 100);

  // A pass row of the first scenario changed: both the rerun and the aggregate disagree.
  const fs::path passes = tables / "generalisation_test_passes.csv";
  const std::string original = slurp(passes);
  auto rows = parse_pass_rows(original, "p");
  ASSERT_TRUE(rows);
  std::size_t counted = 0;
  while (counted < rows->size() && (*rows)[counted].filter != "counted") ++counted;
  ASSERT_LT(counted, rows->size());
  ASSERT_EQ((*rows)[counted].scenario, "passing_3_0000");
  const int in_band = (*rows)[counted].in_band;
  write(passes, replace_cell(original, counted, "in_band_steps", std::to_string(in_band + 1)));
  check = check_suite_tables(*suite, {}, tables, "generalisation_test", k, 2);
  ASSERT_TRUE(check) << check.error().message;
  bool rerun_caught = false, aggregate_caught = false;
  for (const std::string& m : check->mismatches) {
    rerun_caught = rerun_caught || m.find("a fresh run gives") != std::string::npos;
    aggregate_caught =
        aggregate_caught || m.find("recomputed from the passes") != std::string::npos;
  }
  EXPECT_TRUE(rerun_caught);
  EXPECT_TRUE(aggregate_caught);

  // The aggregate changed alone: only its recomputation disagrees.
  write(passes, original);
  const fs::path table = tables / "generalisation_test.csv";
  write(table, replace_cell(slurp(table), 0, "runs with a collision", "7"));
  check = check_suite_tables(*suite, {}, tables, "generalisation_test", k, 2);
  ASSERT_TRUE(check);
  ASSERT_EQ(check->mismatches.size(), 1u);
  EXPECT_NE(check->mismatches[0].find("column 'runs with a collision': committed 7"),
            std::string::npos)
      << check->mismatches[0];

  // A file that is not there is an error, not a pass.
  fs::remove(passes);
  EXPECT_FALSE(check_suite_tables(*suite, {}, tables, "generalisation_test", k, 2));
}

}  // namespace
}  // namespace apfplan::suite
