// The bad-input corpus (tests/bad_inputs/) through load_scenario, and the shipped scenarios.
// tests/cli/ checks the same corpus through the apfplan binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/scenario/scenario.h"
#include "tests/common/expected_errors.h"
#include "tests/common/files.h"

namespace apfplan {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = APFPLAN_SOURCE_DIR;
const fs::path kCorpus = kSourceDir / "tests" / "bad_inputs";

std::vector<testing::ExpectedError> read_manifest() {
  return testing::read_expected_errors(kCorpus / "expected.txt");
}

using testing::TempDir;

TEST(BadInputs, EveryFileIsListedInTheManifestAndTheOtherWayRound) {
  const auto manifest = read_manifest();
  ASSERT_GE(manifest.size(), 30u);
  std::set<std::string> listed;
  for (const auto& e : manifest) EXPECT_TRUE(listed.insert(e.file).second) << e.file;
  std::set<std::string> present;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "README.md" || name == "expected.txt" || name == "generate.py") continue;
    present.insert(name);
  }
  EXPECT_EQ(listed, present);
}

TEST(BadInputs, EachFileGivesItsExpectedOneLineError) {
  for (const auto& e : read_manifest()) {
    const fs::path path = kCorpus / e.file;
    const auto result = load_scenario(path);
    ASSERT_FALSE(result.ok()) << e.file << " loaded";
    const std::string& message = result.error().message;
    const std::string head = path.string() + ": " + e.where + ": ";
    EXPECT_EQ(message.rfind(head, 0), 0u) << e.file << "\n  got: " << message;
    EXPECT_NE(message.find(e.substring, head.size()), std::string::npos)
        << e.file << "\n  got: " << message;
    EXPECT_TRUE(std::all_of(message.begin(), message.end(), [](char c) {
      return c >= 0x20 && c <= 0x7E;
    })) << e.file;
  }
}

TEST(BadInputs, OversizedFilesAreRejectedBeforeParsing) {
  const TempDir dir;
  const fs::path big = dir.path() / "ten_megabytes.json";
  {
    std::ofstream out(big, std::ios::binary);
    out << "{\"schema\": \"apfplan.scenario/1\", \"description\": \"";
    out << std::string(10u << 20, 'x') << "\"}";
  }
  const auto result = load_scenario(big);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().message,
            big.string() + ": /: file is " + std::to_string(fs::file_size(big)) +
                " bytes, more than the " + std::to_string(kMaxScenarioBytes) + " allowed");

  const fs::path just_over = dir.path() / "just_over.json";
  {
    std::ofstream out(just_over, std::ios::binary);
    out << std::string(kMaxScenarioBytes + 1, ' ');
  }
  EXPECT_NE(load_scenario(just_over).error().message.find(": /: file is"), std::string::npos);
}

TEST(BadInputs, MissingFilesAndDirectoriesGiveOneLine) {
  const TempDir dir;
  const fs::path missing = dir.path() / "nope.json";
  EXPECT_EQ(load_scenario(missing).error().message,
            missing.string() + ": /: cannot read: No such file or directory");
  EXPECT_EQ(load_scenario(dir.path()).error().message,
            dir.path().string() + ": /: is a directory, expected a file");
}

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(kSourceDir / "scenarios")) {
    if (entry.path().extension() == ".json") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedScenarios, AllLoad) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 4u);
  for (const auto& file : files) {
    const auto result = load_scenario(file);
    EXPECT_TRUE(result.ok()) << result.error().message;
  }
}

Scenario load(const std::string& stem) {
  auto result = load_scenario(kSourceDir / "scenarios" / (stem + ".json"));
  EXPECT_TRUE(result.ok()) << result.error().message;
  return result ? std::move(result).value() : Scenario{};
}

// The common frame of the four extra scenarios: the brief's ego and road, and a road long
// enough for the whole run plus the planning horizon.
void expect_common_frame(const Scenario& sc, const std::string& stem) {
  EXPECT_EQ(sc.name, stem);
  EXPECT_NEAR(sc.ego.speed, 9.72, 1e-12);
  EXPECT_NEAR(sc.ego.target_speed, 9.72, 1e-12);
  EXPECT_DOUBLE_EQ(sc.ego.length, 4.8);
  EXPECT_DOUBLE_EQ(sc.ego.width, 1.9);
  EXPECT_DOUBLE_EQ(sc.ego.mass, 1500.0);
  EXPECT_DOUBLE_EQ(sc.road.lane_width, 3.5);
  EXPECT_EQ(sc.road.lanes_left, 1);
  EXPECT_EQ(sc.road.lanes_right, 0);
  EXPECT_DOUBLE_EQ(sc.params.simulation.duration, 20.0);
  EXPECT_DOUBLE_EQ(sc.params.simulation.dt, 0.1);
  EXPECT_GE(sc.reference_line.length(), 300.0);
  EXPECT_GE(sc.reference_line.length(),
            sc.ego.s + sc.ego.speed * sc.params.simulation.duration + sc.params.sampling.horizon);
  EXPECT_GT(sc.description.size(), 200u) << "the description explains the choices";
}

TEST(ShippedScenarios, CurvedStaticHasTwoStaticCarsInTheEgoLaneOnTheArc) {
  const Scenario sc = load("curved_static");
  expect_common_frame(sc, "curved_static");
  EXPECT_NEAR(1.0 / sc.reference_line.max_abs_curvature(), 150.0, 1e-6);
  ASSERT_EQ(sc.obstacles.size(), 2u);
  for (const auto& obs : sc.obstacles) {
    EXPECT_EQ(obs.motion, MotionKind::kStatic);
    EXPECT_NEAR(sc.reference_line.at(obs.s).kappa, 1.0 / 150.0, 1e-9) << obs.id;
    // In the ego lane, not centred, and the left lane clear of it.
    EXPECT_LT(std::abs(obs.l), 0.5 * sc.road.lane_width) << obs.id;
    EXPECT_NE(obs.l, 0.0) << obs.id;
    EXPECT_LT(obs.l + 0.5 * obs.width, 0.5 * sc.road.lane_width) << obs.id;
  }
}

TEST(ShippedScenarios, SCurveIsClothoidsThroughPlusAndMinusOneOver120) {
  const Scenario sc = load("s_curve");
  expect_common_frame(sc, "s_curve");
  ASSERT_EQ(sc.road.segments.size(), 5u);
  const double k = 1.0 / 120.0;
  EXPECT_DOUBLE_EQ(sc.road.segments[1].curvature, 0.0);
  EXPECT_NEAR(sc.road.segments[1].curvature_end, k, 1e-15);
  EXPECT_NEAR(sc.road.segments[2].curvature_end, -k, 1e-15);
  EXPECT_DOUBLE_EQ(sc.road.segments[3].curvature_end, 0.0);
  EXPECT_NEAR(sc.reference_line.at(sc.reference_line.length()).heading, 0.0, 1e-9);
  int lane_followers = 0, statics = 0;
  for (const auto& obs : sc.obstacles) {
    if (obs.motion == MotionKind::kLaneFollow) {
      ++lane_followers;
      EXPECT_DOUBLE_EQ(obs.speed, 4.0);
      EXPECT_GT(obs.s, sc.ego.s);
    }
    if (obs.motion == MotionKind::kStatic) ++statics;
  }
  EXPECT_EQ(lane_followers, 1);
  EXPECT_EQ(statics, 1);
}

TEST(ShippedScenarios, DenseTrafficMixesEveryKindOfMotion) {
  const Scenario sc = load("dense_traffic");
  expect_common_frame(sc, "dense_traffic");
  std::set<ObstacleKind> kinds;
  int in_ego_lane = 0, in_left_lane = 0;
  bool crossing = false, parked_on_edge = false;
  for (const auto& obs : sc.obstacles) {
    kinds.insert(obs.kind);
    if (obs.kind == ObstacleKind::kVehicle && obs.motion == MotionKind::kLaneFollow) {
      (std::abs(obs.l) < 0.5 * sc.road.lane_width ? in_ego_lane : in_left_lane) += 1;
    }
    if (obs.kind == ObstacleKind::kPedestrian && obs.motion == MotionKind::kWaypoints) {
      // From outside the band on one side to outside it on the other.
      crossing = obs.l < sc.road.l_lb() && obs.waypoints.back().l > sc.road.l_ub();
    }
    if (obs.motion == MotionKind::kStatic) {
      parked_on_edge =
          obs.l - 0.5 * obs.width < sc.road.l_lb() && obs.l + 0.5 * obs.width > sc.road.l_lb();
    }
  }
  EXPECT_GE(in_ego_lane, 1);
  EXPECT_GE(in_left_lane, 1);
  EXPECT_GE(in_ego_lane + in_left_lane, 4);
  EXPECT_TRUE(kinds.count(ObstacleKind::kBicycle));
  EXPECT_TRUE(crossing);
  EXPECT_TRUE(parked_on_edge);
}

TEST(ShippedScenarios, BlockedRoadLeavesNoGapAcrossTheBand) {
  const Scenario sc = load("blocked_road");
  expect_common_frame(sc, "blocked_road");
  // The lateral extents of the obstacles at one station, merged, cover [l_lb, l_ub]: no gap
  // through which the ego (or anything) could pass.
  ASSERT_GE(sc.obstacles.size(), 2u);
  std::vector<std::pair<double, double>> spans;
  const double s0 = sc.obstacles.front().s;
  for (const auto& obs : sc.obstacles) {
    EXPECT_EQ(obs.motion, MotionKind::kStatic);
    EXPECT_DOUBLE_EQ(obs.s, s0);
    spans.emplace_back(obs.l - 0.5 * obs.width, obs.l + 0.5 * obs.width);
  }
  std::sort(spans.begin(), spans.end());
  double covered = sc.road.l_lb();
  for (const auto& [lo, hi] : spans) {
    EXPECT_LE(lo, covered + 1e-9);
    covered = std::max(covered, hi);
  }
  EXPECT_GE(covered, sc.road.l_ub() - 1e-9);
  // Room to stop before it at the deceleration limit.
  const double stop = sc.ego.speed * sc.ego.speed / (2.0 * -sc.params.speed_qp.a_min);
  EXPECT_LT(sc.ego.s + 0.5 * sc.ego.length + stop, s0 - 0.5 * sc.obstacles.front().length);
}

}  // namespace
}  // namespace apfplan
