// apfplan benchmark through the binary, on two small CommonRoad files of ../shared/commonroad
// and one the importer refuses (tests/data/commonroad/bad): --jobs 1
// and 2 and two merged shards give the same tables but for the timing columns; a refused file
// is a row, not an error; every run writes a solution.xml that validates against
// CommonRoadSolution_schema.xsd; bad arguments exit 2 with one line; the Slurm script submits
// an array and a dependent merge (with a stub sbatch) whose tasks run and merge.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/run_binary.h"
#include "../common/shared_data.h"
#include "core/benchmark/benchmark.h"
#include "core/common/csv.h"

namespace {

namespace fs = std::filesystem;
using namespace apfplan::testing;  // run_apfplan, RunResult, TempDir, slurp, lines_of, kSourceDir

const fs::path kBenchData = shared_commonroad();
const fs::path kBenchBad = kSourceDir / "tests" / "data" / "commonroad" / "bad";

// In the order the benchmark takes them (sorted paths).
std::vector<std::string> inputs() {
  std::vector<std::string> files = {(kBenchData / "DEU_Test-1_1_T-1.xml").string(),
                                    (kBenchData / "ZAM_Tutorial-1_2_T-1.xml").string(),
                                    (kBenchBad / "goal_unreachable.xml").string()};
  std::sort(files.begin(), files.end());
  return files;
}

// The refused file's place in inputs().
std::size_t refused_index() {
  const auto files = inputs();
  return static_cast<std::size_t>(std::find(files.begin(), files.end(), (kBenchBad / "goal_unreachable.xml").string()) -
                                  files.begin());
}

RunResult benchmark(std::vector<std::string> files, const fs::path& out,
                    const std::vector<std::string>& options) {
  std::vector<std::string> args = {"benchmark"};
  args.insert(args.end(), files.begin(), files.end());
  args.insert(args.end(), {"--out", out.string(), "--guides", "dp,apf"});
  args.insert(args.end(), options.begin(), options.end());
  return run_apfplan(args);
}

/// A table's CSV with the timing columns (benchmark::is_timing_column) blanked.
std::string without_timing(const fs::path& csv_file) {
  const apfplan::CsvData csv = apfplan::parse_csv(slurp(csv_file));
  std::string out;
  for (const auto& h : csv.header) out += h + ";";
  for (const auto& row : csv.rows) {
    out += "\n";
    for (std::size_t c = 0; c < row.size(); ++c) {
      out += (apfplan::benchmark::is_timing_column(csv.header[c]) ? "-" : row[c]) + ";";
    }
  }
  return out;
}

void expect_same_tables(const fs::path& a, const fs::path& b) {
  for (const char* table : {"benchmark.csv", "benchmark_summary.csv"}) {
    EXPECT_EQ(without_timing(a / table), without_timing(b / table))
        << a / table << " vs " << b / table;
  }
  EXPECT_EQ(slurp(a / "benchmark_reasons.csv"), slurp(b / "benchmark_reasons.csv"));
}

TEST(BenchmarkCli, JobsAndShardsChangeNothingButTheTimingColumns) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  TempDir tmp;
  const fs::path one = tmp.path() / "jobs1", two = tmp.path() / "jobs2";
  RunResult r = benchmark(inputs(), one, {"--jobs", "1"});
  ASSERT_TRUE(r.exited) << "signal " << r.signal;
  ASSERT_EQ(r.exit_code, 0) << r.err;  // the refused file is a row, not a failure
  // stderr is not a terminal: one line per finished file, the refusal with its element path.
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  EXPECT_NE(r.err.find("goal_unreachable.xml: /commonRoad/planningProblem[@id='100']/goalState/position: no route"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("| dp |"), std::string::npos) << r.out;
  ASSERT_EQ(benchmark(inputs(), two, {"--jobs", "2"}).exit_code, 0);
  expect_same_tables(one, two);

  const apfplan::CsvData rows = apfplan::parse_csv(slurp(one / "benchmark.csv"));
  ASSERT_EQ(rows.rows.size(), 6u);  // 3 files x 2 guides, in sorted path order
  const std::size_t refused = 2 * refused_index();
  EXPECT_EQ(rows.rows[0][0], inputs()[0]);
  EXPECT_EQ(rows.rows[refused][0], inputs()[refused_index()]);
  EXPECT_EQ(rows.rows[refused][rows.column("imported")].rfind(inputs()[refused_index()] + ": /commonRoad/planningProblem", 0),
            0u);
  EXPECT_EQ(rows.rows[refused][rows.column("solved")], "-");
  // Every imported run's records and summary are finite (its solution's block included).
  for (std::size_t i = 0; i < rows.rows.size(); ++i) {
    if (i / 2 == refused_index()) continue;
    EXPECT_EQ(rows.rows[i][rows.column("finite")], "yes") << rows.rows[i][0];
  }
  const apfplan::CsvData summary = apfplan::parse_csv(slurp(one / "benchmark_summary.csv"));
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_EQ(summary.rows[0][summary.column("files imported")], "2");
  EXPECT_EQ(summary.rows[0][summary.column("files given")], "3");

  // Shard 1/2 takes the first and third file of the sorted list, 2/2 the second.
  const fs::path s1 = tmp.path() / "s1", s2 = tmp.path() / "s2", merged = tmp.path() / "merged";
  ASSERT_EQ(benchmark(inputs(), s1, {"--jobs", "1", "--shard", "1/2"}).exit_code, 0);
  ASSERT_EQ(benchmark(inputs(), s2, {"--jobs", "1", "--shard", "2/2"}).exit_code, 0);
  EXPECT_EQ(apfplan::parse_csv(slurp(s2 / "benchmark.csv")).rows.size(), 2u);
  r = run_apfplan({"benchmark", "--merge", s2.string(), s1.string(), "--out", merged.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  expect_same_tables(one, merged);
}

TEST(BenchmarkCli, EveryRunWritesASolutionThatValidates) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  TempDir tmp;
  const RunResult r = benchmark({(kBenchData / "DEU_Test-1_1_T-1.xml").string()}, tmp.path(), {"--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* guide : {"dp", "apf"}) {
    const fs::path dir = tmp.path() / "runs" / "DEU_Test-1_1_T-1" / guide;
    for (const char* f : {"ego.csv", "obstacles.csv", "summary.json", "solution.xml"}) {
      EXPECT_TRUE(fs::exists(dir / f)) << dir / f;
    }
  }
  if (std::system("xmllint --version >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "xmllint is not installed (Debian libxml2-utils; tools/setup.sh installs it)";
  }
  const fs::path solution = tmp.path() / "runs" / "DEU_Test-1_1_T-1" / "apf" / "solution.xml";
  const std::string cmd = "xmllint --noout --schema '" +
                          (kBenchData / "CommonRoadSolution_schema.xsd").string() + "' '" +
                          solution.string() + "' 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "does not validate: " << solution;
}

TEST(BenchmarkCli, BadArgumentsExitTwoWithOneLine) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  const std::string out = (tmp.path() / "out").string();
  const std::vector<std::vector<std::string>> cases = {
      {"benchmark", (kSourceDir / "scenarios" / "paper_static.json").string(), "--out", out},
      {"benchmark", (tmp.path() / "empty").string(), "--out", out},
      {"benchmark", inputs()[0], "--out", out, "--set", "no.such=1"},
      {"benchmark", inputs()[0], "--out", out, "--shard", "3/2"},
      {"benchmark", inputs()[0], "--out", out, "--guides", "apf,nope"},
      {"benchmark", inputs()[0]},
      {"benchmark", "--merge", (tmp.path() / "empty").string(), "--out", out},
      {"benchmark", "--merge", (tmp.path() / "empty").string(), "--out", out, "--jobs", "2"},
  };
  for (const auto& args : cases) {
    const RunResult r = run_apfplan(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("apfplan benchmark: ", 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

// `sh -c COMMAND` with stdout and stderr into `log`; the exit code.
int sh(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " >'" + log.string() + "' 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BenchmarkCli, SlurmScriptSubmitsAnArrayAndADependentMergeThatRun) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  const fs::path script = kSourceDir / "tools" / "benchmark-slurm.sbatch";
  TempDir tmp;
  const fs::path log = tmp.path() / "log", calls_log = tmp.path() / "sbatch.log";
  ASSERT_EQ(sh("bash -n '" + script.string() + "'", log), 0) << slurp(log);
  // A stub sbatch that logs its arguments and answers like `sbatch --parsable`.
  const fs::path stub = tmp.path() / "bin" / "sbatch";
  fs::create_directories(stub.parent_path());
  std::ofstream(stub) << "#!/bin/sh\necho \"$*\" >> '" << calls_log.string() << "'\nn=$(wc -l < '"
                      << calls_log.string() << "')\necho \"$((4000 + n));cluster\"\n";
  fs::permissions(stub, fs::perms::owner_all);
  const fs::path out = tmp.path() / "slurm";
  const std::string env = "APFPLAN='" + kBinary.string() + "' ";
  const std::string tail =
      " '" + out.string() + "' 2 -- '" + inputs()[0] + "' '" + inputs()[2] + "' --guides apf";
  ASSERT_EQ(sh("PATH='" + stub.parent_path().string() + "':\"$PATH\" " + env + "bash '" +
                   script.string() + "' '" + out.string() + "' 2 --partition=short -- '" +
                   inputs()[0] + "' '" + inputs()[2] + "' --guides apf",
               log),
            0)
      << slurp(log);
  const auto calls = lines_of(slurp(calls_log));
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_NE(calls[0].find("--array=1-2"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--partition=short"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find(" 2 -- " + inputs()[0]), std::string::npos) << calls[0];
  EXPECT_NE(calls[1].find("--dependency=afterok:4001"), std::string::npos) << calls[1];
  EXPECT_NE(calls[1].find("APFPLAN_SLURM_ROLE=merge"), std::string::npos) << calls[1];
  // What Slurm would then run: the two array tasks and the merge.
  for (const char* task : {"1", "2"}) {
    ASSERT_EQ(sh(env + "SLURM_ARRAY_TASK_ID=" + task + " SLURM_CPUS_PER_TASK=1 bash '" +
                     script.string() + "'" + tail,
                 log),
              0)
        << slurp(log);
  }
  ASSERT_EQ(sh(env + "APFPLAN_SLURM_ROLE=merge bash '" + script.string() + "'" + tail, log), 0)
      << slurp(log);
  const apfplan::CsvData rows = apfplan::parse_csv(slurp(out / "benchmark.csv"));
  ASSERT_EQ(rows.rows.size(), 2u);
  EXPECT_EQ(rows.rows[0][0], inputs()[0]);
  EXPECT_EQ(rows.rows[1][0], inputs()[2]);
  // Bad benchmark arguments stop the submission before anything is queued.
  EXPECT_EQ(sh("PATH='" + stub.parent_path().string() + "':\"$PATH\" " + env + "bash '" +
                   script.string() + "' '" + out.string() + "' 2 -- '" +
                   (kSourceDir / "README.md").string() + "'",
               log),
            2);
  EXPECT_EQ(lines_of(slurp(calls_log)).size(), 2u);
}

}  // namespace
