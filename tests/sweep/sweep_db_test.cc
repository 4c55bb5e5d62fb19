// The results database: schema, one transaction per run, refusal of another sweep's or a busy
// database, merge (a run twice is kept once, the first wins), CSV export; the metric
// flattening; the runner (thread count does not change results, recorded runs are skipped).
#include "core/sweep/sweep_db.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/csv.h"
#include "core/sweep/run_record.h"
#include "core/sweep/sweep_runner.h"
#include "tests/sweep/sweep_test_util.h"

namespace apfplan::sweep {
namespace {

using testing::TempDir;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::vector<const ParamSpec*> columns() {
  return {find_param("apf.d0"), find_param("rrt.max_iterations"), find_param("solver.backend")};
}

// Built, not assigned: g++ 12 gives a false -Wrestrict on assigning string literals here.
DbInfo info(const std::string& sha = "s1") {
  return DbInfo{.kind = "sweep",
                .name = "t",
                .source = "t.json",
                .sha256 = sha,
                .spec_text = "{\"a\": 'quoted', \"b\": \"x,y\"}\n",
                .run_count = 3,
                .parameters = parameters_json(columns())};
}

RunRecord record(const std::string& id, std::size_t index, double gap) {
  RunRecord r;
  r.run_id = id;
  r.run_index = index;
  r.scenario = "alpha";
  r.scenario_sha256 = "abc";
  r.guide = "apf";
  r.sampling = "adaptive";
  r.seed = 1;
  r.values = {30.0 + static_cast<double>(index), 100.0, 1.0};
  r.status = RunStatus::kOk;
  r.wall_s = 0.25;
  r.finished_utc = "2026-01-01T00:00:00Z";
  r.metrics = {{"summary.gap_min_m", gap}, {"obstacles.o.gap_min_m", kNan}, {"steps", 201.0}};
  return r;
}

TEST(FlattenMetrics, NamesEveryNumberAndAggregatesThePassedObstacles) {
  RunMetrics m;
  m.scenario = "alpha";
  ClearanceMetrics a, b, c;
  a.id = "o1";
  a.passing_steps = 10;
  a.gap_min = 0.9;
  a.in_band_share = 0.5;
  b.id = "o2";
  b.passing_steps = 4;
  b.gap_min = 0.7;
  b.in_band_share = 1.0;
  c.id = "o3";  // never passed: NaN gaps
  m.obstacles = {a, b, c};
  m.smoothness.yaw_rate_rms = 0.04;
  m.collision_steps = 2;
  const auto flat = flatten_metrics(m);
  std::map<std::string, double> byname;
  for (const auto& v : flat) byname[v.name] = v.value;
  EXPECT_TRUE(std::is_sorted(flat.begin(), flat.end(),
                             [](const MetricValue& x, const MetricValue& y) { return x.name < y.name; }));
  EXPECT_EQ(byname.at("obstacles.o1.gap_min_m"), 0.9);
  EXPECT_EQ(byname.at("obstacles.o2.in_band_share"), 1.0);
  EXPECT_TRUE(std::isnan(byname.at("obstacles.o3.gap_min_m")));
  EXPECT_EQ(byname.at("obstacles.o3.passing_steps"), 0.0);
  EXPECT_EQ(byname.at("smoothness.yaw_rate_rms_radps"), 0.04);
  EXPECT_EQ(byname.at("collision_steps"), 2.0);
  EXPECT_EQ(byname.at("summary.obstacles_passed"), 2.0);
  EXPECT_EQ(byname.at("summary.gap_min_m"), 0.7);
  EXPECT_EQ(byname.at("summary.in_band_share"), 0.75);
  EXPECT_EQ(byname.count("scenario"), 0u);
  EXPECT_EQ(byname.count("obstacles.o1.id"), 0u);
}

TEST(FlattenMetrics, NoObstaclePassedGivesUndefinedAggregates) {
  const auto flat = flatten_metrics(RunMetrics{});
  std::map<std::string, double> byname;
  for (const auto& v : flat) byname[v.name] = v.value;
  EXPECT_EQ(byname.at("summary.obstacles_passed"), 0.0);
  EXPECT_TRUE(std::isnan(byname.at("summary.gap_min_m")));
  EXPECT_TRUE(std::isnan(byname.at("summary.in_band_share")));
}

TEST(IsTimingMetric, OnlyTheMilliseconds) {
  EXPECT_TRUE(is_timing_metric("timing.plan_ms_median"));
  EXPECT_TRUE(is_timing_metric("timing.stage_mean.dp_path_ms"));
  EXPECT_FALSE(is_timing_metric("timing.samples_kept_mean"));
  EXPECT_FALSE(is_timing_metric("summary.gap_min_m"));
}

TEST(SweepDb, RecordsRunsAndReadsThemBack) {
  TempDir dir;
  const auto file = dir.path() / "sub" / "sweep.sqlite";
  {
    auto db = SweepDb::open_for_writing(file, info(), columns());
    ASSERT_TRUE(db) << db.error().message;
    ASSERT_TRUE(db->insert(record("r0", 0, 0.5)));
    ASSERT_TRUE(db->insert(record("r1", 1, 0.6)));
    // A second insert of a recorded run fails whole: no metric row is added twice.
    EXPECT_FALSE(db->insert(record("r1", 1, 0.7)));
  }
  auto db = SweepDb::open_existing(file);
  ASSERT_TRUE(db) << db.error().message;
  auto ids = db->run_ids();
  ASSERT_TRUE(ids);
  EXPECT_EQ(*ids, (std::set<std::string>{"r0", "r1"}));
  auto m = db->metrics_of("r1");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->size(), 3u);
  EXPECT_EQ(m->at("summary.gap_min_m"), 0.6);
  EXPECT_TRUE(std::isnan(m->at("obstacles.o.gap_min_m")));
  auto results = read_results(*db);
  ASSERT_TRUE(results);
  EXPECT_EQ(results->params, (std::vector<std::string>{"apf.d0", "rrt.max_iterations", "solver.backend"}));
  ASSERT_EQ(results->runs.size(), 2u);
  const ResultRow& r = results->runs[1];
  EXPECT_EQ(r.run_id, "r1");
  EXPECT_EQ(r.values, (std::vector<double>{31.0, 100.0, 1.0}));
  EXPECT_EQ(r.labels, (std::vector<std::string>{"31", "100", "ipopt"}));
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(r.wall_s, 0.25);
  EXPECT_EQ(results->info.at("sha256"), "s1");
  EXPECT_EQ(results->info.at("spec"), info().spec_text);
  EXPECT_EQ(results->info.at("format"), "apfplan.sweepdb/2");
}

TEST(SweepDb, RefusesAnotherSweepAndASecondWriter) {
  TempDir dir;
  const auto file = dir.path() / "sweep.sqlite";
  {
    auto db = SweepDb::open_for_writing(file, info(), columns());
    ASSERT_TRUE(db);
    auto second = SweepDb::open_for_writing(file, info(), columns());
    ASSERT_FALSE(second);
    EXPECT_NE(second.error().message.find("in use by another process"), std::string::npos)
        << second.error().message;
  }
  auto other = SweepDb::open_for_writing(file, info("s2"), columns());
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("holds the results of sweep 't'"), std::string::npos)
      << other.error().message;
  auto again = SweepDb::open_for_writing(file, info(), columns());
  EXPECT_TRUE(again) << again.error().message;
  auto missing = SweepDb::open_existing(dir.path() / "nope.sqlite");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no such results database"), std::string::npos);
}

TEST(SweepDb, MergeKeepsEachRunOnceTheFirstWins) {
  TempDir dir;
  const auto a = dir.path() / "a" / "sweep.sqlite", b = dir.path() / "b" / "sweep.sqlite";
  {
    auto da = SweepDb::open_for_writing(a, info(), columns());
    auto dbb = SweepDb::open_for_writing(b, info(), columns());
    ASSERT_TRUE(da && dbb);
    ASSERT_TRUE(da->insert(record("r0", 0, 0.5)));
    ASSERT_TRUE(da->insert(record("r1", 1, 0.6)));
    ASSERT_TRUE(dbb->insert(record("r1", 1, 0.9)));  // the same run, other timing-like value
    ASSERT_TRUE(dbb->insert(record("r2", 2, 0.7)));
  }
  const auto out = dir.path() / "m" / "merged.sqlite";
  auto stats = merge_databases(out, {dir.path() / "a", b});
  ASSERT_TRUE(stats) << stats.error().message;
  EXPECT_EQ(stats->runs_added, 3u);
  EXPECT_EQ(stats->runs_duplicate, 1u);
  {
    auto db = SweepDb::open_existing(out);
    ASSERT_TRUE(db);
    auto results = read_results(*db);
    ASSERT_TRUE(results);
    ASSERT_EQ(results->runs.size(), 3u);
    EXPECT_EQ(results->runs[1].metrics.at("summary.gap_min_m"), 0.6);
    EXPECT_EQ(results->runs[1].metrics.size(), 3u);
    EXPECT_EQ(results->info.at("sha256"), "s1");
  }
  auto again = merge_databases(out, {b});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->runs_added, 0u);
  EXPECT_EQ(again->runs_duplicate, 2u);

  const auto c = dir.path() / "c" / "sweep.sqlite";
  ASSERT_TRUE(SweepDb::open_for_writing(c, info("other"), columns()));
  const Status mixed = check_mergeable(dir.path() / "m2.sqlite", {a, c});
  ASSERT_FALSE(mixed);
  EXPECT_NE(mixed.error().message.find("holds sweep 't'"), std::string::npos) << mixed.error().message;
  EXPECT_FALSE(merge_databases(out, {c}));
  EXPECT_FALSE(check_mergeable(a, {a}));
}

TEST(SweepDb, ExportWritesEveryTableShortestExact) {
  TempDir dir;
  const auto file = dir.path() / "sweep.sqlite";
  auto db = SweepDb::open_for_writing(file, info(), columns());
  ASSERT_TRUE(db);
  ASSERT_TRUE(db->insert(record("r0", 0, 0.1 + 0.2)));
  auto files = export_csv(*db, dir.path() / "csv");
  ASSERT_TRUE(files) << files.error().message;
  ASSERT_EQ(files->size(), 3u);
  const CsvData runs = parse_csv(testing::slurp(dir.path() / "csv" / "runs.csv"));
  ASSERT_EQ(runs.rows.size(), 1u);
  EXPECT_EQ(runs.rows[0][static_cast<std::size_t>(runs.column("apf.d0"))], "30");
  EXPECT_EQ(runs.rows[0][static_cast<std::size_t>(runs.column("solver.backend"))], "ipopt");
  const CsvData metrics = parse_csv(testing::slurp(dir.path() / "csv" / "metrics.csv"));
  ASSERT_EQ(metrics.header, (std::vector<std::string>{"run_id", "metric", "value"}));
  ASSERT_EQ(metrics.rows.size(), 3u);
  for (const auto& row : metrics.rows) {
    if (row[1] == "summary.gap_min_m") {
      EXPECT_EQ(std::stod(row[2]), 0.1 + 0.2);
    }
    if (row[1] == "obstacles.o.gap_min_m") {
      EXPECT_EQ(row[2], "");
    }
  }
  EXPECT_NE(testing::slurp(dir.path() / "csv" / "sweep.csv").find("apfplan.sweepdb/2"),
            std::string::npos);
}

// Short real runs: the runner gives the same metrics on 1 and 3 threads and skips what the
// database has.
TEST(RunPlan, ResultsDoNotDependOnThreadsAndRecordedRunsAreSkipped) {
  TempDir dir;
  testing::write_scenario(dir.path() / "a.json", "alpha", 1.0);
  auto scenario = load_scenario(dir.path() / "a.json");
  ASSERT_TRUE(scenario) << scenario.error().message;
  SweepPlan plan;
  plan.scenarios.push_back(*scenario);
  plan.params = {find_param("apf.d0")};
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < 4; ++i) {
    SweepRun run;
    run.index = i;
    run.guide = i % 2 == 0 ? Guide::kApf : Guide::kTraditional;
    run.seed = 1;
    run.values = {30.0 + 10.0 * static_cast<double>(i / 2)};
    run.id = run_id(scenario->sha256, run.guide, run.sampling, run.seed, plan.params, run.values);
    plan.runs.push_back(run);
    all.push_back(i);
  }
  DbInfo i = info();
  i.parameters = parameters_json(plan.params);
  auto one = SweepDb::open_for_writing(dir.path() / "1.sqlite", i, plan.params);
  auto three = SweepDb::open_for_writing(dir.path() / "3.sqlite", i, plan.params);
  ASSERT_TRUE(one && three);
  std::size_t commits = 0;
  RunnerOptions o1{1, [&](const RunRecord&, const SweepProgress&) { ++commits; }};
  const RunnerResult r1 = run_sweep_plan(plan, all, *one, o1);
  ASSERT_TRUE(r1.written);
  EXPECT_EQ(r1.progress.done, 4u);
  EXPECT_EQ(commits, 4u);
  // Half of it first, then all: the second call skips the two recorded runs.
  const RunnerResult r3a = run_sweep_plan(plan, {0, 3}, *three, RunnerOptions{3, {}});
  const RunnerResult r3b = run_sweep_plan(plan, all, *three, RunnerOptions{3, {}});
  ASSERT_TRUE(r3a.written && r3b.written);
  EXPECT_EQ(r3b.progress.skipped, 2u);
  EXPECT_EQ(r3b.progress.done, 4u);
  auto a = read_results(*one), b = read_results(*three);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->runs.size(), 4u);
  ASSERT_EQ(b->runs.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(a->runs[k].run_id, b->runs[k].run_id);
    EXPECT_EQ(a->runs[k].status, "ok");
    for (const auto& [name, value] : a->runs[k].metrics) {
      if (is_timing_metric(name)) continue;
      const double other = b->runs[k].metrics.at(name);
      EXPECT_TRUE(value == other || (std::isnan(value) && std::isnan(other))) << name;
    }
  }
}

}  // namespace
}  // namespace apfplan::sweep
