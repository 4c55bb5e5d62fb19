#include "core/stress/random_scenario.h"

#include "core/stress/brake_test.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

namespace apfplan::stress {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSpeedMax = 25.0;        // [m/s] ego and obstacles
constexpr double kRoadSpeedLimit = 16.7;  // [m/s] the registry's speed_qp.v_max default
constexpr double kHorizonMargin = 120.0;  // [m] planning horizon (80 m) and some
constexpr double kPavement = 2.0;         // [m] obstacles stand up to this far beyond the band
constexpr double kBrakeDecel = 3.0;       // [m/s^2] obstacles ahead leave this much room
constexpr int kMaxObstacles = 8;
constexpr double kHeadingMax = 3.1415;  // [rad] obstacle headings are in [-pi, pi], rounded

nlohmann::ordered_json segment(double length, double curvature) {
  return {{"length", mm(length)}, {"curvature", round_to(curvature, 6)}};
}

nlohmann::ordered_json clothoid(double length, double curvature, double curvature_end) {
  return {{"length", mm(length)},
          {"curvature", round_to(curvature, 6)},
          {"curvature_end", round_to(curvature_end, 6)}};
}

// Straight: one to three straight segments. Curved: straights, arcs and clothoids (curvature
// possibly jumping between segments, as the format allows) with |curvature| <= kappa_cap and
// the heading kept within +-2.5 rad of the start, so the road never winds back over itself.
nlohmann::ordered_json draw_segments(StressRng& rng, bool curved, double length_needed,
                                     double kappa_cap) {
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  double total = 0.0;
  if (!curved) {
    const int pieces = rng.integer(1, 3);
    for (int i = 0; i < pieces; ++i) {
      segments.push_back(segment(std::ceil(length_needed / pieces) + 1.0, 0.0));
    }
    return segments;
  }
  double kappa = 0.0, heading = 0.0;
  bool bent = false;
  while (total < length_needed || !bent) {
    const double length = rng.uniform(30.0, 160.0);
    double target = rng.uniform(-kappa_cap, kappa_cap);
    // The heading change of this segment, at most 1 rad, and the total within +-2.5 rad.
    const double limit = 1.0 / length;
    target = std::clamp(target, -limit, limit);
    const double type = rng.uniform01();
    if (type < 0.25) {
      segments.push_back(segment(length, 0.0));
      kappa = 0.0;
    } else if (type < 0.6) {
      if (std::abs(heading + target * length) > 2.5) target = -target;
      segments.push_back(segment(length, target));
      heading += target * length;
      kappa = target;
      bent = true;
    } else {
      if (std::abs(heading + 0.5 * (kappa + target) * length) > 2.5) target = -target;
      segments.push_back(clothoid(length, kappa, target));
      heading += 0.5 * (kappa + target) * length;
      kappa = target;
      bent = true;
    }
    total += mm(length);
  }
  return segments;
}

struct KindSpec {
  const char* name;
  double length_lo, length_hi, width_lo, width_hi, mass_lo, mass_hi;
  double speed_max;  // [m/s]
};

constexpr KindSpec kKinds[] = {
    {"vehicle", 3.8, 5.2, 1.6, 2.0, 1000.0, 2200.0, kSpeedMax},
    {"truck", 6.0, 12.0, 2.3, 2.6, 5000.0, 20000.0, kSpeedMax},
    {"bicycle", 1.6, 1.9, 0.5, 0.8, 70.0, 110.0, 8.0},
    {"pedestrian", 0.4, 0.7, 0.4, 0.7, 50.0, 100.0, 2.5},
    {"barrier", 0.5, 2.0, 0.5, 4.0, 500.0, 3000.0, 3.0},
};

const KindSpec& draw_kind(StressRng& rng) {
  const double u = rng.uniform01();
  if (u < 0.35) return kKinds[0];
  if (u < 0.45) return kKinds[1];
  if (u < 0.65) return kKinds[2];
  if (u < 0.85) return kKinds[3];
  return kKinds[4];
}

const char* draw_motion(StressRng& rng, const KindSpec& kind) {
  const double u = rng.uniform01();
  if (std::string_view(kind.name) == "barrier" && u < 0.85) return "static";
  if (u < 0.25) return "static";
  if (u < 0.55) return "lane_follow";
  if (u < 0.8) return "constant_velocity";
  return "waypoints";
}

// A lateral position: near a lane centre, or on the pavement beside the band.
double draw_offset(StressRng& rng, const RoadLayout& layout) {
  if (rng.chance(0.15)) {
    const double beyond = rng.uniform(0.5, kPavement);
    return rng.chance(0.5) ? layout.band_hi() + beyond : layout.band_lo() - beyond;
  }
  const int lane = rng.integer(-layout.lanes_right, layout.lanes_left);
  const double spread = 0.5 * layout.lane_width - 0.3;
  return layout.lane_centre(lane) + rng.uniform(-spread, spread);
}

// Waypoints after the start (times strictly increasing), each leg at most the kind's speed.
nlohmann::ordered_json draw_waypoints(StressRng& rng, const RoadLayout& layout,
                                      const KindSpec& kind, double s, double l) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  const int count = rng.integer(1, 4);
  double t = 0.0;
  for (int i = 0; i < count; ++i) {
    const double dt = mm(rng.uniform(1.0, 6.0));
    t = mm(t + dt);
    const double speed = rng.uniform(0.0, kind.speed_max);
    // Mostly forward and across; sometimes backwards.
    const double direction = rng.uniform(-0.75 * kPi, 0.75 * kPi);
    s = std::clamp(s + speed * dt * std::cos(direction), 0.0, layout.road_length);
    l = std::clamp(l + speed * dt * std::sin(direction), layout.band_lo() - kPavement,
                   layout.band_hi() + kPavement);
    points.push_back({t, mm(s), mm(l)});
  }
  return points;
}

struct Placed {
  double s, l;
};

// A free spot for an obstacle of circumradius `radius` that moves at `speed_along` along the
// road: not touching the ego at t = 0, and when it is ahead in the ego's lane and slower than
// the ego, far enough ahead to brake for. Gives up (false) after a few tries.
bool place(StressRng& rng, const RoadLayout& layout, double radius, double speed_along,
           Placed& out) {
  for (int tries = 0; tries < 12; ++tries) {
    const double s = rng.uniform(std::max(0.0, layout.ego_s - 40.0),
                                 std::min(layout.road_length - 5.0, layout.ego_s + 250.0));
    const double l = draw_offset(rng, layout);
    const double ds = s - layout.ego_s, dl = std::abs(l - layout.ego_l);
    const bool beside_or_on = dl < 0.5 * layout.ego_width + radius + 0.5;
    if (beside_or_on && std::abs(ds) < 0.5 * layout.ego_length + radius + 1.0) continue;
    const bool in_ego_lane = dl < 0.5 * layout.lane_width + radius;
    const double closing = layout.ego_speed - std::max(0.0, speed_along);
    if (in_ego_lane && ds > 0.0 && closing > 0.0 &&
        ds < closing * closing / (2.0 * kBrakeDecel) + 0.5 * layout.ego_length + radius + 5.0) {
      continue;
    }
    out = {s, l};
    return true;
  }
  return false;
}

nlohmann::ordered_json draw_obstacle(StressRng& rng, const RoadLayout& layout, int number) {
  const KindSpec& kind = draw_kind(rng);
  const std::string motion = draw_motion(rng, kind);
  const double length = mm(rng.uniform(kind.length_lo, kind.length_hi));
  const double width = mm(rng.uniform(kind.width_lo, kind.width_hi));
  const double mass = round_to(rng.uniform(kind.mass_lo, kind.mass_hi), 0);
  const bool moves_by_speed = motion == "lane_follow" || motion == "constant_velocity";
  double heading = 0.0, speed = 0.0, accel = 0.0;
  if (motion == "static") {
    heading = std::string_view(kind.name) == "pedestrian" ? rng.uniform(-kPi, kPi)
                                                          : rng.uniform(-0.3, 0.3);
  } else if (motion == "lane_follow") {
    heading = rng.uniform(-0.1, 0.1);
  } else if (motion == "constant_velocity") {
    const bool crossing = rng.chance(0.4);
    heading = crossing ? (rng.chance(0.5) ? 1.0 : -1.0) * (0.5 * kPi + rng.uniform(-0.4, 0.4))
                       : rng.uniform(-0.2, 0.2);
  } else {
    heading = rng.uniform(-kPi, kPi);
  }
  if (moves_by_speed) {
    speed = rng.chance(0.1) ? 0.0 : rng.uniform(0.0, kind.speed_max);
    if (rng.chance(0.3)) accel = rng.uniform(-2.0, 0);
  }
  heading = std::clamp(round_to(heading, 4), -kHeadingMax, kHeadingMax);
  const double speed_along =
      motion == "lane_follow" || motion == "constant_velocity" ? speed * std::cos(heading) : 0.0;
  Placed at{};
  if (!place(rng, layout, 0.5 * std::hypot(length, width), speed_along, at)) return nullptr;
  nlohmann::ordered_json obs = {{"id", std::string(kind.name) + "_" + std::to_string(number)},
                                {"kind", kind.name},
                                {"length", length},
                                {"width", width},
                                {"mass", mass},
                                {"s", mm(at.s)},
                                {"l", mm(at.l)},
                                {"heading", heading},
                                {"speed", mm(speed)},
                                {"accel", mm(accel)},
                                {"motion", motion}};
  if (motion != "static" && rng.chance(0.3)) obs["start_time"] = mm(rng.uniform(0.5, 10.0));
  if (motion == "waypoints") obs["waypoints"] = draw_waypoints(rng, layout, kind, at.s, at.l);
  return obs;
}

// One static obstacle per lane at the same station, together spanning the band edge to edge:
// barriers as wide as their lane (and a little more, so no sliver of gap is left), or a car
// standing across its lane. Far enough ahead that the ego can stop.
std::vector<nlohmann::ordered_json> draw_blockade(StressRng& rng, const RoadLayout& layout) {
  std::vector<nlohmann::ordered_json> out;
  const double stop = layout.ego_speed * layout.ego_speed / (2.0 * kBrakeDecel);
  const double s =
      mm(std::min(layout.road_length - 10.0,
                  layout.ego_s + std::max(40.0, stop + 25.0) + rng.uniform(0.0, 60.0)));
  for (int lane = -layout.lanes_right; lane <= layout.lanes_left; ++lane) {
    const std::string id = "block_" + std::to_string(lane + layout.lanes_right);
    nlohmann::ordered_json obs;
    if (rng.chance(0.7)) {
      obs = {{"id", id},
             {"kind", "barrier"},
             {"length", mm(rng.uniform(0.5, 2.0))},
             {"width", mm(layout.lane_width + 0.05)},
             {"mass", 2000.0}};
    } else {
      // Across the lane: its length spans the lane laterally.
      obs = {{"id", id},
             {"kind", "vehicle"},
             {"length", mm(layout.lane_width + 0.3)},
             {"width", mm(rng.uniform(1.6, 2.0))},
             {"mass", round_to(rng.uniform(1000.0, 2200.0), 0)}};
    }
    const bool across = obs["kind"].get<std::string>() == "vehicle";
    obs["s"] = s;
    obs["l"] = mm(layout.lane_centre(lane));
    obs["heading"] = across ? round_to(0.5 * kPi, 4) : 0.0;
    obs["speed"] = 0.0;
    obs["accel"] = 0.0;
    obs["motion"] = "static";
    out.push_back(std::move(obs));
  }
  return out;
}

std::string describe(std::uint64_t seed, int index, int attempt, bool curved, std::size_t segments,
                     const RoadLayout& layout, double target_speed, std::size_t obstacles,
                     bool blocked) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "apfplan stress: scenario %d of seed %llu (attempt %d). %s road of %zu segment%s, "
                "%d lane%s (%d left, %d right of the ego lane) of %.3f m; ego at %.3f m/s "
                "(target %.3f m/s); %zu obstacle%s%s.",
                index, static_cast<unsigned long long>(seed), attempt,
                curved ? "Curved" : "Straight", segments, segments == 1 ? "" : "s",
                1 + layout.lanes_left + layout.lanes_right,
                layout.lanes_left + layout.lanes_right == 0 ? "" : "s", layout.lanes_left,
                layout.lanes_right, layout.lane_width, layout.ego_speed, target_speed, obstacles,
                obstacles == 1 ? "" : "s", blocked ? ", blocked ahead (every lane)" : "");
  return buf;
}

}  // namespace

// Dividing by the exact power of ten gives the double nearest the decimal, which the JSON
// writer prints in its short form (3.284, not 3.2840000000000003).
double round_to(double value, int decimals) {
  constexpr double kScale[] = {1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6};
  const double scale = kScale[std::clamp(decimals, 0, 6)];
  return std::round(value * scale) / scale;
}

double StressRng::uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double StressRng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

int StressRng::integer(int lo, int hi) {
  const double span = static_cast<double>(hi) - static_cast<double>(lo) + 1.0;
  const int k = static_cast<int>(std::floor(uniform01() * span));
  return std::min(hi, lo + k);
}

bool StressRng::chance(double p) { return uniform01() < p; }

std::uint64_t derived_seed(std::uint64_t seed, int index, int attempt) {
  auto splitmix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  std::uint64_t h = splitmix(seed);
  h = splitmix(h ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(index)));
  return splitmix(h ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(attempt)) << 32));
}

double mm(double value) { return round_to(value, 3); }

std::string scenario_name(std::uint64_t seed, int index, const char* prefix) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s_%llu_%04d", prefix, static_cast<unsigned long long>(seed),
                index);
  return buf;
}

nlohmann::ordered_json random_scenario_json(std::uint64_t seed, int index, int attempt,
                                            double duration_s) {
  StressRng rng(derived_seed(seed, index, attempt));
  RoadLayout layout;
  layout.lane_width = mm(rng.uniform(2.8, 4.0));
  layout.lanes_left = rng.integer(0, 3);
  layout.lanes_right = rng.integer(0, 3);

  // ---- ego
  layout.ego_length = mm(rng.uniform(4.0, 5.2));
  layout.ego_width = mm(rng.uniform(1.6, 2.0));
  layout.ego_s = mm(rng.uniform(5.0, 30.0));
  layout.ego_l = mm(rng.uniform(-0.3, 0.3));
  layout.ego_speed = rng.chance(0.1) ? 0.0 : mm(rng.uniform(0.0, kSpeedMax));
  const double target_speed = layout.ego_speed > 0.0 && rng.chance(0.4)
                                  ? layout.ego_speed
                                  : mm(rng.uniform(2.0, kSpeedMax));
  const double ego_accel = rng.chance(0.3) ? mm(rng.uniform(-1.0, 0)) : 0.0;
  const double ego_heading = round_to(rng.uniform(-0.05, 0.05), 4);
  const double ego_mass = round_to(rng.uniform(1000.0, 2500.0), 0);

  // ---- road: long enough for the run at the faster of start and target speed, plus the
  // horizon; curvature small enough that the band and the pavement stay regular twice over.
  const double v_top = std::max(layout.ego_speed, target_speed);
  const double length_needed = layout.ego_s + v_top * duration_s + kHorizonMargin;
  const double reach =
      layout.lane_width * (0.5 + std::max(layout.lanes_left, layout.lanes_right)) + kPavement;
  const double kappa_cap = std::min(0.02, 0.5 / reach);
  const bool curved = rng.chance(0.6);
  nlohmann::ordered_json segments = draw_segments(rng, curved, length_needed, kappa_cap);
  layout.road_length = 0.0;
  for (const auto& seg : segments) layout.road_length += seg["length"].get<double>();
  const double origin_heading = round_to(rng.uniform(-kPi, kPi), 4);

  // ---- obstacles
  const bool blocked = rng.chance(0.1);
  const int wanted = rng.integer(0, kMaxObstacles);
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  if (blocked) {
    for (auto& obs : draw_blockade(rng, layout)) obstacles.push_back(std::move(obs));
  }
  // An obstacle that finds no free spot is dropped; a few spare draws make up for it.
  for (int k = 0; std::cmp_less(obstacles.size(), wanted) && k < 2 * kMaxObstacles; ++k) {
    auto obs = draw_obstacle(rng, layout, k);
    if (!obs.is_null()) obstacles.push_back(std::move(obs));
  }

  const double origin_x = mm(rng.uniform(-1000.0, 1000.0));
  const double origin_y = mm(rng.uniform(-1000.0, 1000.0));
  const char* const tracking = rng.chance(0.15) ? "kinematic_bicycle" : "ideal";
  const int sim_seed = rng.integer(1, 1000000);

  nlohmann::ordered_json doc;
  doc["schema"] = "apfplan.scenario/1";
  doc["name"] = scenario_name(seed, index);
  doc["description"] = describe(seed, index, attempt, curved, segments.size(), layout, target_speed,
                                obstacles.size(), blocked);
  doc["road"] = {{"origin", {{"x", origin_x}, {"y", origin_y}, {"heading", origin_heading}}},
                 {"segments", segments},
                 {"lane_width", layout.lane_width},
                 {"lanes_left", layout.lanes_left},
                 {"lanes_right", layout.lanes_right}};
  doc["ego"] = {{"s", layout.ego_s},         {"l", layout.ego_l},  {"heading", ego_heading},
                {"speed", layout.ego_speed}, {"accel", ego_accel}, {"length", layout.ego_length},
                {"width", layout.ego_width}, {"mass", ego_mass},   {"target_speed", target_speed}};
  doc["obstacles"] = obstacles;
  doc["simulation"] = {
      {"duration", duration_s}, {"dt", 0.1}, {"tracking", tracking}, {"seed", sim_seed}};
  // A scenario that asks for more than the default road speed limit raises it.
  if (v_top > kRoadSpeedLimit) {
    doc["planner"] = {{"speed_qp", {{"v_max", std::ceil(v_top)}}}};
  }
  return doc;
}

bool is_blocked(const Scenario& scenario) {
  struct Extent {
    double s_lo, s_hi, l_lo, l_hi;
  };
  std::vector<Extent> extents;
  for (const ObstacleSpec& obs : scenario.obstacles) {
    if (obs.motion != MotionKind::kStatic) continue;
    const double c = std::abs(std::cos(obs.heading)), s = std::abs(std::sin(obs.heading));
    const double along = obs.length * c + obs.width * s, across = obs.length * s + obs.width * c;
    extents.push_back(
        {obs.s - 0.5 * along, obs.s + 0.5 * along, obs.l - 0.5 * across, obs.l + 0.5 * across});
  }
  const double lo = scenario.road.l_lb(), hi = scenario.road.l_ub();
  const double passable = scenario.ego.width;
  for (const Extent& at : extents) {
    // The obstacles standing at the same station as `at`, and the widest gap they leave.
    std::vector<std::pair<double, double>> spans;
    for (const Extent& e : extents) {
      if (e.s_hi >= at.s_lo && e.s_lo <= at.s_hi) spans.emplace_back(e.l_lo, e.l_hi);
    }
    std::sort(spans.begin(), spans.end());
    double free_from = lo, widest = 0.0;
    for (const auto& [l_lo, l_hi] : spans) {
      widest = std::max(widest, std::min(l_lo, hi) - free_from);
      free_from = std::max(free_from, l_hi);
    }
    widest = std::max(widest, hi - free_from);
    if (widest < passable) return true;
  }
  return false;
}

Result<GeneratedScenario> generate_scenario(std::uint64_t seed, int index, double duration_s) {
  return generate_scenario_with(random_scenario_json, scenario_name(seed, index), seed, index,
                                duration_s, /*brake_test=*/true);
}

Result<GeneratedScenario> generate_scenario_with(ScenarioDraw draw, std::string name,
                                                 std::uint64_t seed, int index, double duration_s,
                                                 bool brake_test) {
  GeneratedScenario out;
  out.name = std::move(name);
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    std::string text = draw(seed, index, attempt, duration_s).dump(2) + "\n";
    auto scenario = parse_scenario(text, out.name + ".json");
    if (scenario && brake_test) {
      if (auto failure = brake_test_failure(*scenario)) {
        out.rejections.push_back(out.name + ".json: an inevitable collision at the start: braking "
                                 "after 1 s still hits " + *failure);
        ++out.inevitable;
        continue;
      }
    }
    if (scenario) {
      out.document = std::move(text);
      out.scenario = std::move(scenario).value();
      out.attempt = attempt;
      return out;
    }
    out.rejections.push_back(scenario.error().message);
  }
  return Error{out.name + ": the generator's " + std::to_string(kMaxAttempts) +
               " attempts were all rejected (by the loader: a generator bug; or by the brake test); "
               "the last: " +
               out.rejections.back()};
}

}  // namespace apfplan::stress
