#include "core/suite/suite_spec.h"

// The parser only: generation is in suite_generate.cc, so that the fuzz build (the loaders
// without the planner) can take this file.
#include "core/experiment/spec_json.h"
#include "core/scenario/json_reader.h"

namespace apfplan::sweep {

namespace {

namespace sj = scenario_json;
using sj::JsonReader;

constexpr int kMaxSuiteSeed = 2147483647;
constexpr int kMaxCount = 100000;
constexpr double kMinDuration = 5.0, kMaxDuration = 120.0;  // [s]

SuiteSpec read_suite(const JsonReader& root) {
  spec_json::check_schema(root, kSuiteSchema);
  root.check_keys(
      {"schema", "name", "description", "generator", "seed", "count", "duration", "role"});
  SuiteSpec spec;
  spec.name = spec_json::read_name(root);
  spec.description = root.optional_string("description", "");
  root.required_choice("generator", {"passing"});
  spec.generator = "passing";
  spec.seed = root.required_integer("seed", 0, kMaxSuiteSeed);
  spec.count = root.required_integer("count", 1, kMaxCount);
  spec.duration_s =
      root.required_number("duration", sj::Bound::closed(kMinDuration, kMaxDuration, "s"));
  if (root.has("role")) {
    spec.role =
        root.required_choice("role", {"train", "test"}) == 0 ? SuiteRole::kTrain : SuiteRole::kTest;
  }
  return spec;
}

}  // namespace

std::string_view to_string(SuiteRole role) { return role == SuiteRole::kTest ? "test" : "train"; }

Result<SuiteSpec> parse_suite(std::string_view text, std::string_view source) {
  return spec_json::parse_spec<SuiteSpec>(text, source, "suite file",
                                          [](const JsonReader& root) { return read_suite(root); });
}

Result<SuiteSpec> load_suite(const std::filesystem::path& path) {
  return spec_json::load_spec<SuiteSpec>(
      path, [](std::string_view text, std::string_view source, const std::filesystem::path&) {
        return parse_suite(text, source);
      });
}

}  // namespace apfplan::sweep
