// The generalisation aggregate (core/experiment/generalisation.h) on constructed pass rows: pooled
// shares, the filters, least gaps, run-level means, the slope; the passes CSV round trip.
#include "core/experiment/generalisation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace apfplan {
namespace {

PassRow row(const std::string& scenario, const std::string& guide, const std::string& group,
            const std::string& pass, const std::string& filter, int steps, int in_band, int below,
            int above) {
  PassRow r;
  r.scenario = scenario;
  r.guide = guide;
  r.obstacle = group + "_1";
  r.group = group;
  r.kind = group == "cyclist" ? "bicycle" : "vehicle";
  r.motion = "static";
  r.pass = pass;
  r.filter = filter;
  r.steps = steps;
  r.in_band = in_band;
  r.below = below;
  r.above = above;
  r.side = pass == "pass" ? 1 : 0;
  return r;
}

std::vector<PassRow> sample_rows() {
  std::vector<PassRow> rows;
  // Run s1/apf: a counted car pass 8 of 10 in band, a counted cyclist pass 2 of 10.
  rows.push_back(row("s1", "apf", "car", "pass", "counted", 10, 8, 1, 1));
  rows.back().gap_min_m = 0.95;
  rows.back().gap_mean_m = 1.10;
  rows.back().lane_centre_gap_m = 1.0;
  rows.back().below_5cm = 1;
  rows.push_back(row("s1", "apf", "cyclist", "pass", "counted", 10, 2, 8, 0));
  rows.back().gap_min_m = 0.30;
  rows.back().gap_mean_m = 0.60;
  rows.back().lane_centre_gap_m = 3.0;
  rows.back().obstacle_collision_steps = 0;
  for (PassRow* r : {&rows[0], &rows[1]}) {
    r->run_collision_steps = 0;
    r->run_yaw_rate_rms_radps = 0.05;
    r->run_progress_m = 100.0;
  }
  // Run s2/apf: a car not in the way (gap 0.2 m, not counted), a crossing pedestrian the ego
  // touched, a car with no room (counted nowhere but in the least gap over all passes).
  rows.push_back(row("s2", "apf", "car", "pass", "not_in_way", 5, 0, 0, 5));
  rows.back().gap_min_m = 2.0;
  rows.push_back(row("s2", "apf", "pedestrian", "crossing", "not_a_pass", 0, 0, 0, 0));
  rows.back().obstacle_collision_steps = 3;
  rows.push_back(row("s2", "apf", "car", "pass", "no_room", 6, 0, 6, 0));
  rows.back().gap_min_m = 0.1;
  rows.push_back(row("s2", "apf", "truck", "pass", "counted", 20, 20, 0, 0));
  rows.back().gap_min_m = 1.0;
  rows.back().gap_mean_m = 1.2;
  rows.back().lane_centre_gap_m = 2.0;
  for (std::size_t i = 2; i < rows.size(); ++i) {
    rows[i].run_collision_steps = 3;
    rows[i].run_yaw_rate_rms_radps = 0.07;
    rows[i].run_progress_m = 80.0;
  }
  // Run s1/dp: one counted car pass entirely below.
  rows.push_back(row("s1", "dp", "car", "pass", "counted", 4, 0, 4, 0));
  rows.back().gap_min_m = 0.5;
  rows.back().gap_mean_m = 0.55;
  rows.back().run_yaw_rate_rms_radps = 0.04;
  rows.back().run_progress_m = 90.0;
  return rows;
}

const GroupAggregate& find(const std::vector<GroupAggregate>& all, const std::string& guide,
                           const std::string& group) {
  for (const GroupAggregate& a : all) {
    if (a.guide == guide && a.group == group) return a;
  }
  ADD_FAILURE() << "no aggregate " << guide << " / " << group;
  return all.front();
}

TEST(Generalisation, AggregatesPoolCountedStepsAndSayWhyPassesAreNotCounted) {
  const auto agg = aggregate_passes(sample_rows());
  // Guide rows first (apf, dp), then groups.
  ASSERT_GE(agg.size(), 2u);
  EXPECT_EQ(agg[0].guide, "apf");
  EXPECT_EQ(agg[0].group, "all");
  EXPECT_EQ(agg[1].guide, "dp");
  EXPECT_EQ(agg[1].group, "all");
  const GroupAggregate& apf = agg[0];
  EXPECT_EQ(apf.runs, 2);
  EXPECT_EQ(apf.obstacles, 6);
  EXPECT_EQ(apf.passes, 5);
  EXPECT_EQ(apf.crossing, 1);
  EXPECT_EQ(apf.counted, 3);
  EXPECT_EQ(apf.not_in_way, 1);
  EXPECT_EQ(apf.no_room, 1);
  EXPECT_EQ(apf.counted_steps, 40);
  EXPECT_DOUBLE_EQ(apf.in_band_share(), 30.0 / 40.0);  // pooled, not the mean of 0.8, 0.2, 1
  EXPECT_DOUBLE_EQ(apf.below_share(), 9.0 / 40.0);
  EXPECT_DOUBLE_EQ(apf.above_share(), 1.0 / 40.0);
  EXPECT_EQ(apf.mostly_in_band, 2);  // 8/10 counts (>= 80 %), 2/10 does not, 20/20 does
  EXPECT_DOUBLE_EQ(apf.mostly_in_band_share(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(apf.least_gap_counted_m, 0.30);
  EXPECT_DOUBLE_EQ(apf.least_gap_passes_m, 0.1);  // the no-room pass
  EXPECT_EQ(apf.below_5cm, 1);
  EXPECT_EQ(apf.runs_collided, 1);
  EXPECT_DOUBLE_EQ(apf.yaw_rate_rms_mean_radps, 0.06);  // per run, not per row
  EXPECT_DOUBLE_EQ(apf.progress_mean_m, 90.0);
  // Slope over (1, 1.1), (3, 0.6), (2, 1.2): Sxx = 2, Sxy = -0.5.
  EXPECT_EQ(apf.fit.n, 3);
  EXPECT_NEAR(apf.fit.slope, -0.25, 1e-12);

  const GroupAggregate& car = find(agg, "apf", "car");
  EXPECT_EQ(car.runs, 2);
  EXPECT_EQ(car.passes, 3);
  EXPECT_EQ(car.counted, 1);
  EXPECT_EQ(car.runs_collided, 0);  // the ego touched the pedestrian, not a car
  EXPECT_EQ(car.fit.n, 1);          // one counted car pass with a lane-centre gap: no slope
  EXPECT_TRUE(std::isnan(car.fit.slope));
  EXPECT_DOUBLE_EQ(car.in_band_share(), 0.8);
  const GroupAggregate& ped = find(agg, "apf", "pedestrian");
  EXPECT_EQ(ped.runs_collided, 1);
  EXPECT_EQ(ped.counted, 0);
  EXPECT_TRUE(std::isnan(ped.in_band_share()));
  const GroupAggregate& dp = agg[1];
  EXPECT_DOUBLE_EQ(dp.below_share(), 1.0);
  EXPECT_EQ(dp.fit.n, 0);  // no lane-centre gap
  // Groups are listed in their fixed order, only those present.
  std::vector<std::string> apf_groups;
  for (const auto& a : agg) {
    if (a.guide == "apf" && a.group != "all") apf_groups.push_back(a.group);
  }
  EXPECT_EQ(apf_groups, (std::vector<std::string>{"car", "truck", "cyclist", "pedestrian"}));
}

TEST(Generalisation, PassRowsRoundTripThroughTheirCsvAndTheTableIsTheSame) {
  const auto rows = sample_rows();
  const std::string text = pass_rows_csv(rows);
  auto back = parse_pass_rows(text, "passes.csv");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), rows.size());
  EXPECT_EQ(pass_rows_csv(*back), text);
  EXPECT_TRUE(std::isnan((*back)[3].gap_min_m));
  EXPECT_EQ(generalisation_table(aggregate_passes(*back)).csv(),
            generalisation_table(aggregate_passes(rows)).csv());
  const std::string md = generalisation_markdown("# heading\n", aggregate_passes(rows), 1.25, 0.5);
  EXPECT_NE(md.find("e_k = 0.94 + (3.6 v_k - 40)/200"), std::string::npos);
  EXPECT_NE(md.find("| apf | all | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| apf | cyclist |"), std::string::npos);
}

TEST(Generalisation, ParsingRejectsAnotherHeaderShortRowsAndNonNumbers) {
  const std::string text = pass_rows_csv(sample_rows());
  EXPECT_FALSE(parse_pass_rows("a,b\n1,2\n", "x.csv").ok());
  std::string short_row = text + "s9,apf\n";
  auto r = parse_pass_rows(short_row, "x.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("x.csv: row 9: 2 cells"), std::string::npos)
      << r.error().message;
  std::string bad = text;
  bad.replace(bad.find(",10,8,1,1,"), 10, ",10,x,1,1,");
  r = parse_pass_rows(bad, "x.csv");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("column in_band_steps"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace apfplan
