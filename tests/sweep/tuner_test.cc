// Tuning: NLopt's three local optimisers on functions whose maximum is known, determinism,
// tune files, the objective's closed form, and a short real tune replayed from its database.
#include "core/sweep/tuner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sqlite3.h>

#include "tests/sweep/sweep_test_util.h"

namespace apfplan::sweep {
namespace {

constexpr TuneAlgorithm kAll[] = {TuneAlgorithm::kBobyqa, TuneAlgorithm::kCobyla,
                                  TuneAlgorithm::kNelderMead};

double bowl(const std::vector<double>& x) {
  return 3.0 - std::pow(x[0] - 0.3, 2) - 2.0 * std::pow(x[1] - 0.7, 2);
}

TEST(Maximize, FindsTheTopOfAConcaveBowl) {
  for (const TuneAlgorithm a : kAll) {
    int calls = 0;
    auto r = maximize(
        a, [&](const std::vector<double>& x) { ++calls; return bowl(x); }, {0.0, 0.0},
        {1.0, 1.0}, {0.5, 0.5}, 400, {0.1, 0.1}, 1e-7);
    ASSERT_TRUE(r) << to_string(a) << ": " << r.error().message;
    EXPECT_NEAR(r->x[0], 0.3, 2e-3) << to_string(a);
    EXPECT_NEAR(r->x[1], 0.7, 2e-3) << to_string(a);
    EXPECT_NEAR(r->f, 3.0, 1e-5) << to_string(a);
    EXPECT_EQ(r->evaluations, calls);
    EXPECT_LE(calls, 400);
    EXPECT_EQ(r->f, bowl(r->x));  // the best point seen, not NLopt's last one
  }
}

TEST(Maximize, StaysInsideTheBoxAndFindsAMaximumOnItsEdge) {
  for (const TuneAlgorithm a : kAll) {
    bool inside = true;
    auto r = maximize(
        a,
        [&](const std::vector<double>& x) {
          inside = inside && x[0] >= 0.0 && x[0] <= 1.0 && x[1] >= 0.0 && x[1] <= 1.0;
          return -std::pow(x[0] - 1.5, 2) - std::pow(x[1] - 0.4, 2);
        },
        {0.0, 0.0}, {1.0, 1.0}, {0.2, 0.2}, 400, {0.1, 0.1}, 1e-7);
    ASSERT_TRUE(r) << to_string(a);
    EXPECT_TRUE(inside) << to_string(a);
    EXPECT_NEAR(r->x[0], 1.0, 2e-3) << to_string(a);
    EXPECT_NEAR(r->x[1], 0.4, 2e-3) << to_string(a);
  }
}

TEST(Maximize, OneParameterWorks) {
  for (const TuneAlgorithm a : kAll) {
    auto r = maximize(
        a, [](const std::vector<double>& x) { return -std::pow(x[0] - 0.25, 2); }, {0.0}, {1.0},
        {0.9}, 200, {0.1}, 1e-7);
    ASSERT_TRUE(r) << to_string(a) << ": " << r.error().message;
    EXPECT_NEAR(r->x[0], 0.25, 2e-3) << to_string(a);
  }
}

TEST(Maximize, IsDeterministicAndKeepsTheEvaluationBudget) {
  for (const TuneAlgorithm a : kAll) {
    std::vector<std::vector<double>> first, second;
    for (auto* trace : {&first, &second}) {
      auto r = maximize(
          a,
          [&](const std::vector<double>& x) {
            trace->push_back(x);
            return bowl(x) + 0.01 * std::sin(40.0 * x[0]);
          },
          {0.0, 0.0}, {1.0, 1.0}, {0.5, 0.5}, 25, {0.2, 0.2}, 1e-9);
      ASSERT_TRUE(r);
    }
    EXPECT_EQ(first, second) << to_string(a);
    EXPECT_LE(first.size(), 25u);
  }
}

TEST(ScenarioObjective, IsTheDocumentedFormula) {
  const TuneWeights w{2.0, 3.0, 10.0};
  const std::map<std::string, double> m = {{"summary.in_band_share", 0.5},
                                           {"smoothness.yaw_rate_rms_radps", 0.1}};
  EXPECT_DOUBLE_EQ(scenario_objective(m, false, w), 2.0 * 0.5 - 3.0 * 0.1);
  EXPECT_DOUBLE_EQ(scenario_objective(m, true, w), 2.0 * 0.5 - 3.0 * 0.1 - 10.0);
  // No obstacle passed: the share is undefined and counts as 0.
  const std::map<std::string, double> none = {{"summary.in_band_share", std::nan("")},
                                              {"smoothness.yaw_rate_rms_radps", 0.2}};
  EXPECT_DOUBLE_EQ(scenario_objective(none, false, w), -0.6);
}

TEST(ScenarioObjective, BandEq4ReadsThePooledCountedShareAndLeavesItOutWithoutACountedPass) {
  const TuneWeights w{2.0, 3.0, 10.0};
  const std::map<std::string, double> m = {{"summary.in_band_share", 0.5},
                                           {"band_eq4.in_share", 0.25},
                                           {"smoothness.yaw_rate_rms_radps", 0.1}};
  EXPECT_DOUBLE_EQ(scenario_objective(m, false, w, TuneObjective::kBandEq4), 2.0 * 0.25 - 0.3);
  EXPECT_DOUBLE_EQ(scenario_objective(m, false, w), 2.0 * 0.5 - 0.3);  // the default is unchanged
  EXPECT_DOUBLE_EQ(scenario_objective(m, true, w, TuneObjective::kBandEq4), 0.5 - 0.3 - 10.0);
  const std::map<std::string, double> none = {{"band_eq4.in_share", std::nan("")},
                                              {"smoothness.yaw_rate_rms_radps", 0.2}};
  EXPECT_DOUBLE_EQ(scenario_objective(none, false, w, TuneObjective::kBandEq4), -0.6);
}

class TuneFileTest : public ::testing::Test {
 protected:
  void SetUp() override { testing::write_scenario(dir_.path() / "a.json", "alpha", 1.0); }
  Result<TuneSpec> parse(const std::string& body) {
    return parse_tune(R"({"schema": "apfplan.tune/1", "name": "t", "scenarios": ["a.json"],
                          "guide": "apf", "algorithm": "bobyqa", "max_evaluations": 3)" +
                          body + "}",
                      "tune.json", dir_.path());
  }
  testing::TempDir dir_;
};

TEST_F(TuneFileTest, ReadsBoundsStartScaleAndWeights) {
  auto spec = parse(R"(, "parameters": {"path_qp.w10_base": {"from": 0.1, "to": 5, "start": 0.5,
                       "scale": "log"}, "apf.d0": {}}, "weights": {"yaw_rate_rms": 2})");
  ASSERT_TRUE(spec) << spec.error().message;
  ASSERT_EQ(spec->params.size(), 2u);
  EXPECT_EQ(spec->params[0].spec->name, "apf.d0");  // registry order
  EXPECT_EQ(spec->params[0].from, 30.0);            // the registry's range
  EXPECT_EQ(spec->params[0].to, 60.0);
  EXPECT_FALSE(spec->params[0].start);
  EXPECT_EQ(spec->params[1].scale, ValueScale::kLog);
  EXPECT_EQ(*spec->params[1].start, 0.5);
  EXPECT_EQ(spec->weights.in_band, 1.0);
  EXPECT_EQ(spec->weights.yaw_rate_rms, 2.0);
  EXPECT_EQ(spec->sampling, SamplingMode::kAdaptive);
}

TEST_F(TuneFileTest, MalformedFilesGiveOneLineWithTheirPointer) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"(, "parameters": {})", "/parameters"},
      {R"(, "parameters": {"simulation.duration": {}})", "/parameters/simulation.duration"},
      {R"(, "parameters": {"solver.backend": {}})", "/parameters/solver.backend"},
      {R"(, "parameters": {"apf.d0": {"from": 20}})", "/parameters/apf.d0/from"},
      {R"(, "parameters": {"apf.d0": {"from": 40, "to": 50, "start": 55}})",
       "/parameters/apf.d0/start"},
      {R"(, "parameters": {"dp_path.w5": {"scale": "log"}})", "/parameters/dp_path.w5/from"},
      {R"(, "parameters": {"apf.d0": {}}, "weights": {"comfort": 1})", "/weights/comfort"},
      {R"(, "parameters": {"apf.d0": {}}, "initial_step": 0)", "/initial_step"},
      {R"(, "parameters": {"apf.d0": {}}, "max_evaluations": 0)", "/max_evaluations"},
  };
  for (const auto& [body, pointer] : cases) {
    auto spec = parse(body);
    ASSERT_FALSE(spec) << body;
    EXPECT_TRUE(spec.error().message.starts_with("tune.json: " + pointer + ": "))
        << body << "\n -> " << spec.error().message;
    EXPECT_EQ(spec.error().message.find('\n'), std::string::npos);
  }
  auto bad_algorithm =
      parse_tune(R"({"schema": "apfplan.tune/1", "name": "t", "scenarios": ["a.json"],
                     "guide": "apf", "algorithm": "lbfgs", "max_evaluations": 3,
                     "parameters": {"apf.d0": {}}})",
                 "tune.json", dir_.path());
  ASSERT_FALSE(bad_algorithm);
  EXPECT_TRUE(bad_algorithm.error().message.starts_with("tune.json: /algorithm: must be one of "
                                                        "bobyqa | cobyla | neldermead"))
      << bad_algorithm.error().message;
}

TEST_F(TuneFileTest, ASuiteReplacesTheScenariosButNeverATestSuite) {
  testing::write_text(dir_.path() / "suites" / "train.json",
                      R"({"schema": "apfplan.suite/1", "name": "tr", "generator": "passing",
                          "seed": 5, "count": 2, "duration": 5})");
  testing::write_text(dir_.path() / "suites" / "test.json",
                      R"({"schema": "apfplan.suite/1", "name": "te", "generator": "passing",
                          "seed": 6, "count": 2, "duration": 5, "role": "test"})");
  const auto tune = [&](const std::string& body) {
    return parse_tune(R"({"schema": "apfplan.tune/1", "name": "t", "guide": "apf",
                          "algorithm": "bobyqa", "max_evaluations": 2,
                          "parameters": {"apf.d0": {}})" +
                          body + "}",
                      "tune.json", dir_.path());
  };
  auto spec = tune(R"(, "suite": "suites/train.json", "objective": "band_eq4")");
  ASSERT_TRUE(spec) << spec.error().message;
  EXPECT_TRUE(spec->scenarios.empty());
  EXPECT_EQ(*spec->suite, dir_.path() / "suites" / "train.json");
  EXPECT_EQ(spec->objective, TuneObjective::kBandEq4);
  auto scenarios = tune_scenarios(*spec, 2);
  ASSERT_TRUE(scenarios) << scenarios.error().message;
  ASSERT_EQ(scenarios->size(), 2u);
  EXPECT_EQ((*scenarios)[1].name, "passing_5_0001");
  EXPECT_EQ(tune_db_info(*spec, scenarios->size()).run_count, 4u);
  EXPECT_EQ(tune(R"(, "scenarios": ["a.json"])")->objective, TuneObjective::kInBand);

  // A real tune over the suite: two evaluations of two generated scenarios, recorded by name
  // and document sha256.
  auto db = SweepDb::open_for_writing(dir_.path() / "suite_out" / "sweep.sqlite",
                                      tune_db_info(*spec, 2), tune_columns(*spec));
  ASSERT_TRUE(db) << db.error().message;
  auto result = run_tune(*spec, *db, 2);
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_FALSE(result->evaluations.empty());
  auto results = read_results(*db);
  ASSERT_TRUE(results);
  ASSERT_FALSE(results->runs.empty());
  EXPECT_EQ(results->runs[0].scenario, "passing_5_0000");
  EXPECT_EQ(results->runs[0].scenario_sha256, (*scenarios)[0].sha256);
  EXPECT_TRUE(results->runs[0].metrics.count("band_eq4.counted_passes"));

  const std::vector<std::pair<std::string, std::string>> bad = {
      {R"(, "suite": "suites/train.json", "scenarios": ["a.json"])", "/suite"},
      {R"(, "suite": "")", "/suite"},
      {R"(, "suite": 3)", "/suite"},
      {R"(, "scenarios": ["a.json"], "objective": "comfort")", "/objective"},
      {"", "/"},
  };
  for (const auto& [body, pointer] : bad) {
    auto r = tune(body);
    ASSERT_FALSE(r) << body;
    EXPECT_TRUE(r.error().message.starts_with("tune.json: " + pointer + ": "))
        << body << "\n -> " << r.error().message;
  }
  // Parsed, but refused when the scenarios are loaded: a test suite, a missing or bad one.
  for (const auto& [file, expected] :
       std::vector<std::pair<std::string, std::string>>{
           {"suites/test.json", "is a test suite (role test)"},
           {"suites/missing.json", "cannot read"}}) {
    auto s2 = tune(R"(, "suite": ")" + file + R"(")");
    ASSERT_TRUE(s2) << s2.error().message;
    auto loaded = tune_scenarios(*s2, 1);
    ASSERT_FALSE(loaded) << file;
    EXPECT_TRUE(loaded.error().message.starts_with("tune.json: /suite: ")) << loaded.error().message;
    EXPECT_NE(loaded.error().message.find(expected), std::string::npos) << loaded.error().message;
  }
}

TEST_F(TuneFileTest, ARealTuneIsRecordedAndReplayedFromItsDatabase) {
  auto spec = parse(R"(, "parameters": {"apf.d0": {"from": 30, "to": 60}})");
  ASSERT_TRUE(spec) << spec.error().message;
  const auto file = dir_.path() / "out" / "sweep.sqlite";
  std::vector<double> objectives;
  {
    auto db = SweepDb::open_for_writing(file, tune_db_info(*spec), tune_columns(*spec));
    ASSERT_TRUE(db) << db.error().message;
    auto result = run_tune(*spec, *db, 2);
    ASSERT_TRUE(result) << result.error().message;
    ASSERT_EQ(result->evaluations.size(), 3u);
    EXPECT_EQ(result->evaluations[0].values[0], 40.0);  // the scenario's d0
    for (const auto& e : result->evaluations) {
      EXPECT_EQ(e.ran, e.index == 0 || e.values != result->evaluations[0].values ? 1u : 0u);
      objectives.push_back(e.objective);
    }
    const auto& block = result->planner_block;
    ASSERT_TRUE(block.contains("planner"));
    EXPECT_EQ(block["planner"]["apf"]["d0"].get<double>(),
              result->evaluations[result->best].values[0]);
    EXPECT_EQ(block["planner"].size(), 1u);
  }
  auto db = SweepDb::open_for_writing(file, tune_db_info(*spec), tune_columns(*spec));
  ASSERT_TRUE(db);
  auto replay = run_tune(*spec, *db, 1);
  ASSERT_TRUE(replay);
  ASSERT_EQ(replay->evaluations.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(replay->evaluations[i].ran, 0u);
    EXPECT_EQ(replay->evaluations[i].objective, objectives[i]);
  }
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db->handle(), "SELECT count(*) FROM evaluations", -1, &st, nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 3);
  sqlite3_finalize(st);
}

}  // namespace
}  // namespace apfplan::sweep
