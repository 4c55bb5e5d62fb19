// The lanelet network and the route through it (importer_detail.h): the ego lane follows the
// start lanelet's successors while there is exactly one; the lanes beside it are its
// same-direction neighbours.

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "core/commonroad/importer_detail.h"

namespace apfplan::importer_detail {

namespace {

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

bool polygon_contains(const Polyline& poly, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a[1] > y) != (b[1] > y) && x < a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1])) inside = !inside;
  }
  return inside;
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
const Lanelet& start_lanelet(const Lanelets& lanelets, double x, double y,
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

std::vector<const Lanelet*> route_from(const Lanelets& lanelets, const Lanelet& start) {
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
std::vector<const Lanelet*> side_chain(const Lanelets& lanelets, const Lanelet& l, bool left) {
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

}  // namespace

Lanelets read_lanelets(pugi::xml_node root) {
  Lanelets out;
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

Polyline outline(const Lanelet& l) {
  Polyline poly = l.left;
  poly.insert(poly.end(), l.right.rbegin(), l.right.rend());
  return poly;
}

Route find_route(const Lanelets& lanelets, const XmlState& ego, pugi::xml_node position,
                 const std::string& source, std::vector<std::string>& warnings) {
  const Lanelet& start = start_lanelet(lanelets, ego.x, ego.y, ego.heading, position);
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
  return {route, std::move(lefts), std::move(rights), std::min<std::size_t>(lanes_left, 10),
          std::min<std::size_t>(lanes_right, 10)};
}

}  // namespace apfplan::importer_detail
