// CommonRoad XML -> apfplan.scenario/1 (importer.h). Each part of the file has its reader
// (importer_detail.h); they throw XmlError at the offending element, and import_commonroad
// turns that into the one-line Error "SOURCE: ELEMENT_PATH: message".

#include "core/commonroad/importer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <pugixml.hpp>
#include <set>

#include "core/common/file_io.h"
#include "core/commonroad/importer_detail.h"
#include "core/geometry/frenet.h"
#include "core/scenario/point_road.h"

namespace apfplan {

namespace importer_detail {

namespace {

constexpr std::size_t kMaxXmlBytes = 64u << 20;
// The scenario format's lanes per side (loader_detail.h kMaxLanesPerSide).
constexpr std::size_t kMaxImportedLanes = 10;

// The root element's attributes: the format, the time step, the scenario's id.
struct FileHeader {
  std::string version;
  double dt = 0.0;  // [s]
  std::string benchmark;
};

FileHeader read_header(const pugi::xml_node root) {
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
  return {version, dt, benchmark};
}

// The map, for the figures: every lanelet's bounds, and whether it is on the route.
nlohmann::json lanelet_shapes(const Lanelets& lanelets, const Route& route) {
  std::set<std::string> on_route;
  for (const RouteStep& step : route.steps) on_route.insert(step.lanelet->id);
  nlohmann::json shapes = nlohmann::json::array();
  // The reference line's lanelets first, in its order; the others by id.
  for (const Lanelet* l : route.spine) {
    shapes.push_back({{"id", l->id}, {"left", xy_array(l->left)}, {"right", xy_array(l->right)},
                      {"route", on_route.count(l->id) > 0}, {"reference", true}});
  }
  const std::set<const Lanelet*> spine(route.spine.begin(), route.spine.end());
  for (const auto& [id, l] : lanelets) {
    if (spine.count(&l)) continue;
    shapes.push_back({{"id", id}, {"left", xy_array(l.left)}, {"right", xy_array(l.right)},
                      {"route", on_route.count(id) > 0}});
  }
  return shapes;
}

// The imported scenario's description: the file, the route, the lanes, the speed limit.
std::string describe_import(const FileHeader& header, const std::string& problem_id,
                            const Route& route, const RoadSpeedLimits& limits) {
  const std::string& benchmark = header.benchmark;
  const std::string& version = header.version;
  std::string route_names;
  for (const RouteStep& step : route.steps) {
    route_names += step.move == LaneMove::kStart       ? ""
                   : step.move == LaneMove::kSuccessor ? " -> "
                   : step.move == LaneMove::kLeft      ? " -> (lane change left) "
                                                       : " -> (lane change right) ";
    route_names += step.lanelet->id;
  }
  std::string spine_names;
  for (const Lanelet* l : route.spine) spine_names += (spine_names.empty() ? "" : ", ") + l->id;
  const std::size_t lanes_left = route.lanes_left(), lanes_right = route.lanes_right();

  return "Imported from CommonRoad " + benchmark + " (format " + version + "), planning problem " +
         problem_id + ": route " + route_names + "; reference line along lanelets " + spine_names +
         "; " + std::to_string(lanes_right) + " lanes right (" +
         std::to_string(route.oncoming_right) + " oncoming) and " + std::to_string(lanes_left) +
         " left (" + std::to_string(route.oncoming_left) + " oncoming) of the reference lane" +
         (route.goal_offset != 0
              ? "; the goal's lane is " + std::to_string(std::abs(route.goal_offset)) +
                    (route.goal_offset > 0 ? " left" : " right") + " of it"
              : "") +
         "; speed limit " + (limits.source.empty() ? "none given" : "from the " + limits.source) +
         ".";
}

struct Importer {
  std::string source;
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, std::string>> origins;

  nlohmann::json run(const pugi::xml_node root, const std::string& wanted_problem);

  // The road's stations along each spine lanelet: /road/lane_edges/K and the line come from it.
  void note_lane_edge_origins(const Route& route, const ReferenceLine& line,
                              const nlohmann::json& edges) {
    for (const Lanelet* l : route.spine) {
      double s_from = 0.0, s_to = 0.0, unused = 0.0;
      xy_to_frenet(line, l->centre.front()[0], l->centre.front()[1], s_from, unused);
      xy_to_frenet(line, l->centre.back()[0], l->centre.back()[1], s_to, unused);
      for (std::size_t k = 0; k < edges.size(); ++k) {
        const double s = edges[k]["s"].get<double>();
        if (s >= s_from - 0.5 && s <= s_to + 0.5)
          origins.emplace_back("/road/lane_edges/" + std::to_string(k), path_of(l->node));
      }
    }
  }
};

// The steps in the order the file is checked (the first error is the one reported, and the
// warnings come in this order).
nlohmann::json Importer::run(const pugi::xml_node root, const std::string& wanted_problem) {
  const FileHeader header = read_header(root);
  const std::string& version = header.version;
  const std::string& benchmark = header.benchmark;
  const double dt = header.dt;

  const auto lanelets = read_lanelets(root);
  if (lanelets.empty()) fail(root, "no <lanelet>");
  const Problem problem = read_problem(root, wanted_problem, source, warnings);
  const XmlState& ego = problem.ego;

  const Route route = find_route(lanelets, ego, child(problem.initial, "position"), goal_lanelets(problem, lanelets));
  if (route.lanes_left() > kMaxImportedLanes || route.lanes_right() > kMaxImportedLanes) {
    fail(route.spine.front()->node, "more than " + std::to_string(kMaxImportedLanes) + " lanes beside lanelet '" +
                                        route.spine.front()->id + "' on one side");
  }
  const RouteLine road = route_line(route);
  const ReferenceLine& line = road.line;
  const nlohmann::json edges = lane_edges(route, line);

  double ego_s = 0.0, ego_l = 0.0;
  xy_to_frenet(line, ego.x, ego.y, ego_s, ego_l);
  const double ego_heading = wrap(ego.heading - line.at(ego_s).heading);

  const Goal goal = read_goal(problem, dt, lanelets, source, warnings);
  std::vector<std::string> obstacle_paths;
  const nlohmann::json obstacles = read_obstacles(root, version, ego, dt, line, source, warnings, obstacle_paths);
  for (std::size_t i = 0; i < obstacle_paths.size(); ++i) {
    origins.emplace_back("/obstacles/" + std::to_string(i), obstacle_paths[i]);
  }
  note_lane_edge_origins(route, line, edges);
  origins.emplace_back("/road", path_of(route.spine.front()->node));
  origins.emplace_back("/ego", path_of(problem.initial));
  origins.emplace_back("/goal", path_of(child(problem.node, "goalState")));
  const RoadSpeedLimits limits = read_speed_limits(root, route, line, edges, obstacles, goal.json, ego_s);
  // The target speed is the road's: its highest limit (the planner keeps to the limit where it
  // is; a goal's speed interval holds where the goal is, not from the start), the initial speed
  // when the scenario gives no limit.
  const double target = std::max(limits.samples.empty() ? ego.speed : limits.top, 0.5);

  const std::size_t lanes_left = route.lanes_left(), lanes_right = route.lanes_right();
  nlohmann::json doc;
  doc["schema"] = "apfplan.scenario/1";
  doc["name"] = benchmark;
  doc["description"] = describe_import(header, problem.id, route, limits);
  doc["road"] = {{"reference_points", xy_array(road.reference)},
                 {"reference_tolerance", kMapReferenceTolerance},
                 {"lane_edges", edges},
                 {"lanes_left", lanes_left},
                 {"lanes_right", lanes_right},
                 {"ends", true}};  // the map's last lanelet ends the road (RoadSpec::ends)
  if (route.oncoming_left > 0) doc["road"]["oncoming_left"] = route.oncoming_left;
  if (route.oncoming_right > 0) doc["road"]["oncoming_right"] = route.oncoming_right;
  if (!limits.samples.empty()) doc["road"]["speed_limits"] = limits.samples;
  doc["ego"] = {{"s", ego_s}, {"l", ego_l}, {"heading", ego_heading}, {"speed", ego.speed},
                {"length", kKs2Length}, {"width", kKs2Width}, {"mass", kKs2Mass}, {"target_speed", target}};
  doc["obstacles"] = obstacles;
  doc["goal"] = goal.json;
  doc["commonroad"] = {{"benchmark_id", benchmark}, {"version", version}, {"planning_problem", problem.id},
                       {"initial_time_step", ego.step}, {"lanelets", lanelet_shapes(lanelets, route)}};
  // The ego is CommonRoad's KS vehicle 2 (simulation.tracking ks2): the trajectory written is
  // one that model drives, which is what CommonRoad's feasibility check asks of a solution.
  doc["simulation"] = {{"duration", (goal.last_step - ego.step) * dt}, {"dt", dt}, {"tracking", "ks2"}};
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

}  // namespace importer_detail

Result<CommonRoadImport> import_commonroad(std::string_view xml, std::string_view source,
                                           const std::string& planning_problem) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    const auto at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(parsed.offset, 0));
    return importer_detail::make_error(
        source, importer_detail::open_element_path(xml, at),
        std::string("XML syntax error at line ") + std::to_string(importer_detail::line_of(xml, parsed.offset)) +
            ": " + parsed.description());
  }
  importer_detail::Importer importer{std::string(source), {}, {}};
  try {
    CommonRoadImport out;
    out.scenario = importer.run(doc.document_element(), planning_problem);
    out.warnings = std::move(importer.warnings);
    out.origins = std::move(importer.origins);
    return out;
  } catch (const importer_detail::XmlError& e) {
    return importer_detail::make_error(source, e.path, e.message);
  }
}

Result<CommonRoadImport> import_commonroad_file(const std::filesystem::path& path,
                                                const std::string& planning_problem) {
  auto text = read_file(path, importer_detail::kMaxXmlBytes);
  if (!text) return text.error();
  return import_commonroad(*text, path.string(), planning_problem);
}

std::string CommonRoadImport::origin_of(std::string_view pointer) const {
  std::string best = "/commonRoad";
  std::size_t best_length = 0;
  for (const auto& [prefix, element] : origins) {
    const bool within = pointer.substr(0, prefix.size()) == prefix &&
                        (pointer.size() == prefix.size() || pointer[prefix.size()] == '/');
    if (within && prefix.size() > best_length) {
      best = element;
      best_length = prefix.size();
    }
  }
  return best;
}

std::string scenario_text(const CommonRoadImport& imported) { return imported.scenario.dump(1) + "\n"; }

Result<Scenario> load_commonroad(const std::filesystem::path& path, const std::string& planning_problem,
                                 std::vector<std::string>* warnings, std::string* json_text) {
  auto text = read_file(path, importer_detail::kMaxXmlBytes);
  if (!text) return text.error();
  auto imported = import_commonroad(*text, path.string(), planning_problem);
  if (!imported) return imported.error();
  if (warnings) *warnings = imported->warnings;
  const std::string source = path.string();
  if (json_text) *json_text = scenario_text(*imported);
  auto scenario = load_imported(*imported, source);
  if (!scenario) return scenario.error();
  scenario->sha256 = sha256_hex(*text);
  return scenario;
}

Result<Scenario> load_imported(const CommonRoadImport& imported, const std::string& source) {
  auto scenario = parse_scenario(scenario_text(imported), source);
  if (!scenario) {
    // "SOURCE: POINTER: message" of the loader, named after the element the part came from.
    std::string message = scenario.error().message;
    if (message.starts_with(source + ": ")) message.erase(0, source.size() + 2);
    const std::size_t colon = message.find(": ");
    const std::string pointer = colon == std::string::npos ? "" : message.substr(0, colon);
    const std::string what = colon == std::string::npos ? message : message.substr(colon + 2);
    return Error{source + ": " + imported.origin_of(pointer) + ": " + what};
  }
  return scenario;
}

bool is_commonroad_path(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".xml";
}

}  // namespace apfplan
