// paper_vs_ours decides every verdict from the evidence: synthetic run metrics and timed
// repeats for which every statement holds, then, row by row, numbers that break it (the
// verdict must turn to "no", or "no difference measured" for a time inside its margin) and
// evidence that lacks what the row needs (the verdict must turn to "no data").
#include "core/experiment/paper_tables.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>

#include "core/experiment/timing_study.h"

namespace apfplan {
namespace {

const std::vector<std::string> kGuides = {"traditional", "dp", "rrt", "apf"};

ClearanceMetrics passing(const std::string& id, double gap_min, double gap_max, double offset) {
  ClearanceMetrics c;
  c.id = id;
  c.passing_steps = 10;
  c.gap_min = gap_min;
  c.gap_max = gap_max;
  c.gap_mean = 0.5 * (gap_min + gap_max);
  c.max_lateral_offset = offset;
  c.min_distance = gap_min;
  return c;
}

RunMetrics run(const std::string& scenario, const std::string& guide) {
  RunMetrics m;
  m.scenario = scenario;
  m.guide = guide;
  m.sampling = "adaptive";
  m.target_speed = 9.72;
  m.progress = 190.0;
  return m;
}

// Repeats whose uniform / adaptive ratio of every statistic is `ratio` (times `wobble[k]`).
RepeatedTiming timed(const std::string& scenario, const std::string& sampling, double median_ms,
                     const std::vector<double>& wobble = {1.0, 1.0, 1.0, 1.0, 1.0}) {
  RepeatedTiming t;
  t.scenario = scenario;
  t.guide = "apf";
  t.sampling = sampling;
  t.cycles = 201;
  for (const double w : wobble) {
    TimingRepeat r;
    r.plan_median = median_ms * w;
    r.plan_mean = 1.1 * median_ms * w;
    r.plan_max = 3.0 * median_ms * w;
    r.dp_path_median = 0.5 * median_ms * w;
    r.dp_speed_median = 0.2 * median_ms * w;
    r.dp_stages_median = 0.7 * median_ms * w;
    t.repeats.push_back(r);
  }
  return t;
}

void set_timing(std::vector<RepeatedTiming>& timing, double adaptive_ms, double uniform_ms) {
  timing.clear();
  for (const char* s : {"paper_static", "paper_dynamic"}) {
    timing.push_back(timed(s, "adaptive", adaptive_ms));
    timing.push_back(timed(s, "uniform", uniform_ms));
  }
}

// Every statement of the paper holds.
PaperEvidence agreeing() {
  PaperEvidence e;
  for (const std::string& v : kGuides) {
    RunMetrics m = run("paper_static", v);
    const bool apf = v == "apf";
    // The RRT's obs_1 range like the paper's: from below the band into it.
    m.obstacles.push_back(apf          ? passing("obs_1", 1.0, 1.2, 3.7)
                          : v == "rrt" ? passing("obs_1", 0.75, 0.93, 3.2)
                          : v == "dp"  ? passing("obs_1", 0.6, 0.77, 3.2)
                                       : passing("obs_1", 0.35, 0.5, 3.2));
    m.obstacles.push_back(apf ? passing("obs_2", 0.9, 1.0, 3.7) : passing("obs_2", 0.45, 0.8, 3.5));
    m.smoothness.yaw_rate_sign_changes = apf ? 2 : (v == "rrt" ? 3 : 6);
    m.smoothness.yaw_rate_rms = v == "traditional" ? 0.09 : (apf ? 0.05 : 0.04);
    e.runs.push_back(m);
  }
  for (const std::string& v : kGuides) {
    RunMetrics m = run("paper_dynamic", v);
    const bool apf = v == "apf";
    for (const char* id : {"obs_3", "obs_4", "obs_5", "obs_6"}) {
      m.obstacles.push_back(apf ? passing(id, 0.9, 1.2, 3.6) : passing(id, 0.6, 0.9, 3.4));
    }
    m.obstacles[0].ego_speed_min_near = 4.5;
    m.obstacles[2].ego_speed_min_near = 7.0;
    m.obstacles[3].overtaken = true;
    e.runs.push_back(m);
  }
  set_timing(e.timing, 10.0, 40.0);
  set_timing(e.density, 10.0, 40.0);
  e.density_grid = "SL 2 m x 0.25 m, ST 0.25 s x 0.1 m";
  // The held-out suite: the APF in band on 95 % of its counted steps, every group >= 85 %.
  const auto aggregate = [](const std::string& guide, const std::string& group, long long in,
                            long long below, long long above) {
    GroupAggregate g;
    g.guide = guide;
    g.group = group;
    g.counted = 10;
    g.in_band = in;
    g.below = below;
    g.above = above;
    g.counted_steps = in + below + above;
    g.fit.n = 10;
    g.fit.slope = 0.05;
    return g;
  };
  e.generalisation = {aggregate("apf", "all", 950, 10, 40),
                      aggregate("traditional", "all", 300, 600, 100),
                      aggregate("apf", "car", 470, 5, 25), aggregate("apf", "cyclist", 480, 5, 15)};
  e.generalisation_suite = "test, seed 1, 300 scenarios";
  return e;
}

RunMetrics& run_of(PaperEvidence& e, const std::string& scenario, const std::string& guide) {
  for (RunMetrics& m : e.runs) {
    if (m.scenario == scenario && m.guide == guide) return m;
  }
  throw std::runtime_error("no run " + scenario + " " + guide);
}

ClearanceMetrics& obstacle(PaperEvidence& e, const std::string& scenario, const std::string& guide,
                           const std::string& id) {
  for (ClearanceMetrics& c : run_of(e, scenario, guide).obstacles) {
    if (c.id == id) return c;
  }
  throw std::runtime_error("no obstacle " + id);
}

void remove_run(PaperEvidence& e, const std::string& scenario, const std::string& guide) {
  std::erase_if(e.runs,
                [&](const RunMetrics& m) { return m.scenario == scenario && m.guide == guide; });
}

const PaperComparison& row(const std::vector<PaperComparison>& rows, const std::string& id) {
  for (const PaperComparison& c : rows) {
    if (c.id == id) return c;
  }
  throw std::runtime_error("no row " + id);
}

Verdict verdict(const PaperEvidence& e, const std::string& id) {
  return row(paper_comparisons(e), id).verdict;
}

// For one row: the agreeing evidence says yes; `breaks` makes it say `broken`; `starves`
// makes it say "no data". A row that says yes has printed its numbers.
void expect_row(const std::string& id, const std::function<void(PaperEvidence&)>& breaks,
                Verdict broken, const std::function<void(PaperEvidence&)>& starves) {
  SCOPED_TRACE(id);
  const PaperEvidence base = agreeing();
  EXPECT_EQ(verdict(base, id), Verdict::kYes);
  PaperEvidence b = base;
  breaks(b);
  EXPECT_EQ(verdict(b, id), broken);
  PaperEvidence s = base;
  starves(s);
  EXPECT_EQ(verdict(s, id), Verdict::kNoData);
  EXPECT_NE(row(paper_comparisons(s), id).ours.find("no data"), std::string::npos);
}

TEST(PaperVsOurs, EveryRowAgreesOnAgreeingEvidenceAndShowsItsNumbers) {
  const auto rows = paper_comparisons(agreeing());
  ASSERT_EQ(rows.size(), 14u);
  for (const PaperComparison& c : rows) {
    SCOPED_TRACE(c.id);
    EXPECT_EQ(c.verdict, Verdict::kYes);
    EXPECT_FALSE(c.ours.empty());
    EXPECT_EQ(c.ours.find("no data"), std::string::npos);
    EXPECT_NE(c.ours.find_first_of("0123456789"), std::string::npos);
  }
}

TEST(PaperVsOurs, EveryRowSaysNoDataWithoutEvidence) {
  for (const PaperComparison& c : paper_comparisons(PaperEvidence{})) {
    SCOPED_TRACE(c.id);
    EXPECT_EQ(c.verdict, Verdict::kNoData);
    EXPECT_FALSE(c.ours.empty());
  }
  const Table t = paper_vs_ours_table(PaperEvidence{});
  for (const auto& r : t.rows) EXPECT_EQ(r[3], "no data");
}

TEST(PaperVsOurs, StaticOffsetRowsFlip) {
  expect_row(
      "static_offset_obs_1",
      [](PaperEvidence& e) {
        obstacle(e, "paper_static", "apf", "obs_1").max_lateral_offset = 3.1;
      },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "apf"); });
  expect_row(
      "static_offset_obs_2",
      [](PaperEvidence& e) {
        obstacle(e, "paper_static", "rrt", "obs_2").max_lateral_offset = 3.9;
      },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "dp"); });
}

TEST(PaperVsOurs, StaticGapRowsFlip) {
  expect_row(
      "static_gap_obs_1_apf",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "apf", "obs_1").gap_max = 1.3; },
      Verdict::kNo,
      [](PaperEvidence& e) { obstacle(e, "paper_static", "apf", "obs_1").passing_steps = 0; });
  expect_row(
      "static_gap_obs_1_apf",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "apf", "obs_1").gap_min = 0.8; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "apf"); });
  expect_row(
      "static_gap_obs_1_traditional_dp",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "dp", "obs_1").gap_max = 0.9; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "traditional"); });
  // The paper's RRT range runs from below the band into it; entirely below, or entirely
  // inside, is another range.
  expect_row(
      "static_gap_obs_1_rrt",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "rrt", "obs_1").gap_min = 0.9; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "rrt"); });
  expect_row(
      "static_gap_obs_1_rrt",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "rrt", "obs_1").gap_max = 0.47; },
      Verdict::kNo,
      [](PaperEvidence& e) { obstacle(e, "paper_static", "rrt", "obs_1").passing_steps = 0; });
  expect_row(
      "static_gap_obs_2",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "traditional", "obs_2").gap_max = 0.9; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "rrt"); });
  expect_row(
      "static_gap_obs_2",
      [](PaperEvidence& e) { obstacle(e, "paper_static", "apf", "obs_2").gap_max = 1.3; },
      Verdict::kNo,
      [](PaperEvidence& e) { obstacle(e, "paper_static", "apf", "obs_2").passing_steps = 0; });
}

// "why they differ" of a gap row names the ranges that do not overlap the paper's, whatever
// the verdict; a row that agrees and overlaps says nothing there.
TEST(PaperVsOurs, GapRowsSayWhereOurRangeMissesThePapers) {
  const auto why = [](const PaperEvidence& e, const std::string& id) {
    const Table t = paper_vs_ours_table(e);
    const auto rows = paper_comparisons(e);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].id == id) return t.rows[i].back();
    }
    throw std::runtime_error("no row " + id);
  };
  const PaperEvidence base = agreeing();
  for (const char* id :
       {"static_gap_obs_1_apf", "static_gap_obs_1_rrt", "static_gap_obs_2", "dynamic_gap_obs_6"}) {
    EXPECT_EQ(why(base, id), "") << id;
  }
  PaperEvidence rrt = agreeing();
  obstacle(rrt, "paper_static", "rrt", "obs_1").gap_min = 0.27;
  obstacle(rrt, "paper_static", "rrt", "obs_1").gap_max = 0.47;
  EXPECT_EQ(verdict(rrt, "static_gap_obs_1_rrt"), Verdict::kNo);
  EXPECT_EQ(
      why(rrt, "static_gap_obs_1_rrt")
          .rfind("ours 0.27-0.47 m and the paper's 0.75-0.93 m do not overlap; RRT is random", 0),
      0u)
      << why(rrt, "static_gap_obs_1_rrt");
  PaperEvidence apf = agreeing();
  obstacle(apf, "paper_static", "apf", "obs_2").gap_min = 1.03;
  obstacle(apf, "paper_static", "apf", "obs_2").gap_max = 1.04;
  EXPECT_EQ(verdict(apf, "static_gap_obs_2"), Verdict::kYes);
  EXPECT_EQ(why(apf, "static_gap_obs_2"),
            "improved APF: ours 1.03-1.04 m and the paper's 0.88-0.91 m do not overlap");
  PaperEvidence others = agreeing();
  for (const char* v : {"traditional", "dp", "rrt"}) {
    obstacle(others, "paper_dynamic", v, "obs_6").gap_min = 0.3;
    obstacle(others, "paper_dynamic", v, "obs_6").gap_max = 0.5;
  }
  EXPECT_EQ(why(others, "dynamic_gap_obs_6"),
            "others: ours 0.30-0.50 m and the paper's 0.52-0.92 m do not overlap");
}

TEST(PaperVsOurs, HeadingRowFlips) {
  expect_row(
      "static_heading",
      [](PaperEvidence& e) {
        run_of(e, "paper_static", "apf").smoothness.yaw_rate_sign_changes = 3;
      },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "traditional"); });
  expect_row(
      "static_heading",
      [](PaperEvidence& e) { run_of(e, "paper_static", "dp").smoothness.yaw_rate_rms = 0.1; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_static", "dp"); });
}

TEST(PaperVsOurs, DynamicRowsFlip) {
  expect_row(
      "dynamic_behaviour",
      [](PaperEvidence& e) { run_of(e, "paper_dynamic", "apf").collision_steps = 1; }, Verdict::kNo,
      [](PaperEvidence& e) { remove_run(e, "paper_dynamic", "apf"); });
  expect_row(
      "dynamic_behaviour",
      [](PaperEvidence& e) {
        obstacle(e, "paper_dynamic", "apf", "obs_3").ego_speed_min_near = 9.5;
      },
      Verdict::kNo,
      [](PaperEvidence& e) {
        std::erase_if(run_of(e, "paper_dynamic", "apf").obstacles,
                      [](const ClearanceMetrics& c) { return c.id == "obs_5"; });
      });
  expect_row(
      "dynamic_behaviour",
      [](PaperEvidence& e) { obstacle(e, "paper_dynamic", "apf", "obs_6").overtaken = false; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_dynamic", "apf"); });
  expect_row(
      "dynamic_gap_obs_6",
      [](PaperEvidence& e) { obstacle(e, "paper_dynamic", "apf", "obs_6").gap_min = 0.5; },
      Verdict::kNo,
      [](PaperEvidence& e) { obstacle(e, "paper_dynamic", "apf", "obs_6").passing_steps = 0; });
  expect_row(
      "dynamic_gains",
      [](PaperEvidence& e) { obstacle(e, "paper_dynamic", "rrt", "obs_4").gap_mean = 5.0; },
      Verdict::kNo, [](PaperEvidence& e) { remove_run(e, "paper_dynamic", "dp"); });
  expect_row(
      "dynamic_gains",
      [](PaperEvidence& e) { obstacle(e, "paper_dynamic", "traditional", "obs_3").gap_mean = 5.0; },
      Verdict::kNo,
      [](PaperEvidence& e) {
        for (ClearanceMetrics& c : run_of(e, "paper_dynamic", "rrt").obstacles) c.passing_steps = 0;
      });
}

TEST(PaperVsOurs, TimingRowsFlipWithTheMeasuredRatio) {
  // Calibrated grid, both scenarios: 4x >= 3.66x is yes, 2x is measured but short of the
  // paper's ratio, 1.02x lies inside the 5 % margin.
  expect_row(
      "planning_time", [](PaperEvidence& e) { set_timing(e.timing, 10.0, 20.0); }, Verdict::kNo,
      [](PaperEvidence& e) { e.timing.clear(); });
  expect_row(
      "planning_time", [](PaperEvidence& e) { set_timing(e.timing, 10.0, 10.2); },
      Verdict::kNoDifference, [](PaperEvidence& e) { e.timing.pop_back(); });
  expect_row(
      "planning_time", [](PaperEvidence& e) { set_timing(e.timing, 20.0, 10.0); }, Verdict::kNo,
      [](PaperEvidence& e) {
        for (RepeatedTiming& t : e.timing) t.repeats.resize(kMinTimingRepeats - 1);
      });
  // Static only: a reduction is yes, adaptive measurably slower is no.
  expect_row(
      "time_reduction", [](PaperEvidence& e) { set_timing(e.timing, 20.0, 10.0); }, Verdict::kNo,
      [](PaperEvidence& e) { e.timing.erase(e.timing.begin()); });
  expect_row(
      "time_reduction", [](PaperEvidence& e) { set_timing(e.timing, 10.0, 10.4); },
      Verdict::kNoDifference, [](PaperEvidence& e) { e.timing.clear(); });
  expect_row(
      "dense_planning_time", [](PaperEvidence& e) { set_timing(e.density, 10.0, 30.0); },
      Verdict::kNo, [](PaperEvidence& e) { e.density.clear(); });
  expect_row(
      "dense_planning_time", [](PaperEvidence& e) { set_timing(e.density, 10.0, 9.7); },
      Verdict::kNoDifference, [](PaperEvidence& e) { e.density.resize(3); });
}

TEST(PaperVsOurs, ATimeDifferenceInsideTheSpreadOfTheRepeatsIsNotMeasured) {
  PaperEvidence e = agreeing();
  // Uniform 4x slower in the median, but one repeat says 0.8x: the spread covers 1.
  const std::vector<double> wobble = {1.0, 1.0, 1.0, 1.0, 0.2};
  for (RepeatedTiming& t : e.density) {
    if (t.sampling == "uniform") t = timed(t.scenario, "uniform", 40.0, wobble);
  }
  EXPECT_EQ(verdict(e, "dense_planning_time"), Verdict::kNoDifference);
  for (RepeatedTiming& t : e.density) {
    if (t.sampling == "uniform") t = timed(t.scenario, "uniform", 40.0, {1.0, 1.0, 1.0, 1.0, 0.9});
  }
  EXPECT_EQ(verdict(e, "dense_planning_time"), Verdict::kYes);
}

TEST(PaperVsOurs, TableSaysWhatEachVerdictWasDecidedFrom) {
  const Table t = paper_vs_ours_table(agreeing());
  ASSERT_EQ(t.columns[3], "agrees");
  ASSERT_EQ(t.columns[4], "decided from");
  int timed = 0;
  for (const auto& r : t.rows) timed += r[4] == "timing";
  EXPECT_EQ(timed, 3);
  EXPECT_EQ(std::count_if(t.rows.begin(), t.rows.end(),
                          [](const auto& r) { return r[4] == "test suite"; }),
            1);
  EXPECT_NE(t.note.find("14 yes, 0 no, 0 no difference measured, 0 no data"), std::string::npos);
}

GroupAggregate& aggregate_of(PaperEvidence& e, const std::string& guide, const std::string& group) {
  for (GroupAggregate& g : e.generalisation) {
    if (g.guide == guide && g.group == group) return g;
  }
  throw std::runtime_error("no aggregate " + guide + " " + group);
}

// Issue 14's four conditions, each alone.
TEST(PaperVsOurs, GeneralisationRowFlipsWithEachOfItsConditions) {
  const auto starve = [](PaperEvidence& e) { e.generalisation.clear(); };
  expect_row(
      "generalisation",
      [](PaperEvidence& e) {
        GroupAggregate& a = aggregate_of(e, "apf", "all");  // 89 % in band
        a.in_band = 890;
        a.above = 100;
      },
      Verdict::kNo, starve);
  expect_row(
      "generalisation",
      [](PaperEvidence& e) {
        GroupAggregate& g = aggregate_of(e, "apf", "cyclist");  // one group at 79 %
        g.in_band = 395;
        g.above = 100;
        g.counted_steps = 500;
      },
      Verdict::kNo, starve);
  expect_row(
      "generalisation", [](PaperEvidence& e) { aggregate_of(e, "apf", "all").below_5cm = 1; },
      Verdict::kNo, starve);
  expect_row(
      "generalisation", [](PaperEvidence& e) { aggregate_of(e, "apf", "all").fit.slope = -0.16; },
      Verdict::kNo, [](PaperEvidence& e) { aggregate_of(e, "apf", "all").counted_steps = 0; });
  // A group without counted passes does not decide; the baselines are shown, not judged.
  PaperEvidence e = agreeing();
  GroupAggregate empty;
  empty.guide = "apf";
  empty.group = "truck";
  e.generalisation.push_back(empty);
  aggregate_of(e, "traditional", "all").in_band = 0;
  const PaperComparison c =
      row(paper_comparisons(e), "generalisation");  // a copy: the rows are a temporary
  EXPECT_EQ(c.verdict, Verdict::kYes);
  EXPECT_NE(c.ours.find("95.0 %"), std::string::npos) << c.ours;
  EXPECT_NE(c.ours.find("traditional"), std::string::npos) << c.ours;
}

TEST(TimeRatio, MedianOfPairedRatiosWithTheSpreadOrTheFloorAsMargin) {
  const TimeRatio r = time_ratio({40, 44, 36, 40, 42}, {10, 10, 10, 10, 10}, 0.05);
  EXPECT_EQ(r.repeats, 5);
  EXPECT_DOUBLE_EQ(r.median, 4.0);
  EXPECT_NEAR(r.margin, 0.4, 1e-12);  // |3.6 - 4| and |4.4 - 4|
  EXPECT_TRUE(r.measured());
  const TimeRatio tight = time_ratio({10.2, 10.2, 10.2, 10.2, 10.2}, {10, 10, 10, 10, 10}, 0.05);
  EXPECT_DOUBLE_EQ(tight.margin, 0.05);
  EXPECT_FALSE(tight.measured());
  const TimeRatio few = time_ratio({40, 40, 40, 40}, {10, 10, 10, 10}, 0.05);
  EXPECT_FALSE(few.enough());
  EXPECT_FALSE(few.measured());
  EXPECT_EQ(time_ratio({1, 2}, {1}, 0.05).repeats, 0);
  EXPECT_EQ(time_ratio({1, 2}, {1, 0}, 0.05).repeats, 0);
  EXPECT_EQ(sum_by_repeat({{1, 2}, {3, 4}}), (std::vector<double>{4, 6}));
  EXPECT_TRUE(sum_by_repeat({{1, 2}, {3}}).empty());
}

TEST(PaperTables, DensityTableShowsTheRatiosBesideThePapers) {
  PaperEvidence e = agreeing();
  const Table t = paper_sampling_density_table(e.density, e.density_grid, 0.05);
  ASSERT_EQ(t.rows.size(), 3u);  // both scenarios and their sum
  EXPECT_EQ(t.rows[2][0], "both (sum)");
  const auto col = std::find(t.columns.begin(), t.columns.end(), "cycle uniform/adaptive [x]") -
                   t.columns.begin();
  EXPECT_EQ(t.rows[2][static_cast<std::size_t>(col)], "4.00x +/- 0.05");
  EXPECT_EQ(t.rows[0].back(), ">= 3.66");
  EXPECT_TRUE(paper_sampling_density_table({}, "", 0.05).rows.empty());
}

}  // namespace
}  // namespace apfplan
