// Drives `apfplan stress` as a user would: 100 scenarios x 4 guide lines (6 s each) exit 0
// with no crash and no non-finite value, write stress.md and stress.csv, and every failure
// file validates and replays; --jobs 1 and --jobs 2 give the same files (on 25 scenarios);
// bad arguments exit 2 with one line. Under the sanitizers the two batch tests run 12 and 4
// scenarios (tests/common/workload.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/common/csv.h"
#include "tests/common/run_binary.h"
#include "tests/common/workload.h"

namespace apfplan {
namespace {

namespace fs = std::filesystem;
using testing::run_apfplan;
using testing::RunResult;
using testing::slurp;
using testing::TempDir;

std::string with_placeholder(std::string text, const std::string& path) {
  for (auto at = text.find(path); at != std::string::npos; at = text.find(path, at)) {
    text.replace(at, path.size(), "OUT");
  }
  return text;
}

// The files under out/failures/<kind>/, sorted.
std::vector<std::string> failure_files(const fs::path& out, const std::string& kind) {
  std::vector<std::string> files;
  const fs::path folder = out / "failures" / kind;
  if (fs::exists(folder)) {
    for (const auto& entry : fs::directory_iterator(folder)) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One test, not a fixture shared by several: ctest runs every test in a process of its own.
TEST(StressCli, HundredScenariosRunWithoutCrashOrNonFiniteValueAndTheirFailuresReplay) {
  const TempDir dir;
  const fs::path out = dir.path() / "stress100";
  const int count = testing::workload(100, 12);
  const RunResult run = run_apfplan({"stress", "--count", std::to_string(count), "--seed", "1",
                                     "--duration", "6", "--jobs", "2", "--out", out.string()});
  ASSERT_TRUE(run.exited) << "killed by signal " << run.signal << "\n" << run.err;
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;

  const CsvData table = parse_csv(slurp(out / "stress.csv"));
  ASSERT_EQ(table.rows.size(), 5u);  // four guide lines and all
  const int guide = table.column("guide"), runs = table.column("runs");
  const int crashes = table.column("crashes [runs]"),
            non_finite = table.column("non-finite [runs]");
  ASSERT_GE(guide, 0);
  ASSERT_GE(runs, 0);
  ASSERT_GE(crashes, 0);
  ASSERT_GE(non_finite, 0);
  for (const char* column : {"collisions [runs]", "collision steps [steps]", "at fault [runs]",
                             "at fault, static [runs]", "ok [cycles]", "fallback [cycles]",
                             "stop [cycles]", "emergency [cycles]", "progress mean [m]"}) {
    EXPECT_GE(table.column(column), 0) << column;
  }
  const std::vector<std::string> names = {"traditional", "dp", "rrt", "apf", "all"};
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& row = table.rows[i];
    EXPECT_EQ(row[static_cast<std::size_t>(guide)], names[i]);
    EXPECT_EQ(row[static_cast<std::size_t>(runs)],
              std::to_string(i + 1 < table.rows.size() ? count : 4 * count));
    EXPECT_EQ(row[static_cast<std::size_t>(crashes)], "0") << names[i];
    EXPECT_EQ(row[static_cast<std::size_t>(non_finite)], "0") << names[i];
  }
  const std::string md = slurp(out / "stress.md");
  EXPECT_NE(md.find("Result: passed"), std::string::npos) << md;
  EXPECT_NE(md.find("| guide | runs | crashes [runs] |"), std::string::npos);
  EXPECT_NE(run.out.find("| guide | runs | crashes [runs] |"), std::string::npos) << run.out;
  EXPECT_TRUE(failure_files(out, "crash").empty());
  EXPECT_TRUE(failure_files(out, "non_finite").empty());

  // Every at-fault file is also a collision file, and both are listed in stress.md.
  for (const std::string& file : failure_files(out, "at_fault")) {
    const std::string name = fs::path(file).filename().string();
    EXPECT_TRUE(fs::exists(out / "failures" / "collision" / name)) << name;
    EXPECT_NE(md.find("failures/at_fault/" + name), std::string::npos) << name;
  }
  // Every collision file is listed in stress.md and validates.
  const std::vector<std::string> files = failure_files(out, "collision");
  for (const std::string& file : files) {
    const std::string relative = "failures/collision/" + fs::path(file).filename().string();
    EXPECT_NE(md.find(relative), std::string::npos) << relative << " is not listed in stress.md";
  }
  if (files.empty())
    return;  // seed 1 has collisions at the time of writing; then nothing to replay
  std::vector<std::string> args = {"validate"};
  args.insert(args.end(), files.begin(), files.end());
  const RunResult validate = run_apfplan(args);
  EXPECT_EQ(validate.exit_code, 0) << validate.err;

  // The first one collides again when replayed with a guide that collided in the stress run
  // (its row in stress.md: | scenario | collision | guides | detail | file |).
  const std::string name = fs::path(files.front()).stem().string();
  const auto line_start = md.find("| " + name + " | collision | ");
  ASSERT_NE(line_start, std::string::npos);
  const std::string line = md.substr(line_start, md.find('\n', line_start) - line_start);
  const auto guides_start = line.find(" | collision | ") + std::string(" | collision | ").size();
  const std::string replayed =
      line.substr(guides_start, line.find_first_of(", ", guides_start) - guides_start);
  const TempDir replay;
  const RunResult rerun =
      run_apfplan({"run", files.front(), "--guides", replayed, "--out", replay.path().string()});
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const auto summary =
      nlohmann::json::parse(slurp(replay.path() / name / replayed / "summary.json"));
  EXPECT_GT(summary["collision_steps"].get<int>(), 0) << name << " " << replayed;

  // The first at-fault file, replayed with its first at-fault guide, has an at-fault
  // collision again.
  const std::vector<std::string> at_fault = failure_files(out, "at_fault");
  if (at_fault.empty()) return;
  const std::string af_name = fs::path(at_fault.front()).stem().string();
  const auto af_start = md.find("| " + af_name + " | at_fault | ");
  ASSERT_NE(af_start, std::string::npos);
  const auto af_guides = af_start + ("| " + af_name + " | at_fault | ").size();
  const std::string af_guide = md.substr(af_guides, md.find_first_of(", |", af_guides) - af_guides);
  const TempDir af_replay;
  const RunResult af_rerun = run_apfplan(
      {"run", at_fault.front(), "--guides", af_guide, "--out", af_replay.path().string()});
  ASSERT_EQ(af_rerun.exit_code, 0) << af_rerun.err;
  const auto af_summary =
      nlohmann::json::parse(slurp(af_replay.path() / af_name / af_guide / "summary.json"));
  EXPECT_GT(af_summary["safety"]["at_fault_collisions"].get<int>(), 0)
      << af_name << " " << af_guide;
}

TEST(StressCli, OneJobGivesTheSameFilesAsTwo) {
  const TempDir one, two;
  auto stress = [](const fs::path& out, const char* jobs) {
    return run_apfplan({"stress", "--count", std::to_string(testing::workload(25, 4)), "--seed",
                        "5", "--duration", "6", "--jobs", jobs, "--out", out.string()});
  };
  const RunResult r1 = stress(one.path(), "1"), r2 = stress(two.path(), "2");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(slurp(one.path() / "stress.md"), slurp(two.path() / "stress.md"));
  EXPECT_EQ(slurp(one.path() / "stress.csv"), slurp(two.path() / "stress.csv"));
  EXPECT_EQ(with_placeholder(r1.out, one.path().string()),
            with_placeholder(r2.out, two.path().string()));
  const auto failures = [](const fs::path& out) {
    std::vector<std::string> all;
    for (const char* kind : {"crash", "non_finite", "collision", "at_fault"}) {
      for (const std::string& f : failure_files(out, kind)) {
        all.push_back(std::string(kind) + "/" + fs::path(f).filename().string() + ":" + slurp(f));
      }
    }
    return all;
  };
  EXPECT_EQ(failures(one.path()), failures(two.path()));
}

TEST(StressCliArguments, BadArgumentsExitTwoWithOneLine) {
  const TempDir dir;
  const std::string out = (dir.path() / "x").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"stress"},
        {"stress", "--count", "0", "--out", out},
        {"stress", "--count", "ten", "--out", out},
        {"stress", "--seed", "-1", "--out", out},
        {"stress", "--seed", "18446744073709551616", "--out", out},
        {"stress", "--jobs", "0", "--out", out},
        {"stress", "--duration", "0", "--out", out},
        {"stress", "--duration", "nan", "--out", out},
        {"stress", "--frobnicate", "--out", out},
        {"stress", "scenarios/paper_static.json", "--out", out}}) {
    const RunResult r = run_apfplan(args);
    EXPECT_EQ(r.exit_code, 2) << args.size() << " " << args.back();
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("apfplan stress: "), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(StressCliArguments, HelpNamesEveryOption) {
  const RunResult r = run_apfplan({"stress", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--out", "--count", "--seed", "--jobs", "--duration", "stress.md",
                             "stress.csv", "failures/"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
  const RunResult top = run_apfplan({"--help"});
  EXPECT_NE(top.out.find("stress"), std::string::npos);
}

TEST(StressCliArguments, ASmallRunWritesItsFilesAndReplacesOldFailures) {
  const TempDir dir;
  const fs::path stale = dir.path() / "failures" / "crash" / "stress_1_9999.json";
  fs::create_directories(stale.parent_path());
  std::ofstream(stale) << "{}";
  const RunResult r = run_apfplan(
      {"stress", "--count", "3", "--seed", "42", "--duration", "1", "--out", dir.path().string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "stress.md"));
  EXPECT_TRUE(fs::exists(dir.path() / "stress.csv"));
  EXPECT_FALSE(fs::exists(stale));
  const std::string md = slurp(dir.path() / "stress.md");
  EXPECT_NE(md.find("3 random scenarios (seed 42)"), std::string::npos) << md;
}

}  // namespace
}  // namespace apfplan
