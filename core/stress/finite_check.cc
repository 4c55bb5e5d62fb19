#include "core/stress/finite_check.h"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <set>
#include <string_view>
#include <utility>

namespace apfplan::stress {

namespace {

using Field = std::pair<std::string_view, double>;

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::optional<std::string> first_bad(std::string_view file, double t, std::string_view id,
                                     std::initializer_list<Field> fields) {
  for (const auto& [name, value] : fields) {
    if (std::isfinite(value)) continue;
    std::string where = std::string(file) + " t = " + number_text(t) + " s";
    if (!id.empty()) where += " id " + std::string(id);
    return where + ": " + std::string(name) + " = " + number_text(value);
  }
  return std::nullopt;
}

// The passing-window metrics of an obstacle: undefined (null) when it was never passed.
const std::set<std::string, std::less<>> kPassingFields = {
    "passing_start_s", "passing_end_s", "gap_min_m",           "gap_max_m",
    "gap_mean_m",      "in_band_share", "max_lateral_offset_m"};

std::optional<std::string> walk(const nlohmann::json& value, const std::string& pointer) {
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (!std::isfinite(v)) return "summary.json " + pointer + " = " + number_text(v);
    return std::nullopt;
  }
  if (value.is_null()) return "summary.json " + pointer + " = null (an undefined metric)";
  if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      if (auto bad = walk(item, pointer + "/" + key)) return bad;
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (auto bad = walk(value[i], pointer + "/" + std::to_string(i))) return bad;
    }
  }
  return std::nullopt;
}

// The Eq. 4 band fields of an obstacle (core/eval/passes.h): undefined (null) unless it is a
// pass; the lane-centre gap is null whenever no lane centre on the passing side clears it.
const std::set<std::string, std::less<>> kBandFields = {
    "band_eq4_in_share", "band_eq4_below_share", "band_eq4_above_share", "margin_eq4_min_m",
    "margin_eq4_max_m",  "centre_gap_m",         "room_min_m",           "room_excess_min_m"};

bool null_allowed(std::string_view key, const nlohmann::json& obstacle, int steps) {
  if (kPassingFields.count(key) > 0) return obstacle.value("passing_steps", -1) == 0;
  if (kBandFields.count(key) > 0) return obstacle.value("band_eq4_steps", -1) == 0;
  if (key == "lane_centre_gap_m") return true;
  if (key == "ego_speed_min_near_mps") return true;
  if (key == "min_distance_m") return steps == 0 || obstacle.value("present_steps", -1) == 0;
  return false;
}

// The safety metrics' undefined values: the least time to collision and when, both null and
// with no obstacle named, when no projection ever touched; the shares of a run without steps.
bool safety_null_allowed(std::string_view key, const nlohmann::json& safety, int steps) {
  if (key == "ttc_min_s" || key == "ttc_min_at_s") {
    return safety.value("ttc_min_s", nlohmann::json(0.0)).is_null() &&
           safety.value("ttc_min_at_s", nlohmann::json(0.0)).is_null() &&
           safety.value("ttc_min_obstacle", std::string("?")).empty();
  }
  if (key == "drivable_area_share" || key == "speed_limit_share") return steps == 0;
  return false;
}

}  // namespace

std::optional<std::string> find_non_finite(const SimulationResult& result) {
  for (const EgoRecord& e : result.ego) {
    const StageTimings& ms = e.ms;
    if (auto bad = first_bad("ego.csv", e.t, "",
                             {{"t", e.t},
                              {"x", e.x},
                              {"y", e.y},
                              {"heading", e.heading},
                              {"speed", e.speed},
                              {"accel", e.accel},
                              {"curvature", e.curvature},
                              {"s", e.s},
                              {"l", e.l},
                              {"steer", e.steer},
                              {"plan_ms", ms.total},
                              {"predict_ms", ms.predict},
                              {"sampling_ms", ms.sampling},
                              {"dp_path_ms", ms.dp_path},
                              {"corridor_ms", ms.corridor},
                              {"guide_ms", ms.guide},
                              {"qp_path_ms", ms.qp_path},
                              {"st_graph_ms", ms.st_graph},
                              {"dp_speed_ms", ms.dp_speed},
                              {"qp_speed_ms", ms.qp_speed}})) {
      return bad;
    }
  }
  for (const ObstacleRecord& o : result.obstacles) {
    if (!o.present) continue;
    if (auto bad = first_bad("obstacles.csv", o.t, o.id,
                             {{"t", o.t},
                              {"x", o.x},
                              {"y", o.y},
                              {"heading", o.heading},
                              {"speed", o.speed},
                              {"length", o.length},
                              {"width", o.width},
                              {"s", o.s},
                              {"l", o.l},
                              {"lateral_gap", o.overlap ? o.lateral_gap : 0.0},
                              {"distance", o.distance}})) {
      return bad;
    }
  }
  return std::nullopt;
}

namespace {

// A feasibility object (summary.json's, or its solution's) at `prefix`: the first violation's
// numbers are null when no step breaks a limit (its name "").
std::optional<std::string> feasibility_non_finite(const nlohmann::json& item,
                                                  const std::string& prefix) {
  const bool none = item.value("first_violation_what", std::string("?")).empty();
  for (const auto& [field, value] : item.items()) {
    if (value.is_null() && none && field.starts_with("first_violation_")) continue;
    if (auto bad = walk(value, prefix + field)) return bad;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> find_non_finite(const nlohmann::json& summary) {
  const int steps = summary.value("steps", 0);
  for (const auto& [key, item] : summary.items()) {
    if (key == "band_eq4" && item.is_object()) {
      // The pooled shares are undefined (null) for a run without a counted pass.
      const bool none = item.value("steps", -1) == 0;
      for (const auto& [field, value] : item.items()) {
        if (value.is_null() && none && field.ends_with("_share")) continue;
        if (auto bad = walk(value, "/band_eq4/" + field)) return bad;
      }
      continue;
    }
    if (key == "goal" && item.is_object()) {
      // A goal not reached has no time.
      const bool reached = item.value("reached", true);
      for (const auto& [field, value] : item.items()) {
        if (value.is_null() && !reached && field == "reached_time_s") continue;
        if (auto bad = walk(value, "/goal/" + field)) return bad;
      }
      continue;
    }
    if (key == "feasibility" && item.is_object()) {
      if (auto bad = feasibility_non_finite(item, "/feasibility/")) return bad;
      continue;
    }
    if (key == "solution" && item.is_object()) {
      // The states a solution holds (reading 59): its feasibility as the run's.
      for (const auto& [field, value] : item.items()) {
        auto bad = field == "feasibility" && value.is_object()
                       ? feasibility_non_finite(value, "/solution/feasibility/")
                       : walk(value, "/solution/" + field);
        if (bad) return bad;
      }
      continue;
    }
    if (key == "safety" && item.is_object()) {
      for (const auto& [field, value] : item.items()) {
        if (value.is_null() && safety_null_allowed(field, item, steps)) continue;
        if (auto bad = walk(value, "/safety/" + field)) return bad;
      }
      continue;
    }
    if (key != "obstacles" || !item.is_array()) {
      if (auto bad = walk(item, "/" + key)) return bad;
      continue;
    }
    for (std::size_t i = 0; i < item.size(); ++i) {
      const nlohmann::json& obstacle = item[i];
      const std::string at = "/obstacles/" + std::to_string(i);
      if (!obstacle.is_object()) {
        if (auto bad = walk(obstacle, at)) return bad;
        continue;
      }
      for (const auto& [field, value] : obstacle.items()) {
        if (value.is_null() && null_allowed(field, obstacle, steps)) continue;
        if (auto bad = walk(value, at + "/" + field)) return bad;
      }
    }
  }
  return std::nullopt;
}

}  // namespace apfplan::stress
