#include "core/sweep/run_record.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/experiment/batch.h"
#include "core/experiment/manifest.h"

namespace apfplan::sweep {

namespace {

void flatten(const nlohmann::json& value, const std::string& name, std::vector<MetricValue>& out) {
  switch (value.type()) {
    case nlohmann::json::value_t::object:
      for (const auto& item : value.items()) {
        flatten(item.value(), name.empty() ? item.key() : name + "." + item.key(), out);
      }
      break;
    case nlohmann::json::value_t::array:
      for (std::size_t i = 0; i < value.size(); ++i) {
        const auto& e = value[i];
        const std::string key = e.is_object() && e.contains("id") && e["id"].is_string()
                                    ? e["id"].get<std::string>()
                                    : std::to_string(i);
        flatten(e, name + "." + key, out);
      }
      break;
    case nlohmann::json::value_t::boolean:
      out.push_back({name, value.get<bool>() ? 1.0 : 0.0});
      break;
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      out.push_back({name, value.get<double>()});
      break;
    case nlohmann::json::value_t::null:
      out.push_back({name, std::numeric_limits<double>::quiet_NaN()});
      break;
    default:  // strings (names, ids) are not metrics
      break;
  }
}

}  // namespace

std::vector<MetricValue> flatten_metrics(const RunMetrics& metrics) {
  std::vector<MetricValue> out;
  nlohmann::json summary = metrics_to_json(metrics);
  // The collision events are a list of what happened, not metrics: every run of a scenario
  // keeps the same set of metric names (their counts are safety.collision_events, ...).
  if (summary.contains("safety")) summary["safety"].erase("collisions");
  flatten(summary, "", out);
  int passed = 0;
  double gap_min = kNaN, share_sum = 0.0;
  for (const ClearanceMetrics& c : metrics.obstacles) {
    if (c.passing_steps <= 0) continue;
    ++passed;
    if (std::isfinite(c.gap_min)) gap_min = std::isfinite(gap_min) ? std::min(gap_min, c.gap_min) : c.gap_min;
    share_sum += std::isfinite(c.in_band_share) ? c.in_band_share : 0.0;
  }
  out.push_back({"summary.obstacles_passed", static_cast<double>(passed)});
  out.push_back({"summary.gap_min_m", gap_min});
  out.push_back({"summary.in_band_share", passed > 0 ? share_sum / passed : kNaN});
  std::sort(out.begin(), out.end(),
            [](const MetricValue& a, const MetricValue& b) { return a.name < b.name; });
  return out;
}

bool is_timing_metric(std::string_view name) {
  return name.starts_with("timing.") && name.find("_ms") != std::string_view::npos;
}

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kCollision:
      return "collision";
    case RunStatus::kError:
      return "error";
  }
  return "error";
}

RunRecord execute_run(const SweepPlan& plan, const SweepRun& run) {
  RunRecord rec;
  rec.run_id = run.id;
  rec.run_index = run.index;
  const Scenario& base = plan.scenarios.at(run.scenario);
  rec.scenario = base.name;
  rec.scenario_sha256 = base.sha256;
  rec.guide = std::string(to_string(run.guide));
  rec.sampling = std::string(to_string(run.sampling));
  rec.seed = run.seed;
  rec.values = run.values;
  const auto start = std::chrono::steady_clock::now();
  try {
    auto scenario = run_scenario(plan, run);
    if (!scenario) {
      rec.status = RunStatus::kError;
      rec.error = scenario.error().message;
    } else {
      const RunOutcome outcome = run_one(RunJob{&*scenario, run.guide, run.sampling}, {});
      rec.metrics = flatten_metrics(outcome.metrics);
      rec.status = outcome.metrics.collision_steps > 0 ? RunStatus::kCollision : RunStatus::kOk;
    }
  } catch (const std::exception& e) {
    rec.status = RunStatus::kError;
    rec.error = std::string("exception: ") + e.what();
    rec.metrics.clear();
  } catch (...) {
    rec.status = RunStatus::kError;
    rec.error = "unknown exception";
    rec.metrics.clear();
  }
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rec.finished_utc = utc_now_iso8601();
  return rec;
}

}  // namespace apfplan::sweep
