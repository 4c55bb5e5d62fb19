#pragma once

// The CommonRoad importer's steps (importer.h), shared by its files: reading values at an
// element path (importer_xml.cc), the lanelet network and the route (importer_lanelets.cc),
// the reference line and lane edges (importer_road.cc), the planning problem
// (importer_problem.cc), the obstacles (importer_obstacles.cc); importer.cc runs them in order
// and assembles the document. Each reader throws XmlError at the offending element.

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/reference_line.h"

namespace apfplan::importer_detail {

inline constexpr double kPi = std::numbers::pi;

struct XmlError {
  std::string path, message;
};

// ---- element paths and values (importer_xml.cc)

std::string path_of(pugi::xml_node n);
[[noreturn]] void fail(pugi::xml_node n, std::string message);
[[noreturn]] void fail_attr(pugi::xml_node n, std::string_view attr, std::string message);
/// The child element `name`, which must be there.
pugi::xml_node child(pugi::xml_node n, const char* name);
std::string trimmed(std::string_view text);
double number(pugi::xml_node n);
double positive(pugi::xml_node n);
double exact(pugi::xml_node n);
/// An <exact> value as {v, v}, or <intervalStart> and <intervalEnd>.
std::array<double, 2> interval(pugi::xml_node n);
std::array<double, 2> point_of(pugi::xml_node p);

using Polyline = std::vector<std::array<double, 2>>;

Polyline points_of(pugi::xml_node n);
nlohmann::json xy_array(const Polyline& p);

struct XmlState {
  long long step = 0;
  double x = 0.0, y = 0.0, heading = 0.0, speed = 0.0;
};

XmlState read_state(pugi::xml_node st, bool need_velocity);

inline double wrap(double a) { return std::remainder(a, 2 * kPi); }

// ---- lanelets and the route (importer_lanelets.cc)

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

using Lanelets = std::map<std::string, Lanelet>;

Lanelets read_lanelets(pugi::xml_node root);
/// The lanelet's boundary polygon: its left bound, then its right bound backwards.
Polyline outline(const Lanelet& l);

/// The ego lane from the start lanelet on, and the lanes kept beside it.
struct Route {
  std::vector<const Lanelet*> lanelets;  ///< start first
  /// Per route lanelet, its same-direction neighbours on each side, nearest first.
  std::vector<std::vector<const Lanelet*>> lefts, rights;
  std::size_t lanes_left = 0, lanes_right = 0;  ///< kept on each side (as many as every lanelet has)
};

/// The route from the lanelet holding (x, y) at the given heading; `position` is the element
/// blamed when no lanelet holds it.
Route find_route(const Lanelets& lanelets, const XmlState& ego, pugi::xml_node position,
                 const std::string& source, std::vector<std::string>& warnings);

// ---- reference line and lane edges (importer_road.cc)

struct RouteLine {
  Polyline reference;  ///< the route's centre line, thinned: road.reference_points
  ReferenceLine line;  ///< the smoothed line through them
};

RouteLine route_line(const Route& route);
/// road.lane_edges: every bound beside the route, right to left, sampled along the line.
nlohmann::json lane_edges(const Route& route, const ReferenceLine& line);

// ---- the planning problem (importer_problem.cc)

struct Problem {
  pugi::xml_node node;
  std::string id;
  pugi::xml_node initial;  ///< its <initialState>
  XmlState ego;
};

/// The planning problem `wanted` (empty: the first) and its initial state.
Problem read_problem(pugi::xml_node root, const std::string& wanted);

struct Goal {
  nlohmann::json json;    ///< the document's goal
  double last_step = 0.0;  ///< end of the goal's time interval [time steps]
};

Goal read_goal(const Problem& problem, double dt, const Lanelets& lanelets, const std::string& source,
               std::vector<std::string>& warnings);
double target_speed(double initial_speed, const nlohmann::json& goal);

// ---- obstacles (importer_obstacles.cc)

/// The document's obstacles: every obstacle element of the root that is kept, its states from
/// the ego's initial time step on.
nlohmann::json read_obstacles(pugi::xml_node root, const std::string& version, long long initial_step,
                              double dt, const ReferenceLine& line, const std::string& source,
                              std::vector<std::string>& warnings);

}  // namespace apfplan::importer_detail
