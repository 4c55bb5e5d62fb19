#include "core/sweep/suite_spec.h"

#include <algorithm>
#include <mutex>

#include "core/eval/batch.h"
#include "core/scenario/json_reader.h"
#include "core/stress/passing_scenario.h"
#include "core/sweep/spec_json.h"

namespace apfplan::sweep {

namespace {

namespace sj = scenario_json;
using sj::JsonReader;

constexpr int kMaxSeed = 2147483647;
constexpr int kMaxCount = 100000;
constexpr double kMinDuration = 5.0, kMaxDuration = 120.0;  // [s]

SuiteSpec read_suite(const JsonReader& root) {
  spec_json::check_schema(root, kSuiteSchema);
  root.check_keys({"schema", "name", "description", "generator", "seed", "count", "duration",
                   "role"});
  SuiteSpec spec;
  spec.name = spec_json::read_name(root);
  spec.description = root.optional_string("description", "");
  root.required_choice("generator", {"passing"});
  spec.generator = "passing";
  spec.seed = root.required_integer("seed", 0, kMaxSeed);
  spec.count = root.required_integer("count", 1, kMaxCount);
  spec.duration_s =
      root.required_number("duration", sj::Bound::closed(kMinDuration, kMaxDuration, "s"));
  if (root.has("role")) {
    spec.role = root.required_choice("role", {"train", "test"}) == 0 ? SuiteRole::kTrain
                                                                      : SuiteRole::kTest;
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

Result<std::vector<stress::GeneratedScenario>> generate_suite(const SuiteSpec& suite, int jobs,
                                                              int first, int count) {
  const int begin = std::clamp(first, 0, suite.count);
  const int end = count < 0 ? suite.count : std::min(suite.count, begin + count);
  std::vector<Result<stress::GeneratedScenario>> drawn(
      static_cast<std::size_t>(end - begin), Result<stress::GeneratedScenario>(Error{""}));
  parallel_for(drawn.size(), jobs, [&](std::size_t i) {
    drawn[i] = stress::generate_passing_scenario(static_cast<std::uint64_t>(suite.seed),
                                                 begin + static_cast<int>(i), suite.duration_s);
  });
  std::vector<stress::GeneratedScenario> out;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    if (!drawn[i]) return Error{suite.source_path + ": " + drawn[i].error().message};
    out.push_back(std::move(drawn[i]).value());
    out.back().scenario.source_path =
        suite.source_path + "#" + std::to_string(begin + static_cast<int>(i));
  }
  return out;
}

Result<std::vector<Scenario>> suite_scenarios(const SuiteSpec& suite, int jobs) {
  auto generated = generate_suite(suite, jobs);
  if (!generated) return generated.error();
  std::vector<Scenario> out;
  out.reserve(generated->size());
  for (auto& g : *generated) out.push_back(std::move(g.scenario));
  return out;
}

}  // namespace apfplan::sweep
