// Clean interruption (issue "Reliability"): SIGINT / SIGTERM during run, reproduce and sweep
// stop after the runs in flight, leave only complete files (and a resumable sweep database),
// and exit 128 + signal with a one-line message.
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "../common/run_binary.h"

namespace apfplan::testing {
namespace {

// Every summary.json below `dir`.
std::vector<fs::path> summaries(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() == "summary.json") found.push_back(it->path());
  }
  return found;
}

// Starts `args` (writing under out_dir), sends `sig` once the first run is written, waits.
RunResult interrupt_after_first_run(const std::vector<std::string>& args, const fs::path& out_dir,
                                    const fs::path& logs, int sig) {
  const fs::path out = logs / "stdout", err = logs / "stderr";
  const pid_t pid = spawn_apfplan(args, out, err);
  if (pid < 0) return {};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (summaries(out_dir).empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, sig);
  return wait_process(pid, out, err);
}

using apfplan::testing::lines_of;

// Every run folder (one holding ego.csv, obstacles.csv or summary.json) has all three, whole;
// no temporary file is left. Returns the number of run folders.
std::size_t expect_only_complete_runs(const fs::path& dir) {
  std::size_t runs = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << entry.path();
    if (!entry.is_directory()) continue;
    const fs::path d = entry.path();
    const bool any = fs::exists(d / "ego.csv") || fs::exists(d / "obstacles.csv") ||
                     fs::exists(d / "summary.json");
    if (!any) continue;
    ++runs;
    EXPECT_TRUE(fs::exists(d / "ego.csv")) << d;
    EXPECT_TRUE(fs::exists(d / "obstacles.csv")) << d;
    EXPECT_TRUE(nlohmann::json::accept(slurp(d / "summary.json"))) << d;
  }
  return runs;
}

TEST(Interrupt, SigintDuringRunFinishesTheRunInFlightAndWritesNoTables) {
  const TempDir dir;
  const fs::path out = dir.path() / "out";
  const std::vector<std::string> args = {
      "run",       (kSourceDir / "scenarios" / "paper_static.json").string(),
      (kSourceDir / "scenarios" / "paper_dynamic.json").string(),
      "--sampling", "adaptive,uniform", "--jobs", "1", "--out", out.string()};
  const RunResult r = interrupt_after_first_run(args, out, dir.path(), SIGINT);
  ASSERT_TRUE(r.exited) << "killed by signal " << r.signal;
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const auto err = lines_of(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_NE(err[0].find("apfplan run: interrupted by SIGINT after "), std::string::npos) << err[0];
  EXPECT_NE(err[0].find(" of 16 runs"), std::string::npos) << err[0];
  const std::size_t runs = expect_only_complete_runs(out);
  EXPECT_GE(runs, 1u);
  EXPECT_LT(runs, 16u);
  EXPECT_NE(err[0].find("after " + std::to_string(runs) + " of"), std::string::npos) << err[0];
  EXPECT_FALSE(fs::exists(out / "tables"));
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
}

TEST(Interrupt, SigtermDuringReproduceWritesNoTablesFiguresOrManifest) {
  const TempDir dir;
  const fs::path out = dir.path() / "paper";
  const RunResult r = interrupt_after_first_run(
      {"reproduce", "--scenarios", (kSourceDir / "scenarios").string(), "--jobs", "1", "--out",
       out.string()},
      out, dir.path(), SIGTERM);
  ASSERT_TRUE(r.exited) << "killed by signal " << r.signal;
  EXPECT_EQ(r.exit_code, 143) << r.err;
  const auto err = lines_of(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_NE(err[0].find("apfplan reproduce: interrupted by SIGTERM after "), std::string::npos);
  const std::size_t runs = expect_only_complete_runs(out);
  EXPECT_GE(runs, 1u);
  EXPECT_LT(runs, 16u);
  EXPECT_FALSE(fs::exists(out / "tables"));
  EXPECT_FALSE(fs::exists(out / "figures"));
  EXPECT_FALSE(fs::exists(out / "manifest.json"));
}

TEST(Interrupt, SigintDuringSweepCommitsTheRunsInFlightAndTheSameCommandContinues) {
  const TempDir dir;
  const fs::path out = dir.path() / "sweep";
  const fs::path smoke = kSourceDir / "scenarios" / "sweeps" / "smoke.json";
  const std::vector<std::string> args = {"sweep", smoke.string(), "--out", out.string(), "--jobs",
                                         "1", "--verbose"};
  const fs::path log = dir.path() / "stdout", errf = dir.path() / "stderr";
  const pid_t pid = spawn_apfplan(args, log, errf);
  ASSERT_GT(pid, 0);
  // --verbose prints a line per committed run: interrupt after the first.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (lines_of(slurp(log)).empty() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGINT);
  const RunResult r = wait_process(pid, log, errf);
  ASSERT_TRUE(r.exited) << "killed by signal " << r.signal;
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const auto err = lines_of(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_NE(err[0].find("apfplan sweep: interrupted by SIGINT after "), std::string::npos);
  // Per-run lines, then nothing else on stdout (no summary line).
  const std::size_t committed = lines_of(r.out).size();
  EXPECT_GE(committed, 1u);
  EXPECT_LT(committed, 12u);
  const RunResult rerun = run_apfplan({"sweep", smoke.string(), "--out", out.string()});
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.out.find(", " + std::to_string(committed) + " already recorded, " +
                           std::to_string(12 - committed) + " run now"),
            std::string::npos)
      << rerun.out;
}

}  // namespace
}  // namespace apfplan::testing
