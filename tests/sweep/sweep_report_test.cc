// The sweep report on a synthetic sweep whose metrics are closed-form functions of its
// factors, so that the best and worst runs and the level means are known exactly.
#include "core/sweep/sweep_report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/sweep/sweep_test_util.h"

namespace apfplan::sweep {
namespace {

// d0 in {30, 45, 60} x w5 in {0.1, 0.2} x guide in {apf, traditional}, d0 slowest:
//   gap = d0 / 100 + w5 + (apf ? 0.05 : 0),  share = 2 w5,  yaw = d0 / 1000,  plan = 1 + w5.
SweepResults synthetic() {
  SweepResults r;
  r.info = {{"name", "synthetic"}, {"kind", "sweep"}, {"run_count", "12"}, {"source", "s.json"},
            {"sha256", "0123456789abcdef0123"}};
  r.params = {"apf.d0", "dp_path.w5"};
  std::size_t index = 0;
  for (const double d0 : {30.0, 45.0, 60.0}) {
    for (const double w5 : {0.1, 0.2}) {
      for (const std::string guide : {"apf", "traditional"}) {
        ResultRow row;
        row.run_id = "r" + std::to_string(index);
        row.run_index = index++;
        row.scenario = "alpha";
        row.guide = guide;
        row.sampling = "adaptive";
        row.seed = 1;
        row.values = {d0, w5};
        row.labels = {canonical_value(*find_param("apf.d0"), d0),
                      canonical_value(*find_param("dp_path.w5"), w5)};
        row.status = "ok";
        row.metrics = {{"summary.gap_min_m", d0 / 100 + w5 + (guide == "apf" ? 0.05 : 0.0)},
                       {"summary.in_band_share", 2 * w5},
                       {"smoothness.yaw_rate_rms_radps", d0 / 1000},
                       {"timing.plan_ms_median", 1 + w5}};
        r.runs.push_back(row);
      }
    }
  }
  return r;
}

const ReportMetric& metric(const std::string& name) {
  for (const auto& m : report_metrics()) {
    if (m.name == name) return m;
  }
  throw std::runtime_error(name);
}

TEST(SweepReport, BestAndWorstRuns) {
  const SweepResults r = synthetic();
  const auto best = best_runs(r, metric("summary.gap_min_m"), 2);
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(r.runs[best[0]].run_id, "r10");  // d0 60, w5 0.2, apf: 0.85
  EXPECT_EQ(r.runs[best[1]].run_id, "r11");  // d0 60, w5 0.2, traditional: 0.8
  const auto worst = worst_runs(r, metric("summary.gap_min_m"), 1);
  EXPECT_EQ(r.runs[worst.at(0)].run_id, "r1");  // d0 30, w5 0.1, traditional: 0.4
  // Lower is better for the yaw rate; ties go to the lower run index.
  const auto calm = best_runs(r, metric("smoothness.yaw_rate_rms_radps"), 3);
  EXPECT_EQ(r.runs[calm[0]].run_id, "r0");
  EXPECT_EQ(r.runs[calm[1]].run_id, "r1");
  EXPECT_EQ(r.runs[calm[2]].run_id, "r2");
  EXPECT_EQ(best_runs(r, metric("timing.plan_ms_median"), 100).size(), 12u);
}

TEST(SweepReport, LevelMeansAreTheMarginalMeans) {
  const SweepResults r = synthetic();
  const auto factors = sweep_factors(r);
  ASSERT_EQ(factors.size(), 3u);  // guide, apf.d0, dp_path.w5 (one sampling mode)
  EXPECT_EQ(factors[0].name, "guide");
  EXPECT_EQ(factors[0].labels, (std::vector<std::string>{"apf", "traditional"}));
  const Factor& d0 = factors[1];
  EXPECT_EQ(d0.labels, (std::vector<std::string>{"30", "45", "60"}));
  const LevelMeans gap = level_means(r, d0, "summary.gap_min_m");
  // d0 / 100 + mean(w5) + mean(apf bonus) = d0 / 100 + 0.15 + 0.025.
  EXPECT_NEAR(gap.mean[0], 0.475, 1e-12);
  EXPECT_NEAR(gap.mean[1], 0.625, 1e-12);
  EXPECT_NEAR(gap.mean[2], 0.775, 1e-12);
  EXPECT_EQ(gap.count, (std::vector<std::size_t>{4, 4, 4}));
  const LevelMeans share = level_means(r, factors[2], "summary.in_band_share");
  EXPECT_NEAR(share.mean[0], 0.2, 1e-12);
  EXPECT_NEAR(share.mean[1], 0.4, 1e-12);
  const LevelMeans v = level_means(r, factors[0], "summary.gap_min_m");
  EXPECT_NEAR(v.mean[0] - v.mean[1], 0.05, 1e-12);
}

TEST(SweepReport, ManyDistinctValuesAreBinned) {
  SweepResults r;
  r.params = {"dp_path.w5", "apf.d0"};
  for (int i = 0; i < 30; ++i) {
    ResultRow row;
    row.run_index = static_cast<std::size_t>(i);
    row.guide = "apf";
    row.sampling = "adaptive";
    row.values = {std::pow(10.0, 3.0 * i / 29.0), 30.0 + i};  // 1 .. 1000, 30 .. 59
    row.labels = {"", ""};
    r.runs.push_back(row);
  }
  const auto factors = sweep_factors(r);
  ASSERT_EQ(factors.size(), 2u);
  const Factor& w5 = factors[0];
  EXPECT_TRUE(w5.log_bins);
  ASSERT_EQ(w5.labels.size(), 6u);
  EXPECT_EQ(w5.level.front(), 0);
  EXPECT_EQ(w5.level.back(), 5);
  EXPECT_EQ(w5.level[15], 3);  // 10^(45/29) = 35.6, in the fourth half-decade [31.6, 100)
  const Factor& d0 = factors[1];
  EXPECT_FALSE(d0.log_bins);
  EXPECT_EQ(d0.level[4], 0);   // 34 in [30, 34.83)
  EXPECT_EQ(d0.level[5], 1);   // 35
  EXPECT_EQ(d0.level.back(), 5);
}

TEST(SweepReport, MarkdownHasTheTables) {
  const std::string md = report_markdown(synthetic(), {"effect_apf.d0.png"}, 2);
  EXPECT_NE(md.find("# Sweep report: synthetic"), std::string::npos);
  EXPECT_NE(md.find("Runs recorded: 12 of 12 (ok 12, collision 0, error 0)"), std::string::npos);
  EXPECT_NE(md.find("| best 1 | `r10` | alpha | apf | adaptive | 1 | 60 | 0.2 | 0.850 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| worst 1 | `r1` |"), std::string::npos);
  // Effect of d0 on the gap: 0.775 - 0.475.
  EXPECT_NE(md.find("| apf.d0 | 0.300 (best 60) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 45 | 4 | 0.625 | 30.0 % | 0.0450 | 1.15 |"), std::string::npos) << md;
  EXPECT_NE(md.find("![apf.d0](effect_apf.d0.png)"), std::string::npos);
  EXPECT_EQ(md.find("Runs with a collision"), std::string::npos);
}

TEST(SweepReport, WritesMarkdownAndFigures) {
  testing::TempDir dir;
  auto files = write_report(synthetic(), dir.path() / "report", 3, true);
  ASSERT_TRUE(files) << files.error().message;
  EXPECT_EQ(files->markdown, dir.path() / "report" / "report.md");
  ASSERT_EQ(files->figures.size(), 3u);  // two effects, one heat map
  EXPECT_EQ(files->figures[2].filename(), "heatmap_apf.d0__dp_path.w5.png");
  for (const auto& f : files->figures) {
    const std::string png = testing::slurp(f);
    ASSERT_GT(png.size(), 1000u) << f;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f;
  }
  const std::string md = testing::slurp(files->markdown);
  EXPECT_NE(md.find("![heatmap_apf.d0__dp_path.w5.png](heatmap_apf.d0__dp_path.w5.png)"),
            std::string::npos);
}

}  // namespace
}  // namespace apfplan::sweep
