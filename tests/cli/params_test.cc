// `apfplan params` shows the whole registry, the model numbers moved out of the stages
// (issue 17) included, with the defaults the registry holds.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "../common/run_binary.h"

namespace {

using apfplan::testing::run_apfplan;

TEST(ParamsCommand, ShowsTheModelNumbersWithTheirDefaults) {
  const auto text = run_apfplan({"params"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  const auto json = run_apfplan({"params", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json all = nlohmann::json::parse(json.out);
  const struct {
    const char* name;
    double value;
  } moved[] = {{"corridor.lane_window_stations", 2.0}, {"st.path_step", 0.1},
               {"planner.time_speed_min", 1.0},        {"planner.hold_length", 1.0},
               {"tracking.substeps", 10.0},            {"eval.time_margin_min", 0.1}};
  for (const auto& m : moved) {
    EXPECT_NE(text.out.find(m.name), std::string::npos) << m.name;
    bool found = false;
    for (const auto& p : all) {
      if (p["name"] != m.name) continue;
      found = true;
      EXPECT_DOUBLE_EQ(p["default"].get<double>(), m.value) << m.name;
      EXPECT_FALSE(p["doc"].get<std::string>().empty()) << m.name;
    }
    EXPECT_TRUE(found) << m.name;
  }
}

}  // namespace
