// `apfplan run` as a function (core/experiment/run_experiment.h): what it writes, and that a
// folder it cannot write stops it before any run.
#include "core/experiment/run_experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/params/registry.h"

namespace apfplan {
namespace {

namespace fs = std::filesystem;

// paper_static, cut to 1 s.
Scenario short_paper_static() {
  auto s = load_scenario(fs::path(APFPLAN_SOURCE_DIR) / "scenarios" / "paper_static.json");
  EXPECT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(apply_override(s->params, "simulation.duration=1").ok());
  return std::move(s).value();
}

RunExperimentSpec spec_into(const fs::path& out, int jobs) {
  RunExperimentSpec spec;
  spec.scenarios.push_back(short_paper_static());
  spec.scenario_texts.push_back("{}\n");
  spec.guides = {Guide::kTraditional, Guide::kApf};
  spec.sampling = {SamplingMode::kAdaptive};
  spec.jobs = jobs;
  spec.out = out;
  spec.command = {"apfplan", "run", "test"};
  return spec;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("apfplan_run_experiment_" + name);
  fs::remove_all(dir);
  return dir;
}

TEST(RunExperiment, WritesEveryRunItsTablesAndTheManifest) {
  const fs::path out = fresh_dir("writes");
  int calls = 0;
  RunExperimentSpec spec = spec_into(out, 2);
  spec.progress = [&](const RunOutcome&, int done, std::size_t total) {
    ++calls;
    EXPECT_LE(static_cast<std::size_t>(done), total);
  };
  const ExperimentResult r = run_experiment(spec);
  EXPECT_TRUE(r.errors.empty());
  EXPECT_FALSE(r.interrupted);
  ASSERT_EQ(r.outcomes.size(), 2u);
  EXPECT_EQ(calls, 2);
  // Job order: the scenario's guide lines as given, whatever finished first.
  EXPECT_EQ(r.outcomes[0].job.guide, Guide::kTraditional);
  EXPECT_EQ(r.outcomes[1].job.guide, Guide::kApf);
  const std::string name = spec.scenarios.front().name;
  EXPECT_EQ(*read_file(out / name / "scenario.json", 1 << 10), "{}\n");
  for (const char* run : {"traditional", "apf"}) {
    EXPECT_TRUE(fs::exists(out / name / run / "ego.csv")) << run;
    EXPECT_TRUE(fs::exists(out / name / run / "summary.json")) << run;
  }
  for (const char* table : {"runs", "clearance", "safety", "collisions"}) {
    EXPECT_TRUE(fs::exists(out / "tables" / (std::string(table) + ".csv"))) << table;
    EXPECT_TRUE(fs::exists(out / "tables" / (std::string(table) + ".md"))) << table;
  }
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  const CsvData runs = parse_csv(*read_file(out / "tables" / "runs.csv", 1 << 20));
  EXPECT_EQ(runs.rows.size(), 2u);
  fs::remove_all(out);
}

TEST(RunExperiment, AFolderItCannotWriteStopsItBeforeAnyRun) {
  const fs::path blocker = fresh_dir("blocked");
  std::ofstream(blocker) << "a file where the output folder should be\n";
  const ExperimentResult r = run_experiment(spec_into(blocker, 1));
  EXPECT_TRUE(r.outcomes.empty());
  ASSERT_EQ(r.errors.size(), 1u);
  // The one line names where it could not write: the scenario's folder under the blocker.
  EXPECT_NE(r.errors.front().find((blocker / "paper_static").string()), std::string::npos)
      << r.errors.front();
  fs::remove_all(blocker);
}

}  // namespace
}  // namespace apfplan
