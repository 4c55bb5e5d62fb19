#include "core/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>

#include "core/common/json_number.h"
#include "core/eval/goal.h"
#include "core/geometry/frenet.h"

namespace apfplan {

namespace {

// nuPlan's ego comfort limits (nuplan-devkit, ego_is_comfortable).
constexpr double kLonAccMin = -4.05, kLonAccMax = 2.40;  // [m/s^2]
constexpr double kLatAccMax = 4.89;                      // [m/s^2]
constexpr double kYawRateMax = 0.95;                     // [rad/s]
constexpr double kYawAccMax = 1.93;                      // [rad/s^2]
constexpr double kLonJerkMax = 4.13;                     // [m/s^3]
constexpr double kJerkMax = 8.37;                        // [m/s^3]
constexpr double kNearAhead = 30.0;  // [m] an obstacle this close ahead is one the ego reacts to

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double sum = 0.0;
  for (const double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Central differences (one-sided at the ends) of a uniformly sampled signal.
std::vector<double> derivative(const std::vector<double>& v, double dt) {
  const std::size_t n = v.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
    d[i] = (v[b] - v[a]) / (static_cast<double>(b - a) * dt);
  }
  return d;
}

double share(int part, int whole) {
  return whole > 0 ? static_cast<double>(part) / whole : kNaN;
}

// The comfort signals of every step (nuPlan's ego_is_comfortable measures).
struct ComfortSignals {
  std::vector<double> lon_acc, lat_acc, yaw_rate, yaw_acc, lon_jerk, lat_jerk;
};

// Shares of the steps with include[k] within nuPlan's limits; steps_counted gets their number.
ComfortMetrics comfort_shares(const ComfortSignals& sig, const std::vector<bool>& include,
                              int& steps_counted) {
  ComfortMetrics cm;
  int all = 0, counted = 0;
  for (std::size_t k = 0; k < sig.lon_acc.size(); ++k) {
    if (!include[k]) continue;
    ++counted;
    const bool lon = sig.lon_acc[k] >= kLonAccMin && sig.lon_acc[k] <= kLonAccMax;
    const bool lat = std::abs(sig.lat_acc[k]) <= kLatAccMax;
    const bool yr = std::abs(sig.yaw_rate[k]) <= kYawRateMax;
    const bool ya = std::abs(sig.yaw_acc[k]) <= kYawAccMax;
    const bool lj = std::abs(sig.lon_jerk[k]) <= kLonJerkMax;
    const bool j = std::hypot(sig.lon_jerk[k], sig.lat_jerk[k]) <= kJerkMax;
    cm.lon_acc += lon;
    cm.lat_acc += lat;
    cm.yaw_rate += yr;
    cm.yaw_acc += ya;
    cm.lon_jerk += lj;
    cm.jerk += j;
    all += lon && lat && yr && ya && lj && j;
  }
  steps_counted = counted;
  if (counted == 0) return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  const double nn = static_cast<double>(counted);
  cm.lon_acc /= nn;
  cm.lat_acc /= nn;
  cm.yaw_rate /= nn;
  cm.yaw_acc /= nn;
  cm.lon_jerk /= nn;
  cm.jerk /= nn;
  cm.all = all / nn;
  return cm;
}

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

}  // namespace

std::vector<bool> emergency_motion_steps(const std::vector<EgoRecord>& ego) {
  std::vector<bool> out(ego.size(), false);
  for (std::size_t k = 0; k < ego.size(); ++k) {
    for (std::size_t back = 0; back <= 2 && back <= k; ++back) {
      if (ego[k - back].status == PlanStatus::kEmergency) out[k] = true;
    }
  }
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, values.size() - 1);
  return values[i] + (pos - static_cast<double>(i)) * (values[j] - values[i]);
}

namespace {

// Clearance to each obstacle over its passing window, in scenario order.
std::vector<ClearanceMetrics> clearance_metrics(const Scenario& scenario, const Params& params,
                                                const SimulationResult& result) {
  const double band_lo = params.safety.gap_min, band_hi = params.safety.gap_max;
  std::vector<ClearanceMetrics> obstacles;
  std::map<std::string, std::size_t> index;
  for (const auto& spec : scenario.obstacles) {
    index[spec.id] = obstacles.size();
    ClearanceMetrics c;
    c.id = spec.id;
    obstacles.push_back(c);
  }
  std::vector<double> gaps_sum(obstacles.size(), 0.0);
  std::vector<int> in_band(obstacles.size(), 0);
  const std::size_t per_step = scenario.obstacles.size();
  for (std::size_t k = 0; k < result.obstacles.size(); ++k) {
    const ObstacleRecord& o = result.obstacles[k];
    if (!o.present) continue;
    const EgoRecord& e = result.ego[per_step ? k / per_step : 0];
    ClearanceMetrics& c = obstacles[index.at(o.id)];
    ++c.present_steps;
    c.min_distance = std::isnan(c.min_distance) ? o.distance : std::min(c.min_distance, o.distance);
    const double ahead = o.s - e.s;
    if (ahead >= 0.0 && ahead <= kNearAhead) {
      c.ego_speed_min_near =
          std::isnan(c.ego_speed_min_near) ? e.speed : std::min(c.ego_speed_min_near, e.speed);
    }
    if (o.distance <= 0.0) ++c.collision_steps;
    if (!o.overlap) continue;
    const std::size_t i = index.at(o.id);
    if (c.passing_steps == 0) {
      c.passing_start = o.t;
      c.gap_min = c.gap_max = o.lateral_gap;
      c.max_lateral_offset = std::abs(e.l);
    }
    ++c.passing_steps;
    c.passing_end = o.t;
    c.gap_min = std::min(c.gap_min, o.lateral_gap);
    c.gap_max = std::max(c.gap_max, o.lateral_gap);
    c.max_lateral_offset = std::max(c.max_lateral_offset, std::abs(e.l));
    gaps_sum[i] += o.lateral_gap;
    if (o.lateral_gap >= band_lo && o.lateral_gap <= band_hi) ++in_band[i];
  }
  if (per_step > 0 && !result.obstacles.empty()) {
    const EgoRecord& last = result.ego.back();
    for (std::size_t k = result.obstacles.size() - per_step; k < result.obstacles.size(); ++k) {
      const ObstacleRecord& o = result.obstacles[k];
      if (!o.present) continue;
      ClearanceMetrics& c = obstacles[index.at(o.id)];
      c.overtaken =
          c.passing_steps > 0 && last.s - 0.5 * scenario.ego.length > o.s + 0.5 * o.length;
    }
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    ClearanceMetrics& c = obstacles[i];
    if (c.passing_steps > 0) {
      c.gap_mean = gaps_sum[i] / c.passing_steps;
      c.in_band_share = static_cast<double>(in_band[i]) / c.passing_steps;
    }
  }
  return obstacles;
}

// Each obstacle's pass against the band of Eq. 4 (passes.h), and the counted ones pooled.
BandEq4Summary band_eq4_passes(const Scenario& scenario, const Params& params,
                               const SimulationResult& result,
                               std::vector<ClearanceMetrics>& obstacles) {
  BandEq4Summary b;
  std::vector<PassMetrics> passes = compute_passes(scenario, params, result);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    ClearanceMetrics& c = obstacles[i];
    c.group = obstacle_group(scenario.obstacles[i]);
    c.pass = std::move(passes[i]);
    if (!c.pass.counted()) continue;
    ++b.counted_passes;
    b.steps += c.pass.steps;
    b.in_band += c.pass.in_band;
    b.below += c.pass.below;
    b.above += c.pass.above;
    b.below_5cm += c.pass.below_5cm;
  }
  return b;
}

// The ego's motion at every step: the comfort signals (lon_acc is the recorded acceleration),
// the speed and the heading relative to the road.
struct MotionSignals {
  ComfortSignals comfort;
  std::vector<double> speed, rel_heading;
};

MotionSignals motion_signals(const Scenario& scenario, double dt,
                             const std::vector<EgoRecord>& ego) {
  const std::size_t n = ego.size();
  std::vector<double> yaw_rate(n, 0.0), speed(n), accel(n), rel_heading(n);
  for (std::size_t k = 0; k < n; ++k) {
    speed[k] = ego[k].speed;
    accel[k] = ego[k].accel;
    rel_heading[k] = normalize_angle(ego[k].heading - scenario.reference_line.at(ego[k].s).heading);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
    if (b > a) {
      yaw_rate[k] =
          normalize_angle(ego[b].heading - ego[a].heading) / (static_cast<double>(b - a) * dt);
    }
  }
  std::vector<double> lat_acc(n);
  for (std::size_t k = 0; k < n; ++k) lat_acc[k] = speed[k] * yaw_rate[k];
  const std::vector<double> lat_jerk = derivative(lat_acc, dt);
  const std::vector<double> lon_jerk = derivative(accel, dt);
  const std::vector<double> yaw_acc = derivative(yaw_rate, dt);
  return {{accel, lat_acc, yaw_rate, yaw_acc, lon_jerk, lat_jerk}, speed, rel_heading};
}

SmoothnessMetrics smoothness_metrics(const MotionSignals& motion, const std::vector<EgoRecord>& ego,
                                     double yaw_rate_deadband) {
  const std::vector<double>& yaw_rate = motion.comfort.yaw_rate;
  SmoothnessMetrics sm;
  sm.yaw_rate_rms = rms(yaw_rate);
  sm.yaw_rate_max = max_abs(yaw_rate);
  int last_sign = 0;
  for (const double r : yaw_rate) {
    if (std::abs(r) <= yaw_rate_deadband) continue;
    const int sign = r > 0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign) ++sm.yaw_rate_sign_changes;
    last_sign = sign;
  }
  sm.lat_acc_peak = max_abs(motion.comfort.lat_acc);
  sm.lat_jerk_rms = rms(motion.comfort.lat_jerk);
  for (const auto& e : ego) sm.curvature_max = std::max(sm.curvature_max, std::abs(e.curvature));
  const auto [hmin, hmax] =
      std::minmax_element(motion.rel_heading.begin(), motion.rel_heading.end());
  sm.heading_range = *hmax - *hmin;
  return sm;
}

// Cycles per plan status and per reason (every reason listed).
void count_cycles(const std::vector<EgoRecord>& ego, RunMetrics& m) {
  for (const PlanReason r : kAllPlanReasons) m.reason_cycles[std::string(to_string(r))] = 0;
  for (const auto& e : ego) {
    ++m.reason_cycles[std::string(to_string(e.reason))];
    m.status_ok += e.status == PlanStatus::kOk;
    m.status_fallback += e.status == PlanStatus::kFallback;
    m.status_stop += e.status == PlanStatus::kStop;
    m.status_emergency += e.status == PlanStatus::kEmergency;
  }
}

TimingMetrics timing_metrics(const std::vector<EgoRecord>& ego) {
  std::vector<double> plan, predict, sampling_ms, dp_path, corridor, guide, qp_path, st_graph, dp_speed,
      qp_speed, kept, total, st_kept, st_total;
  for (const auto& e : ego) {
    plan.push_back(e.ms.total);
    predict.push_back(e.ms.predict);
    sampling_ms.push_back(e.ms.sampling);
    dp_path.push_back(e.ms.dp_path);
    corridor.push_back(e.ms.corridor);
    guide.push_back(e.ms.guide);
    qp_path.push_back(e.ms.qp_path);
    st_graph.push_back(e.ms.st_graph);
    dp_speed.push_back(e.ms.dp_speed);
    qp_speed.push_back(e.ms.qp_speed);
    kept.push_back(e.samples_kept);
    total.push_back(e.samples_total);
    st_kept.push_back(e.st_samples_kept);
    st_total.push_back(e.st_samples_total);
  }
  TimingMetrics tm;
  tm.plan_median = quantile(plan, 0.5);
  tm.plan_p95 = quantile(plan, 0.95);
  tm.plan_p99 = quantile(plan, 0.99);
  tm.plan_max = quantile(plan, 1.0);
  tm.plan_mean = mean(plan);
  const std::pair<const char*, const std::vector<double>*> stages[] = {
      {"predict", &predict},      {"sampling", &sampling_ms}, {"dp_path", &dp_path},
      {"corridor", &corridor},
      {"guide", &guide},          {"qp_path", &qp_path},  {"st_graph", &st_graph},
      {"dp_speed", &dp_speed},    {"qp_speed", &qp_speed}};
  for (const auto& [name, values] : stages) {
    tm.stage_median[name] = quantile(*values, 0.5);
    tm.stage_mean[name] = mean(*values);
  }
  tm.samples_total_mean = mean(total);
  tm.samples_kept_mean = mean(kept);
  tm.st_samples_total_mean = mean(st_total);
  tm.st_samples_kept_mean = mean(st_kept);
  return tm;
}

}  // namespace

RunMetrics compute_metrics(const Scenario& scenario, const Params& params,
                           const SimulationResult& result, std::string variant,
                           std::string sampling) {
  RunMetrics m;
  m.scenario = scenario.name;
  m.variant = std::move(variant);
  m.sampling = std::move(sampling);
  m.steps = static_cast<int>(result.ego.size());
  if (result.ego.empty()) return m;
  m.obstacles = clearance_metrics(scenario, params, result);
  m.collision_steps = result.collisions;
  m.band_eq4 = band_eq4_passes(scenario, params, result, m.obstacles);
  if (scenario.goal) {
    const GoalOutcome goal = evaluate_goal(*scenario.goal, result.ego);
    m.goal_reached = goal.reached ? 1 : 0;
    if (goal.reached) m.goal_reached_time = goal.time;
  }

  const MotionSignals motion = motion_signals(scenario, params.simulation.dt, result.ego);
  m.smoothness = smoothness_metrics(motion, result.ego, params.eval.yaw_rate_deadband);
  int counted = 0;
  m.comfort = comfort_shares(motion.comfort, std::vector<bool>(result.ego.size(), true), counted);
  std::vector<bool> calm = emergency_motion_steps(result.ego);
  calm.flip();
  m.comfort_without_emergency =
      comfort_shares(motion.comfort, calm, m.comfort_steps_without_emergency);

  m.s_end = result.ego.back().s;
  m.progress = result.ego.back().s - result.ego.front().s;
  m.l_end = result.ego.back().l;
  m.speed_min = *std::min_element(motion.speed.begin(), motion.speed.end());
  m.target_speed = scenario.ego.target_speed;
  count_cycles(result.ego, m);
  m.timing = timing_metrics(result.ego);
  m.safety = compute_safety_metrics(scenario, params, result);
  m.feasibility =
      check_ks2_feasibility(result.ego, params.simulation.dt, params.simulation.tracking);
  return m;
}

namespace {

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

}  // namespace

nlohmann::json metrics_to_json(const RunMetrics& m) {
  nlohmann::json obstacles = nlohmann::json::array();
  for (const auto& c : m.obstacles) {
    const PassMetrics& p = c.pass;
    obstacles.push_back({{"id", c.id},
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
                         {"lane_centre_gap_m", json_number(p.lane_centre_gap_m)}});
    put_numbers(obstacles.back(), c, kClearanceKeys);
  }
  const BandEq4Summary& b = m.band_eq4;
  const nlohmann::json band_eq4 = {{"counted_passes", b.counted_passes},
                                   {"steps", b.steps},
                                   {"in_steps", b.in_band},
                                   {"below_steps", b.below},
                                   {"above_steps", b.above},
                                   {"below_5cm_steps", b.below_5cm},
                                   {"in_share", json_number(b.in_share())},
                                   {"below_share", json_number(b.below_share())},
                                   {"above_share", json_number(b.above_share())}};
  const auto& sm = m.smoothness;
  const auto& cm = m.comfort;
  const auto& tm = m.timing;
  nlohmann::json stage_median, stage_mean;
  for (const auto& [k, v] : tm.stage_median) stage_median[k + "_ms"] = v;
  for (const auto& [k, v] : tm.stage_mean) stage_mean[k + "_ms"] = v;
  nlohmann::json out = {
      {"scenario", m.scenario},
      {"variant", m.variant},
      {"sampling", m.sampling},
      {"steps", m.steps},
      {"obstacles", obstacles},
      {"band_eq4", band_eq4},
      {"smoothness",
       {{"yaw_rate_rms_radps", sm.yaw_rate_rms}, {"yaw_rate_max_radps", sm.yaw_rate_max},
        {"yaw_rate_sign_changes", sm.yaw_rate_sign_changes}, {"lat_acc_peak_mps2", sm.lat_acc_peak},
        {"lat_jerk_rms_mps3", sm.lat_jerk_rms}, {"curvature_max_per_m", sm.curvature_max},
        {"heading_range_rad", sm.heading_range}}},
      {"comfort_share", comfort_json(cm)},
      {"comfort_share_without_emergency", comfort_json(m.comfort_without_emergency)},
      {"comfort_steps_without_emergency", m.comfort_steps_without_emergency},
      {"progress", {{"s_end_m", m.s_end}, {"progress_m", m.progress}, {"l_end_m", m.l_end},
                    {"speed_min_mps", m.speed_min}, {"target_speed_mps", m.target_speed}}},
      {"timing",
       {{"plan_ms_median", tm.plan_median}, {"plan_ms_p95", tm.plan_p95},
        {"plan_ms_p99", tm.plan_p99}, {"plan_ms_max", tm.plan_max},
        {"plan_ms_mean", tm.plan_mean}, {"stage_median", stage_median}, {"stage_mean", stage_mean},
        {"samples_total_mean", tm.samples_total_mean}, {"samples_kept_mean", tm.samples_kept_mean},
        {"st_samples_total_mean", tm.st_samples_total_mean},
        {"st_samples_kept_mean", tm.st_samples_kept_mean}}},
      {"status", {{"ok", m.status_ok}, {"fallback", m.status_fallback}, {"stop", m.status_stop},
                  {"emergency", m.status_emergency}}},
      {"reason_cycles", m.reason_cycles},
      {"collision_steps", m.collision_steps},
      {"safety", safety_to_json(m.safety)},
      {"feasibility", feasibility_to_json(m.feasibility)},
  };
  if (m.goal_reached >= 0) {
    out["goal"] = {{"reached", m.goal_reached == 1},
                   {"reached_time_s", m.goal_reached == 1 ? nlohmann::json(m.goal_reached_time) : nlohmann::json()}};
  }
  return out;
}

RunMetrics metrics_from_json(const nlohmann::json& j) {
  RunMetrics m;
  m.scenario = j.value("scenario", "");
  m.variant = j.value("variant", "");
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
  return m;
}

}  // namespace apfplan
