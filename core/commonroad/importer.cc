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

namespace apfplan {

namespace importer_detail {

namespace {

constexpr std::size_t kMaxXmlBytes = 64u << 20;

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
  for (const Lanelet* l : route.lanelets) on_route.insert(l->id);
  nlohmann::json shapes = nlohmann::json::array();
  for (const auto& [id, l] : lanelets) {
    shapes.push_back({{"id", id}, {"left", xy_array(l.left)}, {"right", xy_array(l.right)},
                      {"route", on_route.count(id) > 0}});
  }
  return shapes;
}

struct Importer {
  std::string source;
  std::vector<std::string> warnings;

  nlohmann::json run(const pugi::xml_node root, const std::string& wanted_problem);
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
  const Problem problem = read_problem(root, wanted_problem);
  const XmlState& ego = problem.ego;

  const Route route = find_route(lanelets, ego, child(problem.initial, "position"), source, warnings);
  const RouteLine road = route_line(route);
  const ReferenceLine& line = road.line;
  const nlohmann::json edges = lane_edges(route, line);

  double ego_s = 0.0, ego_l = 0.0;
  xy_to_frenet(line, ego.x, ego.y, ego_s, ego_l);
  const double ego_heading = wrap(ego.heading - line.at(ego_s).heading);

  const Goal goal = read_goal(problem, dt, lanelets, source, warnings);
  const double target = target_speed(ego.speed, goal.json);
  const nlohmann::json obstacles = read_obstacles(root, version, ego.step, dt, line, source, warnings);

  std::string route_names;
  for (const Lanelet* l : route.lanelets) route_names += (route_names.empty() ? "" : " -> ") + l->id;
  const std::size_t lanes_left = route.lanes_left, lanes_right = route.lanes_right;

  nlohmann::json doc;
  doc["schema"] = "apfplan.scenario/1";
  doc["name"] = benchmark;
  doc["description"] = "Imported from CommonRoad " + benchmark + " (format " + version + "), planning problem " +
                       problem.id + ": route lanelets " + route_names + ", " + std::to_string(lanes_right) +
                       " lanes right and " + std::to_string(lanes_left) + " left of the ego lane.";
  doc["road"] = {{"reference_points", xy_array(road.reference)},
                 {"lane_edges", edges},
                 {"lanes_left", lanes_left},
                 {"lanes_right", lanes_right}};
  doc["ego"] = {{"s", ego_s}, {"l", ego_l}, {"heading", ego_heading}, {"speed", ego.speed},
                {"length", kKs2Length}, {"width", kKs2Width}, {"mass", kKs2Mass}, {"target_speed", target}};
  doc["obstacles"] = obstacles;
  doc["goal"] = goal.json;
  doc["commonroad"] = {{"benchmark_id", benchmark}, {"version", version}, {"planning_problem", problem.id},
                       {"initial_time_step", ego.step}, {"lanelets", lanelet_shapes(lanelets, route)}};
  doc["simulation"] = {{"duration", (goal.last_step - ego.step) * dt}, {"dt", dt}};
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
  importer_detail::Importer importer{std::string(source), {}};
  try {
    CommonRoadImport out;
    out.scenario = importer.run(doc.document_element(), planning_problem);
    out.warnings = std::move(importer.warnings);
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

std::string scenario_text(const CommonRoadImport& imported) { return imported.scenario.dump(1) + "\n"; }

Result<Scenario> load_commonroad(const std::filesystem::path& path, const std::string& planning_problem,
                                 std::vector<std::string>* warnings, std::string* json_text) {
  auto text = read_file(path, importer_detail::kMaxXmlBytes);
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
