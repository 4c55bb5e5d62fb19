// Suite files (core/suite/suite_spec.h): the shipped train and test suites, strictness (one line
// with the file and the JSON pointer), and generation that does not depend on the job count.
#include "core/suite/suite_spec.h"

#include <gtest/gtest.h>

#include <set>

#include "core/suite/passing_scenario.h"
#include "tests/sweep/sweep_test_util.h"

namespace apfplan::sweep {
namespace {

const std::filesystem::path kSuites = testing::kSourceDir / "scenarios" / "suites";

TEST(SuiteSpec, TheShippedTrainAndTestSuitesLoadWithDisjointSeeds) {
  auto train = load_suite(kSuites / "train.json");
  auto test = load_suite(kSuites / "test.json");
  ASSERT_TRUE(train) << train.error().message;
  ASSERT_TRUE(test) << test.error().message;
  EXPECT_EQ(train->role, SuiteRole::kTrain);
  EXPECT_EQ(test->role, SuiteRole::kTest);
  EXPECT_NE(train->seed, test->seed);
  EXPECT_GE(test->count, 300);
  EXPECT_GE(train->count, 100);
  EXPECT_LE(train->count, 150);
  for (const SuiteSpec* s : {&*train, &*test}) {
    EXPECT_GE(s->duration_s, 12.0);
    EXPECT_LE(s->duration_s, 15.0);
    EXPECT_EQ(s->generator, "passing");
    EXPECT_EQ(s->sha256.size(), 64u);
  }
  // No scenario of one is a scenario of the other (names carry the seed; documents differ).
  auto a = generate_suite(*train, 2, 0, 40);
  auto b = generate_suite(*test, 2, 0, 40);
  ASSERT_TRUE(a && b);
  std::set<std::string> sha;
  for (const auto& g : *a) sha.insert(g.scenario.sha256);
  for (const auto& g : *b) EXPECT_EQ(sha.count(g.scenario.sha256), 0u) << g.name;
  EXPECT_EQ((*a)[3].scenario.source_path, (kSuites / "train.json").string() + "#3");
  EXPECT_EQ((*b)[0].name, stress::passing_scenario_name(static_cast<std::uint64_t>(test->seed), 0));
}

TEST(SuiteSpec, GenerationIsTheSameOnOneThreadOrManyAndSlicesAgree) {
  auto suite = parse_suite(R"({"schema": "apfplan.suite/1", "name": "s", "generator": "passing",
                               "seed": 77, "count": 12, "duration": 9})",
                           "s.json");
  ASSERT_TRUE(suite) << suite.error().message;
  auto one = generate_suite(*suite, 1);
  auto two = generate_suite(*suite, 2);
  auto slice = generate_suite(*suite, 2, 5, 4);
  auto clipped = generate_suite(*suite, 2, 10, 100);
  ASSERT_TRUE(one && two && slice && clipped);
  ASSERT_EQ(one->size(), 12u);
  ASSERT_EQ(slice->size(), 4u);
  ASSERT_EQ(clipped->size(), 2u);
  for (std::size_t i = 0; i < one->size(); ++i) {
    EXPECT_EQ((*one)[i].document, (*two)[i].document);
    EXPECT_EQ((*one)[i].document,
              stress::generate_passing_scenario(77, static_cast<int>(i), 9.0)->document);
    EXPECT_DOUBLE_EQ((*one)[i].scenario.params.simulation.duration, 9.0);
  }
  for (std::size_t i = 0; i < slice->size(); ++i) {
    EXPECT_EQ((*slice)[i].document, (*one)[5 + i].document);
    EXPECT_EQ((*slice)[i].scenario.source_path, "s.json#" + std::to_string(5 + i));
  }
  EXPECT_EQ((*clipped)[1].name, (*one)[11].name);
  auto scenarios = suite_scenarios(*suite, 2);
  ASSERT_TRUE(scenarios);
  EXPECT_EQ(scenarios->size(), 12u);
}

TEST(SuiteSpec, MalformedFilesGiveOneLineWithTheFileAndThePointer) {
  const std::string ok_head =
      R"({"schema": "apfplan.suite/1", "name": "s", "generator": "passing")";
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {R"({"schema": "apfplan.sweep/1"})", "/schema", "apfplan.suite/1"},
      {R"([1, 2])", "/", "object"},
      {ok_head + R"(, "seed": 1, "count": 3, "duration": 10, "colour": 1})", "/colour",
       "unknown key"},
      {ok_head + R"(, "count": 3, "duration": 10})", "/", "missing required key 'seed'"},
      {ok_head + R"(, "seed": "1", "count": 3, "duration": 10})", "/seed", "got string"},
      {ok_head + R"(, "seed": -1, "count": 3, "duration": 10})", "/seed", ""},
      {ok_head + R"(, "seed": 1.5, "count": 3, "duration": 10})", "/seed", ""},
      {ok_head + R"(, "seed": 1, "count": 0, "duration": 10})", "/count", ""},
      {ok_head + R"(, "seed": 1, "count": 100001, "duration": 10})", "/count", ""},
      {ok_head + R"(, "seed": 1, "count": 3, "duration": 4})", "/duration", "5"},
      {ok_head + R"(, "seed": 1, "count": 3, "duration": 121})", "/duration", "120"},
      {ok_head + R"(, "seed": 1, "count": 3, "duration": true})", "/duration", ""},
      {ok_head + R"(, "seed": 1, "count": 3, "duration": 10, "role": "dev"})", "/role",
       "train | test"},
      {R"({"schema": "apfplan.suite/1", "name": "s", "generator": "stress", "seed": 1,
           "count": 3, "duration": 10})",
       "/generator", "passing"},
      {R"({"schema": "apfplan.suite/1", "name": "a b", "generator": "passing", "seed": 1,
           "count": 3, "duration": 10})",
       "/name", ""},
      {ok_head + R"(, "seed": 1, "seed": 2, "count": 3, "duration": 10})", "/seed", "duplicate"},
      {ok_head + R"(, "seed": 1, "count": 3, "duration": 10)", "/", ""},
  };
  for (const auto& [text, pointer, substring] : cases) {
    auto suite = parse_suite(text, "bad.json");
    ASSERT_FALSE(suite) << text;
    const std::string& m = suite.error().message;
    EXPECT_TRUE(m.starts_with("bad.json: " + pointer + ": ")) << text << "\n -> " << m;
    EXPECT_NE(m.find(substring), std::string::npos) << text << "\n -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  const testing::TempDir dir;
  auto missing = load_suite(dir.path() / "missing.json");
  ASSERT_FALSE(missing);
  EXPECT_TRUE(missing.error().message.starts_with((dir.path() / "missing.json").string() + ": /: "))
      << missing.error().message;
}

}  // namespace
}  // namespace apfplan::sweep
