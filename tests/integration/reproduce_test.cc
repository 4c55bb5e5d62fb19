// The committed reproduction must be what the code computes now: re-run `apfplan reproduce`
// and compare it with results/paper/tables as committed, read from git (`git show HEAD:...`,
// so that a tools/reproduce.sh that has just overwritten the working tree cannot make the
// test pass), or, without git or outside a checkout, from the copy CMake took at the first
// configure (APFPLAN_COMMITTED_TABLES).
//
// Compared: every cell of every table except the measured times, and every verdict of
// paper_vs_ours except those decided from timing data. Measured times are the cells of a
// column whose name holds "[ms]" or "[x]" or ends with "(timed)" (core/experiment/paper_tables.h),
// the "ours", "agrees" and "why they differ" cells of the paper_vs_ours rows whose "decided
// from" is "timing", and the whole of sampling_density (every number in it comes from the
// density experiment). The reproduction runs with --timing-repeats 0, which skips the timing
// replays and the density experiment, and --suite none, which skips the 300-scenario test
// suite (the test then costs what the 16 runs cost, under the sanitizers too); its timing rows
// and its test-suite row must then say "no data". The test suite's tables and its row are
// checked by CommittedGeneralisationTableMatchesTheCodeOnItsFirstScenarios.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "../common/run_binary.h"
#include "../common/workload.h"
#include "core/common/csv.h"
#include "core/experiment/paper_tables.h"
#include "core/suite/evaluate.h"

namespace apfplan {
namespace {

using testing::kSourceDir;
using testing::run_apfplan;
using testing::slurp;
using testing::TempDir;

bool timing_column(const std::string& name) {
  const std::string timed = "(timed)";
  return name.find("[ms]") != std::string::npos || name.find("[x]") != std::string::npos ||
         (name.size() >= timed.size() && name.compare(name.size() - timed.size(), timed.size(), timed) == 0);
}

// The output of a shell command, or nothing when it fails.
std::optional<std::string> run_command(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return std::nullopt;
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  return ::pclose(pipe) == 0 ? std::optional(out) : std::nullopt;
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The committed tables: name -> CSV text, from git HEAD, else from the configure-time copy.
struct Committed {
  std::map<std::string, std::string> tables;
  std::string source;
};

Committed committed_tables() {
  Committed c;
  const std::string git = "git -C " + quoted(kSourceDir.string()) + " ";
  if (auto list = run_command(git + "ls-tree --name-only HEAD results/paper/tables/ 2>/dev/null")) {
    std::istringstream lines(*list);
    for (std::string path; std::getline(lines, path);) {
      if (std::filesystem::path(path).extension() != ".csv") continue;
      if (auto text = run_command(git + "show " + quoted("HEAD:" + path) + " 2>/dev/null")) {
        c.tables[std::filesystem::path(path).filename().string()] = *text;
      }
    }
    if (!c.tables.empty()) {
      c.source = "git HEAD";
      return c;
    }
  }
  const std::filesystem::path copy = APFPLAN_COMMITTED_TABLES;
  if (std::filesystem::exists(copy)) {
    for (const auto& entry : std::filesystem::directory_iterator(copy)) {
      if (entry.path().extension() == ".csv") c.tables[entry.path().filename().string()] = slurp(entry.path());
    }
  }
  c.source = "the configure-time copy " + copy.string();
  return c;
}

int column_of(const CsvData& t, const std::string& name) {
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (t.header[c] == name) return static_cast<int>(c);
  }
  return -1;
}

TEST(Reproduce, CommittedTablesEqualAFreshReproduction) {
  const Committed committed = committed_tables();
  ASSERT_FALSE(committed.tables.empty()) << "no committed results/paper/tables: run tools/reproduce.sh and commit";
  SCOPED_TRACE("committed tables from " + committed.source);
  const TempDir dir;
  const auto r = run_apfplan({"reproduce", "--out", (dir.path() / "paper").string(), "--scenarios",
                              (kSourceDir / "scenarios").string(), "--timing-repeats", "0",
                              "--suite", "none"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int compared = 0, verdicts = 0;
  for (const auto& [table, text] : committed.tables) {
    if (table == "sampling_density.csv") continue;  // all of it from the density experiment
    // The test suite's tables: CommittedGeneralisationTableMatchesTheCodeOnItsFirstScenarios.
    if (table.rfind("generalisation_test", 0) == 0) continue;
    const CsvData want = parse_csv(text);
    const CsvData got = parse_csv(slurp(dir.path() / "paper" / "tables" / table));
    ASSERT_EQ(want.header, got.header) << table;
    ASSERT_EQ(want.rows.size(), got.rows.size()) << table;
    const bool vs = table == "paper_vs_ours.csv";
    const int decided = vs ? column_of(want, "decided from") : -1;
    if (vs) {
      ASSERT_GE(decided, 0);
    }
    for (std::size_t i = 0; i < want.rows.size(); ++i) {
      const std::string& from = vs ? want.rows[i][static_cast<std::size_t>(decided)] : "";
      const bool timed_row = from == "timing" || from == "test suite";
      for (std::size_t c = 0; c < want.header.size(); ++c) {
        const std::string& column = want.header[c];
        if (timing_column(column)) continue;
        if (timed_row && (column == "ours" || column == "agrees" || column == "why they differ")) {
          if (column == "agrees") {
            EXPECT_EQ(got.rows[i][c], "no data") << "row " << i << " without repeats or suite";
          }
          continue;
        }
        EXPECT_EQ(want.rows[i][c], got.rows[i][c]) << table << " row " << i << " column " << column;
        ++compared;
        verdicts += vs && column == "agrees";
      }
      if (vs) {
        // A committed "yes" stands on numbers it shows.
        const auto& row = want.rows[i];
        const int ours = column_of(want, "ours"), agrees = column_of(want, "agrees");
        if (row[static_cast<std::size_t>(agrees)] == "yes") {
          EXPECT_FALSE(row[static_cast<std::size_t>(ours)].empty() || row[static_cast<std::size_t>(ours)] == "-")
              << "row " << i;
        }
      }
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GE(verdicts, 10);  // the paper_vs_ours verdicts decided from the runs
  for (const char* f : {"xy_paper_static.png", "gap_paper_static_obs_1.png", "sl_sampling_paper_static.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "paper" / "figures" / f)) << f;
  }
}

// The generalisation table of the test suite as the reproduction commits it
// (tables/generalisation_test.{md,csv} and generalisation_test_passes.csv, written by
// suite::write_suite_tables): the first K scenarios are re-run and their pass rows compared
// with the committed ones cell by cell, and the whole aggregate is recomputed from the
// committed passes file, without running all 300 scenarios.
TEST(Reproduce, CommittedGeneralisationTableMatchesTheCodeOnItsFirstScenarios) {
  const auto tables = kSourceDir / "results" / "paper" / "tables";
  ASSERT_TRUE(std::filesystem::exists(tables / "generalisation_test_passes.csv"))
      << "no results/paper/tables/generalisation_test_passes.csv: run tools/reproduce.sh and commit";
  auto suite = sweep::load_suite(kSourceDir / "scenarios" / "suites" / "test.json");
  ASSERT_TRUE(suite) << suite.error().message;
  const int k = testing::workload(8, 2);
  auto check = suite::check_suite_tables(*suite, {}, tables, "generalisation_test", k, 2);
  ASSERT_TRUE(check) << check.error().message;
  EXPECT_GT(check->rows_rerun, 0);
  EXPECT_GT(check->cells_compared, 100);
  for (const std::string& m : check->mismatches) ADD_FAILURE() << m;
  // The paper_vs_ours row decided from the suite is what its committed passes give.
  auto rows = parse_pass_rows(slurp(tables / "generalisation_test_passes.csv"), "passes");
  ASSERT_TRUE(rows) << rows.error().message;
  PaperEvidence evidence;
  evidence.generalisation = aggregate_passes(*rows);
  evidence.generalisation_suite = apfplan::suite::suite_title(*suite);
  PaperComparison want;
  for (const PaperComparison& c : paper_comparisons(evidence)) {
    if (c.suite) want = c;
  }
  ASSERT_EQ(want.id, "generalisation");
  const CsvData vs = parse_csv(slurp(tables / "paper_vs_ours.csv"));
  const int decided = column_of(vs, "decided from"), ours = column_of(vs, "ours"),
            agrees = column_of(vs, "agrees"), result = column_of(vs, "result");
  ASSERT_GE(std::min({decided, ours, agrees, result}), 0);
  int found = 0;
  for (const auto& row : vs.rows) {
    if (row[static_cast<std::size_t>(decided)] != "test suite") continue;
    ++found;
    EXPECT_EQ(row[static_cast<std::size_t>(result)], want.result);
    EXPECT_EQ(row[static_cast<std::size_t>(ours)], want.ours);
    EXPECT_EQ(row[static_cast<std::size_t>(agrees)], to_string(want.verdict));
  }
  EXPECT_EQ(found, 1);
}

}  // namespace
}  // namespace apfplan
