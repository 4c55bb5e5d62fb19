// The guide-line choice has one name, `guide` (issue 28); the older names are read the same:
// --variants / --variant on the command line, "variants" / "variant" in sweep and tune files
// (core/sweep; giving both names is an error naming the older one).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../common/run_binary.h"
#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/sweep/sweep_spec.h"
#include "core/sweep/tuner.h"

namespace {

namespace fs = std::filesystem;
using namespace apfplan::testing;  // run_apfplan, RunResult, TempDir, slurp, kSourceDir

RunResult run_static_dp(const std::string& option, const fs::path& out) {
  return run_apfplan({"run", (kSourceDir / "scenarios" / "paper_static.json").string(), option,
                      "dp", "--set", "simulation.duration=0.5", "--out", out.string()});
}

// ego.csv without its wall-time columns (*_ms).
std::string ego_without_wall_times(const fs::path& csv_file) {
  const apfplan::CsvData csv = apfplan::parse_csv(slurp(csv_file));
  std::string out;
  for (const auto& row : csv.rows) {
    for (std::size_t i = 0; i < row.size() && i < csv.header.size(); ++i) {
      if (!csv.header[i].ends_with("_ms")) out += row[i] + ",";
    }
    out += "\n";
  }
  return out;
}

TEST(GuideAlias, VariantsOnTheCommandLineRunsWhatGuidesRuns) {
  const TempDir dir;
  const RunResult guides = run_static_dp("--guides", dir.path() / "guides");
  const RunResult variants = run_static_dp("--variants", dir.path() / "variants");
  ASSERT_EQ(guides.exit_code, 0) << guides.err;
  ASSERT_EQ(variants.exit_code, 0) << variants.err;
  for (const fs::path& out : {dir.path() / "guides", dir.path() / "variants"}) {
    EXPECT_TRUE(fs::exists(out / "paper_static" / "dp" / "ego.csv")) << out;
    EXPECT_FALSE(fs::exists(out / "paper_static" / "apf")) << out;
  }
  EXPECT_EQ(ego_without_wall_times(dir.path() / "guides" / "paper_static" / "dp" / "ego.csv"),
            ego_without_wall_times(dir.path() / "variants" / "paper_static" / "dp" / "ego.csv"));
  // A command without a guide option still refuses the older name.
  const RunResult bad = run_apfplan({"validate", "--variants", "dp", "x.json"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--variants"), std::string::npos) << bad.err;
}

TEST(GuideAlias, SweepAndTuneFilesReadTheOlderKeysTheSame) {
  const TempDir dir;
  apfplan::write_file_atomic(dir.path() / "a.json",
                             slurp(kSourceDir / "scenarios" / "paper_static.json"));
  const std::string head =
      R"({"schema": "apfplan.sweep/1", "name": "t", "scenarios": ["a.json"], )";
  auto guides =
      apfplan::sweep::parse_sweep(head + R"("guides": ["rrt", "dp"]})", "s.json", dir.path());
  auto variants =
      apfplan::sweep::parse_sweep(head + R"("variants": ["rrt", "dp"]})", "s.json", dir.path());
  ASSERT_TRUE(guides) << guides.error().message;
  ASSERT_TRUE(variants) << variants.error().message;
  EXPECT_EQ(guides->guides, variants->guides);
  auto both = apfplan::sweep::parse_sweep(head + R"("guides": ["dp"], "variants": ["dp"]})",
                                          "s.json", dir.path());
  ASSERT_FALSE(both);
  EXPECT_NE(both.error().message.find("/variants"), std::string::npos) << both.error().message;

  const std::string tune = R"({"schema": "apfplan.tune/1", "name": "t", "scenarios": ["a.json"],
      "algorithm": "bobyqa", "max_evaluations": 3,
      "parameters": {"apf.d0": {}}, )";
  auto tune_guide = apfplan::sweep::parse_tune(tune + R"("guide": "rrt"})", "t.json", dir.path());
  auto tune_variant =
      apfplan::sweep::parse_tune(tune + R"("variant": "rrt"})", "t.json", dir.path());
  ASSERT_TRUE(tune_guide) << tune_guide.error().message;
  ASSERT_TRUE(tune_variant) << tune_variant.error().message;
  EXPECT_EQ(tune_guide->guide, apfplan::Guide::kRrt);
  EXPECT_EQ(tune_variant->guide, apfplan::Guide::kRrt);
}

}  // namespace
