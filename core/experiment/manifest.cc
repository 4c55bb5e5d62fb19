#include "core/experiment/manifest.h"

#include <chrono>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/common/build_info.h"
#include "core/params/registry.h"

namespace apfplan {

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

nlohmann::json manifest_header(const std::vector<std::string>& command_line,
                               const std::string& start_time_utc, int jobs) {
  const BuildInfo& info = build_info();
  return {{"tool", "apfplan"},
          {"version", info.version},
          {"git_revision", info.git_revision},
          {"git_tree", info.git_tree},
          {"build_type", info.build_type},
          {"compiler", info.compiler},
          {"cpu", cpu_model()},
          {"command_line", command_line},
          {"start_time_utc", start_time_utc},
          {"jobs", jobs}};
}

nlohmann::json run_walls(const std::vector<RunOutcome>& outcomes) {
  nlohmann::json runs = nlohmann::json::array();
  for (const RunOutcome& o : outcomes) {
    runs.push_back({{"scenario", o.job.scenario->name},
                    {"guide", to_string(o.job.guide)},
                    {"sampling", to_string(o.job.sampling)},
                    {"wall_s", o.wall_s}});
  }
  return runs;
}

nlohmann::json make_manifest(const std::vector<const Scenario*>& scenarios,
                             const std::vector<RunOutcome>& outcomes,
                             const std::vector<std::string>& command_line,
                             const std::string& start_time_utc, int jobs) {
  nlohmann::json sc = nlohmann::json::array();
  for (const Scenario* s : scenarios) {
    sc.push_back({{"name", s->name},
                  {"path", s->source_path},
                  {"sha256", s->sha256},
                  {"seed", s->params.simulation.seed},
                  {"params", params_to_json(s->params)},
                  {"params_changed_from_defaults", params_diff_json(s->params, default_params())}});
  }
  nlohmann::json m = manifest_header(command_line, start_time_utc, jobs);
  m["scenarios"] = sc;
  m["runs"] = run_walls(outcomes);
  return m;
}

}  // namespace apfplan
