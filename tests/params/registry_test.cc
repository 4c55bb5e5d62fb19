#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "core/params/registry.h"

namespace apfplan {
namespace {

TEST(Registry, NamesAreUniqueAndDefaultsInRange) {
  std::set<std::string_view> names;
  for (const auto& spec : param_registry()) {
    EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
    EXPECT_LE(spec.min_value, spec.default_value) << spec.name;
    EXPECT_GE(spec.max_value, spec.default_value) << spec.name;
    EXPECT_FALSE(spec.doc.empty()) << spec.name;
    EXPECT_NE(spec.name.find('.'), std::string_view::npos) << spec.name;
  }
}

TEST(Registry, DefaultsFollowThePaper) {
  const Params p = default_params();
  EXPECT_GE(p.apf.d0, 30.0);
  EXPECT_LE(p.apf.d0, 60.0);
  EXPECT_DOUBLE_EQ(p.apf.m_d, 0.6);
  EXPECT_DOUBLE_EQ(p.apf.eta, 5.0);
  EXPECT_DOUBLE_EQ(p.safety.gap_min, 0.87);
  EXPECT_DOUBLE_EQ(p.safety.gap_max, 1.25);
  EXPECT_DOUBLE_EQ(p.simulation.dt, 0.1);
  EXPECT_DOUBLE_EQ(p.simulation.duration, 20.0);
}

// The model numbers that were constants in the stages (issue 17) are registered, with the
// values they had as constants, so no result changed when they moved.
TEST(Registry, ListsTheModelNumbersOfTheStagesWithTheirFormerValues) {
  const struct {
    const char* name;
    const char* unit;
    double value;
  } moved[] = {
      {"corridor.lane_window_stations", "1", 2.0},  // planner.cc: 2.0 * sampling.ds
      {"st.path_step", "m", 0.1},                   // st_graph.h: kStPathStep
      {"planner.time_speed_min", "m/s", 1.0},       // sampling_grid.h: TimeMapping::kMinSpeed
      {"planner.hold_length", "m", 1.0},            // planner.cc: the 1 m lateral hold
      {"tracking.substeps", "1", 10},               // simulator.cc: 10 sub-steps
      {"eval.time_margin_min", "1", 0.1},            // reproduce: the timing verdicts' margin floor
      {"eval.density_sl_ds", "m", 2.0},             // reproduce: the density experiment's grid
      {"eval.density_sl_dl", "m", 0.25},
      {"eval.density_st_dt", "s", 0.25},
      {"eval.density_st_ds", "m", 0.0625},
  };
  for (const auto& m : moved) {
    const ParamSpec* spec = find_param(m.name);
    ASSERT_NE(spec, nullptr) << m.name;
    EXPECT_EQ(spec->unit, m.unit) << m.name;
    EXPECT_DOUBLE_EQ(spec->default_value, m.value) << m.name;
    EXPECT_FALSE(spec->doc.empty()) << m.name;
    EXPECT_LT(spec->min_value, spec->max_value) << m.name;
  }
  EXPECT_EQ(default_params().tracking.substeps, 10);
}

TEST(Registry, RejectsOutOfRangeOverrides) {
  Params p = default_params();
  const Status st = set_param(p, "apf.d0", 70.0);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "apf.d0: must be in [30, 60] m (got 70)");
  EXPECT_DOUBLE_EQ(p.apf.d0, default_params().apf.d0);  // unchanged
  EXPECT_FALSE(set_param(p, "apf.d0", 29.999).ok());
  EXPECT_TRUE(set_param(p, "apf.d0", 30.0).ok());
  EXPECT_TRUE(set_param(p, "apf.d0", 60.0).ok());
  EXPECT_DOUBLE_EQ(p.apf.d0, 60.0);
}

TEST(Registry, RejectsUnknownNamesNonNumbersAndNonIntegers) {
  Params p = default_params();
  EXPECT_FALSE(set_param(p, "apf.nope", 1.0).ok());
  EXPECT_FALSE(set_param_text(p, "apf.d0", "forty").ok());
  EXPECT_FALSE(set_param_text(p, "apf.d0", "40m").ok());
  EXPECT_FALSE(set_param_text(p, "apf.d0", "").ok());
  EXPECT_FALSE(set_param_text(p, "apf.d0", "nan").ok());
  EXPECT_FALSE(set_param_text(p, "rrt.max_iterations", "10.5").ok());
  EXPECT_FALSE(set_param_text(p, "simulation.tracking", "teleport").ok());
  EXPECT_TRUE(set_param_text(p, "simulation.tracking", "kinematic_bicycle").ok());
  EXPECT_EQ(p.simulation.tracking, Tracking::kKinematicBicycle);
  EXPECT_FALSE(apply_override(p, "apf.d0").ok());
  EXPECT_FALSE(apply_override(p, "=3").ok());
  EXPECT_TRUE(apply_override(p, "apf.d0=45.5").ok());
  EXPECT_DOUBLE_EQ(p.apf.d0, 45.5);
}

TEST(Registry, JsonHoldsEveryParameterAndDiffOnlyTheChanged) {
  Params p = default_params();
  const auto all = params_to_json(p);
  std::size_t count = 0;
  for (const auto& [group, fields] : all.items()) count += fields.size();
  EXPECT_EQ(count, param_registry().size());
  EXPECT_TRUE(params_diff_json(p, default_params()).empty());
  ASSERT_TRUE(set_param(p, "safety.gap_min", 0.9).ok());
  const auto diff = params_diff_json(p, default_params());
  EXPECT_EQ(diff.dump(), R"({"safety":{"gap_min":0.9}})");
  EXPECT_FALSE(params_equal(p, default_params()));
}

}  // namespace
}  // namespace apfplan
