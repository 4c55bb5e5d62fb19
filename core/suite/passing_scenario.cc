#include "core/suite/passing_scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>
#include <vector>

namespace apfplan::stress {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCurvatureMax = 0.005;  // [1/m] radius >= 200 m
constexpr double kHeadingBudget = 1.5;   // [rad] from the start heading
constexpr double kRoadMargin = 150.0;    // [m] beyond the run: the 80 m horizon and some
constexpr double kBrakeDecel = 3.0;      // [m/s^2] as the stress generator
constexpr double kBrakeSpare = 5.0;      // [m] left after braking to the obstacle's speed
constexpr double kFirstWindow = 2.0;     // [s] earliest start of the first passing window
constexpr double kMinSeparation = 2.0;   // [s] between passing windows
constexpr double kWindowsEnd = 0.9;      // passing windows end by this share of the duration
constexpr double kEmergencyDecel = 8.0;  // [m/s^2] a crossing leaves room for this stop
constexpr double kReaction = 0.3;        // [s] before it
constexpr double kCrossingWait = 4.0;    // [s] the ego may stand for a crossing this long
constexpr double kRearSpare = 10.0;      // [m] a passed moving obstacle stays this far behind
constexpr int kRedraws = 8;

nlohmann::ordered_json arc(double length, double curvature) {
  return {{"length", length}, {"curvature", round_to(curvature, 6)}};
}

nlohmann::ordered_json clothoid(double length, double from, double to) {
  return {{"length", length}, {"curvature", round_to(from, 6)}, {"curvature_end", round_to(to, 6)}};
}

// Straight: one or two straight segments. Curved: clothoids to new curvatures and arcs that
// keep the curvature reached (so the curvature is continuous), the heading within the budget.
nlohmann::ordered_json draw_road(StressRng& rng, bool curved, double length_needed) {
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  if (!curved) {
    const int pieces = rng.integer(1, 2);
    for (int i = 0; i < pieces; ++i) {
      segments.push_back(arc(std::ceil(length_needed / pieces) + 1.0, 0.0));
    }
    return segments;
  }
  double total = 0.0, kappa = 0.0, heading = 0.0;
  bool bent = false;
  while (total < length_needed || !bent) {
    const double length = mm(rng.uniform(40.0, 120.0));
    const bool turn = rng.chance(0.55) || !bent;
    double target = kappa;
    if (turn) {
      target =
          rng.chance(0.3) && bent ? 0.0 : round_to(rng.uniform(-kCurvatureMax, kCurvatureMax), 6);
    }
    // Keep the heading within the budget: turn the other way, or straighten.
    if (std::abs(heading + 0.5 * (kappa + target) * length) > kHeadingBudget) target = -target;
    if (std::abs(heading + 0.5 * (kappa + target) * length) > kHeadingBudget) target = 0.0;
    if (target == kappa) {
      segments.push_back(arc(length, kappa));
    } else {
      segments.push_back(clothoid(length, kappa, target));
    }
    heading += 0.5 * (kappa + target) * length;
    kappa = target;
    bent = bent || kappa != 0.0;
    total += length;
  }
  return segments;
}

// An obstacle to pass.
struct Pass {
  std::string stem;  // id stem: car, truck, cyclist, slow_car
  const char* kind = "vehicle";
  double length = 0.0, width = 0.0, mass = 0.0, l = 0.0, speed = 0.0;  // speed 0: static
  double s = 0.0, t_start = 0.0, t_end = 0.0;  // placement, with the ego at its start speed
};

Pass draw_pass(StressRng& rng, const RoadLayout& lay) {
  Pass p;
  const double v = lay.ego_speed;
  const double u = rng.uniform01();
  if (u < 0.3) {
    p.stem = "car";
    p.length = mm(rng.uniform(4.2, 5.0));
    p.width = mm(rng.uniform(1.75, 1.95));
    p.mass = round_to(rng.uniform(1200.0, 1900.0), 0);
    p.l = mm(rng.uniform(-0.6, 0.6));
  } else if (u < 0.5) {
    p.stem = "truck";
    p.kind = "truck";
    p.length = 10.0;
    p.width = mm(rng.uniform(2.4, 2.55));
    p.mass = round_to(rng.uniform(10000.0, 18000.0), 0);
    p.l = mm(rng.uniform(-0.6, 0.6));
    if (rng.chance(0.5)) p.speed = mm(rng.uniform(1.5, std::min(4.0, 0.45 * v)));
  } else if (u < 0.8) {
    p.stem = "cyclist";
    p.kind = "bicycle";
    p.length = mm(rng.uniform(1.6, 1.9));
    p.width = mm(rng.uniform(0.55, 0.7));
    p.mass = round_to(rng.uniform(75.0, 100.0), 0);
    p.l = mm(-0.5 * lay.lane_width + rng.uniform(0.4, 0.8));
    if (!rng.chance(0.3)) p.speed = mm(rng.uniform(2.0, std::min(6.0, 0.6 * v)));
  } else {
    p.stem = "slow_car";
    p.length = mm(rng.uniform(4.2, 5.0));
    p.width = mm(rng.uniform(1.75, 1.95));
    p.mass = round_to(rng.uniform(1200.0, 1900.0), 0);
    p.l = mm(rng.uniform(-0.3, 0.3));
    p.speed = mm(v * rng.uniform(0.25, 0.5));
  }
  return p;
}

// The earliest start of a passing window at which the ego, closing at `closing`, can brake to
// the obstacle's speed at kBrakeDecel with kBrakeSpare to spare.
double brake_start(double closing) { return closing / (2.0 * kBrakeDecel) + kBrakeSpare / closing; }

// Places p so its window starts at t_start; fills s and t_end.
void place_at(Pass& p, const RoadLayout& lay, double t_start) {
  const double closing = lay.ego_speed - p.speed;
  const double half = 0.5 * (lay.ego_length + p.length);
  p.t_start = t_start;
  p.t_end = t_start + 2.0 * half / closing;
  p.s = mm(lay.ego_s + closing * t_start + half);
}

// Two obstacles whose lateral extents overlap come within a metre of each other along the
// road during the run (they do not see each other).
bool conflict(const Pass& a, const Pass& b, double duration) {
  if (a.l + 0.5 * a.width + 0.2 < b.l - 0.5 * b.width ||
      b.l + 0.5 * b.width + 0.2 < a.l - 0.5 * a.width) {
    return false;
  }
  const double d0 = b.s - a.s, d1 = d0 + (b.speed - a.speed) * duration;
  const double clear = 0.5 * (a.length + b.length) + 1.0;
  return d0 * d1 <= 0.0 || std::min(std::abs(d0), std::abs(d1)) <= clear;
}

// The passes, one after another along the ego's nominal timeline, ending by `budget`.
std::vector<Pass> place_passes(StressRng& rng, const RoadLayout& lay, int wanted, double budget) {
  std::vector<Pass> out;
  const double v = lay.ego_speed;
  for (int k = 0; k < wanted; ++k) {
    bool placed = false;
    for (int tries = 0; tries < kRedraws && !placed; ++tries) {
      Pass p = draw_pass(rng, lay);
      const double closing = v - p.speed;
      double earliest = std::max(kFirstWindow, brake_start(closing));
      if (!out.empty()) {
        const double gap = std::max(kMinSeparation, rng.uniform(20.0, 35.0) / v);
        earliest = std::max(earliest, out.back().t_end + gap);
      }
      place_at(p, lay, earliest + rng.uniform(0.0, 1.0));
      if (p.t_end > budget) continue;
      if (std::any_of(out.begin(), out.end(),
                      [&](const Pass& q) { return conflict(q, p, lay.duration); })) {
        continue;
      }
      out.push_back(std::move(p));
      placed = true;
    }
    if (placed) continue;
    if (!out.empty()) break;
    // Nothing fitted: a parked car at the earliest start keeps the scenario a passing one.
    Pass car;
    car.stem = "car";
    car.length = 4.5;
    car.width = 1.8;
    car.mass = 1500.0;
    car.l = mm(rng.uniform(-0.6, 0.6));
    place_at(car, lay, std::max(kFirstWindow, brake_start(v)));
    out.push_back(std::move(car));
  }
  return out;
}

struct Crossing {
  bool pedestrian = true;
  double length = 0.0, width = 0.0, mass = 0.0, speed = 0.0;
  double l = 0.0, heading = 0.0, s = 0.0, start_time = 0.0, t_reach = 0.0;
};

// A crosser after the passes: the ego, at its start speed, is `lead` metres short of its path
// when it starts (at least the 8 m/s^2 stop after 0.3 s, and about as far as the ego travels
// while the crosser reaches the ego lane); it reaches that path after every passed moving
// obstacle has fallen far enough behind that a wait of kCrossingWait s leaves it behind.
Crossing draw_crossing(StressRng& rng, const RoadLayout& lay) {
  Crossing c;
  c.pedestrian = rng.chance(0.6);
  if (c.pedestrian) {
    c.length = c.width = mm(rng.uniform(0.45, 0.6));
    c.mass = round_to(rng.uniform(55.0, 90.0), 0);
    c.speed = mm(rng.uniform(1.0, 1.6));
  } else {
    c.length = mm(rng.uniform(1.6, 1.9));
    c.width = mm(rng.uniform(0.55, 0.7));
    c.mass = round_to(rng.uniform(75.0, 100.0), 0);
    c.speed = mm(rng.uniform(3.0, 5.0));
  }
  const bool from_right = rng.chance(0.6);
  const double beyond = rng.uniform(1.0, 2.0);
  c.l = mm(from_right ? lay.band_lo() - beyond : lay.band_hi() + beyond);
  c.heading = round_to(from_right ? 0.5 * kPi : -0.5 * kPi, 4);
  return c;
}

double stop_distance(double v) { return kReaction * v + v * v / (2.0 * kEmergencyDecel); }

// Fixes the crosser's station and start time for an ego reaching its path at t_reach.
void time_crossing(Crossing& c, StressRng& rng, const RoadLayout& lay, double earliest_reach) {
  const double v = lay.ego_speed;
  // Lateral distance to the ego lane's near edge, and so when it gets there.
  const double to_lane = c.l < 0.0 ? -0.5 * lay.lane_width - c.l : c.l - 0.5 * lay.lane_width;
  const double lead = std::max(stop_distance(v) + rng.uniform(3.0, 20.0), v * to_lane / c.speed);
  c.t_reach = std::max(earliest_reach, 0.5 + lead / v) + rng.uniform(0.0, 1.0);
  c.start_time = mm(c.t_reach - lead / v);
  // Crossing at right angles, its extent along the road is its width.
  c.s = mm(lay.ego_s + v * c.t_reach + 0.5 * lay.ego_length + 0.5 * c.width);
}

double crossing_earliest(const std::vector<Pass>& passes, const RoadLayout& lay) {
  const double v = lay.ego_speed;
  double t = passes.empty() ? kFirstWindow : passes.back().t_end + kMinSeparation;
  for (const Pass& p : passes) {
    if (p.speed > 0.0) {
      t = std::max(t, p.t_end + (kCrossingWait * p.speed + kRearSpare) / (v - p.speed));
    }
  }
  return t;
}

std::string describe(std::uint64_t seed, int index, int attempt, bool curved, std::size_t segments,
                     const RoadLayout& lay, const std::vector<Pass>& passes,
                     const Crossing* crossing) {
  std::string list;
  for (const Pass& p : passes) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s at l = %.3f m%s", list.empty() ? "" : ", ", p.stem.c_str(),
                  p.l, p.speed > 0.0 ? " moving" : "");
    list += buf;
  }
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "apfplan passing scenario %d of seed %llu (attempt %d). %s road of %zu "
                "segment%s, the ego in the rightmost of %d lanes of %.3f m at %.3f m/s; "
                "to pass: %s%s.",
                index, static_cast<unsigned long long>(seed), attempt,
                curved ? "Curved" : "Straight", segments, segments == 1 ? "" : "s",
                1 + lay.lanes_left, lay.lane_width, lay.ego_speed, list.c_str(),
                crossing == nullptr    ? ""
                : crossing->pedestrian ? "; then a crossing pedestrian"
                                       : "; then a crossing cyclist");
  return buf;
}

nlohmann::ordered_json obstacle_json(const std::string& id, const char* kind, double length,
                                     double width, double mass, double s, double l, double heading,
                                     double speed, const char* motion) {
  return {{"id", id},       {"kind", kind}, {"length", length}, {"width", width},
          {"mass", mass},   {"s", s},       {"l", l},           {"heading", heading},
          {"speed", speed}, {"accel", 0.0}, {"motion", motion}};
}

}  // namespace

std::string passing_scenario_name(std::uint64_t seed, int index) {
  return scenario_name(seed, index, "passing");
}

nlohmann::ordered_json passing_scenario_json(std::uint64_t seed, int index, int attempt,
                                             double duration_s) {
  StressRng rng(derived_seed(seed, index, attempt));
  RoadLayout lay;
  lay.duration = duration_s;
  lay.lane_width = mm(rng.uniform(3.25, 3.75));
  lay.lanes_left = rng.integer(1, 2);
  lay.ego_length = mm(rng.uniform(4.4, 5.0));
  lay.ego_width = mm(rng.uniform(1.75, 1.95));
  lay.ego_s = mm(rng.uniform(10.0, 20.0));
  lay.ego_speed = mm(rng.uniform(6.0, 14.0));
  const double ego_mass = round_to(rng.uniform(1300.0, 1900.0), 0);

  const bool curved = rng.chance(0.6);
  const double length_needed = lay.ego_s + lay.ego_speed * duration_s + kRoadMargin;
  nlohmann::ordered_json segments = draw_road(rng, curved, length_needed);

  const double u = rng.uniform01();
  const int wanted = u < 0.25 ? 1 : u < 0.6 ? 2 : 3;
  const bool with_crossing = rng.chance(0.2);
  const double end = kWindowsEnd * duration_s;
  std::vector<Pass> passes =
      place_passes(rng, lay, wanted, with_crossing ? end - kCrossingWait : end);
  Crossing crossing;
  if (with_crossing) {
    crossing = draw_crossing(rng, lay);
    time_crossing(crossing, rng, lay, crossing_earliest(passes, lay));
    // Make room for it by leaving out the last passes (never the first).
    while (passes.size() > 1 && crossing.t_reach > end) {
      passes.pop_back();
      time_crossing(crossing, rng, lay, crossing_earliest(passes, lay));
    }
  }

  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  int number = 0;
  for (const Pass& p : passes) {
    const char* motion = p.speed > 0.0 ? "lane_follow" : "static";
    obstacles.push_back(obstacle_json(p.stem + "_" + std::to_string(++number), p.kind, p.length,
                                      p.width, p.mass, p.s, p.l, 0.0, p.speed, motion));
  }
  if (with_crossing) {
    auto obs = obstacle_json(crossing.pedestrian ? "crossing_pedestrian" : "crossing_cyclist",
                             crossing.pedestrian ? "pedestrian" : "bicycle", crossing.length,
                             crossing.width, crossing.mass, crossing.s, crossing.l,
                             crossing.heading, crossing.speed, "constant_velocity");
    obs["start_time"] = crossing.start_time;
    obstacles.push_back(std::move(obs));
  }
  const int sim_seed = rng.integer(1, 1000000);

  nlohmann::ordered_json doc;
  doc["schema"] = "apfplan.scenario/1";
  doc["name"] = passing_scenario_name(seed, index);
  doc["description"] = describe(seed, index, attempt, curved, segments.size(), lay, passes,
                                with_crossing ? &crossing : nullptr);
  doc["road"] = {{"origin", {{"x", 0.0}, {"y", 0.0}, {"heading", 0.0}}},
                 {"segments", segments},
                 {"lane_width", lay.lane_width},
                 {"lanes_left", lay.lanes_left},
                 {"lanes_right", 0}};
  doc["ego"] = {{"s", lay.ego_s},         {"l", 0.0},         {"heading", 0.0},
                {"speed", lay.ego_speed}, {"accel", 0.0},     {"length", lay.ego_length},
                {"width", lay.ego_width}, {"mass", ego_mass}, {"target_speed", lay.ego_speed}};
  doc["obstacles"] = obstacles;
  doc["simulation"] = {
      {"duration", duration_s}, {"dt", 0.1}, {"tracking", "ideal"}, {"seed", sim_seed}};
  return doc;
}

Result<GeneratedScenario> generate_passing_scenario(std::uint64_t seed, int index,
                                                    double duration_s) {
  return generate_scenario_with(passing_scenario_json, passing_scenario_name(seed, index), seed,
                                index, duration_s);
}

}  // namespace apfplan::stress
