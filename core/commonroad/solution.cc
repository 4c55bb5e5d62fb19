#include "core/commonroad/solution.h"

#include <charconv>
#include <cmath>

#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/common/nan.h"

namespace apfplan {

namespace {

// The shortest text that reads back as the same double.
std::string number17(double v) {
  char buf[40];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

}  // namespace

std::vector<KsState> ks_states(const std::vector<double>& t, const std::vector<double>& x,
                               const std::vector<double>& y, const std::vector<double>& heading,
                               const std::vector<double>& speed,
                               const std::vector<double>& curvature,
                               const std::vector<double>& steer, double dt,
                               int initial_time_step) {
  std::vector<KsState> out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    KsState s =
        ks2_state(x.at(i), y.at(i), heading.at(i), speed.at(i),
                  curvature.empty() ? 0.0 : curvature.at(i), i < steer.size() ? steer[i] : kNaN);
    s.time_step = initial_time_step + std::llround(t[i] / dt);
    out.push_back(s);
  }
  return out;
}

std::string solution_xml(const CommonRoadSource& source, const std::vector<KsState>& states) {
  std::string xml = "<?xml version=\"1.0\" ?>\n";
  xml += "<CommonRoadSolution benchmark_id=\"KS2:SM1:" + source.benchmark_id + ":" + source.version + "\">\n";
  xml += "  <ksTrajectory planningProblem=\"" + source.planning_problem + "\">\n";
  for (const KsState& s : states) {
    xml += "    <ksState>\n";
    xml += "      <x>" + number17(s.x) + "</x>\n";
    xml += "      <y>" + number17(s.y) + "</y>\n";
    xml += "      <steeringAngle>" + number17(s.steering_angle) + "</steeringAngle>\n";
    xml += "      <velocity>" + number17(s.velocity) + "</velocity>\n";
    xml += "      <orientation>" + number17(s.orientation) + "</orientation>\n";
    xml += "      <time>" + std::to_string(s.time_step) + "</time>\n";
    xml += "    </ksState>\n";
  }
  xml += "  </ksTrajectory>\n</CommonRoadSolution>\n";
  return xml;
}

Status write_solution(const std::filesystem::path& run_folder, const Scenario& scenario,
                      std::size_t steps) {
  if (!scenario.commonroad) {
    return Error{scenario.source_path + ": not from CommonRoad input (no /commonroad block)"};
  }
  auto text = read_file(run_folder / "ego.csv", 1u << 30);
  if (!text) return text.error();
  const CsvData csv = parse_csv(*text);
  for (const char* column : {"t", "x", "y", "heading", "speed"}) {
    if (csv.column(column) < 0) return Error{(run_folder / "ego.csv").string() + ": no column " + column};
  }
  auto states =
      ks_states(csv.numbers("t"), csv.numbers("x"), csv.numbers("y"), csv.numbers("heading"),
                csv.numbers("speed"), csv.numbers("curvature"),
                records_steer(scenario.params.simulation.tracking) ? csv.numbers("steer")
                                                                   : std::vector<double>{},
                scenario.params.simulation.dt, scenario.commonroad->initial_time_step);
  if (steps < states.size()) states.resize(steps);
  for (const KsState& s : states) {
    for (const double v : {s.x, s.y, s.steering_angle, s.velocity, s.orientation}) {
      if (!std::isfinite(v)) return Error{(run_folder / "ego.csv").string() + ": a non-finite ego state"};
    }
  }
  return write_file_atomic(run_folder / "solution.xml", solution_xml(*scenario.commonroad, states));
}

}  // namespace apfplan
