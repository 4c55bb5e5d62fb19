#pragma once

// Suite files (`apfplan.suite/1`): a set of generated scenarios named by a generator profile,
// a seed, a count and a duration, so that a suite of hundreds of scenarios is one small file
// that anyone regenerates byte for byte.
//
//   {
//     "schema": "apfplan.suite/1",
//     "name": "test",                 1-64 of [A-Za-z0-9_-]
//     "description": "...",           optional
//     "generator": "passing",         the profile: passing (core/suite/passing_scenario.h)
//     "seed": 20260002,               0 to 2147483647
//     "count": 300,                   1 to 100000 scenarios
//     "duration": 14.0,               simulated seconds per run, 5 to 120
//     "role": "test"                  optional: train (default) | test; `apfplan tune`
//                                     refuses a test suite
//   }
//
// Strict like every input: unknown or duplicate keys, wrong types and out-of-range values are
// one line "SUITE_FILE: JSON_POINTER: what was wrong (got ...)". Scenario i of a suite is
// generate_passing_scenario(seed, i, duration): its document, name ("passing_<seed>_<i>") and
// sha256 are the same on every machine; its source_path is "SUITE_FILE#i".

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/scenario/scenario.h"
#include "core/stress/random_scenario.h"

namespace apfplan::sweep {

inline constexpr std::string_view kSuiteSchema = "apfplan.suite/1";

enum class SuiteRole { kTrain, kTest };
std::string_view to_string(SuiteRole role);

struct SuiteSpec {
  std::string name, description;
  std::string generator = "passing";
  int seed = 0;
  int count = 0;
  double duration_s = 0.0;
  SuiteRole role = SuiteRole::kTrain;
  std::string source_path;  ///< as given
  std::string sha256;       ///< of the file's bytes
  std::string text;         ///< the file's bytes
};

Result<SuiteSpec> load_suite(const std::filesystem::path& path);
/// As load_suite from text; `source` names it in errors.
Result<SuiteSpec> parse_suite(std::string_view text, std::string_view source);

/// Scenarios [first, first + count) of the suite (count clipped to the suite's), generated on
/// `jobs` threads (the result does not depend on it), in index order, with source_path
/// "SUITE_FILE#i". An error names the scenario the generator could not make (a generator bug).
Result<std::vector<stress::GeneratedScenario>> generate_suite(const SuiteSpec& suite, int jobs,
                                                              int first = 0, int count = -1);

/// The Scenarios of generate_suite.
Result<std::vector<Scenario>> suite_scenarios(const SuiteSpec& suite, int jobs);

}  // namespace apfplan::sweep
