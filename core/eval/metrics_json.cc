// summary.json of a run: RunMetrics written and read back (metrics.h).
#include <nlohmann/json.hpp>

#include "core/common/json_number.h"
#include "core/common/nan.h"
#include "core/eval/metrics.h"

namespace apfplan {
namespace {

double share(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : kNaN; }

// A number of a metrics struct under its summary.json key: written as null where it is not
// finite, read back as NaN where it is null or missing.
template <class T>
struct NumberKey {
  double T::*field;
  const char* key;
};

template <class T, std::size_t N>
void put_numbers(nlohmann::json& j, const T& from, const NumberKey<T> (&keys)[N]) {
  for (const auto& [field, key] : keys) j[key] = json_number(from.*field);
}

template <class T, std::size_t N>
void get_numbers(const nlohmann::json& j, T& to, const NumberKey<T> (&keys)[N]) {
  for (const auto& [field, key] : keys) to.*field = json_number_or_nan(j, key);
}

constexpr NumberKey<ComfortMetrics> kComfortKeys[] = {
    {&ComfortMetrics::lon_acc, "lon_acc"},   {&ComfortMetrics::lat_acc, "lat_acc"},
    {&ComfortMetrics::yaw_rate, "yaw_rate"}, {&ComfortMetrics::yaw_acc, "yaw_acc"},
    {&ComfortMetrics::lon_jerk, "lon_jerk"}, {&ComfortMetrics::jerk, "jerk"},
    {&ComfortMetrics::all, "all"},
};

nlohmann::json comfort_json(const ComfortMetrics& cm) {
  nlohmann::json j = nlohmann::json::object();
  put_numbers(j, cm, kComfortKeys);
  return j;
}

ComfortMetrics comfort_from_json(const nlohmann::json& cm) {
  ComfortMetrics c;
  get_numbers(cm, c, kComfortKeys);
  return c;
}

// The clearance numbers of an obstacle's row of summary.json; its counts, names and pass are
// listed where the row is written and read.
constexpr NumberKey<ClearanceMetrics> kClearanceKeys[] = {
    {&ClearanceMetrics::passing_start, "passing_start_s"},
    {&ClearanceMetrics::passing_end, "passing_end_s"},
    {&ClearanceMetrics::gap_min, "gap_min_m"},
    {&ClearanceMetrics::gap_max, "gap_max_m"},
    {&ClearanceMetrics::gap_mean, "gap_mean_m"},
    {&ClearanceMetrics::in_band_share, "in_band_share"},
    {&ClearanceMetrics::max_lateral_offset, "max_lateral_offset_m"},
    {&ClearanceMetrics::min_distance, "min_distance_m"},
    {&ClearanceMetrics::ego_speed_min_near, "ego_speed_min_near_mps"},
};

// summary.json's blocks back, as metrics_to_json writes them: an obstacle's row, band_eq4,
// smoothness, timing.
ClearanceMetrics obstacle_from_json(const nlohmann::json& o) {
  ClearanceMetrics c;
  c.id = o.value("id", "");
  c.present_steps = o.value("present_steps", 0);
  c.passing_steps = o.value("passing_steps", 0);
  c.collision_steps = o.value("collision_steps", 0);
  c.overtaken = o.value("overtaken", false);
  get_numbers(o, c, kClearanceKeys);
  const std::string group = o.value("group", "other");
  for (const ObstacleGroup g : kAllObstacleGroups) {
    if (to_string(g) == group) c.group = g;
  }
  PassMetrics& p = c.pass;
  const std::string kind = o.value("pass", "not_passed");
  for (const PassKind k : {PassKind::kNotPassed, PassKind::kCrossing, PassKind::kPass}) {
    if (to_string(k) == kind) p.kind = k;
  }
  const std::string filter = o.value("band_filter", "not_a_pass");
  for (const PassFilter f :
       {PassFilter::kNotAPass, PassFilter::kCounted, PassFilter::kNotInWay, PassFilter::kNoRoom}) {
    if (to_string(f) == filter) p.filter = f;
  }
  p.steps = o.value("band_eq4_steps", 0);
  p.in_band = o.value("band_eq4_in_steps", 0);
  p.below = o.value("band_eq4_below_steps", 0);
  p.above = o.value("band_eq4_above_steps", 0);
  p.below_5cm = o.value("band_eq4_below_5cm_steps", 0);
  p.margin_min_m = json_number_or_nan(o, "margin_eq4_min_m");
  p.margin_max_m = json_number_or_nan(o, "margin_eq4_max_m");
  p.side = o.value("pass_side", 0);
  p.centre_gap_m = json_number_or_nan(o, "centre_gap_m");
  p.room_min_m = json_number_or_nan(o, "room_min_m");
  p.room_excess_min_m = json_number_or_nan(o, "room_excess_min_m");
  p.lane_centre_gap_m = json_number_or_nan(o, "lane_centre_gap_m");
  return c;
}

BandEq4Summary band_eq4_from_json(const nlohmann::json& band) {
  BandEq4Summary b;
  b.counted_passes = band.value("counted_passes", 0);
  b.steps = band.value("steps", 0);
  b.in_band = band.value("in_steps", 0);
  b.below = band.value("below_steps", 0);
  b.above = band.value("above_steps", 0);
  b.below_5cm = band.value("below_5cm_steps", 0);
  return b;
}

SmoothnessMetrics smoothness_from_json(const nlohmann::json& sm) {
  SmoothnessMetrics s;
  s.yaw_rate_rms = json_number_or_nan(sm, "yaw_rate_rms_radps");
  s.yaw_rate_max = json_number_or_nan(sm, "yaw_rate_max_radps");
  s.yaw_rate_sign_changes = sm.value("yaw_rate_sign_changes", 0);
  s.lat_acc_peak = json_number_or_nan(sm, "lat_acc_peak_mps2");
  s.lat_jerk_rms = json_number_or_nan(sm, "lat_jerk_rms_mps3");
  s.curvature_max = json_number_or_nan(sm, "curvature_max_per_m");
  s.heading_range = json_number_or_nan(sm, "heading_range_rad");
  return s;
}

TimingMetrics timing_from_json(const nlohmann::json& tm) {
  TimingMetrics t;
  t.plan_median = json_number_or_nan(tm, "plan_ms_median");
  t.plan_p95 = json_number_or_nan(tm, "plan_ms_p95");
  t.plan_p99 = json_number_or_nan(tm, "plan_ms_p99");
  t.plan_max = json_number_or_nan(tm, "plan_ms_max");
  t.plan_mean = json_number_or_nan(tm, "plan_ms_mean");
  for (const char* key : {"stage_median", "stage_mean"}) {
    auto& target = std::string(key) == "stage_median" ? t.stage_median : t.stage_mean;
    // Bound to a name: a range-for over value(...).items() would iterate a destroyed
    // temporary (only the outermost temporary of the range expression lives on).
    const nlohmann::json stages = tm.value(key, nlohmann::json::object());
    for (const auto& [k, v] : stages.items()) {
      target[k.substr(0, k.size() - 3)] = v.get<double>();
    }
  }
  t.samples_total_mean = json_number_or_nan(tm, "samples_total_mean");
  t.samples_kept_mean = json_number_or_nan(tm, "samples_kept_mean");
  t.st_samples_total_mean = json_number_or_nan(tm, "st_samples_total_mean");
  t.st_samples_kept_mean = json_number_or_nan(tm, "st_samples_kept_mean");
  return t;
}

// An obstacle's row of summary.json.
nlohmann::json obstacle_json(const ClearanceMetrics& c) {
  const PassMetrics& p = c.pass;
  nlohmann::json row = {{"id", c.id},
                        {"present_steps", c.present_steps},
                        {"passing_steps", c.passing_steps},
                        {"collision_steps", c.collision_steps},
                        {"overtaken", c.overtaken},
                        {"group", to_string(c.group)},
                        {"pass", to_string(p.kind)},
                        {"band_filter", to_string(p.filter)},
                        {"band_counted", p.counted()},
                        {"band_eq4_steps", p.steps},
                        {"band_eq4_in_steps", p.in_band},
                        {"band_eq4_below_steps", p.below},
                        {"band_eq4_above_steps", p.above},
                        {"band_eq4_below_5cm_steps", p.below_5cm},
                        {"band_eq4_in_share", json_number(share(p.in_band, p.steps))},
                        {"band_eq4_below_share", json_number(share(p.below, p.steps))},
                        {"band_eq4_above_share", json_number(share(p.above, p.steps))},
                        {"margin_eq4_min_m", json_number(p.margin_min_m)},
                        {"margin_eq4_max_m", json_number(p.margin_max_m)},
                        {"pass_side", p.side},
                        {"centre_gap_m", json_number(p.centre_gap_m)},
                        {"room_min_m", json_number(p.room_min_m)},
                        {"room_excess_min_m", json_number(p.room_excess_min_m)},
                        {"lane_centre_gap_m", json_number(p.lane_centre_gap_m)}};
  put_numbers(row, c, kClearanceKeys);
  return row;
}

// band_eq4 of summary.json.
nlohmann::json band_eq4_json(const BandEq4Summary& b) {
  return {{"counted_passes", b.counted_passes},
          {"steps", b.steps},
          {"in_steps", b.in_band},
          {"below_steps", b.below},
          {"above_steps", b.above},
          {"below_5cm_steps", b.below_5cm},
          {"in_share", json_number(b.in_share())},
          {"below_share", json_number(b.below_share())},
          {"above_share", json_number(b.above_share())}};
}

}  // namespace

nlohmann::json metrics_to_json(const RunMetrics& m) {
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& c : m.obstacles) obstacles.push_back(obstacle_json(c));
  const nlohmann::json band_eq4 = band_eq4_json(m.band_eq4);
  const auto& sm = m.smoothness;
  const auto& cm = m.comfort;
  const auto& tm = m.timing;
  nlohmann::json stage_median, stage_mean;
  for (const auto& [k, v] : tm.stage_median) stage_median[k + "_ms"] = v;
  for (const auto& [k, v] : tm.stage_mean) stage_mean[k + "_ms"] = v;
  nlohmann::json out = {
      {"scenario", m.scenario},
      {"guide", m.guide},
      {"sampling", m.sampling},
      {"steps", m.steps},
      {"obstacles", obstacles},
      {"band_eq4", band_eq4},
      {"smoothness",
       {{"yaw_rate_rms_radps", sm.yaw_rate_rms},
        {"yaw_rate_max_radps", sm.yaw_rate_max},
        {"yaw_rate_sign_changes", sm.yaw_rate_sign_changes},
        {"lat_acc_peak_mps2", sm.lat_acc_peak},
        {"lat_jerk_rms_mps3", sm.lat_jerk_rms},
        {"curvature_max_per_m", sm.curvature_max},
        {"heading_range_rad", sm.heading_range}}},
      {"comfort_share", comfort_json(cm)},
      {"comfort_share_without_emergency", comfort_json(m.comfort_without_emergency)},
      {"comfort_steps_without_emergency", m.comfort_steps_without_emergency},
      {"progress",
       {{"s_end_m", m.s_end},
        {"progress_m", m.progress},
        {"l_end_m", m.l_end},
        {"speed_min_mps", m.speed_min},
        {"target_speed_mps", m.target_speed}}},
      {"timing",
       {{"plan_ms_median", tm.plan_median},
        {"plan_ms_p95", tm.plan_p95},
        {"plan_ms_p99", tm.plan_p99},
        {"plan_ms_max", tm.plan_max},
        {"plan_ms_mean", tm.plan_mean},
        {"stage_median", stage_median},
        {"stage_mean", stage_mean},
        {"samples_total_mean", tm.samples_total_mean},
        {"samples_kept_mean", tm.samples_kept_mean},
        {"st_samples_total_mean", tm.st_samples_total_mean},
        {"st_samples_kept_mean", tm.st_samples_kept_mean}}},
      {"status",
       {{"ok", m.status_ok},
        {"fallback", m.status_fallback},
        {"stop", m.status_stop},
        {"emergency", m.status_emergency}}},
      {"reason_cycles", m.reason_cycles},
      {"collision_steps", m.collision_steps},
      {"safety", safety_to_json(m.safety)},
      {"feasibility", feasibility_to_json(m.feasibility)},
  };
  if (m.goal_reached >= 0) {
    out["goal"] = {{"reached", m.goal_reached == 1},
                   {"reached_time_s",
                    m.goal_reached == 1 ? nlohmann::json(m.goal_reached_time) : nlohmann::json()}};
    const SolutionMetrics& sol = m.solution;
    out["solution"] = {{"steps", sol.steps},
                       {"t_end_s", json_number(sol.t_end)},
                       {"collision_steps", sol.collision_steps},
                       {"drivable_area_share", json_number(sol.drivable_area_share)},
                       {"feasibility", feasibility_to_json(sol.feasibility)}};
  }
  return out;
}

RunMetrics metrics_from_json(const nlohmann::json& j) {
  RunMetrics m;
  m.scenario = j.value("scenario", "");
  m.guide = j.value("guide", j.value("variant", ""));  // "variant": its older name
  m.sampling = j.value("sampling", "");
  m.steps = j.value("steps", 0);
  for (const auto& o : j.value("obstacles", nlohmann::json::array())) {
    m.obstacles.push_back(obstacle_from_json(o));
  }
  m.band_eq4 = band_eq4_from_json(j.value("band_eq4", nlohmann::json::object()));
  m.smoothness = smoothness_from_json(j.value("smoothness", nlohmann::json::object()));
  m.comfort = comfort_from_json(j.value("comfort_share", nlohmann::json::object()));
  m.comfort_without_emergency =
      comfort_from_json(j.value("comfort_share_without_emergency", nlohmann::json::object()));
  m.comfort_steps_without_emergency = j.value("comfort_steps_without_emergency", 0);
  const auto pr = j.value("progress", nlohmann::json::object());
  m.s_end = json_number_or_nan(pr, "s_end_m");
  m.progress = json_number_or_nan(pr, "progress_m");
  m.l_end = json_number_or_nan(pr, "l_end_m");
  m.speed_min = json_number_or_nan(pr, "speed_min_mps");
  m.target_speed = json_number_or_nan(pr, "target_speed_mps");
  m.timing = timing_from_json(j.value("timing", nlohmann::json::object()));
  const auto st = j.value("status", nlohmann::json::object());
  m.status_ok = st.value("ok", 0);
  m.status_fallback = st.value("fallback", 0);
  m.status_stop = st.value("stop", 0);
  m.status_emergency = st.value("emergency", 0);
  if (const auto it = j.find("reason_cycles"); it != j.end() && it->is_object()) {
    for (const auto& [k, v] : it->items()) {
      if (v.is_number_integer()) m.reason_cycles[k] = v.get<int>();
    }
  }
  m.collision_steps = j.value("collision_steps", 0);
  m.safety = safety_from_json(j.value("safety", nlohmann::json::object()));
  m.feasibility = feasibility_from_json(j.value("feasibility", nlohmann::json::object()));
  if (const auto goal = j.find("goal"); goal != j.end() && goal->is_object()) {
    m.goal_reached = goal->value("reached", false) ? 1 : 0;
    m.goal_reached_time = json_number_or_nan(*goal, "reached_time_s");
  }
  // Without a "solution" block (no goal, or a summary.json from before it) the solution is the
  // whole run.
  m.solution = {m.steps, kNaN, m.collision_steps, m.safety.drivable_area_share, m.feasibility};
  if (const auto sol = j.find("solution"); sol != j.end() && sol->is_object()) {
    m.solution.steps = sol->value("steps", m.steps);
    m.solution.t_end = json_number_or_nan(*sol, "t_end_s");
    m.solution.collision_steps = sol->value("collision_steps", 0);
    m.solution.drivable_area_share = json_number_or_nan(*sol, "drivable_area_share");
    m.solution.feasibility =
        feasibility_from_json(sol->value("feasibility", nlohmann::json::object()));
  }
  return m;
}

}  // namespace apfplan
