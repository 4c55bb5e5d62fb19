// The benchmark's parts that need no closed-loop run: collecting and sharding files, the
// tables of hand-made rows, benchmark.json read back, and merging records. The runs
// themselves, --jobs and the merge of real shards: tests/cli/benchmark_cli_test.cc.
#include "core/benchmark/benchmark.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/common/files.h"

namespace apfplan::benchmark {
namespace {

namespace fs = std::filesystem;
using apfplan::testing::slurp;
using apfplan::testing::TempDir;

void touch(const fs::path& path) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << "<commonRoad/>\n";
}

TEST(BenchmarkFiles, AFolderGivesItsXmlFilesSortedAndEachOnce) {
  TempDir tmp;
  for (const char* f : {"b.xml", "a.XML", "notes.txt", "sub/c.xml"}) touch(tmp.path() / f);
  const std::string dir = tmp.path().string();
  auto files = collect_files({dir, dir + "/b.xml"}, false);
  ASSERT_TRUE(files) << files.error().message;
  EXPECT_EQ(*files, (std::vector<std::string>{dir + "/a.XML", dir + "/b.xml"}));
  files = collect_files({dir}, true);
  ASSERT_TRUE(files) << files.error().message;
  EXPECT_EQ(*files, (std::vector<std::string>{dir + "/a.XML", dir + "/b.xml", dir + "/sub/c.xml"}));
}

TEST(BenchmarkFiles, RefusesWhatIsNotABenchmarkInput) {
  TempDir tmp;
  touch(tmp.path() / "notes.txt");
  touch(tmp.path() / "x" / "same.xml");
  touch(tmp.path() / "y" / "same.xml");
  fs::create_directories(tmp.path() / "empty");
  const std::string dir = tmp.path().string();
  auto r = collect_files({dir + "/notes.txt"}, false);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind(dir + "/notes.txt: not a CommonRoad file", 0), 0u)
      << r.error().message;
  r = collect_files({dir + "/empty"}, false);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no CommonRoad file"), std::string::npos);
  r = collect_files({dir + "/missing.xml"}, false);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no such file"), std::string::npos);
  r = collect_files({dir}, true);  // two stems "same": their run folders would clash
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("same stem"), std::string::npos) << r.error().message;
}

TEST(BenchmarkFiles, ShardsSplitTheSortedListAsSweepDoes) {
  const std::vector<std::string> files = {"a", "b", "c", "d", "e"};
  EXPECT_EQ(shard_files(files, {1, 2}), (std::vector<std::string>{"a", "c", "e"}));
  EXPECT_EQ(shard_files(files, {2, 2}), (std::vector<std::string>{"b", "d"}));
  EXPECT_EQ(shard_files(files, {1, 1}), files);
  EXPECT_EQ(shard_files(files, {3, 7}), (std::vector<std::string>{"c"}));
}

BenchmarkRow run_row(const std::string& file, const std::string& guide, bool solved_run) {
  BenchmarkRow r;
  r.file = file;
  r.guide = guide;
  r.evidence = {solved_run, 4.0, 3.0, 5.0, 4.0, 0, 1.0, solved_run};
  r.solved = solved(r.evidence);
  r.feasibility.checked = true;
  r.feasibility.feasible = solved_run;
  if (!solved_run) r.feasibility.first = FeasibilityViolation{1.5, "steering_rate", 0.6, 0.4, "rad/s"};
  r.ok_cycles = 30;
  r.cycles = 40;
  r.non_ok_reasons = {{"qp_infeasible", 6}, {"emergency", 4}};
  r.ttc_min_s = 1.25;
  r.plan_median_ms = 2.0;
  r.plan_p99_ms = 5.0;
  r.wall_s = 0.5;
  return r;
}

BenchmarkRow refused_row(const std::string& file, const std::string& guide) {
  BenchmarkRow r;
  r.file = file;
  r.guide = guide;
  r.refusal = file + ": /commonRoad/lanelet[@id='3']: a junction | two successors";
  return r;
}

BenchmarkRecord sample_record() {
  BenchmarkRecord rec;
  rec.guides = {"dp", "apf"};
  rec.overrides = {"simulation.duration=3"};
  rec.files_total = 3;
  rec.rows = {run_row("a.xml", "dp", true),  run_row("a.xml", "apf", false),
              refused_row("b.xml", "dp"),    refused_row("b.xml", "apf"),
              run_row("c.xml", "dp", false), run_row("c.xml", "apf", false)};
  rec.rows[5].collision_events = 2;
  rec.rows[5].evidence.collision_steps = 3;
  rec.rows[5].at_fault_collisions = 1;
  rec.rows[4].collision_events = 1;  // hit from behind by a recorded car
  rec.rows[4].evidence.collision_steps = 2;
  rec.rows[4].rear_contacts = 1;
  return rec;
}

std::vector<std::string> column(const Table& t, const std::string& name) {
  const auto at = std::find(t.columns.begin(), t.columns.end(), name);
  EXPECT_NE(at, t.columns.end()) << name;
  std::vector<std::string> out;
  for (const auto& row : t.rows)
    out.push_back(row.at(static_cast<std::size_t>(at - t.columns.begin())));
  return out;
}

TEST(BenchmarkTables, PerGuideCountsFilesRunsAndShares) {
  const Table t = guides_table(sample_record());
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(column(t, "guide"), (std::vector<std::string>{"dp", "apf"}));
  EXPECT_EQ(column(t, "files solved"), (std::vector<std::string>{"1", "0"}));
  EXPECT_EQ(column(t, "files imported"), (std::vector<std::string>{"2", "2"}));
  EXPECT_EQ(column(t, "files given"), (std::vector<std::string>{"3", "3"}));
  EXPECT_EQ(column(t, "at-fault runs"), (std::vector<std::string>{"0", "1"}));
  EXPECT_EQ(column(t, "not-at-fault runs"), (std::vector<std::string>{"1", "0"}));
  EXPECT_EQ(column(t, "feasible [%]"), (std::vector<std::string>{"50.0 %", "0.0 %"}));
  EXPECT_EQ(column(t, "ok share [%]"), (std::vector<std::string>{"75.0 %", "75.0 %"}));
  EXPECT_EQ(column(t, "plan p99 [ms]"), (std::vector<std::string>{"5.000", "5.000"}));
}

TEST(BenchmarkTables, PerFileRowsSayWhatWasRefusedAndWhy) {
  const Table t = files_table(sample_record().rows);
  ASSERT_EQ(t.rows.size(), 6u);
  EXPECT_EQ(column(t, "imported")[0], "yes");
  EXPECT_EQ(column(t, "imported")[2], sample_record().rows[2].refusal);
  EXPECT_EQ(column(t, "solved"), (std::vector<std::string>{"yes", "no", "-", "-", "no", "no"}));
  EXPECT_EQ(column(t, "not-at-fault collisions")[4], "1");
  EXPECT_EQ(column(t, "rear contacts")[4], "1");
  EXPECT_EQ(column(t, "at-fault collisions")[5], "1");
  EXPECT_EQ(column(t, "feasible")[1], "no (steering_rate 0.600, limit 0.400, at 1.50 s)");
  // Most severe reason first (PlanReason's order), not alphabetical.
  EXPECT_EQ(column(t, "non-ok reasons [cycles]")[0], "emergency 4, qp_infeasible 6");
  const Table reasons = reasons_table(sample_record().rows);
  EXPECT_EQ(reasons.rows.size(), 8u);  // four runs x two reasons; none for refused files
  EXPECT_EQ(reasons.rows[0], (std::vector<std::string>{"a.xml", "dp", "emergency", "4", "10.0 %"}));
}

TEST(BenchmarkTables, ADrivableShareJustBelowOneNeverReadsAsWhole) {
  BenchmarkRecord rec = sample_record();
  rec.rows[0].evidence.drivable_area_share = 0.9999;
  EXPECT_EQ(column(files_table(rec.rows), "drivable area [%]")[0], "99.9 %");
}

TEST(BenchmarkRecordFile, ReadsBackToTheSameTables) {
  const BenchmarkRecord rec = sample_record();
  const std::string text = record_to_json(rec).dump();
  auto back = record_from_json(nlohmann::json::parse(text), "benchmark.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(files_table(back->rows).csv(), files_table(rec.rows).csv());
  EXPECT_EQ(guides_table(*back).csv(), guides_table(rec).csv());
  EXPECT_EQ(back->rows[1].feasibility.first->what, "steering_rate");
  EXPECT_TRUE(std::isnan(back->rows[2].ttc_min_s));
  nlohmann::json broken = nlohmann::json::parse(text);
  broken["rows"][1]["cycles"] = "forty";
  auto bad = record_from_json(broken, "x/benchmark.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message.rfind("x/benchmark.json: /rows/1/cycles: ", 0), 0u)
      << bad.error().message;
  // A record of the format before `guide` (apfplan.benchmark/1) is refused, both named.
  nlohmann::json older = nlohmann::json::parse(text);
  older["format"] = "apfplan.benchmark/1";
  auto refused = record_from_json(older, "x/benchmark.json");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("x/benchmark.json: /format: expected "
                                         "\"apfplan.benchmark/3\" (got \"apfplan.benchmark/1\""),
            std::string::npos)
      << refused.error().message;
}

TEST(BenchmarkRecordFile, MarkdownEscapesABarInARefusal) {
  TempDir tmp;
  ASSERT_TRUE(write_benchmark(tmp.path(), sample_record()));
  const std::string md = slurp(tmp.path() / "benchmark.md");
  EXPECT_NE(md.find("a junction \\| two successors"), std::string::npos);
  for (const char* f : {"benchmark.csv", "benchmark_summary.csv", "benchmark_reasons.csv",
                        "benchmark_reasons.md", "benchmark.json"}) {
    EXPECT_TRUE(fs::exists(tmp.path() / f)) << f;
  }
}

TEST(BenchmarkMerge, JoinsShardsInTheOrderOfTheWholeSet) {
  TempDir tmp;
  const BenchmarkRecord whole = sample_record();
  BenchmarkRecord first = whole, second = whole;
  first.shard = {1, 2};
  second.shard = {2, 2};
  first.rows = {whole.rows[0], whole.rows[1], whole.rows[4], whole.rows[5]};  // a.xml, c.xml
  second.rows = {whole.rows[2], whole.rows[3]};                               // b.xml
  ASSERT_TRUE(write_benchmark(tmp.path() / "s1", first));
  ASSERT_TRUE(write_benchmark(tmp.path() / "s2", second));
  std::vector<std::string> notes;
  auto merged = merge_records({tmp.path() / "s2", tmp.path() / "s1"}, &notes);
  ASSERT_TRUE(merged) << merged.error().message;
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(files_table(merged->rows).csv(), files_table(whole.rows).csv());
  EXPECT_EQ(guides_table(*merged).csv(), guides_table(whole).csv());
  EXPECT_EQ(merged->shard.count, 1u);
  // A shard given twice: each file kept once, and said so; a missing shard is said too.
  merged = merge_records({tmp.path() / "s1", tmp.path() / "s1"}, &notes);
  ASSERT_TRUE(merged);
  EXPECT_EQ(merged->rows.size(), 4u);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find("merged 1 of 2 shards"), std::string::npos) << notes[0];
  EXPECT_NE(notes[1].find("2 file(s) found in more than one shard"), std::string::npos) << notes[1];
}

TEST(BenchmarkMerge, RefusesRecordsOfAnotherBenchmark) {
  TempDir tmp;
  BenchmarkRecord a = sample_record(), b = sample_record();
  b.guides = {"dp"};
  ASSERT_TRUE(write_benchmark(tmp.path() / "a", a));
  ASSERT_TRUE(write_benchmark(tmp.path() / "b", b));
  auto merged = merge_records({tmp.path() / "a", tmp.path() / "b"});
  ASSERT_FALSE(merged);
  EXPECT_EQ(
      merged.error().message.rfind((tmp.path() / "b").string() + ": guides dp, but dp, apf", 0), 0u)
      << merged.error().message;
  merged = merge_records({tmp.path() / "nothing"});
  ASSERT_FALSE(merged);
  EXPECT_NE(merged.error().message.find("benchmark.json"), std::string::npos)
      << merged.error().message;
}

}  // namespace
}  // namespace apfplan::benchmark
