// libFuzzer target of the apfplan.scenario/1 loader (tools/fuzz.sh): parse_scenario on any
// bytes must neither crash nor trip ASan/UBSan/LSan, and keeps the promises of scenario.h: an
// error is one line naming the source and a JSON pointer (invariants.h); an accepted scenario
// holds finite numbers inside the ranges of the format (DESIGN.md "Scenario format").
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <set>
#include <string>
#include <string_view>

#include "core/scenario/scenario.h"
#include "fuzz/invariants.h"

namespace {

using apfplan::fuzz::require;
using apfplan::fuzz::within;

constexpr std::string_view kSource = "fuzz_scenario.json";
constexpr double kPi = std::numbers::pi;

bool is_name(std::string_view text, bool allow_dot) {
  if (text.empty() || text.size() > 64) return false;
  for (const char c : text) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || (allow_dot && c == '.');
    if (!ok) return false;
  }
  return true;
}

void check_lane_edges(const apfplan::RoadSpec& road) {
  const std::size_t count = static_cast<std::size_t>(road.lanes_left + road.lanes_right) + 2;
  double previous_s = -1.0;
  for (const apfplan::LaneEdgeSample& e : road.lane_edges) {
    require(within(e.s, 0.0, 1e5) && e.s > previous_s, "lane-edge stations not increasing in [0, 1e5]");
    previous_s = e.s;
    require(e.l.size() == count, "lane-edge sample with the wrong number of edges");
    for (std::size_t k = 0; k + 1 < e.l.size(); ++k) {
      require(within(e.l[k], -50.0, 50.0) && e.l[k + 1] > e.l[k], "lane edges not increasing in [-50, 50]");
    }
    const auto ego_lane = static_cast<std::size_t>(road.lanes_right);
    require(e.l[ego_lane] < 0.0 && e.l[ego_lane + 1] > 0.0, "reference line outside the ego lane");
  }
}

void check_road(const apfplan::Scenario& sc) {
  const apfplan::RoadSpec& road = sc.road;
  const apfplan::ReferenceLine& line = sc.reference_line;
  require(road.segments.empty() != road.reference_points.empty(),
          "road with both or neither of segments and reference points");
  double total = 0.0, max_kappa = 0.0;
  if (!road.segments.empty()) {
    require(within(road.origin.x, -1e6, 1e6) && within(road.origin.y, -1e6, 1e6) &&
                within(road.origin.heading, -2.0 * kPi, 2.0 * kPi),
            "road origin out of range");
    for (const auto& seg : road.segments) {
      require(within(seg.length, 0.0, 1e5) && seg.length > 0.0, "segment length not in (0, 1e5]");
      require(within(seg.curvature, -1.0, 1.0) && within(seg.curvature_end, -1.0, 1.0),
              "segment curvature not in [-1, 1]");
      total += seg.length;
      max_kappa = std::max({max_kappa, std::abs(seg.curvature), std::abs(seg.curvature_end)});
    }
    require(total <= 1e5, "road longer than 100 km");
    require(std::abs(line.length() - total) <= 1e-9 * total + 1e-9,
            "reference line length differs from the segments' sum");
  } else {
    require(road.reference_points.size() >= 2, "fewer than 2 reference points");
    for (const auto& p : road.reference_points) {
      require(within(p[0], -1e6, 1e6) && within(p[1], -1e6, 1e6), "reference point out of range");
    }
    max_kappa = line.max_abs_curvature();
  }
  require(within(road.lane_width, 0.0, 10.0) && road.lane_width > 0.0, "lane_width not in (0, 10]");
  require(road.lanes_left >= 0 && road.lanes_left <= 10 && road.lanes_right >= 0 &&
              road.lanes_right <= 10,
          "lane count not in [0, 10]");
  check_lane_edges(road);
  if (road.segments.empty() || road.varying_width()) {
    // The sampled check of the loader (1 - |kappa| reach >= 0.2), at a few stations.
    for (const double s : {0.0, 0.25 * line.length(), 0.5 * line.length(), line.length()}) {
      const std::vector<double> e = road.edges_at(s);
      const double reach = std::max(std::abs(e.front()), std::abs(e.back()));
      require(1.0 - std::abs(line.at(s).kappa) * reach >= 0.2 - 1e-9,
              "drivable band too close to the Frenet frame's singularity");
    }
  } else {
    const double reach = std::max(std::abs(road.l_lb()), std::abs(road.l_ub()));
    require(max_kappa * reach < 1.0, "drivable band reaches the Frenet frame's singularity");
  }

  require(std::isfinite(line.length()) && line.length() > 0.0, "reference line length not > 0");
  require(std::isfinite(line.max_abs_curvature()), "reference line curvature not finite");
  require(!road.segments.empty() ? within(line.max_abs_curvature(), 0.0, 1.0) : true,
          "reference line curvature not in [0, 1]");
  for (const double s : {0.0, 0.5 * line.length(), line.length()}) {
    const apfplan::RefPoint p = line.at(s);
    require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading) &&
                std::isfinite(p.kappa) && std::isfinite(p.dkappa),
            "reference line point not finite");
  }
}

void check_ego(const apfplan::Scenario& sc) {
  const apfplan::EgoSpec& ego = sc.ego;
  const double length = sc.reference_line.length();
  require(within(ego.s, 0.0, length), "ego s not on the road");
  require(within(ego.heading, -0.5 * kPi, 0.5 * kPi) && std::abs(ego.heading) < 0.5 * kPi,
          "ego heading not in (-pi/2, pi/2)");
  require(within(ego.speed, 0.0, 70.0), "ego speed not in [0, 70]");
  require(within(ego.accel, -10.0, 10.0), "ego accel not in [-10, 10]");
  require(within(ego.length, 0.0, 30.0) && ego.length > 0.0, "ego length not in (0, 30]");
  require(within(ego.width, 0.0, 5.0) && ego.width > 0.0, "ego width not in (0, 5]");
  require(within(ego.mass, 0.0, 1e5) && ego.mass > 0.0, "ego mass not in (0, 1e5]");
  require(within(ego.target_speed, 0.0, 70.0) && ego.target_speed > 0.0,
          "ego target_speed not in (0, 70]");
  require(sc.road.lane_width > ego.width, "lane not wider than the ego");
  const std::vector<double> edges = sc.road.edges_at(ego.s);
  require(within(ego.l, edges.front() + 0.5 * ego.width, edges.back() - 0.5 * ego.width),
          "ego footprint outside the drivable band");
}

void check_offset(double l, const apfplan::ReferenceLine& line) {
  require(within(l, -50.0, 50.0), "obstacle or waypoint l not in [-50, 50]");
  require(line.max_abs_curvature() * std::abs(l) < 1.0, "obstacle l at a Frenet singularity");
}

void check_obstacles(const apfplan::Scenario& sc) {
  using apfplan::MotionKind;
  const double length = sc.reference_line.length();
  std::set<std::string> ids;
  for (const apfplan::ObstacleSpec& obs : sc.obstacles) {
    require(is_name(obs.id, true), "obstacle id not 1-64 of [A-Za-z0-9_.-]", obs.id);
    require(ids.insert(obs.id).second, "duplicate obstacle id", obs.id);
    require(static_cast<int>(obs.kind) >= 0 && static_cast<int>(obs.kind) <= 4,
            "obstacle kind out of range", obs.id);
    require(static_cast<int>(obs.motion) >= 0 && static_cast<int>(obs.motion) <= 4,
            "obstacle motion out of range", obs.id);
    require(within(obs.length, 0.0, 50.0) && obs.length > 0.0, "obstacle length not in (0, 50]",
            obs.id);
    require(within(obs.width, 0.0, 10.0) && obs.width > 0.0, "obstacle width not in (0, 10]",
            obs.id);
    require(within(obs.mass, 0.0, 1e6) && obs.mass > 0.0, "obstacle mass not in (0, 1e6]", obs.id);
    require((obs.motion == MotionKind::kTrajectory) == !obs.trajectory.empty(),
            "trajectory present without motion trajectory, or missing with it", obs.id);
    double previous_state_t = -1.0;
    for (const apfplan::TrajectoryState& p : obs.trajectory) {
      require(within(p.t, 0.0, 1e4) && p.t > previous_state_t, "state times not increasing in [0, 1e4]", obs.id);
      previous_state_t = p.t;
      require(within(p.x, -1e6, 1e6) && within(p.y, -1e6, 1e6) && within(p.heading, -2.0 * kPi, 2.0 * kPi) &&
                  within(p.speed, 0.0, 70.0),
              "trajectory state out of range", obs.id);
    }
    if (obs.motion != MotionKind::kTrajectory) {  // a recorded track may start off the route
      require(within(obs.s, 0.0, length), "obstacle s not on the road", obs.id);
      check_offset(obs.l, sc.reference_line);
    }
    require(within(obs.heading, -kPi, kPi), "obstacle heading not in [-pi, pi]", obs.id);
    require(within(obs.speed, 0.0, 70.0), "obstacle speed not in [0, 70]", obs.id);
    require(within(obs.accel, -10.0, 10.0), "obstacle accel not in [-10, 10]", obs.id);
    require(within(obs.start_time, 0.0, 1e4), "obstacle start_time not in [0, 1e4]", obs.id);
    if (obs.motion == MotionKind::kStatic) {
      require(obs.speed == 0.0 && obs.accel == 0.0, "static obstacle that moves", obs.id);
    }
    require((obs.motion == MotionKind::kWaypoints) == !obs.waypoints.empty(),
            "waypoints present without motion waypoints, or missing with it", obs.id);
    double previous_t = 0.0;
    for (const apfplan::Waypoint& w : obs.waypoints) {
      require(within(w.t, 0.0, 1e4) && w.t > previous_t,
              "waypoint times not increasing in (0, 1e4]", obs.id);
      previous_t = w.t;
      require(within(w.s, 0.0, length), "waypoint s not on the road", obs.id);
      check_offset(w.l, sc.reference_line);
    }
  }
}

void check_scenario(const apfplan::Scenario& sc) {
  require(is_name(sc.name, false), "name not 1-64 of [A-Za-z0-9_-]", sc.name);
  require(sc.source_path == kSource, "source_path is not the source given", sc.source_path);
  require(apfplan::fuzz::is_hex(sc.sha256, 64), "sha256 not 64 hex digits", sc.sha256);
  check_road(sc);
  check_ego(sc);
  check_obstacles(sc);
  apfplan::fuzz::check_params_valid(sc.params, "scenario");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // load_scenario refuses larger files before parsing; parse_scenario is not asked to.
  if (size > apfplan::kMaxScenarioBytes) return -1;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto scenario = apfplan::parse_scenario(text, kSource);
  if (scenario) {
    check_scenario(*scenario);
  } else {
    apfplan::fuzz::check_error(scenario.error(), kSource);
  }
  return 0;
}
