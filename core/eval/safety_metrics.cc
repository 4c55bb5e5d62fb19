#include "core/eval/safety_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/common/json_number.h"
#include "core/common/nan.h"
#include "core/geometry/frenet.h"

namespace apfplan {

namespace {

// Round-off of the Frenet projections and of the speed QP's bounds: below this a footprint is
// on the road's edge and a speed at its limit, not beyond. Not a tunable.
constexpr double kRoundOff = 1e-9;

Vec2 to_local(const OrientedBox& box, Vec2 p) {
  const double c = std::cos(box.heading), s = std::sin(box.heading);
  const double dx = p.x - box.cx, dy = p.y - box.cy;
  return {dx * c + dy * s, -dx * s + dy * c};
}

Vec2 to_world(const OrientedBox& box, Vec2 p) {
  const double c = std::cos(box.heading), s = std::sin(box.heading);
  return {box.cx + p.x * c - p.y * s, box.cy + p.x * s + p.y * c};
}

double cross(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Sutherland-Hodgman: the part of the convex polygon left of the directed line p0 -> p1.
std::vector<Vec2> clip(const std::vector<Vec2>& poly, Vec2 p0, Vec2 p1) {
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    const double da = cross(p0, p1, a), db = cross(p0, p1, b);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) {
      const double f = da / (da - db);
      out.push_back({a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)});
    }
  }
  return out;
}

ContactClass nearest_edge(double u, double w, double hl, double hw) {
  const double front = hl - u, rear = hl + u, side = std::min(hw - w, hw + w);
  if (front <= rear && front <= side) return ContactClass::kFront;
  return rear <= side ? ContactClass::kRear : ContactClass::kSide;
}

OrientedBox ego_box(const EgoSpec& ego, const EgoRecord& r) {
  return {r.x, r.y, r.heading, ego.length, ego.width};
}

OrientedBox obstacle_box(const ObstacleRecord& o) {
  return {o.x, o.y, o.heading, o.length, o.width};
}

// The footprint's extent in l: its corners and the midpoints of its long sides (on a curve the
// long sides bulge towards the inner edge between the corners).
void footprint_l_range(const ReferenceLine& line, const OrientedBox& box, double& lo, double& hi) {
  const auto c = box.corners();  // front-left, rear-left, rear-right, front-right
  const std::array<Vec2, 6> points = {c[0],
                                      c[1],
                                      c[2],
                                      c[3],
                                      Vec2{0.5 * (c[0].x + c[1].x), 0.5 * (c[0].y + c[1].y)},
                                      Vec2{0.5 * (c[2].x + c[3].x), 0.5 * (c[2].y + c[3].y)}};
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const Vec2& p : points) {
    double s = 0.0, l = 0.0;
    xy_to_frenet(line, p.x, p.y, s, l);
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
}

// How far the footprint reaches beyond the road's edges [m], 0 inside: points of its outline
// (its corners, and along each side at most kOutlineStep apart) each against the edges at its
// own station, so that a road that narrows or widens under the ego's length is judged where it
// does (CommonRoad's drivable area holds the whole footprint polygon).
double road_excursion(const RoadSpec& road, const ReferenceLine& line, const OrientedBox& box) {
  constexpr double kOutlineStep = 0.25;  // [m]
  const auto c = box.corners();          // front-left, rear-left, rear-right, front-right
  double beyond = 0.0;
  for (std::size_t side = 0; side < 4; ++side) {
    const Vec2 a = c[side], b = c[(side + 1) % 4];
    const int pieces =
        std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / kOutlineStep)));
    for (int i = 0; i < pieces; ++i) {  // each side's first point up to the next corner
      const double f = static_cast<double>(i) / static_cast<double>(pieces);
      double s = 0.0, l = 0.0;
      xy_to_frenet(line, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), s, l);
      const std::vector<double> edges = road.edges_at(s);
      beyond = std::max({beyond, l - edges.back(), edges.front() - l});
      // Reading 60: past a map's last lanelet nothing is drivable (CommonRoad's boundary).
      if (road.ends) beyond = std::max(beyond, s - line.length());
    }
  }
  return beyond;
}

// Angle between the ego's heading and the line from its rear axle to p [rad], 0..pi.
double bearing(const OrientedBox& ego, double rear_offset, Vec2 p) {
  const double c = std::cos(ego.heading), s = std::sin(ego.heading);
  const double dx = p.x - (ego.cx - rear_offset * c), dy = p.y - (ego.cy - rear_offset * s);
  const double d = std::hypot(dx, dy);
  if (d <= 0.0) return 0.0;
  return std::acos(std::clamp((dx * c + dy * s) / d, -1.0, 1.0));
}

std::string_view kind_name(ObstacleKind kind) { return to_string(kind); }

ObstacleKind kind_from(const std::string& name) {
  for (const ObstacleKind k : {ObstacleKind::kVehicle, ObstacleKind::kTruck, ObstacleKind::kBicycle,
                               ObstacleKind::kPedestrian, ObstacleKind::kBarrier}) {
    if (to_string(k) == name) return k;
  }
  return ObstacleKind::kVehicle;
}

ContactClass class_from(const std::string& name) {
  for (const ContactClass c :
       {ContactClass::kStatic, ContactClass::kFront, ContactClass::kSide, ContactClass::kRear}) {
    if (to_string(c) == name) return c;
  }
  return ContactClass::kFront;
}


}  // namespace

std::string_view to_string(ContactClass c) {
  switch (c) {
    case ContactClass::kStatic:
      return "static";
    case ContactClass::kFront:
      return "front";
    case ContactClass::kSide:
      return "side";
    case ContactClass::kRear:
      return "rear";
  }
  return "front";
}

Vec2 contact_point(const OrientedBox& a, const OrientedBox& b) {
  const auto ca = a.corners(), cb = b.corners();  // counter-clockwise
  std::vector<Vec2> poly(cb.begin(), cb.end());
  for (std::size_t i = 0; i < 4 && !poly.empty(); ++i) poly = clip(poly, ca[i], ca[(i + 1) % 4]);
  if (poly.empty()) {
    const Vec2 c = to_local(b, {a.cx, a.cy});
    return to_world(b, {std::clamp(c.x, -0.5 * b.length, 0.5 * b.length),
                        std::clamp(c.y, -0.5 * b.width, 0.5 * b.width)});
  }
  double area = 0.0, cx = 0.0, cy = 0.0, mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    const double w = p.x * q.y - q.x * p.y;
    area += w;
    cx += (p.x + q.x) * w;
    cy += (p.y + q.y) * w;
    mx += p.x;
    my += p.y;
  }
  const double n = static_cast<double>(poly.size());
  if (std::abs(area) < 1e-12) return {mx / n, my / n};  // touching only: a segment or a point
  return {cx / (3.0 * area), cy / (3.0 * area)};
}

ContactClass contact_side(const OrientedBox& ego, Vec2 point, Vec2 relative_displacement) {
  const double hl = 0.5 * ego.length, hw = 0.5 * ego.width;
  const Vec2 p = to_local(ego, point);
  const Vec2 d = relative_displacement;
  const Vec2 q{p.x - d.x, p.y - d.y};  // where the obstacle's contact point was a step before
  const bool q_inside = std::abs(q.x) < hl && std::abs(q.y) < hw;
  if (std::hypot(d.x, d.y) <= 0.0 || q_inside) return nearest_edge(p.x, p.y, hl, hw);
  // Slab test of the segment q -> p: the face crossed last on the way in is the entry face.
  double enter_u = -std::numeric_limits<double>::infinity(), enter_w = enter_u;
  if (d.x != 0.0) {
    enter_u = std::min((-hl - q.x) / d.x, (hl - q.x) / d.x);
  } else if (std::abs(q.x) > hl) {
    return nearest_edge(p.x, p.y, hl, hw);
  }
  if (d.y != 0.0) {
    enter_w = std::min((-hw - q.y) / d.y, (hw - q.y) / d.y);
  } else if (std::abs(q.y) > hw) {
    return nearest_edge(p.x, p.y, hl, hw);
  }
  if (enter_u >= enter_w) return d.x > 0.0 ? ContactClass::kRear : ContactClass::kFront;
  return ContactClass::kSide;
}

double time_to_collision(const OrientedBox& a, double speed_a, const OrientedBox& b, double speed_b,
                         double horizon, double step) {
  const double reach = (std::abs(speed_a) + std::abs(speed_b)) * horizon +
                       0.5 * (std::hypot(a.length, a.width) + std::hypot(b.length, b.width));
  if (std::hypot(a.cx - b.cx, a.cy - b.cy) > reach) return kNaN;
  const auto steps = static_cast<int>(std::floor(horizon / step + 1e-9));
  const double ax = speed_a * std::cos(a.heading), ay = speed_a * std::sin(a.heading);
  const double bx = speed_b * std::cos(b.heading), by = speed_b * std::sin(b.heading);
  for (int i = 1; i <= steps; ++i) {
    const double t = i * step;
    OrientedBox pa = a, pb = b;
    pa.cx += ax * t;
    pa.cy += ay * t;
    pb.cx += bx * t;
    pb.cy += by * t;
    if (boxes_intersect(pa, pb)) return t;
  }
  return kNaN;
}

namespace {

// Per step: the ego's footprint, its extent in l, whether it is inside one lane, whether the ego
// stands (at the step and the one before).
struct EgoSteps {
  std::vector<OrientedBox> boxes;
  std::vector<double> s, l_lo, l_hi;
  std::vector<double> road_excursion;  ///< road_excursion of each step's footprint [m]
  std::vector<bool> in_lane, stopped;
};

EgoSteps ego_steps(const Scenario& scenario, const EvalParams& ev,
                   const std::vector<EgoRecord>& ego) {
  const std::size_t n = ego.size();
  EgoSteps out;
  out.boxes.resize(n);
  out.s.resize(n);
  out.l_lo.resize(n);
  out.l_hi.resize(n);
  out.road_excursion.resize(n);
  out.in_lane.resize(n);
  out.stopped.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const EgoRecord& e = ego[k];
    out.boxes[k] = ego_box(scenario.ego, e);
    double lo = 0.0, hi = 0.0;
    footprint_l_range(scenario.reference_line, out.boxes[k], lo, hi);
    out.l_lo[k] = lo;
    out.l_hi[k] = hi;
    out.s[k] = e.s;
    out.road_excursion[k] = road_excursion(scenario.road, scenario.reference_line, out.boxes[k]);
    out.in_lane[k] = scenario.road.inside_one_lane(e.s, lo, hi);
    out.stopped[k] =
        e.speed <= ev.stopped_speed && (k == 0 || ego[k - 1].speed <= ev.stopped_speed);
  }
  return out;
}

// The share of steps within a bound and the largest amount beyond it.
struct Compliance {
  double share = SafetyMetrics::kUndefined;
  double beyond_max = 0.0;
};

// The footprint inside the road's edges (EgoSteps::road_excursion); the largest excursion [m].
Compliance drivable_area_compliance(const EgoSteps& steps) {
  const std::size_t n = steps.boxes.size();
  Compliance out;
  int on_road = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double excursion = steps.road_excursion[k];
    out.beyond_max = std::max(out.beyond_max, excursion);
    on_road += excursion <= kRoundOff;
  }
  out.share = static_cast<double>(on_road) / static_cast<double>(n);
  return out;
}

// The speed at or below the road's limit where the ego is (speed_qp.v_max where the road gives
// none); the largest excess [m/s].
Compliance speed_limit_compliance(const std::vector<EgoRecord>& ego, const RoadSpec& road, double v_max) {
  const std::size_t n = ego.size();
  Compliance out;
  int within_limit = 0;
  for (const EgoRecord& e : ego) {
    const double excess = e.speed - road.speed_limit_at(e.s, v_max);
    out.beyond_max = std::max(out.beyond_max, excess);
    within_limit += excess <= kRoundOff;
  }
  out.share = static_cast<double>(within_limit) / static_cast<double>(n);
  return out;
}

// The obstacles' records: one per step and obstacle, in scenario order within each step.
struct ObstacleRecords {
  const std::vector<ObstacleRecord>& records;
  std::size_t m;  // obstacles
  const ObstacleRecord& at(std::size_t k, std::size_t j) const { return records[k * m + j]; }
};

// The collision with obstacle j (spec) that starts at step k, classified there; t_end and steps
// are left to the caller.
CollisionEvent classify_collision(const ObstacleSpec& spec, const EvalParams& ev,
                                  const std::vector<EgoRecord>& ego, const EgoSteps& steps,
                                  const ObstacleRecords& records, std::size_t k, std::size_t j) {
  const ObstacleRecord& o = records.at(k, j);
  // An obstacle that has just appeared has no step before: it is its own previous state.
  const bool has_prev = k > 0 && records.at(k - 1, j).present;
  const ObstacleRecord& prev = has_prev ? records.at(k - 1, j) : o;
  CollisionEvent ev_out;
  ev_out.obstacle = o.id;
  ev_out.kind = o.kind;
  ev_out.t_start = o.t;
  ev_out.ego_speed = ego[k].speed;
  ev_out.obstacle_speed = o.speed;
  ev_out.ego_stopped = steps.stopped[k];
  ev_out.ego_in_lane = steps.in_lane[k];
  const bool standing = spec.motion == MotionKind::kStatic ||
                        (o.speed <= ev.stopped_speed && prev.speed <= ev.stopped_speed);
  if (standing) {
    ev_out.contact = ContactClass::kStatic;
    ev_out.at_fault = true;
  } else {
    const OrientedBox ob = obstacle_box(o);
    Vec2 moved{0.0, 0.0};
    if (has_prev) {
      const Vec2 now = to_local(steps.boxes[k], {o.x, o.y});
      const Vec2 before = to_local(steps.boxes[k - 1], {prev.x, prev.y});
      moved = {now.x - before.x, now.y - before.y};
    }
    ev_out.contact = contact_side(steps.boxes[k], contact_point(steps.boxes[k], ob), moved);
    ev_out.at_fault =
        !ev_out.ego_stopped && (ev_out.contact == ContactClass::kFront ||
                                (ev_out.contact == ContactClass::kSide && !ev_out.ego_in_lane));
  }
  return ev_out;
}

// Per step, per obstacle: whether an at-fault collision starts there.
using AtFaultStarts = std::vector<std::vector<bool>>;

// The collision events, each classified at its first contact step; obstacle by obstacle, not yet
// in order of first contact.
std::vector<CollisionEvent> collision_events(const Scenario& scenario, const EvalParams& ev,
                                             const std::vector<EgoRecord>& ego,
                                             const EgoSteps& steps, const ObstacleRecords& records,
                                             AtFaultStarts& at_fault_start) {
  const std::size_t n = ego.size(), m = records.m;
  std::vector<CollisionEvent> out;
  for (std::size_t j = 0; j < m; ++j) {
    const ObstacleSpec& spec = scenario.obstacles[j];
    for (std::size_t k = 0; k < n; ++k) {
      if (!records.at(k, j).present || records.at(k, j).distance > 0.0) continue;
      CollisionEvent ev_out = classify_collision(spec, ev, ego, steps, records, k, j);
      at_fault_start[k][j] = ev_out.at_fault;
      std::size_t last = k;
      while (last + 1 < n && records.at(last + 1, j).present && records.at(last + 1, j).distance <= 0.0) {
        ++last;
      }
      ev_out.t_end = records.at(last, j).t;
      ev_out.steps = static_cast<int>(last - k + 1);
      out.push_back(ev_out);
      k = last;
    }
  }
  return out;
}

// The events in order of first contact, and the counts of the at-fault ones.
void record_collisions(std::vector<CollisionEvent> events, SafetyMetrics& out) {
  out.collisions = std::move(events);
  std::stable_sort(
      out.collisions.begin(), out.collisions.end(),
      [](const CollisionEvent& a, const CollisionEvent& b) { return a.t_start < b.t_start; });
  for (const CollisionEvent& c : out.collisions) {
    ++out.collision_events;
    if (!c.at_fault) continue;
    ++out.at_fault_collisions;
    out.at_fault_static_collisions += c.contact == ContactClass::kStatic;
    if (std::find(out.at_fault_obstacles.begin(), out.at_fault_obstacles.end(), c.obstacle) ==
        out.at_fault_obstacles.end()) {
      out.at_fault_obstacles.push_back(c.obstacle);
    }
  }
}

// Least time to collision.
struct LeastTtc {
  double ttc = SafetyMetrics::kUndefined;  // [s]; NaN: never within the horizon
  double t = SafetyMetrics::kUndefined;    // the step [s]
  std::string obstacle;
};

LeastTtc least_time_to_collision(const Scenario& scenario, const Params& params,
                                 const std::vector<EgoRecord>& ego, const EgoSteps& steps,
                                 const ObstacleRecords& records,
                                 const AtFaultStarts& at_fault_start) {
  const std::size_t n = ego.size(), m = records.m;
  const EvalParams& ev = params.eval;
  LeastTtc out;
  const double rear_axle = 0.5 * std::min(params.tracking.wheelbase, scenario.ego.length);
  auto take = [&](double ttc, double t, const std::string& id) {
    if (std::isfinite(ttc) && !(ttc >= out.ttc)) {
      out.ttc = ttc;
      out.t = t;
      out.obstacle = id;
    }
  };
  for (std::size_t k = 0; k < n; ++k) {
    const EgoRecord& e = ego[k];
    for (std::size_t j = 0; j < m; ++j) {
      if (at_fault_start[k][j]) take(0.0, e.t, records.at(k, j).id);
    }
    if (e.speed <= ev.stopped_speed) continue;
    for (std::size_t j = 0; j < m; ++j) {
      const ObstacleRecord& o = records.at(k, j);
      if (!o.present || o.distance <= 0.0) continue;
      const double angle = bearing(steps.boxes[k], rear_axle, {o.x, o.y});
      const bool relevant =
          angle < ev.ttc_ahead_angle || (!steps.in_lane[k] && angle <= ev.ttc_behind_angle);
      if (!relevant) continue;
      take(time_to_collision(steps.boxes[k], e.speed, obstacle_box(o), o.speed, ev.ttc_horizon,
                             ev.ttc_step),
           e.t, o.id);
    }
  }
  return out;
}

}  // namespace

double drivable_area_share(const Scenario& scenario, const EvalParams& ev,
                           const std::vector<EgoRecord>& ego) {
  if (ego.empty()) return SafetyMetrics::kUndefined;
  return drivable_area_compliance(ego_steps(scenario, ev, ego)).share;
}

SafetyMetrics compute_safety_metrics(const Scenario& scenario, const Params& params,
                                     const SimulationResult& result) {
  SafetyMetrics out;
  out.speed_limit = scenario.road.speed_limit_max(params.speed_qp.v_max);
  const std::size_t n = result.ego.size(), m = scenario.obstacles.size();
  if (n == 0) return out;
  const EvalParams& ev = params.eval;

  const EgoSteps steps = ego_steps(scenario, ev, result.ego);
  const Compliance drivable = drivable_area_compliance(steps);
  out.drivable_excursion_max = drivable.beyond_max;
  out.drivable_area_share = drivable.share;
  const Compliance speed = speed_limit_compliance(result.ego, scenario.road, params.speed_qp.v_max);
  out.speed_excess_max = speed.beyond_max;
  out.speed_limit_share = speed.share;
  if (m == 0 || result.obstacles.size() != n * m) return out;
  const ObstacleRecords records{result.obstacles, m};

  AtFaultStarts at_fault_start(n, std::vector<bool>(m, false));
  record_collisions(collision_events(scenario, ev, result.ego, steps, records, at_fault_start),
                    out);
  const LeastTtc ttc =
      least_time_to_collision(scenario, params, result.ego, steps, records, at_fault_start);
  out.ttc_min = ttc.ttc;
  out.ttc_min_t = ttc.t;
  out.ttc_min_obstacle = ttc.obstacle;
  return out;
}

nlohmann::json safety_to_json(const SafetyMetrics& s) {
  nlohmann::json events = nlohmann::json::array();
  for (const CollisionEvent& c : s.collisions) {
    events.push_back({{"obstacle", c.obstacle},
                      {"kind", std::string(kind_name(c.kind))},
                      {"t_start_s", c.t_start},
                      {"t_end_s", c.t_end},
                      {"steps", c.steps},
                      {"class", std::string(to_string(c.contact))},
                      {"at_fault", c.at_fault},
                      {"ego_stopped", c.ego_stopped},
                      {"ego_in_lane", c.ego_in_lane},
                      {"ego_speed_mps", c.ego_speed},
                      {"obstacle_speed_mps", c.obstacle_speed}});
  }
  return {{"collision_events", s.collision_events},
          {"at_fault_collisions", s.at_fault_collisions},
          {"at_fault_static_collisions", s.at_fault_static_collisions},
          {"at_fault_obstacles", s.at_fault_obstacles},
          {"collisions", events},
          {"ttc_min_s", json_number(s.ttc_min)},
          {"ttc_min_at_s", json_number(s.ttc_min_t)},
          {"ttc_min_obstacle", s.ttc_min_obstacle},  // "" when ttc_min_s is null
          {"drivable_area_share", json_number(s.drivable_area_share)},
          {"drivable_excursion_max_m", s.drivable_excursion_max},
          {"speed_limit_mps", s.speed_limit},
          {"speed_limit_share", json_number(s.speed_limit_share)},
          {"speed_excess_max_mps", s.speed_excess_max}};
}

SafetyMetrics safety_from_json(const nlohmann::json& j) {
  SafetyMetrics s;
  for (const auto& e : j.value("collisions", nlohmann::json::array())) {
    CollisionEvent c;
    c.obstacle = e.value("obstacle", "");
    c.kind = kind_from(e.value("kind", ""));
    c.t_start = json_number_or_nan(e, "t_start_s");
    c.t_end = json_number_or_nan(e, "t_end_s");
    c.steps = e.value("steps", 0);
    c.contact = class_from(e.value("class", ""));
    c.at_fault = e.value("at_fault", false);
    c.ego_stopped = e.value("ego_stopped", false);
    c.ego_in_lane = e.value("ego_in_lane", true);
    c.ego_speed = json_number_or_nan(e, "ego_speed_mps");
    c.obstacle_speed = json_number_or_nan(e, "obstacle_speed_mps");
    s.collisions.push_back(c);
  }
  s.collision_events = j.value("collision_events", 0);
  s.at_fault_collisions = j.value("at_fault_collisions", 0);
  s.at_fault_static_collisions = j.value("at_fault_static_collisions", 0);
  for (const auto& id : j.value("at_fault_obstacles", nlohmann::json::array())) {
    if (id.is_string()) s.at_fault_obstacles.push_back(id.get<std::string>());
  }
  s.ttc_min = json_number_or_nan(j, "ttc_min_s");
  s.ttc_min_t = json_number_or_nan(j, "ttc_min_at_s");
  if (j.contains("ttc_min_obstacle") && j["ttc_min_obstacle"].is_string()) {
    s.ttc_min_obstacle = j["ttc_min_obstacle"].get<std::string>();
  }
  s.drivable_area_share = json_number_or_nan(j, "drivable_area_share");
  s.drivable_excursion_max = json_number_or_nan(j, "drivable_excursion_max_m");
  s.speed_limit = json_number_or_nan(j, "speed_limit_mps");
  s.speed_limit_share = json_number_or_nan(j, "speed_limit_share");
  s.speed_excess_max = json_number_or_nan(j, "speed_excess_max_mps");
  return s;
}

}  // namespace apfplan
