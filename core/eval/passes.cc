#include "core/eval/passes.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/frenet.h"

namespace apfplan {

std::string_view to_string(PassKind kind) {
  switch (kind) {
    case PassKind::kNotPassed:
      return "not_passed";
    case PassKind::kCrossing:
      return "crossing";
    case PassKind::kPass:
      return "pass";
  }
  return "not_passed";
}

std::string_view to_string(PassFilter filter) {
  switch (filter) {
    case PassFilter::kNotAPass:
      return "not_a_pass";
    case PassFilter::kCounted:
      return "counted";
    case PassFilter::kNotInWay:
      return "not_in_way";
    case PassFilter::kNoRoom:
      return "no_room";
  }
  return "not_a_pass";
}

std::string_view to_string(ObstacleGroup group) {
  switch (group) {
    case ObstacleGroup::kCar:
      return "car";
    case ObstacleGroup::kSlowCar:
      return "slow_car";
    case ObstacleGroup::kTruck:
      return "truck";
    case ObstacleGroup::kCyclist:
      return "cyclist";
    case ObstacleGroup::kPedestrian:
      return "pedestrian";
    case ObstacleGroup::kOther:
      return "other";
  }
  return "other";
}

ObstacleGroup obstacle_group(const ObstacleSpec& spec) {
  switch (spec.kind) {
    case ObstacleKind::kVehicle:
      return spec.motion == MotionKind::kStatic ? ObstacleGroup::kCar : ObstacleGroup::kSlowCar;
    case ObstacleKind::kTruck:
      return ObstacleGroup::kTruck;
    case ObstacleKind::kBicycle:
      return ObstacleGroup::kCyclist;
    case ObstacleKind::kPedestrian:
      return ObstacleGroup::kPedestrian;
    case ObstacleKind::kBarrier:
      return ObstacleGroup::kOther;
  }
  return ObstacleGroup::kOther;
}

double free_room_m(double band_lo, double band_hi, const LateralExtent& obstacle, int side,
                   const std::vector<LateralExtent>& others) {
  const double centre = 0.5 * (obstacle.lo + obstacle.hi);
  if (side > 0) {
    double bound = band_hi;
    for (const LateralExtent& o : others) {
      if (0.5 * (o.lo + o.hi) > centre) bound = std::min(bound, o.lo);
    }
    return bound - obstacle.hi;
  }
  double bound = band_lo;
  for (const LateralExtent& o : others) {
    if (0.5 * (o.lo + o.hi) < centre) bound = std::max(bound, o.hi);
  }
  return obstacle.lo - bound;
}

double lane_centre_gap_m(const RoadSpec& road, double ego_width, double obs_l, double obs_width,
                         int side) {
  double best = kNaN;
  for (int lane = -road.lanes_right; lane <= road.lanes_left; ++lane) {
    const double centre = lane * road.lane_width;
    if (side * (centre - obs_l) <= 0.0) continue;  // not on the passing side
    const double gap = std::abs(centre - obs_l) - 0.5 * (ego_width + obs_width);
    if (gap >= 0.0 && !(gap >= best)) best = gap;
  }
  return best;
}

namespace {

// |l_dot| > planner.crossing_speed, with l_dot as the planner predicts it (Planner::predict).
bool crossing_at(const ObstacleRecord& o, const ReferenceLine& line, double crossing_speed) {
  const double relative = normalize_angle(o.heading - line.at(o.s).heading);
  return std::abs(o.speed * std::sin(relative)) > crossing_speed;
}

// The records of one run, obstacle by obstacle, with which of them cross the road.
struct PassRecords {
  const SimulationResult& result;
  std::size_t n;               // obstacles
  std::vector<char> crossing;  // per record

  const ObstacleRecord& at(std::size_t k, std::size_t i) const {
    return result.obstacles[k * n + i];
  }
  bool crosses(std::size_t k, std::size_t i) const { return crossing[k * n + i] != 0; }
};

// Each passing step's gap against the band [e(v), gap_max] of Eq. 4; the side of the pass and
// the gap to the lane's centre at the least gap.
void classify_steps(const PassRecords& r, std::size_t i, const std::vector<std::size_t>& window,
                    const Scenario& scenario, double gap_max, PassMetrics& p) {
  std::size_t least = window.front();
  for (const std::size_t k : window) {
    const double gap = r.at(k, i).lateral_gap;
    const double e = eq4_margin(r.result.ego[k].speed);
    p.step_gap_m.push_back(gap);
    p.step_margin_m.push_back(e);
    p.margin_min_m = std::isnan(p.margin_min_m) ? e : std::min(p.margin_min_m, e);
    p.margin_max_m = std::isnan(p.margin_max_m) ? e : std::max(p.margin_max_m, e);
    if (gap < e) {
      ++p.below;
      if (gap < e - kDeepBelowMargin_m) ++p.below_5cm;
    } else if (gap > gap_max) {
      ++p.above;
    } else {
      ++p.in_band;
    }
    if (gap < r.at(least, i).lateral_gap) least = k;
  }
  const ObstacleRecord& at_least = r.at(least, i);
  p.side = r.result.ego[least].l >= at_least.l ? 1 : -1;
  p.lane_centre_gap_m =
      lane_centre_gap_m(scenario.road, scenario.ego.width, at_least.l, at_least.width, p.side);
}

// The least centre gap over the pass, and the room the band leaves on the pass's side.
void measure_room(const PassRecords& r, std::size_t i, const std::vector<std::size_t>& window,
                  const Scenario& scenario, PassMetrics& p) {
  const double w_ego = scenario.ego.width;
  const double band_lo = scenario.road.l_lb(), band_hi = scenario.road.l_ub();
  for (std::size_t w = 0; w < window.size(); ++w) {
    const std::size_t k = window[w];
    const ObstacleRecord& o = r.at(k, i);
    const double centre_gap = std::abs(o.l) - 0.5 * (w_ego + o.width);
    p.centre_gap_m = std::isnan(p.centre_gap_m) ? centre_gap : std::min(p.centre_gap_m, centre_gap);
    std::vector<LateralExtent> others;
    for (std::size_t j = 0; j < r.n; ++j) {
      const ObstacleRecord& q = r.at(k, j);
      if (j == i || !q.overlap || r.crosses(k, j)) continue;
      others.push_back({q.l - 0.5 * q.width, q.l + 0.5 * q.width});
    }
    const double room =
        free_room_m(band_lo, band_hi, {o.l - 0.5 * o.width, o.l + 0.5 * o.width}, p.side, others);
    const double excess = room - (w_ego + p.step_margin_m[w]);
    p.room_min_m = std::isnan(p.room_min_m) ? room : std::min(p.room_min_m, room);
    p.room_excess_min_m =
        std::isnan(p.room_excess_min_m) ? excess : std::min(p.room_excess_min_m, excess);
  }
}

}  // namespace

std::vector<PassMetrics> compute_passes(const Scenario& scenario, const Params& params,
                                        const SimulationResult& result) {
  const std::size_t n = scenario.obstacles.size();
  std::vector<PassMetrics> out(n);
  const std::size_t steps = result.ego.size();
  if (n == 0 || steps == 0 || result.obstacles.size() != steps * n) return out;
  PassRecords r{result, n, std::vector<char>(result.obstacles.size())};
  for (std::size_t k = 0; k < result.obstacles.size(); ++k) {
    r.crossing[k] =
        result.obstacles[k].present &&
        crossing_at(result.obstacles[k], scenario.reference_line, params.planner.crossing_speed);
  }
  const double gap_max = params.safety.gap_max;
  for (std::size_t i = 0; i < n; ++i) {
    PassMetrics& p = out[i];
    std::vector<std::size_t> window;
    bool crosses = false;
    for (std::size_t k = 0; k < steps; ++k) {
      if (!r.at(k, i).overlap) continue;
      window.push_back(k);
      crosses = crosses || r.crosses(k, i);
    }
    if (window.empty()) continue;
    if (crosses) {
      p.kind = PassKind::kCrossing;
      continue;
    }
    p.kind = PassKind::kPass;
    p.steps = static_cast<int>(window.size());
    classify_steps(r, i, window, scenario, gap_max, p);
    measure_room(r, i, window, scenario, p);
    if (!(p.centre_gap_m < gap_max)) {
      p.filter = PassFilter::kNotInWay;
    } else if (!(p.room_excess_min_m >= 0.0)) {
      p.filter = PassFilter::kNoRoom;
    } else {
      p.filter = PassFilter::kCounted;
    }
  }
  return out;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit fit;
  std::vector<std::pair<double, double>> points;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) points.emplace_back(x[i], y[i]);
  }
  fit.n = static_cast<int>(points.size());
  if (points.size() < 2) return fit;
  double mx = 0.0, my = 0.0, sum_x2 = 0.0;
  for (const auto& [px, py] : points) {
    mx += px;
    my += py;
    sum_x2 += px * px;
  }
  mx /= static_cast<double>(points.size());
  my /= static_cast<double>(points.size());
  double sxx = 0.0, sxy = 0.0;
  for (const auto& [px, py] : points) {
    sxx += (px - mx) * (px - mx);
    sxy += (px - mx) * (py - my);
  }
  // All x equal (up to rounding in the mean): no slope.
  if (!(sxx > 1e-12 * sum_x2) || sxx <= 0.0) return fit;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  if (points.size() >= 3) {
    double ssr = 0.0;
    for (const auto& [px, py] : points) {
      const double r = py - (fit.intercept + fit.slope * px);
      ssr += r * r;
    }
    fit.slope_se = std::sqrt(ssr / static_cast<double>(points.size() - 2) / sxx);
  }
  return fit;
}

}  // namespace apfplan
