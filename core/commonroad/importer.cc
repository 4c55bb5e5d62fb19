// CommonRoad XML -> apfplan.scenario/1 (importer.h). Each part of the file has its reader;
// they throw XmlError at the offending element, and import_commonroad turns that into the
// one-line Error "SOURCE: ELEMENT_PATH: message".

#include "core/commonroad/importer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <set>

#include "core/common/file_io.h"
#include "core/geometry/frenet.h"
#include "core/scenario/point_road.h"

namespace apfplan {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::size_t kMaxXmlBytes = 64u << 20;
// Centre-line points closer than this to the last one kept are dropped: map polylines come
// with near-duplicate vertices (NGSIM US-101: 1.4 cm apart) that carry no shape.
constexpr double kThinSpacing = 0.5;  // [m]
// Lane edges are sampled along the smoothed line this often.
constexpr double kEdgeSpacing = 1.0;  // [m]
// Obstacles farther than this from the route (|l|) are left out (the format's limit).
constexpr double kMaxOffset = 50.0;  // [m]
// Masses by kind (CommonRoad gives none; the APF's equivalent mass, Eq. 6, needs one):
// reading, typical values.
constexpr double kMassVehicle = 1500.0, kMassTruck = 12000.0, kMassMotorcycle = 250.0,
                 kMassBicycle = 90.0, kMassPedestrian = 75.0, kMassBarrier = 1000.0;  // [kg]

struct XmlError {
  std::string path, message;
};

// ---- element paths: /commonRoad/lanelet[@id='31']/leftBound/point[3]

std::string path_of(pugi::xml_node n) {
  std::vector<std::string> parts;
  for (; n && n.type() == pugi::node_element; n = n.parent()) {
    std::string part = n.name();
    if (const auto id = n.attribute("id")) {
      part += "[@id='" + std::string(id.value()) + "']";
    } else if (const auto ref = n.attribute("ref")) {
      part += "[@ref='" + std::string(ref.value()) + "']";
    } else {
      int index = 0, count = 0;
      for (pugi::xml_node s = n.parent().child(n.name()); s; s = s.next_sibling(n.name())) {
        ++count;
        if (s == n) index = count;
      }
      if (count > 1) part += "[" + std::to_string(index) + "]";
    }
    parts.push_back(part);
  }
  std::string out;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) out += "/" + *it;
  return out.empty() ? "/" : out;
}

[[noreturn]] void fail(pugi::xml_node n, std::string message) {
  throw XmlError{path_of(n), std::move(message)};
}

[[noreturn]] void fail_attr(pugi::xml_node n, std::string_view attr, std::string message) {
  throw XmlError{path_of(n) + "/@" + std::string(attr), std::move(message)};
}

pugi::xml_node child(pugi::xml_node n, const char* name) {
  const pugi::xml_node c = n.child(name);
  if (!c) fail(n, std::string("missing <") + name + ">");
  return c;
}

std::string trimmed(std::string_view text) {
  const auto b = text.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(b, e - b + 1));
}

double number(pugi::xml_node n) {
  const std::string text = trimmed(n.child_value());
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size()) {
    fail(n, "expected a number (got \"" + text.substr(0, 40) + "\")");
  }
  if (!std::isfinite(v)) fail(n, "expected a finite number (got " + text.substr(0, 40) + ")");
  return v;
}

double positive(pugi::xml_node n) {
  const double v = number(n);
  if (!(v > 0.0)) fail(n, "must be > 0 (got " + trimmed(n.child_value()) + ")");
  return v;
}

// <orientation><exact>v</exact></orientation> and the like.
double exact(pugi::xml_node n) {
  if (const auto e = n.child("exact")) return number(e);
  if (n.child("intervalStart")) fail(n, "an interval here is not supported (an exact value is needed)");
  fail(n, "missing <exact>");
}

std::array<double, 2> interval(pugi::xml_node n) {
  if (const auto e = n.child("exact")) {
    const double v = number(e);
    return {v, v};
  }
  const double lo = number(child(n, "intervalStart"));
  const double hi = number(child(n, "intervalEnd"));
  if (!(hi >= lo)) fail(n.child("intervalEnd"), "interval end below its start");
  return {lo, hi};
}

std::array<double, 2> point_of(pugi::xml_node p) { return {number(child(p, "x")), number(child(p, "y"))}; }

using Polyline = std::vector<std::array<double, 2>>;

Polyline points_of(pugi::xml_node n) {
  Polyline out;
  for (pugi::xml_node p = n.child("point"); p; p = p.next_sibling("point")) out.push_back(point_of(p));
  return out;
}

// ---- lanelets

struct Neighbour {
  std::string id;
  bool same = true;
  pugi::xml_node node;
};

struct Lanelet {
  std::string id;
  pugi::xml_node node;
  Polyline left, right, centre;
  std::vector<std::string> successors;
  std::optional<Neighbour> adj_left, adj_right;
};

std::optional<Neighbour> read_neighbour(pugi::xml_node n, const char* name) {
  const pugi::xml_node a = n.child(name);
  if (!a) return std::nullopt;
  Neighbour nb;
  nb.node = a;
  nb.id = a.attribute("ref").value();
  if (nb.id.empty()) fail(a, "missing attribute ref");
  const std::string dir = a.attribute("drivingDir").value();
  if (dir != "same" && dir != "opposite") {
    fail_attr(a, "drivingDir", "must be same or opposite (got '" + dir + "')");
  }
  nb.same = dir == "same";
  return nb;
}

std::map<std::string, Lanelet> read_lanelets(pugi::xml_node root) {
  std::map<std::string, Lanelet> out;
  for (pugi::xml_node n = root.child("lanelet"); n; n = n.next_sibling("lanelet")) {
    Lanelet l;
    l.node = n;
    l.id = n.attribute("id").value();
    if (l.id.empty()) fail(n, "missing attribute id");
    const pugi::xml_node lb = n.child("leftBound"), rb = n.child("rightBound");
    if (!lb) fail(n, "missing <leftBound>");
    if (!rb) fail(n, "missing <rightBound>");
    l.left = points_of(lb);
    l.right = points_of(rb);
    if (l.left.size() < 2) fail(lb, std::to_string(l.left.size()) + " points, a bound needs at least 2");
    if (l.right.size() != l.left.size()) {
      fail(lb, std::to_string(l.left.size()) + " points, rightBound has " + std::to_string(l.right.size()));
    }
    for (std::size_t i = 0; i < l.left.size(); ++i) {
      l.centre.push_back({0.5 * (l.left[i][0] + l.right[i][0]), 0.5 * (l.left[i][1] + l.right[i][1])});
    }
    for (pugi::xml_node s = n.child("successor"); s; s = s.next_sibling("successor")) {
      const std::string ref = s.attribute("ref").value();
      if (ref.empty()) fail(s, "missing attribute ref");
      l.successors.push_back(ref);
    }
    l.adj_left = read_neighbour(n, "adjacentLeft");
    l.adj_right = read_neighbour(n, "adjacentRight");
    if (!out.emplace(l.id, l).second) fail_attr(n, "id", "duplicate lanelet id '" + l.id + "'");
  }
  // Every reference must name a lanelet.
  for (const auto& [id, l] : out) {
    for (const char* name : {"successor", "predecessor", "adjacentLeft", "adjacentRight"}) {
      for (pugi::xml_node r = l.node.child(name); r; r = r.next_sibling(name)) {
        const std::string ref = r.attribute("ref").value();
        if (!out.count(ref)) fail(r, std::string(name) + " refers to lanelet '" + ref + "', which does not exist");
      }
    }
  }
  return out;
}

bool polygon_contains(const Polyline& poly, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a[1] > y) != (b[1] > y) && x < a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1])) inside = !inside;
  }
  return inside;
}

Polyline outline(const Lanelet& l) {
  Polyline poly = l.left;
  poly.insert(poly.end(), l.right.rbegin(), l.right.rend());
  return poly;
}

double polyline_distance(const Polyline& line, double x, double y, double* direction = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const double ex = line[i + 1][0] - line[i][0], ey = line[i + 1][1] - line[i][1];
    const double len2 = ex * ex + ey * ey;
    const double f = len2 > 0 ? std::clamp(((x - line[i][0]) * ex + (y - line[i][1]) * ey) / len2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(x - line[i][0] - f * ex, y - line[i][1] - f * ey);
    if (d < best) {
      best = d;
      if (direction) *direction = std::atan2(ey, ex);
    }
  }
  return best;
}

// The lanelet holding (x, y): of those whose outline contains it, the one whose centre line
// runs closest to the heading, then nearest.
const Lanelet& start_lanelet(const std::map<std::string, Lanelet>& lanelets, double x, double y,
                             double heading, pugi::xml_node position) {
  const Lanelet* best = nullptr;
  double best_score = std::numeric_limits<double>::infinity();
  const Lanelet* nearest = nullptr;
  double nearest_d = std::numeric_limits<double>::infinity();
  for (const auto& [id, l] : lanelets) {
    double direction = 0.0;
    const double d = polyline_distance(l.centre, x, y, &direction);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = &l;
    }
    if (!polygon_contains(outline(l), x, y)) continue;
    const double score = std::abs(std::remainder(direction - heading, 2 * kPi)) * 10.0 + d;
    if (score < best_score) {
      best_score = score;
      best = &l;
    }
  }
  if (best == nullptr) {
    fail(position, "the initial position (" + std::to_string(x) + ", " + std::to_string(y) +
                       ") lies on no lanelet" +
                       (nearest ? " (nearest: lanelet '" + nearest->id + "', " + std::to_string(nearest_d) + " m from its centre line)" : ""));
  }
  return *best;
}

std::vector<const Lanelet*> route_from(const std::map<std::string, Lanelet>& lanelets, const Lanelet& start) {
  std::vector<const Lanelet*> route = {&start};
  std::set<std::string> seen = {start.id};
  for (const Lanelet* l = &start; !l->successors.empty();) {
    if (l->successors.size() > 1) {
      std::string names;
      for (const auto& s : l->successors) names += (names.empty() ? "" : ", ") + s;
      fail(l->node, "junction: lanelet '" + l->id + "' has " + std::to_string(l->successors.size()) +
                        " successors (" + names + "); the route must be a single road");
    }
    const Lanelet& next = lanelets.at(l->successors.front());
    if (!seen.insert(next.id).second) {
      fail(l->node.child("successor"), "successor cycle: lanelet '" + l->id + "' leads back to lanelet '" + next.id + "' on the route");
    }
    route.push_back(&next);
    l = &next;
  }
  return route;
}

// The same-direction neighbours of a lanelet on one side, nearest first; an opposite one is
// refused.
std::vector<const Lanelet*> side_chain(const std::map<std::string, Lanelet>& lanelets, const Lanelet& l, bool left) {
  std::vector<const Lanelet*> chain;
  std::set<std::string> seen = {l.id};
  for (const Lanelet* at = &l;;) {
    const auto& nb = left ? at->adj_left : at->adj_right;
    if (!nb) break;
    if (!nb->same) {
      fail(nb->node, std::string("opposite-direction neighbour: lanelet '") + nb->id + "' beside lanelet '" +
                         at->id + "' drives the other way (roads with oncoming lanes are not supported)");
    }
    if (!seen.insert(nb->id).second) break;
    at = &lanelets.at(nb->id);
    chain.push_back(at);
  }
  return chain;
}

// ---- obstacles

struct ObstacleType {
  std::string kind;
  double mass = 0.0;
  bool force_static = false;
  bool skip = false;
};

ObstacleType map_type(pugi::xml_node type_node) {
  const std::string t = trimmed(type_node.child_value());
  if (t == "car" || t == "taxi" || t == "priorityVehicle" || t == "vehicle") return {"vehicle", kMassVehicle};
  if (t == "motorcycle") return {"vehicle", kMassMotorcycle};
  if (t == "truck" || t == "bus") return {"truck", kMassTruck};
  if (t == "bicycle") return {"bicycle", kMassBicycle};
  if (t == "pedestrian") return {"pedestrian", kMassPedestrian};
  if (t == "parkedVehicle") return {"vehicle", kMassVehicle, true};
  if (t == "constructionZone") return {"barrier", kMassBarrier, true};
  if (t == "roadBoundary" || t == "building" || t == "pillar" || t == "median") return {"", 0.0, true, true};
  if (t == "train" || t == "unknown") fail(type_node, "obstacle type '" + t + "' is not supported");
  fail(type_node, "unknown obstacle type '" + t.substr(0, 40) +
                      "' (expected car, truck, bus, motorcycle, bicycle, pedestrian, parkedVehicle, ...)");
}

// A shape as a rectangle in the obstacle's frame: size, centre offset and orientation.
struct Footprint {
  double length = 0.0, width = 0.0, dx = 0.0, dy = 0.0, dheading = 0.0;
};

Footprint read_shape(pugi::xml_node shape, const std::string& source, std::vector<std::string>& warnings) {
  Footprint f;
  int count = 0;
  for (pugi::xml_node c = shape.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element) ++count;
  }
  if (count != 1) fail(shape, "expected one rectangle, circle or polygon (got " + std::to_string(count) + " shapes)");
  if (const auto r = shape.child("rectangle")) {
    f.length = positive(child(r, "length"));
    f.width = positive(child(r, "width"));
    if (const auto o = r.child("orientation")) f.dheading = number(o);
    if (const auto c = r.child("center")) {
      f.dx = number(child(c, "x"));
      f.dy = number(child(c, "y"));
    }
    return f;
  }
  if (const auto c = shape.child("circle")) {
    const double radius = positive(child(c, "radius"));
    f.length = f.width = 2.0 * radius;
    if (const auto ctr = c.child("center")) {
      f.dx = number(child(ctr, "x"));
      f.dy = number(child(ctr, "y"));
    }
    warnings.push_back(source + ": " + path_of(c) + ": circle taken as its bounding square");
    return f;
  }
  if (const auto p = shape.child("polygon")) {
    const Polyline pts = points_of(p);
    if (pts.size() < 3) fail(p, "a polygon needs at least 3 points (got " + std::to_string(pts.size()) + ")");
    double x0 = pts[0][0], x1 = x0, y0 = pts[0][1], y1 = y0;
    for (const auto& q : pts) {
      x0 = std::min(x0, q[0]);
      x1 = std::max(x1, q[0]);
      y0 = std::min(y0, q[1]);
      y1 = std::max(y1, q[1]);
    }
    if (!(x1 > x0 && y1 > y0)) fail(p, "a polygon with no area");
    f.length = x1 - x0;
    f.width = y1 - y0;
    f.dx = 0.5 * (x0 + x1);
    f.dy = 0.5 * (y0 + y1);
    warnings.push_back(source + ": " + path_of(p) + ": polygon taken as its bounding rectangle");
    return f;
  }
  fail(shape.first_child(), std::string("unsupported shape <") + shape.first_child().name() + ">");
}

struct XmlState {
  long long step = 0;
  double x = 0.0, y = 0.0, heading = 0.0, speed = 0.0;
};

XmlState read_state(pugi::xml_node st, bool need_velocity) {
  XmlState s;
  const pugi::xml_node pos = child(st, "position");
  const pugi::xml_node p = pos.child("point");
  if (!p) fail(pos, "expected an exact <point> (uncertain positions are not supported)");
  const auto xy = point_of(p);
  s.x = xy[0];
  s.y = xy[1];
  s.heading = exact(child(st, "orientation"));
  const pugi::xml_node time = child(st, "time");
  s.step = static_cast<long long>(std::llround(exact(time)));
  if (exact(time) != static_cast<double>(s.step)) fail(time, "a time step must be an integer");
  if (const auto v = st.child("velocity")) {
    s.speed = exact(v);
  } else if (need_velocity) {
    fail(st, "missing <velocity>");
  }
  return s;
}

double wrap(double a) { return std::remainder(a, 2 * kPi); }

// ---- the document

struct Importer {
  std::string source;
  std::vector<std::string> warnings;

  nlohmann::json run(const pugi::xml_node root, const std::string& wanted_problem);
};

nlohmann::json xy_array(const Polyline& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& q : p) a.push_back({q[0], q[1]});
  return a;
}

Polyline thin(const Polyline& in) {
  Polyline out;
  for (const auto& p : in) {
    if (!out.empty() && std::hypot(p[0] - out.back()[0], p[1] - out.back()[1]) < kThinSpacing) continue;
    out.push_back(p);
  }
  // Keep the true end: it replaces the last kept point when that is too close.
  if (out.size() >= 2 && (out.back() != in.back())) {
    if (std::hypot(in.back()[0] - out.back()[0], in.back()[1] - out.back()[1]) < kThinSpacing) out.pop_back();
    out.push_back(in.back());
  }
  return out;
}

nlohmann::json Importer::run(const pugi::xml_node root, const std::string& wanted_problem) {
  if (std::string(root.name()) != "commonRoad") {
    fail(root, std::string("the root element must be <commonRoad> (got <") + root.name() + ">)");
  }
  const std::string version = root.attribute("commonRoadVersion").value();
  if (version != "2018b" && version != "2020a") {
    fail_attr(root, "commonRoadVersion", "format '" + version.substr(0, 20) + "' is not supported (2018b or 2020a)");
  }
  const pugi::xml_attribute dt_attr = root.attribute("timeStepSize");
  double dt = 0.0;
  {
    const std::string text = dt_attr.value();
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), dt);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !(dt > 0.0) || !std::isfinite(dt)) {
      fail_attr(root, "timeStepSize", "must be a time step > 0 s (got '" + text.substr(0, 20) + "')");
    }
  }
  std::string benchmark = root.attribute("benchmarkID").value();
  if (benchmark.empty()) fail_attr(root, "benchmarkID", "missing (the scenario id)");

  const auto lanelets = read_lanelets(root);
  if (lanelets.empty()) fail(root, "no <lanelet>");

  // Planning problem.
  pugi::xml_node problem;
  for (pugi::xml_node p = root.child("planningProblem"); p; p = p.next_sibling("planningProblem")) {
    if (wanted_problem.empty() || wanted_problem == p.attribute("id").value()) {
      problem = p;
      break;
    }
  }
  if (!problem) {
    fail(root, wanted_problem.empty() ? "no <planningProblem>" : "no <planningProblem> with id '" + wanted_problem + "'");
  }
  const std::string problem_id = problem.attribute("id").value();
  if (problem_id.empty()) fail(problem, "missing attribute id");
  const pugi::xml_node initial = child(problem, "initialState");
  const XmlState ego = read_state(initial, true);
  if (ego.speed < 0.0) fail(child(initial, "velocity"), "a reversing ego (velocity < 0) is not supported");

  // Route and lanes.
  const Lanelet& start = start_lanelet(lanelets, ego.x, ego.y, ego.heading, child(initial, "position"));
  const std::vector<const Lanelet*> route = route_from(lanelets, start);
  std::size_t lanes_left = std::numeric_limits<std::size_t>::max(), lanes_right = lanes_left;
  std::vector<std::vector<const Lanelet*>> lefts, rights;
  for (const Lanelet* l : route) {
    lefts.push_back(side_chain(lanelets, *l, true));
    rights.push_back(side_chain(lanelets, *l, false));
    lanes_left = std::min(lanes_left, lefts.back().size());
    lanes_right = std::min(lanes_right, rights.back().size());
  }
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (lefts[i].size() > lanes_left || rights[i].size() > lanes_right) {
      warnings.push_back(source + ": " + path_of(route[i]->node) + ": " + std::to_string(lefts[i].size()) +
                         " lanes left and " + std::to_string(rights[i].size()) +
                         " right of the route here; kept " + std::to_string(lanes_left) + " and " +
                         std::to_string(lanes_right) + ", the lanes beside every route lanelet");
    }
  }
  lanes_left = std::min<std::size_t>(lanes_left, 10);
  lanes_right = std::min<std::size_t>(lanes_right, 10);

  Polyline centre;
  for (const Lanelet* l : route) {
    for (const auto& p : l->centre) {
      if (!centre.empty() && std::hypot(p[0] - centre.back()[0], p[1] - centre.back()[1]) < 1e-6) continue;
      centre.push_back(p);
    }
  }
  const Polyline reference = thin(centre);
  auto line_result = smooth_reference_points(reference);
  if (!line_result) fail(start.node, "the route's centre line: " + line_result.error().message);
  const ReferenceLine& line = *line_result;

  // Lane edges: each edge's bound polylines (one per route lanelet), projected onto the line.
  const std::size_t edge_count = lanes_left + lanes_right + 2;
  std::vector<std::vector<std::array<double, 2>>> edge_sl(edge_count);  // (s, l) samples
  for (std::size_t i = 0; i < route.size(); ++i) {
    std::vector<const Polyline*> bounds(edge_count);
    bounds[lanes_right] = &route[i]->right;
    bounds[lanes_right + 1] = &route[i]->left;
    for (std::size_t k = 0; k < lanes_right; ++k) bounds[lanes_right - 1 - k] = &rights[i][k]->right;
    for (std::size_t k = 0; k < lanes_left; ++k) bounds[lanes_right + 2 + k] = &lefts[i][k]->left;
    for (std::size_t e = 0; e < edge_count; ++e) {
      for (const auto& p : *bounds[e]) {
        double s = 0.0, l = 0.0;
        xy_to_frenet(line, p[0], p[1], s, l);
        edge_sl[e].push_back({s, l});
      }
    }
  }
  for (auto& samples : edge_sl) {
    std::stable_sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  }
  const auto edge_at = [](const std::vector<std::array<double, 2>>& samples, double s) {
    auto it = std::lower_bound(samples.begin(), samples.end(), s,
                               [](const std::array<double, 2>& p, double v) { return p[0] < v; });
    if (it == samples.begin()) return samples.front()[1];
    if (it == samples.end()) return samples.back()[1];
    const auto& b = *it;
    const auto& a = *std::prev(it);
    return b[0] - a[0] > 1e-9 ? a[1] + (b[1] - a[1]) * (s - a[0]) / (b[0] - a[0]) : b[1];
  };
  nlohmann::json lane_edges = nlohmann::json::array();
  const auto stations = static_cast<std::size_t>(std::ceil(line.length() / kEdgeSpacing));
  for (std::size_t k = 0; k <= stations; ++k) {
    const double s = std::min(line.length(), static_cast<double>(k) * kEdgeSpacing);
    nlohmann::json l = nlohmann::json::array();
    for (const auto& samples : edge_sl) l.push_back(edge_at(samples, s));
    lane_edges.push_back({{"s", s}, {"l", l}});
  }

  // Ego.
  double ego_s = 0.0, ego_l = 0.0;
  xy_to_frenet(line, ego.x, ego.y, ego_s, ego_l);
  const double ego_heading = wrap(ego.heading - line.at(ego_s).heading);

  // Goal.
  const pugi::xml_node goal_state = child(problem, "goalState");
  if (goal_state.next_sibling("goalState")) {
    warnings.push_back(source + ": " + path_of(problem) + ": several goal states; the first is kept");
  }
  nlohmann::json goal;
  const pugi::xml_node goal_time = child(goal_state, "time");
  const auto steps = interval(goal_time);
  if (steps[1] <= static_cast<double>(ego.step)) fail(goal_time, "the goal's time interval ends before the initial state");
  goal["time"] = {std::max(0.0, (steps[0] - ego.step) * dt), (steps[1] - ego.step) * dt};
  if (const auto v = goal_state.child("velocity")) goal["speed"] = interval(v);
  if (const auto o = goal_state.child("orientation")) goal["heading"] = interval(o);
  if (const auto pos = goal_state.child("position")) {
    nlohmann::json areas = nlohmann::json::array();
    for (pugi::xml_node a = pos.first_child(); a; a = a.next_sibling()) {
      if (a.type() != pugi::node_element) continue;
      const std::string kind = a.name();
      if (kind == "lanelet") {
        const std::string ref = a.attribute("ref").value();
        const auto it = lanelets.find(ref);
        if (it == lanelets.end()) fail(a, "refers to lanelet '" + ref + "', which does not exist");
        areas.push_back({{"name", "lanelet " + ref}, {"polygon", xy_array(outline(it->second))}});
      } else if (kind == "rectangle") {
        const double len = positive(child(a, "length")), wid = positive(child(a, "width"));
        const double o = a.child("orientation") ? number(a.child("orientation")) : 0.0;
        const auto c = a.child("center") ? point_of(a.child("center")) : std::array<double, 2>{0.0, 0.0};
        Polyline poly;
        for (const auto& [u, v] : {std::pair{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}}) {
          poly.push_back({c[0] + u * len * std::cos(o) - v * wid * std::sin(o), c[1] + u * len * std::sin(o) + v * wid * std::cos(o)});
        }
        areas.push_back({{"name", "rectangle"}, {"polygon", xy_array(poly)}});
      } else if (kind == "circle") {
        const auto c = a.child("center") ? point_of(a.child("center")) : std::array<double, 2>{0.0, 0.0};
        areas.push_back({{"name", "circle"}, {"circle", {c[0], c[1], positive(child(a, "radius"))}}});
      } else if (kind == "polygon") {
        const Polyline poly = points_of(a);
        if (poly.size() < 3) fail(a, "a polygon needs at least 3 points");
        areas.push_back({{"name", "polygon"}, {"polygon", xy_array(poly)}});
      } else {
        fail(a, "unsupported goal position <" + kind + ">");
      }
    }
    if (!areas.empty()) goal["areas"] = areas;
  }
  // Reading: the target speed is the initial speed clamped into the goal's velocity interval
  // shrunk by 10 % of its width on each side, so that the ego drives on as it came unless the
  // goal asks for another speed, and lands inside the interval rather than on its edge.
  double target = ego.speed;
  if (goal.contains("speed")) {
    const double lo = goal["speed"][0], hi = goal["speed"][1];
    const double margin = 0.1 * (hi - lo);
    target = std::clamp(target, lo + margin, hi - margin);
  }
  target = std::max(target, 0.5);

  // Obstacles.
  nlohmann::json obstacles = nlohmann::json::array();
  for (pugi::xml_node o = root.first_child(); o; o = o.next_sibling()) {
    const std::string tag = o.name();
    bool dynamic = false;
    if (tag == "obstacle") {
      if (version != "2018b") fail(o, "<obstacle> belongs to format 2018b (this file says " + version + ")");
      const std::string role = trimmed(child(o, "role").child_value());
      if (role != "static" && role != "dynamic") fail(child(o, "role"), "must be static or dynamic (got '" + role.substr(0, 20) + "')");
      dynamic = role == "dynamic";
    } else if (tag == "dynamicObstacle" || tag == "staticObstacle") {
      if (version == "2018b") fail(o, "<" + tag + "> belongs to format 2020a (this file says 2018b)");
      dynamic = tag == "dynamicObstacle";
    } else if (tag == "environmentObstacle" || tag == "phantomObstacle") {
      warnings.push_back(source + ": " + path_of(o) + ": left out (" + tag + ")");
      continue;
    } else {
      continue;
    }
    const std::string id = o.attribute("id").value();
    if (id.empty()) fail(o, "missing attribute id");
    const ObstacleType type = map_type(child(o, "type"));
    const Footprint shape = read_shape(child(o, "shape"), source, warnings);
    if (type.skip) {
      warnings.push_back(source + ": " + path_of(o) + ": left out (type " + trimmed(child(o, "type").child_value()) + ")");
      continue;
    }
    const pugi::xml_node init = child(o, "initialState");
    std::vector<XmlState> states = {read_state(init, false)};
    if (dynamic && !type.force_static) {
      if (const auto traj = o.child("trajectory")) {
        if (!traj.child("state")) fail(traj, "an empty trajectory (no <state>)");
        for (pugi::xml_node st = traj.child("state"); st; st = st.next_sibling("state")) {
          XmlState s = read_state(st, true);
          if (s.step <= states.back().step) {
            fail(child(st, "time"), "time steps out of order: step " + std::to_string(s.step) +
                                        " after step " + std::to_string(states.back().step));
          }
          states.push_back(s);
        }
      } else if (o.child("occupancySet")) {
        fail(o.child("occupancySet"), "occupancy-set predictions are not supported (a trajectory is needed)");
      }
    }
    // The footprint's centre: the state's position plus the shape's offset, turned by its heading.
    for (XmlState& s : states) {
      const double c = std::cos(s.heading), sn = std::sin(s.heading);
      s.x += c * shape.dx - sn * shape.dy;
      s.y += sn * shape.dx + c * shape.dy;
      s.heading = wrap(s.heading + shape.dheading);
      if (s.speed < 0.0) fail(init, "obstacle '" + id + "' reverses (velocity < 0), which is not supported");
    }
    std::vector<XmlState> kept;
    for (const XmlState& s : states) {
      if (s.step >= ego.step) kept.push_back(s);
    }
    if (kept.empty()) {
      warnings.push_back(source + ": " + path_of(o) + ": left out (its states end before the initial time step)");
      continue;
    }
    double s0 = 0.0, l0 = 0.0;
    xy_to_frenet(line, kept.front().x, kept.front().y, s0, l0);
    if (std::abs(l0) > kMaxOffset || s0 < 0.0 || s0 > line.length()) {
      if (kept.size() == 1 || !dynamic) {
        warnings.push_back(source + ": " + path_of(o) + ": left out (off the route: s = " + std::to_string(s0) +
                           " m, l = " + std::to_string(l0) + " m)");
        continue;
      }
    }
    nlohmann::json j = {{"id", id}, {"kind", type.kind}, {"length", shape.length},
                        {"width", shape.width}, {"mass", type.mass}};
    if (!dynamic || type.force_static) {
      j["motion"] = "static";
      j["s"] = s0;
      j["l"] = l0;
      j["heading"] = wrap(kept.front().heading - line.at(s0).heading);
    } else {
      j["motion"] = "trajectory";
      nlohmann::json traj = nlohmann::json::array();
      for (const XmlState& s : kept) {
        traj.push_back({(s.step - ego.step) * dt, s.x, s.y, s.heading, s.speed});
      }
      j["trajectory"] = traj;
    }
    obstacles.push_back(j);
  }

  // The map, for the figures.
  std::set<std::string> on_route;
  for (const Lanelet* l : route) on_route.insert(l->id);
  nlohmann::json shapes = nlohmann::json::array();
  for (const auto& [id, l] : lanelets) {
    shapes.push_back({{"id", id}, {"left", xy_array(l.left)}, {"right", xy_array(l.right)},
                      {"route", on_route.count(id) > 0}});
  }
  std::string route_names;
  for (const Lanelet* l : route) route_names += (route_names.empty() ? "" : " -> ") + l->id;

  nlohmann::json doc;
  doc["schema"] = "apfplan.scenario/1";
  doc["name"] = benchmark;
  doc["description"] = "Imported from CommonRoad " + benchmark + " (format " + version + "), planning problem " +
                       problem_id + ": route lanelets " + route_names + ", " + std::to_string(lanes_right) +
                       " lanes right and " + std::to_string(lanes_left) + " left of the ego lane.";
  doc["road"] = {{"reference_points", xy_array(reference)},
                 {"lane_edges", lane_edges},
                 {"lanes_left", lanes_left},
                 {"lanes_right", lanes_right}};
  doc["ego"] = {{"s", ego_s}, {"l", ego_l}, {"heading", ego_heading}, {"speed", ego.speed},
                {"length", kKs2Length}, {"width", kKs2Width}, {"mass", kKs2Mass}, {"target_speed", target}};
  doc["obstacles"] = obstacles;
  doc["goal"] = goal;
  doc["commonroad"] = {{"benchmark_id", benchmark}, {"version", version}, {"planning_problem", problem_id},
                       {"initial_time_step", ego.step}, {"lanelets", shapes}};
  doc["simulation"] = {{"duration", (steps[1] - ego.step) * dt}, {"dt", dt}};
  return doc;
}

// The element still open where a parse error struck (the innermost one whose end tag had
// not come), as an element path: a small scan of the tags before the error's offset, with
// the sibling counts and ids path_of uses. "/" when no element was open.
std::string open_element_path(std::string_view text, std::size_t end) {
  struct Open {
    std::string name, id;
    std::map<std::string, int> child_count;
    int index = 0, same_named = 0;
  };
  std::vector<Open> stack(1);  // a virtual root
  std::size_t i = 0;
  end = std::min(end, text.size());
  const auto skip_to = [&](std::string_view closing) {
    const auto at = text.find(closing, i);
    i = at == std::string_view::npos ? end : at + closing.size();
  };
  while (i < end) {
    const auto lt = text.find('<', i);
    if (lt == std::string_view::npos || lt >= end) break;
    i = lt + 1;
    if (text.compare(lt, 4, "<!--") == 0) {
      skip_to("-->");
    } else if (text.compare(lt, 9, "<![CDATA[") == 0) {
      skip_to("]]>");
    } else if (i < end && (text[i] == '?' || text[i] == '!')) {
      skip_to(">");
    } else if (i < end && text[i] == '/') {
      const auto gt = text.find('>', i);
      if (gt == std::string_view::npos || gt >= end) break;  // the broken end tag itself
      i = gt + 1;
      if (stack.size() > 1) stack.pop_back();
    } else {
      const auto gt = text.find('>', i);
      const std::size_t tag_end = gt == std::string_view::npos ? end : gt;
      const std::string_view tag = text.substr(i, tag_end - i);
      const auto name_end = tag.find_first_of(" \t\r\n/");
      Open e;
      e.name = std::string(tag.substr(0, name_end));
      if (const auto at = tag.find(" id=\""); at != std::string_view::npos) {
        const auto close = tag.find('"', at + 5);
        e.id = std::string(tag.substr(at + 5, close == std::string_view::npos ? 0 : close - at - 5));
      }
      e.index = ++stack.back().child_count[e.name];
      i = tag_end + 1;
      if (!tag.empty() && tag.back() == '/') continue;  // self-closing
      stack.push_back(std::move(e));
    }
  }
  if (stack.size() == 1) return "/";
  std::string out;
  for (std::size_t k = 1; k < stack.size(); ++k) {
    out += "/" + stack[k].name;
    if (!stack[k].id.empty()) {
      out += "[@id='" + stack[k].id + "']";
    } else if (stack[k - 1].child_count[stack[k].name] > 1 || stack[k].index > 1) {
      out += "[" + std::to_string(stack[k].index) + "]";
    }
  }
  return out;
}

std::size_t line_of(std::string_view text, std::ptrdiff_t offset) {
  const auto end = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(offset, 0, static_cast<std::ptrdiff_t>(text.size())));
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

Error make_error(std::string_view source, const std::string& path, const std::string& message) {
  std::string text = std::string(source) + ": " + path + ": " + message;
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return Error{text};
}

}  // namespace

Result<CommonRoadImport> import_commonroad(std::string_view xml, std::string_view source,
                                           const std::string& planning_problem) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    return make_error(source, open_element_path(xml, static_cast<std::size_t>(std::max<std::ptrdiff_t>(parsed.offset, 0))),
                      std::string("XML syntax error at line ") + std::to_string(line_of(xml, parsed.offset)) +
                          ": " + parsed.description());
  }
  Importer importer{std::string(source), {}};
  try {
    CommonRoadImport out;
    out.scenario = importer.run(doc.document_element(), planning_problem);
    out.warnings = std::move(importer.warnings);
    return out;
  } catch (const XmlError& e) {
    return make_error(source, e.path, e.message);
  }
}

Result<CommonRoadImport> import_commonroad_file(const std::filesystem::path& path,
                                                const std::string& planning_problem) {
  auto text = read_file(path, kMaxXmlBytes);
  if (!text) return text.error();
  return import_commonroad(*text, path.string(), planning_problem);
}

std::string scenario_text(const CommonRoadImport& imported) { return imported.scenario.dump(1) + "\n"; }

Result<Scenario> load_commonroad(const std::filesystem::path& path, const std::string& planning_problem,
                                 std::vector<std::string>* warnings, std::string* json_text) {
  auto text = read_file(path, kMaxXmlBytes);
  if (!text) return text.error();
  auto imported = import_commonroad(*text, path.string(), planning_problem);
  if (!imported) return imported.error();
  if (warnings) *warnings = imported->warnings;
  const std::string source = path.string();
  const std::string doc = scenario_text(*imported);
  if (json_text) *json_text = doc;
  auto scenario = parse_scenario(doc, source);
  if (!scenario) {
    std::string message = scenario.error().message;
    if (message.starts_with(source + ": ")) message.erase(0, source.size() + 2);
    return Error{source + ": imported scenario: " + message};
  }
  scenario->sha256 = sha256_hex(*text);
  return scenario;
}

bool is_commonroad_path(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".xml";
}

}  // namespace apfplan
