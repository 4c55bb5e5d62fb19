// CommonRoad input and output through the apfplan binary: the bad-input corpus
// (tests/data/commonroad/bad/expected.txt), the three shipped scenarios run with the four
// guide lines and --commonroad-solution (no crash, finite records, every solution.xml valid
// against CommonRoadSolution_schema.xsd by xmllint and given the KS2 verdict summary.json
// reports), and apfplan import.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/ks_solution.h"
#include "../common/run_binary.h"
#include "../common/shared_data.h"

namespace {

namespace fs = std::filesystem;

using apfplan::testing::kSourceDir;
using apfplan::testing::run_apfplan;
using apfplan::testing::RunResult;
using apfplan::testing::slurp;
using apfplan::testing::TempDir;

// The CommonRoad files of other repositories are read in ../shared; the broken ones made here
// are in tests/data/commonroad/bad.
const fs::path kData = apfplan::testing::shared_commonroad();
const fs::path kBad = kSourceDir / "tests" / "data" / "commonroad" / "bad";
const char* const kShipped[] = {"USA_US101-3_3_T-1.xml", "ZAM_Tutorial-1_2_T-1.xml", "DEU_Test-1_1_T-1.xml"};

using apfplan::testing::lines_of;

std::vector<apfplan::testing::ExpectedError> bad_xml_expectations() {
  return apfplan::testing::read_expected_errors(kBad / "expected.txt");
}

bool have_xmllint() { return std::system("xmllint --version >/dev/null 2>&1") == 0; }

TEST(CommonRoadCli, EveryBadFileGivesOneLineWithItsElementPath) {
  const auto manifest = bad_xml_expectations();
  ASSERT_GE(manifest.size(), 15u);
  std::vector<std::string> args = {"validate"};
  for (const auto& e : manifest) args.push_back((kBad / e.file).string());
  const RunResult r = run_apfplan(args);
  ASSERT_TRUE(r.exited);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  const auto lines = lines_of(r.err);
  ASSERT_EQ(lines.size(), manifest.size()) << r.err;
  for (std::size_t i = 0; i < manifest.size(); ++i) {
    const std::string head = (kBad / manifest[i].file).string() + ": " + manifest[i].where + ": ";
    EXPECT_EQ(lines[i].rfind(head, 0), 0u) << "expected " << head << "\ngot " << lines[i];
    EXPECT_NE(lines[i].find(manifest[i].substring), std::string::npos) << lines[i];
  }
  // Every file of the folder is in the manifest.
  std::size_t xml_files = 0;
  for (const auto& entry : fs::directory_iterator(kBad)) xml_files += entry.path().extension() == ".xml";
  EXPECT_EQ(xml_files, manifest.size());
}

TEST(CommonRoadCli, ImportRefusesWithTheSameLineAndWritesNothing) {
  TempDir tmp;
  for (const char* file : {"junction.xml", "point_count_mismatch.xml", "unclosed_tag.xml"}) {
    const fs::path out = tmp.path() / "out.json";
    const RunResult r = run_apfplan({"import", (kBad / file).string(), "--out", out.string()});
    ASSERT_TRUE(r.exited);
    EXPECT_EQ(r.exit_code, 2) << file;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(fs::exists(out)) << file;
  }
}

TEST(CommonRoadCli, ImportWritesAScenarioThatValidatesAndRuns) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  TempDir tmp;
  const fs::path out = tmp.path() / "us101.json";
  RunResult r = run_apfplan({"import", (kData / "USA_US101-3_3_T-1.xml").string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(doc["road"]["lanes_right"], 5);
  EXPECT_EQ(doc["obstacles"].size(), 12u);
  r = run_apfplan({"validate", out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "ok USA_US101-3_3_T-1\n");
}

TEST(CommonRoadCli, ShippedScenariosRunWithFourGuidesAndValidSolutions) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  TempDir tmp;
  std::vector<std::string> args = {"run"};
  for (const char* f : kShipped) args.push_back((kData / f).string());
  args.insert(args.end(), {"--out", tmp.path().string(), "--commonroad-solution", "--jobs", "2"});
  const RunResult r = run_apfplan(args);
  ASSERT_TRUE(r.exited) << "signal " << r.signal;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const bool lint = have_xmllint();
  int solutions = 0;
  for (const std::string scenario : {"USA_US101-3_3_T-1", "ZAM_Tutorial-1_1_T-1", "DEU_Test-1_1_T-1"}) {
    // The imported scenario is kept beside the runs, and loads.
    EXPECT_EQ(run_apfplan({"validate", (tmp.path() / scenario / "scenario.json").string()}).exit_code, 0);
    for (const std::string guide : {"traditional", "dp", "rrt", "apf"}) {
      const fs::path dir = tmp.path() / scenario / guide;
      const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
      ASSERT_TRUE(summary.contains("goal")) << dir;
      EXPECT_TRUE(summary["goal"]["reached"].is_boolean());
      // Every number of ego.csv is finite.
      const auto rows = lines_of(slurp(dir / "ego.csv"));
      ASSERT_GT(rows.size(), 30u) << dir;
      for (std::size_t i = 1; i < rows.size(); ++i) {
        // Field by field: the reason column holds words such as qp_infeasible.
        std::istringstream fields(rows[i]);
        for (std::string f; std::getline(fields, f, ',');) {
          for (const char* bad : {"nan", "-nan", "inf", "-inf"}) EXPECT_NE(f, bad) << dir << ": " << rows[i];
        }
      }
      const std::string xml = slurp(dir / "solution.xml");
      EXPECT_NE(xml.find("benchmark_id=\"KS2:SM1:" + scenario + ":"), std::string::npos);
      EXPECT_EQ(xml.find("nan"), std::string::npos);
      // One KS state per simulation step, up to the first step in the goal (reading 59): as
      // many as summary.json's solution judges (SolutionCheck finds that step again from the file).
      std::size_t states = 0;
      for (std::size_t at = xml.find("<ksState>"); at != std::string::npos; at = xml.find("<ksState>", at + 1)) ++states;
      const auto& solution = summary.at("solution");
      EXPECT_EQ(states, solution.at("steps").get<std::size_t>()) << dir;
      EXPECT_LE(states, rows.size() - 1) << dir;
      if (!summary["goal"]["reached"].get<bool>()) EXPECT_EQ(states, rows.size() - 1) << dir;
      // summary.json's KS2 verdict of the solution is the one the written solution gets: same
      // feasibility, same first violation.
      const auto& feasibility = solution.at("feasibility");
      const double dt =
          nlohmann::json::parse(slurp(tmp.path() / scenario / "scenario.json"))["simulation"]["dt"];
      const apfplan::FeasibilityMetrics from_xml =
          apfplan::check_ks2_feasibility(apfplan::testing::solution_states(xml), dt);
      EXPECT_TRUE(feasibility.at("checked").get<bool>()) << dir;
      EXPECT_EQ(feasibility.at("feasible").get<bool>(), from_xml.feasible) << dir;
      EXPECT_EQ(feasibility.at("violating_steps").get<int>(), from_xml.violating_steps) << dir;
      if (from_xml.first) {
        EXPECT_EQ(feasibility.at("first_violation_what"), from_xml.first->what) << dir;
        EXPECT_NEAR(feasibility.at("first_violation_t_s").get<double>(), from_xml.first->t, 1e-9);
      }
      if (lint) {
        const std::string cmd = "xmllint --noout --schema '" + (kData / "CommonRoadSolution_schema.xsd").string() +
                                "' '" + (dir / "solution.xml").string() + "' 2>/dev/null";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << "solution does not validate: " << dir / "solution.xml";
      }
      ++solutions;
    }
  }
  EXPECT_EQ(solutions, 12);
  if (!lint) GTEST_SKIP() << "xmllint is not installed (Debian libxml2-utils, which tools/setup.sh installs): "
                             "the solutions were checked but not validated against the schema";
}

TEST(CommonRoadCli, XmllintRejectsABrokenSolution) {
  APFPLAN_SKIP_WITHOUT_SHARED();
  // The schema check can fail: a solution without its benchmark id does not validate.
  if (!have_xmllint()) GTEST_SKIP() << "xmllint is not installed (Debian libxml2-utils; tools/setup.sh installs it)";
  TempDir tmp;
  const fs::path bad = tmp.path() / "solution.xml";
  std::ofstream(bad) << "<?xml version=\"1.0\" ?>\n<CommonRoadSolution><ksTrajectory planningProblem=\"1\">"
                        "<ksState><x>1</x><y>2</y><velocity>3</velocity><orientation>0</orientation>"
                        "<time>0</time></ksState></ksTrajectory></CommonRoadSolution>\n";
  const std::string cmd = "xmllint --noout --schema '" + (kData / "CommonRoadSolution_schema.xsd").string() +
                          "' '" + bad.string() + "' 2>/dev/null";
  EXPECT_NE(std::system(cmd.c_str()), 0);
}

TEST(CommonRoadCli, SolutionNeedsCommonRoadInput) {
  TempDir tmp;
  const RunResult r = run_apfplan({"run", (kSourceDir / "scenarios" / "paper_static.json").string(), "--out",
                                   tmp.path().string(), "--commonroad-solution"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
}

}  // namespace
