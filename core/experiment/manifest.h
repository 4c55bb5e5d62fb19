#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/experiment/batch.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// manifest.json of an output folder: what ran, with what, where and when, so that anyone can
/// repeat it: tool version, git revision and whether the tree was clean at build time, build type,
/// compiler, CPU model, command line, start time (UTC), each scenario's path, sha256 and full
/// resolved parameters (and so its seeds), the guides and sampling modes, the job count, and each
/// run's wall time.
nlohmann::json make_manifest(const std::vector<const Scenario*>& scenarios,
                             const std::vector<RunOutcome>& outcomes,
                             const std::vector<std::string>& command_line,
                             const std::string& start_time_utc, int jobs);

/// The head every manifest shares: tool, version, git revision and tree state, build type,
/// compiler, CPU model, command line, start time (UTC) and job count.
nlohmann::json manifest_header(const std::vector<std::string>& command_line,
                               const std::string& start_time_utc, int jobs);
/// Each run's scenario, guide, sampling and wall time [s].
nlohmann::json run_walls(const std::vector<RunOutcome>& outcomes);

/// "2026-12-14T17:13:06Z".
std::string utc_now_iso8601();

/// The CPU model from /proc/cpuinfo ("unknown" when absent).
std::string cpu_model();

}  // namespace apfplan
