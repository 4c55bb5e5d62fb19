#include "core/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/common/nan.h"
#include "core/eval/goal_reached.h"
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

// The solution's states (SolutionMetrics): the run up to `steps` states, judged as the whole
// run is, by the same functions.
SolutionMetrics solution_metrics(const Scenario& scenario, const Params& params,
                                 const SimulationResult& result, std::size_t steps) {
  SolutionMetrics out;
  out.steps = static_cast<int>(steps);
  out.t_end = result.ego[steps - 1].t;
  const std::size_t m = scenario.obstacles.size();
  if (m > 0 && result.obstacles.size() == result.ego.size() * m) {
    for (std::size_t k = 0; k < steps; ++k) {
      const auto first = result.obstacles.begin() + static_cast<std::ptrdiff_t>(k * m);
      out.collision_steps += std::any_of(first, first + static_cast<std::ptrdiff_t>(m), touching);
    }
  }
  const std::vector<EgoRecord> ego(result.ego.begin(),
                                   result.ego.begin() + static_cast<std::ptrdiff_t>(steps));
  out.drivable_area_share = drivable_area_share(scenario, params.eval, ego);
  out.feasibility = check_ks2_feasibility(ego, params.simulation.dt, params.simulation.tracking);
  return out;
}

}  // namespace

RunMetrics compute_metrics(const Scenario& scenario, const Params& params,
                           const SimulationResult& result, std::string guide,
                           std::string sampling) {
  RunMetrics m;
  m.scenario = scenario.name;
  m.guide = std::move(guide);
  m.sampling = std::move(sampling);
  m.steps = static_cast<int>(result.ego.size());
  if (result.ego.empty()) return m;
  m.obstacles = clearance_metrics(scenario, params, result);
  m.collision_steps = result.collisions;
  m.band_eq4 = band_eq4_passes(scenario, params, result, m.obstacles);
  std::size_t solution_steps = result.ego.size();
  if (scenario.goal) {
    const GoalOutcome goal = evaluate_goal(*scenario.goal, result.ego);
    m.goal_reached = goal.reached ? 1 : 0;
    if (goal.reached) {
      m.goal_reached_time = goal.time;
      solution_steps = goal.step + 1;  // reading 59: the solution ends there
    }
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
  m.solution = solution_steps == result.ego.size()
                   ? SolutionMetrics{m.steps, result.ego.back().t, m.collision_steps,
                                     m.safety.drivable_area_share, m.feasibility}
                   : solution_metrics(scenario, params, result, solution_steps);
  return m;
}

}  // namespace apfplan
