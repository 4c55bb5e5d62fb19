// Sweep files: parsing, strict one-line errors with JSON pointers, the expansion (its size and
// order), run ids and shards.
#include "core/sweep/sweep_spec.h"
#include "core/sweep/tuner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/common/file_io.h"
#include "tests/sweep/sweep_test_util.h"

namespace apfplan::sweep {
namespace {

using testing::TempDir;
using testing::write_scenario;
using testing::write_text;

class SweepSpecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_scenario(dir_.path() / "a.json", "alpha");
    write_scenario(dir_.path() / "b.json", "beta");
    write_text(dir_.path() / "notes.txt", "not a scenario");
  }
  Result<SweepSpec> parse(const std::string& text) {
    return parse_sweep(text, "test.json", dir_.path());
  }
  std::string header(const std::string& scenarios = R"(["a.json"])") {
    return R"({"schema": "apfplan.sweep/1", "name": "t", "scenarios": )" + scenarios;
  }
  TempDir dir_;
};

TEST_F(SweepSpecTest, ExpansionIsTheCartesianProductInDocumentedOrder) {
  auto spec = parse(header(R"(["a.json", "b.json"])") + R"(,
    "guides": ["apf", "dp"], "sampling": "both", "seeds": [1, 2],
    "parameters": {"dp_path.w5": {"from": 0.1, "to": 0.3, "steps": 3}, "apf.d0": [30, 45]}})");
  ASSERT_TRUE(spec) << spec.error().message;
  auto plan = expand_sweep(*spec);
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->runs.size(), 2u * 2 * 2 * 2 * 2 * 3);
  // Columns in registry order: apf.* before dp_path.*.
  ASSERT_EQ(plan->params.size(), 2u);
  EXPECT_EQ(plan->params[0]->name, "apf.d0");
  EXPECT_EQ(plan->params[1]->name, "dp_path.w5");
  const auto& r = plan->runs;
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i].index, i);
  // The last parameter varies fastest, the scenario slowest.
  EXPECT_EQ(r[0].values, (std::vector<double>{30.0, 0.1}));
  EXPECT_DOUBLE_EQ(r[1].values[1], 0.2);
  EXPECT_EQ(r[2].values[1], 0.3);
  EXPECT_EQ(r[3].values, (std::vector<double>{45.0, 0.1}));
  EXPECT_EQ(r[6].seed, 2);
  EXPECT_EQ(r[12].sampling, SamplingMode::kUniform);
  EXPECT_EQ(r[24].guide, Guide::kDp);
  EXPECT_EQ(r[48].scenario, 1u);
  EXPECT_EQ(r[0].guide, Guide::kApf);
  EXPECT_EQ(r[0].sampling, SamplingMode::kAdaptive);
  std::set<std::string> ids;
  for (const SweepRun& run : r) {
    ids.insert(run.id);
    EXPECT_EQ(run.id, run_id(plan->scenarios[run.scenario].sha256, run.guide, run.sampling,
                             run.seed, plan->params, run.values));
  }
  EXPECT_EQ(ids.size(), r.size());
}

TEST_F(SweepSpecTest, DefaultsAreApfAdaptiveAndTheScenarioSeed) {
  auto spec = parse(header() + "}");
  ASSERT_TRUE(spec) << spec.error().message;
  auto plan = expand_sweep(*spec);
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->runs.size(), 1u);
  EXPECT_EQ(plan->runs[0].guide, Guide::kApf);
  EXPECT_EQ(plan->runs[0].sampling, SamplingMode::kAdaptive);
  EXPECT_EQ(plan->runs[0].seed, plan->scenarios[0].params.simulation.seed);
}

TEST_F(SweepSpecTest, RunScenarioAppliesSeedAndValues) {
  auto spec = parse(header() + R"(, "seeds": {"from": 5, "to": 6},
    "parameters": {"apf.d0": [33], "solver.backend": ["ipopt"], "rrt.max_iterations": [200]}})");
  ASSERT_TRUE(spec) << spec.error().message;
  auto plan = expand_sweep(*spec);
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->runs.size(), 2u);
  auto s = run_scenario(*plan, plan->runs[1]);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->params.simulation.seed, 6);
  EXPECT_EQ(s->params.apf.d0, 33.0);
  EXPECT_EQ(s->params.solver.backend, QpBackend::kIpopt);
  EXPECT_EQ(s->params.rrt.max_iterations, 200);
  EXPECT_EQ(plan->scenarios[0].params.apf.d0, 40.0);  // the plan's copy is untouched
}

TEST_F(SweepSpecTest, ASeedRangeMayEndAtTheLargestSeed) {
  // The loop over the range overflowed its int counter past 2147483647: UBSan aborts
  // fuzz/sweep_fuzz.cc on fuzz/seeds/sweep_seed_range_to_max.json, a release build looped
  // until it ran out of memory.
  auto spec = parse(header() + R"(, "seeds": {"from": 2147483646, "to": 2147483647}})");
  ASSERT_TRUE(spec) << spec.error().message;
  EXPECT_EQ(spec->seeds, (std::vector<int>{2147483646, 2147483647}));
}

TEST_F(SweepSpecTest, DrawsAreInsideTheirRangesAndReproducible) {
  const std::string text = header() + R"(,
    "parameters": {"apf.d0": {"from": 30, "to": 60}, "dp_path.w5": {"from": 0.01, "to": 10, "scale": "log"},
                   "rrt.max_iterations": {"from": 100, "to": 200}, "apf.k_rep": [0.1, 0.2]},
    "draw": {"method": "latin_hypercube", "samples": 16, "seed": 4}})";
  auto a = parse(text), b = parse(text);
  ASSERT_TRUE(a) << a.error().message;
  auto pa = expand_sweep(*a), pb = expand_sweep(*b);
  ASSERT_TRUE(pa && pb);
  ASSERT_EQ(pa->runs.size(), 32u);
  std::set<int> d0_strata;
  for (std::size_t i = 0; i < pa->runs.size(); ++i) {
    const auto& v = pa->runs[i].values;  // apf.k_rep, apf.d0, dp_path.w5, rrt.max_iterations
    EXPECT_EQ(v, pb->runs[i].values);
    EXPECT_GE(v[1], 30.0);
    EXPECT_LE(v[1], 60.0);
    EXPECT_GE(v[2], 0.01);
    EXPECT_LE(v[2], 10.0);
    EXPECT_EQ(v[3], std::round(v[3]));
    if (v[0] == 0.1) d0_strata.insert(static_cast<int>(std::floor((v[1] - 30.0) / 30.0 * 16)));
  }
  EXPECT_EQ(d0_strata.size(), 16u);  // one d0 per sixteenth of its range, as an LHS must
  // The same draw for both values of the list parameter.
  EXPECT_EQ(pa->runs[0].values[1], pa->runs[16].values[1]);
}

TEST_F(SweepSpecTest, GlobsAreSortedAndAFileCountsOnce) {
  auto spec = parse(header(R"(["b.json", "*.json"])") + "}");
  ASSERT_TRUE(spec) << spec.error().message;
  ASSERT_EQ(spec->scenarios.size(), 2u);
  EXPECT_EQ(spec->scenarios[0].path.filename(), "b.json");
  EXPECT_EQ(spec->scenarios[1].path.filename(), "a.json");
  EXPECT_EQ(spec->scenarios[1].entry, 1u);
}

TEST_F(SweepSpecTest, ScenariosWithTheSameContentAreRejected) {
  write_text(dir_.path() / "copy.json", testing::slurp(dir_.path() / "a.json"));
  auto spec = parse(header(R"(["a.json", "copy.json"])") + "}");
  ASSERT_TRUE(spec);
  auto plan = expand_sweep(*spec);
  ASSERT_FALSE(plan);
  EXPECT_TRUE(plan.error().message.starts_with("test.json: /scenarios/1: ")) << plan.error().message;
}

TEST_F(SweepSpecTest, MalformedFilesGiveOneLineWithTheirPointer) {
  struct Case {
    std::string text, pointer, message;
  };
  const std::string h = header();
  const std::vector<Case> cases = {
      {"", "/", "empty file"},
      {"[1]", "/", "must be an object"},
      {R"({"schema": "apfplan.scenario/1"})", "/schema", "apfplan.sweep/1"},
      {h + R"(, "extra": 1})", "/extra", "unknown key"},
      {h + R"(, "name": "u"})", "/name", "duplicate key"},
      {R"({"schema": "apfplan.sweep/1", "name": "a b", "scenarios": ["a.json"]})", "/name", "A-Z"},
      {R"({"schema": "apfplan.sweep/1", "name": "t"})", "/", "missing required key 'scenarios'"},
      {header("[]") + "}", "/scenarios", "at least one"},
      {header(R"(["z*.json"])") + "}", "/scenarios/0", "no file matches"},
      {h + R"(, "guides": ["apf", "apf"]})", "/guides/1", "duplicate guide"},
      {h + R"(, "guides": "some"})", "/guides", "all"},
      {h + R"(, "sampling": ["fast"]})", "/sampling/0", "adaptive | uniform"},
      {h + R"(, "seeds": [1, -1]})", "/seeds/1", ">= 0"},
      {h + R"(, "seeds": {"from": 3, "to": 1}})", "/seeds/to", ">= 3"},
      {h + R"(, "parameters": {"apf.nope": [1]}})", "/parameters/apf.nope", "unknown parameter"},
      {h + R"(, "parameters": {"apf.d0": [70]}})", "/parameters/apf.d0/0", "must be in [30, 60] m"},
      {h + R"(, "parameters": {"apf.d0": []}})", "/parameters/apf.d0", "at least one value"},
      {h + R"(, "parameters": {"apf.d0": [40, 40]}})", "/parameters/apf.d0/1", "duplicate value"},
      {h + R"(, "parameters": {"apf.d0": "40"}})", "/parameters/apf.d0", "a list of values"},
      {h + R"(, "parameters": {"apf.d0": {"from": 40, "to": 35, "steps": 2}}})",
       "/parameters/apf.d0/to", "must be > from"},
      {h + R"(, "parameters": {"apf.d0": {"from": 40, "to": 50, "steps": 1}}})",
       "/parameters/apf.d0/steps", ">= 2"},
      {h + R"(, "parameters": {"apf.d0": {"from": 40, "to": 50, "step": 2}}})",
       "/parameters/apf.d0/step", "unknown key"},
      {h + R"(, "parameters": {"dp_path.w5": {"from": 0, "to": 5, "steps": 3, "scale": "log"}}})",
       "/parameters/dp_path.w5/from", "> 0 with scale log"},
      {h + R"(, "parameters": {"apf.d0": {"from": 40, "to": 50}}})", "/parameters/apf.d0",
       "needs /draw"},
      {h + R"(, "parameters": {"apf.d0": [40]}, "draw": {"method": "uniform", "samples": 2, "seed": 1}})",
       "/draw", "no parameter is drawn"},
      {h + R"(, "parameters": {"apf.d0": {"from": 30, "to": 50}}, "draw": {"method": "sobol", "samples": 2, "seed": 1}})",
       "/draw/method", "uniform | latin_hypercube"},
      {h + R"(, "parameters": {"rrt.max_iterations": [10.5]}})", "/parameters/rrt.max_iterations/0",
       "integer"},
      {h + R"(, "parameters": {"rrt.max_iterations": {"from": 10, "to": 12, "steps": 4}}})",
       "/parameters/rrt.max_iterations/steps", "repeated values"},
      {h + R"(, "parameters": {"solver.backend": ["ipm", "osqp"]}})",
       "/parameters/solver.backend/1", "ipm | ipopt"},
      {h + R"(, "parameters": {"solver.backend": {"from": 0, "to": 1, "steps": 2}}})",
       "/parameters/solver.backend", "list of its names"},
      {h + R"(, "parameters": {"simulation.seed": [1]}})", "/parameters/simulation.seed", "/seeds"},
      {h + R"(, "parameters": {"apf.d0": {"from": 30, "to": 60, "steps": 2000}, "dp_path.w1": {"from": 1, "to": 2, "steps": 2000}}})",
       "/", "more than the limit"},
      {h + R"(, "parameters": {"apf.d0": [30)", "/parameters/apf.d0", "invalid JSON"},
  };
  for (const Case& c : cases) {
    auto spec = parse(c.text);
    ASSERT_FALSE(spec) << c.text;
    const std::string& m = spec.error().message;
    EXPECT_TRUE(m.starts_with("test.json: " + c.pointer + ": ")) << c.text << "\n -> " << m;
    EXPECT_NE(m.find(c.message), std::string::npos) << c.text << "\n -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST_F(SweepSpecTest, CrossParameterChecksNameTheSweptParameter) {
  auto spec = parse(header() + R"(, "parameters": {"safety.gap_min": [0.5, 1.3]}})");
  ASSERT_TRUE(spec);
  auto plan = expand_sweep(*spec);
  ASSERT_FALSE(plan);
  EXPECT_TRUE(plan.error().message.starts_with("test.json: /parameters/safety.gap_min: "))
      << plan.error().message;
  EXPECT_NE(plan.error().message.find("run 1"), std::string::npos) << plan.error().message;
}

TEST(RunId, IsTheDocumentedHash) {
  const std::vector<const ParamSpec*> params = {find_param("rrt.max_iterations"),
                                                find_param("apf.d0"), find_param("solver.backend")};
  const std::vector<double> values = {100.0, 40.5, 1.0};
  const std::string expected =
      sha256_hex(
          "apfplan.run/1\nscenario_sha256=abc\nvariant=apf\nsampling=uniform\nseed=3\n"
          "apf.d0=40.5\nrrt.max_iterations=100\nsolver.backend=ipopt\n")
          .substr(0, 16);
  EXPECT_EQ(run_id("abc", Guide::kApf, SamplingMode::kUniform, 3, params, values), expected);
}

TEST(RunId, ChangesWithEveryComponentAndNotWithColumnOrder) {
  const std::vector<const ParamSpec*> p = {find_param("apf.d0"), find_param("dp_path.w5")};
  const std::vector<double> v = {40.0, 0.5};
  const std::string base = run_id("abc", Guide::kApf, SamplingMode::kAdaptive, 1, p, v);
  EXPECT_EQ(base.size(), 16u);
  EXPECT_EQ(run_id("abc", Guide::kApf, SamplingMode::kAdaptive, 1, {p[1], p[0]}, {0.5, 40.0}),
            base);
  EXPECT_NE(run_id("abd", Guide::kApf, SamplingMode::kAdaptive, 1, p, v), base);
  EXPECT_NE(run_id("abc", Guide::kDp, SamplingMode::kAdaptive, 1, p, v), base);
  EXPECT_NE(run_id("abc", Guide::kApf, SamplingMode::kUniform, 1, p, v), base);
  EXPECT_NE(run_id("abc", Guide::kApf, SamplingMode::kAdaptive, 2, p, v), base);
  EXPECT_NE(run_id("abc", Guide::kApf, SamplingMode::kAdaptive, 1, p, {40.0, 0.5000000001}), base);
}

TEST(CanonicalValue, RoundTripsExactly) {
  const ParamSpec& real = *find_param("dp_path.w5");
  for (const double v : {0.1, 1.0 / 3.0, 1e-8, 123456.789, 2e5}) {
    EXPECT_EQ(std::stod(canonical_value(real, v)), v);
  }
  EXPECT_EQ(canonical_value(real, 0.1), "0.1");
  EXPECT_EQ(canonical_value(*find_param("rrt.max_iterations"), 3000.0), "3000");
  EXPECT_EQ(canonical_value(*find_param("solver.backend"), 1.0), "ipopt");
}

TEST(Shard, PartitionsTheRunsEvenly) {
  const std::size_t runs = 10, n = 3;
  std::vector<int> owner(runs, 0);
  std::vector<std::size_t> sizes;
  for (std::size_t i = 1; i <= n; ++i) {
    auto s = parse_shard(std::to_string(i) + "/" + std::to_string(n));
    ASSERT_TRUE(s);
    std::size_t size = 0;
    for (std::size_t r = 0; r < runs; ++r) {
      if (s->contains(r)) {
        ++owner[r];
        ++size;
      }
    }
    sizes.push_back(size);
  }
  for (const int o : owner) EXPECT_EQ(o, 1);
  EXPECT_EQ(sizes, (std::vector<std::size_t>{4, 3, 3}));
  for (const char* bad : {"0/2", "3/2", "1/0", "a/b", "1/2x", "12", ""}) {
    auto s = parse_shard(bad);
    ASSERT_FALSE(s) << bad;
    EXPECT_TRUE(s.error().message.starts_with("--shard: expected I/N")) << s.error().message;
  }
}

}  // namespace
}  // namespace apfplan::sweep

namespace apfplan::sweep {
namespace {

// The sweep and tune files shipped in scenarios/sweeps/ load, and expand to the run counts
// their descriptions promise.
TEST(ShippedSweeps, LoadAndExpandToTheDescribedRuns) {
  const std::filesystem::path dir = testing::kSourceDir / "scenarios" / "sweeps";
  const std::vector<std::pair<std::string, std::size_t>> sweeps = {{"smoke.json", 12},
                                                                   {"nightly.json", 320}};
  for (const auto& [file, runs] : sweeps) {
    auto spec = load_sweep(dir / file);
    ASSERT_TRUE(spec) << spec.error().message;
    auto plan = expand_sweep(*spec);
    ASSERT_TRUE(plan) << plan.error().message;
    EXPECT_EQ(plan->runs.size(), runs) << file;
  }
  auto tune = load_tune(dir / "tune_apf.json");
  ASSERT_TRUE(tune) << tune.error().message;
  EXPECT_EQ(tune->scenarios.size(), 2u);
  EXPECT_EQ(tune->params.size(), 3u);
  EXPECT_EQ(tune->max_evaluations, 40);
  // The band calibration (docs/generalisation.md, "Calibration") starts from the pre-calibration values, so the
  // command repeats it although the registry now holds its result.
  auto band = load_tune(dir / "tune_apf_band.json");
  ASSERT_TRUE(band) << band.error().message;
  EXPECT_EQ(band->params.size(), 5u);
  EXPECT_TRUE(band->suite.has_value());
}

}  // namespace
}  // namespace apfplan::sweep
