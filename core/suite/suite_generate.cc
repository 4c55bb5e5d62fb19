// Generating a suite's scenarios (suite_spec.h), apart from the parser.
#include <algorithm>

#include "core/experiment/batch.h"
#include "core/suite/passing_scenario.h"
#include "core/suite/suite_spec.h"

namespace apfplan::sweep {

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
