// Drives the built apfplan binary (APFPLAN_BINARY) and the launcher scripts as a user would,
// on scenarios/sweeps/smoke.json: --jobs 1 and --jobs 2 give the same metrics, two shards
// merged equal the unsharded sweep, a sweep killed with SIGKILL resumes with every run
// exactly once, malformed files get one line with their JSON pointer and exit 2, GNU
// parallel on localhost equals the unsharded sweep, the Slurm script parses and submits an
// array and a dependent merge (with a stub sbatch), export, sweep-report and tune write
// their files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../common/run_binary.h"
#include "core/common/csv.h"
#include "core/sweep/sweep_db.h"
#include "tests/sweep/sweep_test_util.h"

namespace apfplan::sweep {
namespace {

namespace fs = std::filesystem;
using testing::kSourceDir;
using testing::slurp;
using testing::TempDir;
using testing::write_text;

const fs::path kBinary = APFPLAN_BINARY;
const fs::path kSmoke = kSourceDir / "scenarios" / "sweeps" / "smoke.json";

using apfplan::testing::RunResult;
using apfplan::testing::spawn_process;

RunResult run(const std::vector<std::string>& argv, const std::vector<std::string>& env = {}) {
  return apfplan::testing::run_process(argv, env);
}

RunResult apfplan(std::vector<std::string> args) {
  args.insert(args.begin(), kBinary.string());
  return run(args);
}

using apfplan::testing::lines_of;

// What must not depend on threads, shards or resuming: per run id, the identity columns and
// every metric but the timing ones.
struct Snapshot {
  std::map<std::string, std::string> identity;
  std::map<std::string, std::map<std::string, double>> metrics;
};

Snapshot snapshot(const fs::path& db_path) {
  Snapshot s;
  auto db = SweepDb::open_existing(database_path(db_path));
  if (!db) {
    ADD_FAILURE() << db.error().message;
    return s;
  }
  auto results = read_results(*db);
  if (!results) {
    ADD_FAILURE() << results.error().message;
    return s;
  }
  for (const ResultRow& r : results->runs) {
    std::string id = std::to_string(r.run_index) + " " + r.scenario + " " + r.scenario_sha256 +
                     " " + r.guide + " " + r.sampling + " " + std::to_string(r.seed) + " " +
                     r.status;
    for (const auto& l : r.labels) id += " " + l;
    s.identity[r.run_id] = id;
    for (const auto& [name, value] : r.metrics) {
      if (!is_timing_metric(name)) s.metrics[r.run_id][name] = value;
    }
  }
  return s;
}

// Metric by metric, bit for bit (NaN equal to NaN).
void expect_same(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.identity, b.identity);
  ASSERT_EQ(a.metrics.size(), b.metrics.size());
  for (const auto& [id, metrics] : a.metrics) {
    const auto it = b.metrics.find(id);
    ASSERT_NE(it, b.metrics.end()) << id;
    ASSERT_EQ(metrics.size(), it->second.size()) << id;
    for (const auto& [name, value] : metrics) {
      const double other = it->second.at(name);
      EXPECT_TRUE(value == other || (std::isnan(value) && std::isnan(other)))
          << id << " " << name << ": " << value << " vs " << other;
    }
  }
}

std::vector<std::string> dry_run_ids(const fs::path& sweep) {
  const RunResult r = apfplan({"sweep", sweep.string(), "--dry-run"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> ids;
  const auto lines = lines_of(r.out);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::istringstream fields(lines[i]);
    std::string index, id;
    fields >> index >> id;
    ids.push_back(id);
  }
  return ids;
}

// A tiny sweep for the tests of the other commands: 4 runs of 1 s.
fs::path tiny_sweep(const fs::path& dir, const std::string& name = "tiny") {
  testing::write_scenario(dir / "a.json", "alpha", 1.0);
  const fs::path file = dir / (name + ".json");
  write_text(file, R"({"schema": "apfplan.sweep/1", "name": ")" + name + R"(",
    "scenarios": ["a.json"], "guides": ["apf", "traditional"],
    "parameters": {"apf.d0": [30, 50], "dp_path.w5": [0.5]}})");
  return file;
}

TEST(SweepCli, JobsOneAndTwoGiveTheSameMetrics) {
  const TempDir dir;
  const RunResult one = apfplan({"sweep", kSmoke.string(), "--out", (dir.path() / "j1").string(),
                                 "--jobs", "1"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const RunResult two = apfplan({"sweep", kSmoke.string(), "--out", (dir.path() / "j2").string(),
                                 "--jobs", "2"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(one.out.find("12 runs (shard 1/1 of 12), 0 already recorded, 12 run now"),
            std::string::npos)
      << one.out;
  const Snapshot a = snapshot(dir.path() / "j1"), b = snapshot(dir.path() / "j2");
  EXPECT_EQ(a.metrics.size(), 12u);
  expect_same(a, b);
  // Every run passed at least one obstacle, so the comparison covers clearance metrics.
  for (const auto& [id, m] : a.metrics) EXPECT_GE(m.at("summary.obstacles_passed"), 1.0) << id;
}

TEST(SweepCli, TwoShardsMergedEqualTheUnshardedSweep) {
  const TempDir dir;
  const fs::path s1 = dir.path() / "s1", s2 = dir.path() / "s2", all = dir.path() / "all";
  ASSERT_EQ(apfplan({"sweep", kSmoke.string(), "--out", s1.string(), "--shard", "1/2"}).exit_code,
            0);
  ASSERT_EQ(apfplan({"sweep", kSmoke.string(), "--out", s2.string(), "--shard", "2/2"}).exit_code,
            0);
  ASSERT_EQ(apfplan({"sweep", kSmoke.string(), "--out", all.string()}).exit_code, 0);
  const Snapshot a = snapshot(s1), b = snapshot(s2);
  EXPECT_EQ(a.metrics.size(), 6u);
  EXPECT_EQ(b.metrics.size(), 6u);
  for (const auto& [id, m] : a.metrics) EXPECT_EQ(b.metrics.count(id), 0u) << id;
  const fs::path merged = dir.path() / "merged" / "sweep.sqlite";
  // The first shard twice: a run present twice is kept once.
  const RunResult m = apfplan({"merge", merged.string(), s1.string(), (s2 / "sweep.sqlite").string(),
                               s1.string()});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("12 runs added, 6 duplicates kept once"), std::string::npos) << m.out;
  expect_same(snapshot(merged), snapshot(all));
}

TEST(SweepCli, SigkilledSweepResumesWithEveryRunExactlyOnce) {
  const TempDir dir;
  const fs::path out = dir.path() / "out", log = dir.path() / "log", err = dir.path() / "err";
  const pid_t pid = spawn_process({kBinary.string(), "sweep", kSmoke.string(), "--out",
                                   out.string(), "--jobs", "2", "--verbose"},
                                  log, err);
  ASSERT_GT(pid, 0);
  // --verbose prints a line after each commit: kill once two runs are in the database.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (lines_of(slurp(log)).size() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the sweep finished before it was killed";
  const std::size_t committed = lines_of(slurp(log)).size();
  ASSERT_GE(committed, 2u);
  ASSERT_LT(committed, 12u);
  {
    // What was committed before the kill is there, whole.
    const Snapshot killed = snapshot(out);
    EXPECT_GE(killed.metrics.size(), committed);
  }
  const RunResult rerun = apfplan({"sweep", kSmoke.string(), "--out", out.string(), "--jobs", "2"});
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(rerun.out.find(" 0 already recorded"), std::string::npos) << rerun.out;

  auto ids = dry_run_ids(kSmoke);
  std::sort(ids.begin(), ids.end());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((out / "sweep.sqlite").c_str(), &db), SQLITE_OK);
  auto query = [&](const std::string& sql) {
    std::vector<std::string> rows;
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
    while (st != nullptr && sqlite3_step(st) == SQLITE_ROW) {
      rows.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)));
    }
    sqlite3_finalize(st);
    return rows;
  };
  EXPECT_EQ(query("PRAGMA integrity_check"), (std::vector<std::string>{"ok"}));
  EXPECT_EQ(query("SELECT run_id FROM runs ORDER BY run_id"), ids);
  EXPECT_EQ(query("SELECT count(*) FROM runs"), (std::vector<std::string>{"12"}));
  // Every run has its whole set of metrics (as many as the other runs of its scenario).
  EXPECT_EQ(query("SELECT count(DISTINCT n) FROM (SELECT r.scenario, count(*) AS n FROM runs r "
                  "JOIN metrics m USING (run_id) GROUP BY r.run_id) GROUP BY scenario"),
            (std::vector<std::string>{"1", "1"}));
  sqlite3_close(db);
}

TEST(SweepCli, MalformedSweepFilesGetOneLineWithTheirPointerAndExit2) {
  const TempDir dir;
  testing::write_scenario(dir.path() / "a.json", "alpha", 1.0);
  const std::string h = R"({"schema": "apfplan.sweep/1", "name": "bad", "scenarios": ["a.json"])";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {h + R"(, "parameters": {"apf.d0": [70]}})", "/parameters/apf.d0/0"},
      {h + R"(, "parameters": {"apf.nope": [1]}})", "/parameters/apf.nope"},
      {h + R"(, "guides": ["apf", "fast"]})", "/guides/1"},
      {h + R"(, "seeds": [1, 1]})", "/seeds/1"},
      {h + R"(, "parametres": {}})", "/parametres"},
      {h + R"(, "parameters": {"apf.d0": {"from": 30, "to": 60}}})", "/parameters/apf.d0"},
      {h + R"(, "parameters": {"apf.d0": [40], "apf.d0": [50]}})", "/parameters/apf.d0"},
      {h + R"(, "parameters": {"safety.gap_min": [2.0]}})", "/parameters/safety.gap_min"},
      {R"({"schema": "apfplan.sweep/1", "name": "bad", "scenarios": ["missing.json"]})",
       "/scenarios/0"},
      {h + ", ", "/"},
  };
  const fs::path file = dir.path() / "bad.json";
  for (const auto& [text, pointer] : cases) {
    write_text(file, text);
    const RunResult r = apfplan({"sweep", file.string(), "--out", (dir.path() / "out").string()});
    EXPECT_TRUE(r.exited);
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_EQ(r.out, "") << text;
    const auto lines = lines_of(r.err);
    ASSERT_EQ(lines.size(), 1u) << text << "\n" << r.err;
    EXPECT_TRUE(lines[0].starts_with(file.string() + ": " + pointer + ": "))
        << text << "\n -> " << lines[0];
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << "no database for a bad sweep";
  }
  // Bad options are usage errors too.
  EXPECT_EQ(apfplan({"sweep", kSmoke.string(), "--out", "x", "--shard", "3/2"}).exit_code, 2);
  EXPECT_EQ(apfplan({"sweep", kSmoke.string(), "--out", "x", "--jobs", "0"}).exit_code, 2);
  EXPECT_EQ(apfplan({"sweep", kSmoke.string()}).exit_code, 2);
}

TEST(SweepCli, AnotherSweepIntoTheSameFolderIsRefused) {
  const TempDir dir;
  const fs::path a = tiny_sweep(dir.path(), "first"), b = tiny_sweep(dir.path(), "second");
  const fs::path out = dir.path() / "out";
  const RunResult first = apfplan({"sweep", a.string(), "--out", out.string()});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const RunResult second = apfplan({"sweep", b.string(), "--out", out.string()});
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_NE(second.err.find("holds the results of sweep 'first'"), std::string::npos) << second.err;
  EXPECT_EQ(lines_of(second.err).size(), 1u);
  const RunResult merge = apfplan({"merge", (dir.path() / "m.sqlite").string(), out.string(),
                                   (dir.path() / "none").string()});
  EXPECT_EQ(merge.exit_code, 2) << merge.err;
}

TEST(SweepCli, GnuParallelTwoShardsOnLocalhostMergeToTheUnshardedSweep) {
  if (run({"sh", "-c", "command -v parallel"}).exit_code != 0) {
    GTEST_SKIP() << "GNU parallel is not installed";
  }
  const TempDir dir;
  const fs::path out = dir.path() / "par", all = dir.path() / "all";
  const RunResult r = run({"bash", (kSourceDir / "tools" / "sweep-parallel.sh").string(), "-n", "2",
                           kSmoke.string(), out.string()},
                          {"APFPLAN=" + kBinary.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "shards" / "1-of-2" / "sweep.sqlite"));
  EXPECT_TRUE(fs::exists(out / "shards" / "2-of-2" / "sweep.sqlite"));
  ASSERT_EQ(apfplan({"sweep", kSmoke.string(), "--out", all.string()}).exit_code, 0);
  expect_same(snapshot(out), snapshot(all));
  // Run again: everything is recorded, nothing is added.
  const RunResult again = run({"bash", (kSourceDir / "tools" / "sweep-parallel.sh").string(), "-n",
                               "2", kSmoke.string(), out.string()},
                              {"APFPLAN=" + kBinary.string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 runs added, 12 duplicates kept once"), std::string::npos) << again.out;
  // A bad sweep file stops the script before any shard starts.
  write_text(dir.path() / "bad.json", "{}");
  const RunResult bad = run({"bash", (kSourceDir / "tools" / "sweep-parallel.sh").string(),
                             (dir.path() / "bad.json").string(), (dir.path() / "bad").string()},
                            {"APFPLAN=" + kBinary.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir.path() / "bad"));
}

TEST(SweepCli, SlurmScriptParsesAndSubmitsAnArrayAndADependentMerge) {
  const fs::path script = kSourceDir / "tools" / "sweep-slurm.sbatch";
  const RunResult syntax = run({"bash", "-n", script.string()});
  ASSERT_EQ(syntax.exit_code, 0) << syntax.err;
  // A stub sbatch that logs its arguments and answers like `sbatch --parsable`.
  const TempDir dir;
  const fs::path stub = dir.path() / "bin" / "sbatch", log = dir.path() / "sbatch.log";
  write_text(stub,
             "#!/bin/sh\n"
             "echo \"$*\" >> " + log.string() + "\n"
             "n=$(wc -l < " + log.string() + ")\n"
             "echo \"$((4000 + n));cluster\"\n");
  fs::permissions(stub, fs::perms::owner_all);
  const fs::path sweep = tiny_sweep(dir.path()), out = dir.path() / "slurm";
  const std::string path_env = "PATH=" + stub.parent_path().string() + ":" + std::getenv("PATH");
  const RunResult submit = run({"bash", script.string(), sweep.string(), out.string(), "2",
                                "--partition=short"},
                               {path_env, "APFPLAN=" + kBinary.string()});
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  const auto calls = lines_of(slurp(log));
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_NE(calls[0].find("--array=1-2"), std::string::npos) << calls[0];
  EXPECT_NE(calls[0].find("--partition=short"), std::string::npos) << calls[0];
  EXPECT_NE(calls[1].find("--dependency=afterok:4001"), std::string::npos) << calls[1];
  EXPECT_NE(calls[1].find("APFPLAN_SLURM_ROLE=merge"), std::string::npos) << calls[1];
  // What Slurm would then run: the two array tasks and the merge.
  for (const char* task : {"1", "2"}) {
    const RunResult t = run({"bash", script.string(), sweep.string(), out.string(), "2"},
                            {std::string("SLURM_ARRAY_TASK_ID=") + task, "SLURM_CPUS_PER_TASK=1",
                             "APFPLAN=" + kBinary.string()});
    ASSERT_EQ(t.exit_code, 0) << t.err;
  }
  const RunResult merge = run({"bash", script.string(), sweep.string(), out.string(), "2"},
                              {"APFPLAN_SLURM_ROLE=merge", "APFPLAN=" + kBinary.string()});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_EQ(snapshot(out).metrics.size(), 4u);
}

TEST(SweepCli, ExportReportAndTuneWriteTheirFiles) {
  const TempDir dir;
  const fs::path sweep = tiny_sweep(dir.path()), out = dir.path() / "out";
  ASSERT_EQ(apfplan({"sweep", sweep.string(), "--out", out.string()}).exit_code, 0);
  const RunResult exported = apfplan({"export", out.string(), "--csv"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const CsvData runs = parse_csv(slurp(out / "runs.csv"));
  EXPECT_EQ(runs.rows.size(), 4u);
  EXPECT_GE(runs.column("apf.d0"), 0);
  EXPECT_GT(parse_csv(slurp(out / "metrics.csv")).rows.size(), 4u * 40);
  const RunResult report = apfplan({"sweep-report", out.string()});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(slurp(out / "report" / "report.md").find("# Sweep report: tiny"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "report" / "effect_apf.d0.png"));
  EXPECT_EQ(apfplan({"export", (dir.path() / "nothing").string(), "--csv"}).exit_code, 2);

  write_text(dir.path() / "tune.json", R"({"schema": "apfplan.tune/1", "name": "tiny",
    "scenarios": ["a.json"], "guide": "apf", "algorithm": "cobyla", "max_evaluations": 2,
    "parameters": {"apf.d0": {"from": 35, "to": 55}}})");
  const fs::path tuned = dir.path() / "tuned";
  const RunResult tune = apfplan({"tune", (dir.path() / "tune.json").string(), "--out", tuned.string()});
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  const auto block = nlohmann::json::parse(slurp(tuned / "best_planner.json"));
  EXPECT_EQ(nlohmann::json::parse(tune.out), block);
  ASSERT_TRUE(block["planner"]["apf"]["d0"].is_number());
  const double d0 = block["planner"]["apf"]["d0"].get<double>();
  EXPECT_GE(d0, 35.0);
  EXPECT_LE(d0, 55.0);
  EXPECT_EQ(lines_of(tune.err).size(), 3u) << tune.err;  // two evaluations and the best
  const auto summary = nlohmann::json::parse(slurp(tuned / "tune_summary.json"));
  EXPECT_EQ(summary["evaluations"], 2);
}

}  // namespace
}  // namespace apfplan::sweep
