#include "core/render/run_data.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <system_error>

#include "core/common/csv.h"
#include "core/common/file_io.h"

namespace apfplan::render {
namespace {

namespace fs = std::filesystem;

// Run outputs are at most a few MB; larger files are not ours.
constexpr std::size_t kMaxCsvBytes = std::size_t{256} << 20;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::optional<CsvData> read_csv(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  auto text = read_file(path, kMaxCsvBytes);
  if (!text) return std::nullopt;
  CsvData data = parse_csv(*text);
  if (data.header.empty()) return std::nullopt;
  return data;
}

std::vector<std::string> strings(const CsvData& csv, std::string_view name) {
  std::vector<std::string> out(csv.rows.size());
  const int c = csv.column(name);
  if (c < 0) return out;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    if (static_cast<std::size_t>(c) < csv.rows[i].size()) out[i] = csv.rows[i][std::size_t(c)];
  }
  return out;
}

// A column as numbers, or as many NaNs as there are rows when it is missing (so that series
// stay aligned).
std::vector<double> numbers(const CsvData& csv, std::string_view name) {
  if (csv.column(name) < 0) return std::vector<double>(csv.rows.size(), kNan);
  return csv.numbers(name);
}

int guide_rank(std::string_view guide) {
  constexpr std::array<std::string_view, 4> kOrder = {"traditional", "dp", "rrt", "apf"};
  for (std::size_t i = 0; i < kOrder.size(); ++i) {
    if (kOrder[i] == guide) return static_cast<int>(i);
  }
  return static_cast<int>(kOrder.size());
}

constexpr std::string_view kUniformSuffix = "-uniform";

void split_folder(const std::string& folder, std::string& guide, bool& uniform) {
  uniform = folder.size() > kUniformSuffix.size() && folder.ends_with(kUniformSuffix);
  guide = uniform ? folder.substr(0, folder.size() - kUniformSuffix.size()) : folder;
}

double json_number(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::vector<fs::path> subdirectories(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec)) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

PathSeries path_of(const std::optional<CsvData>& csv, std::string_view s_col,
                   std::string_view l_col) {
  PathSeries p;
  if (!csv || csv->column(s_col) < 0 || csv->column(l_col) < 0) return p;
  p.s = csv->numbers(s_col);
  p.l = csv->numbers(l_col);
  return p;
}

SampleSet samples_of(const std::optional<CsvData>& csv, std::string_view x_col,
                     std::string_view y_col) {
  SampleSet set;
  if (!csv || csv->column(x_col) < 0 || csv->column(y_col) < 0) return set;
  set.x = csv->numbers(x_col);
  set.y = csv->numbers(y_col);
  set.u = numbers(*csv, "u");
  set.state = strings(*csv, "state");
  return set;
}

// field.csv holds U_APF at the nodes of a regular grid, s-major; the grid is rebuilt from the
// distinct coordinates, and a node that is not in the file stays NaN (drawn as "no value").
FieldGrid field_of(const std::optional<CsvData>& csv) {
  FieldGrid g;
  if (!csv || csv->column("s") < 0 || csv->column("l") < 0 || csv->column("u") < 0) return g;
  const std::vector<double> s = csv->numbers("s"), l = csv->numbers("l"), u = csv->numbers("u");
  const auto distinct = [](std::vector<double> v) {
    std::erase_if(v, [](double x) { return !std::isfinite(x); });
    std::sort(v.begin(), v.end());
    std::vector<double> out;
    for (double x : v) {
      // Coordinates printed with 10 significant digits: closer than 1e-6 m is the same node.
      if (out.empty() || x - out.back() > 1e-6) out.push_back(x);
    }
    return out;
  };
  g.s = distinct(s);
  g.l = distinct(l);
  if (g.s.size() < 2 || g.l.size() < 2 || g.s.size() * g.l.size() > (std::size_t{1} << 24)) {
    return {};
  }
  g.u.assign(g.s.size() * g.l.size(), kNan);
  const auto index = [](const std::vector<double>& axis, double v) {
    const auto it = std::lower_bound(axis.begin(), axis.end(), v - 1e-6);
    return it == axis.end() ? axis.size() : static_cast<std::size_t>(it - axis.begin());
  };
  for (std::size_t k = 0; k < u.size(); ++k) {
    const std::size_t is = index(g.s, s[k]), il = index(g.l, l[k]);
    if (is < g.s.size() && il < g.l.size()) g.u[il * g.s.size() + is] = u[k];
  }
  return g;
}

}  // namespace

bool ObstacleTrack::moving() const {
  return std::any_of(speed_mps.begin(), speed_mps.end(), [](double v) { return v > 0.05; });
}

std::size_t ObstacleTrack::index_at(double time_s) const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (std::abs(t[i] - time_s) < std::abs(t[best] - time_s)) best = i;
  }
  return best;
}

std::size_t SampleSet::count(std::string_view wanted) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), wanted));
}

const RunSeries* ScenarioRuns::run(std::string_view folder) const {
  for (const RunSeries& r : runs) {
    if (r.folder == folder) return &r;
  }
  return nullptr;
}

const CycleLayers* ScenarioRuns::cycle(std::string_view folder) const {
  for (const CycleLayers& c : cycles) {
    if (c.folder == folder) return &c;
  }
  return nullptr;
}

bool guide_folder_less(const std::string& a, const std::string& b) {
  std::string va, vb;
  bool ua = false, ub = false;
  split_folder(a, va, ua);
  split_folder(b, vb, ub);
  const int ra = guide_rank(va), rb = guide_rank(vb);
  if (ra != rb) return ra < rb;
  if (va != vb) return va < vb;
  return !ua && ub;
}

std::optional<RunSeries> read_run(const fs::path& dir) {
  const auto ego_csv = read_csv(dir / "ego.csv");
  if (!ego_csv || ego_csv->rows.empty() || ego_csv->column("t") < 0) return std::nullopt;
  RunSeries run;
  run.folder = dir.filename().string();
  split_folder(run.folder, run.guide, run.uniform);
  EgoSeries& e = run.ego;
  e.t = numbers(*ego_csv, "t");
  e.x = numbers(*ego_csv, "x");
  e.y = numbers(*ego_csv, "y");
  e.heading_rad = numbers(*ego_csv, "heading");
  e.speed_mps = numbers(*ego_csv, "speed");
  e.s = numbers(*ego_csv, "s");
  e.l = numbers(*ego_csv, "l");
  e.plan_ms = numbers(*ego_csv, "plan_ms");

  const auto obs_csv = read_csv(dir / "obstacles.csv");
  if (!obs_csv || obs_csv->column("id") < 0 || obs_csv->column("t") < 0) return run;
  const std::vector<std::string> ids = strings(*obs_csv, "id"), kinds = strings(*obs_csv, "kind");
  const std::vector<double> t = numbers(*obs_csv, "t"), x = numbers(*obs_csv, "x"),
                            y = numbers(*obs_csv, "y"), h = numbers(*obs_csv, "heading"),
                            v = numbers(*obs_csv, "speed"), len = numbers(*obs_csv, "length"),
                            wid = numbers(*obs_csv, "width"), s = numbers(*obs_csv, "s"),
                            l = numbers(*obs_csv, "l"), ov = numbers(*obs_csv, "overlap"),
                            gap = numbers(*obs_csv, "lateral_gap"),
                            dist = numbers(*obs_csv, "distance");
  // Files written before obstacles came and went have no `present` column: all present.
  const bool has_present = obs_csv->column("present") >= 0;
  const std::vector<double> present = has_present ? numbers(*obs_csv, "present") : std::vector<double>{};
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (has_present && present[i] != 1.0) continue;
    auto [it, added] = index.try_emplace(ids[i], run.obstacles.size());
    if (added) {
      run.obstacles.push_back({});
      run.obstacles.back().id = ids[i];
      run.obstacles.back().kind = kinds[i];
    }
    ObstacleTrack& o = run.obstacles[it->second];
    o.t.push_back(t[i]);
    o.x.push_back(x[i]);
    o.y.push_back(y[i]);
    o.heading_rad.push_back(h[i]);
    o.speed_mps.push_back(v[i]);
    o.length_m.push_back(len[i]);
    o.width_m.push_back(wid[i]);
    o.s.push_back(s[i]);
    o.l.push_back(l[i]);
    o.overlap.push_back(ov[i]);
    o.lateral_gap_m.push_back(ov[i] == 1.0 ? gap[i] : kNan);
    o.distance_m.push_back(dist[i]);
  }
  return run;
}

namespace {

// cycle.json's obstacles.
void read_cycle_obstacles(const nlohmann::json& j, CycleLayers& c) {
  if (const auto it = j.find("obstacles"); it != j.end() && it->is_array()) {
    for (const auto& o : *it) {
      if (!o.is_object()) continue;
      CycleObstacle co;
      if (o.contains("id") && o["id"].is_string()) co.id = o["id"].get<std::string>();
      if (o.contains("kind") && o["kind"].is_string()) co.kind = o["kind"].get<std::string>();
      co.s = json_number(o, "s_m", 0.0);
      co.l = json_number(o, "l_m", 0.0);
      co.heading_rad = json_number(o, "heading_rad", 0.0);
      co.length_m = json_number(o, "length_m", 0.0);
      co.width_m = json_number(o, "width_m", 0.0);
      co.s_dot_mps = json_number(o, "s_dot_mps", 0.0);
      co.l_dot_mps = json_number(o, "l_dot_mps", 0.0);
      co.dynamic = o.contains("dynamic") && o["dynamic"].is_boolean() && o["dynamic"].get<bool>();
      c.obstacles.push_back(std::move(co));
    }
  }
}

// st_graph.csv: each obstacle's ST region, its rows in time order.
void read_st_regions(const fs::path& dir, CycleLayers& c) {
  if (const auto st = read_csv(dir / "st_graph.csv"); st && st->column("id") >= 0) {
    const std::vector<std::string> ids = strings(*st, "id");
    const std::vector<double> t = numbers(*st, "t"), lo = numbers(*st, "s_lo"),
                              hi = numbers(*st, "s_hi");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      auto it = std::find_if(c.st_regions.begin(), c.st_regions.end(),
                             [&](const StRegion& r) { return r.id == ids[i]; });
      if (it == c.st_regions.end()) {
        c.st_regions.push_back({ids[i], {}, {}, {}});
        it = c.st_regions.end() - 1;
      }
      it->t.push_back(t[i]);
      it->s_lo.push_back(lo[i]);
      it->s_hi.push_back(hi[i]);
    }
  }
}

// speed.csv: the DP and the QP speed profiles.
void read_speed_profiles(const fs::path& dir, CycleLayers& c) {
  if (const auto speed = read_csv(dir / "speed.csv"); speed && speed->column("t") >= 0) {
    const std::vector<std::string> source = strings(*speed, "source");
    const std::vector<double> t = numbers(*speed, "t"), s = numbers(*speed, "s"),
                              v = numbers(*speed, "v");
    for (std::size_t i = 0; i < source.size(); ++i) {
      SpeedSeries* target = source[i] == "dp"   ? &c.dp_speed
                            : source[i] == "qp" ? &c.qp_speed
                                                : nullptr;
      if (target == nullptr) continue;
      target->t.push_back(t[i]);
      target->s.push_back(s[i]);
      target->v.push_back(v[i]);
    }
  }
}

}  // namespace

std::optional<CycleLayers> read_cycle(const fs::path& dir) {
  auto text = read_file(dir / "cycle.json", std::size_t{16} << 20);
  if (!text) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  CycleLayers c;
  c.folder = dir.filename().string();
  split_folder(c.folder, c.guide, c.uniform);
  c.time_s = json_number(j, "time_s", 0.0);
  if (j.contains("status") && j["status"].is_string()) c.status = j["status"].get<std::string>();
  if (const auto it = j.find("start"); it != j.end() && it->is_object()) {
    c.start_s = json_number(*it, "s_m", 0.0);
    c.start_l = json_number(*it, "l_m", 0.0);
    c.start_speed_mps = json_number(*it, "s_dot_mps", 0.0);
  }
  if (const auto it = j.find("ego"); it != j.end() && it->is_object()) {
    c.ego_length_m = json_number(*it, "length_m", c.ego_length_m);
    c.ego_width_m = json_number(*it, "width_m", c.ego_width_m);
  }
  if (const auto it = j.find("road"); it != j.end() && it->is_object()) {
    c.l_lb = json_number(*it, "l_lb_m", 0.0);
    c.l_ub = json_number(*it, "l_ub_m", 0.0);
    if (const auto lines = it->find("lane_lines_m"); lines != it->end() && lines->is_array()) {
      for (const auto& v : *lines) {
        if (v.is_number()) c.lane_lines.push_back(v.get<double>());
      }
    }
  }
  c.samples_total = static_cast<int>(json_number(j, "samples_total", 0.0));
  c.samples_kept = static_cast<int>(json_number(j, "samples_kept", 0.0));
  c.st_samples_total = static_cast<int>(json_number(j, "st_samples_total", 0.0));
  c.st_samples_kept = static_cast<int>(json_number(j, "st_samples_kept", 0.0));
  read_cycle_obstacles(j, c);
  c.path = path_of(read_csv(dir / "path.csv"), "station", "l");
  c.dp_path = path_of(read_csv(dir / "dp_path.csv"), "station", "l");
  c.guide_line = path_of(read_csv(dir / "guide.csv"), "station", "ref");
  c.rrt_path = path_of(read_csv(dir / "rrt_path.csv"), "s", "l");
  if (const auto corridor = read_csv(dir / "corridor.csv");
      corridor && corridor->column("station") >= 0) {
    c.corridor_s = corridor->numbers("station");
    c.corridor_l_min = numbers(*corridor, "l_min");
    c.corridor_l_max = numbers(*corridor, "l_max");
  }
  c.samples = samples_of(read_csv(dir / "samples.csv"), "s", "l");
  c.st_samples = samples_of(read_csv(dir / "st_samples.csv"), "t", "s");
  c.field = field_of(read_csv(dir / "field.csv"));
  read_st_regions(dir, c);
  read_speed_profiles(dir, c);
  return c;
}

std::vector<std::string> scenario_folders(const fs::path& run_dir) {
  std::vector<std::string> out;
  for (const fs::path& dir : subdirectories(run_dir)) {
    const std::string name = dir.filename().string();
    if (name == "cycles" || name == "tables" || name == "figures") continue;
    std::error_code ec;
    for (const fs::path& sub : subdirectories(dir)) {
      if (fs::is_regular_file(sub / "ego.csv", ec)) {
        out.push_back(name);
        break;
      }
    }
  }
  return out;
}

std::vector<ScenarioRuns> read_run_dir(const fs::path& run_dir) {
  std::vector<ScenarioRuns> out;
  for (const std::string& name : scenario_folders(run_dir)) {
    const fs::path dir = run_dir / name;
    ScenarioRuns sr;
    sr.name = name;
    for (const fs::path& sub : subdirectories(dir)) {
      if (auto run = read_run(sub)) sr.runs.push_back(std::move(*run));
    }
    if (sr.runs.empty()) continue;
    std::sort(sr.runs.begin(), sr.runs.end(), [](const RunSeries& a, const RunSeries& b) {
      return guide_folder_less(a.folder, b.folder);
    });
    const fs::path scenario_file = dir / "scenario.json";
    std::error_code ec;
    if (!fs::is_regular_file(scenario_file, ec)) {
      sr.scenario_error = "no " + scenario_file.string();
    } else if (auto s = load_scenario(scenario_file)) {
      sr.scenario = std::move(*s);
      for (RunSeries& r : sr.runs) relative_heading(r.ego, sr.scenario->reference_line);
    } else {
      sr.scenario_error = s.error().message;
    }
    for (const fs::path& sub : subdirectories(run_dir / "cycles" / name)) {
      if (auto cycle = read_cycle(sub)) sr.cycles.push_back(std::move(*cycle));
    }
    std::sort(sr.cycles.begin(), sr.cycles.end(), [](const CycleLayers& a, const CycleLayers& b) {
      return guide_folder_less(a.folder, b.folder);
    });
    out.push_back(std::move(sr));
  }
  return out;
}

void relative_heading(EgoSeries& ego, const ReferenceLine& line) {
  ego.heading_rel_rad.assign(ego.t.size(), kNan);
  for (std::size_t i = 0; i < ego.t.size() && i < ego.s.size() && i < ego.heading_rad.size(); ++i) {
    if (!std::isfinite(ego.s[i]) || !std::isfinite(ego.heading_rad[i])) continue;
    // remainder() wraps to [-pi, pi] without drift for any number of turns.
    ego.heading_rel_rad[i] =
        std::remainder(ego.heading_rad[i] - line.at(ego.s[i]).heading, 2.0 * std::numbers::pi);
  }
}

RoadLines road_lines(const Scenario& scenario, double s_from, double s_to) {
  RoadLines out;
  const ReferenceLine& line = scenario.reference_line;
  s_from = std::clamp(s_from, 0.0, line.length());
  s_to = std::clamp(s_to, 0.0, line.length());
  if (!(s_to > s_from)) return out;
  // Chord error below 1 cm on the outer edge: step^2 kappa / 8 <= 0.01 m.
  const double kappa = std::max(line.max_abs_curvature(), 1e-9);
  const double step = std::clamp(std::sqrt(0.08 / kappa), 0.05, 1.0);
  const int n = static_cast<int>(std::ceil((s_to - s_from) / step));
  const auto offset_line = [&](double l, std::vector<double>& xs, std::vector<double>& ys) {
    for (int i = 0; i <= n; ++i) {
      const RefPoint p = line.at(s_from + (s_to - s_from) * i / n);
      xs.push_back(p.x - l * std::sin(p.heading));
      ys.push_back(p.y + l * std::cos(p.heading));
    }
  };
  if (scenario.road.varying_width()) {
    // Lanes of varying width: each edge and lane line where it is at every station.
    const std::size_t edges = scenario.road.lane_edges.front().l.size();
    for (std::size_t e = 0; e < edges; ++e) {
      const bool road_edge = e == 0 || e + 1 == edges;
      auto& xs = road_edge ? out.edge_x.emplace_back() : out.lane_x.emplace_back();
      auto& ys = road_edge ? out.edge_y.emplace_back() : out.lane_y.emplace_back();
      for (int i = 0; i <= n; ++i) {
        const double s = s_from + (s_to - s_from) * i / n;
        const RefPoint p = line.at(s);
        const double l = scenario.road.edges_at(s)[e];
        xs.push_back(p.x - l * std::sin(p.heading));
        ys.push_back(p.y + l * std::cos(p.heading));
      }
    }
    return out;
  }
  for (double l : {scenario.road.l_lb(), scenario.road.l_ub()}) {
    out.edge_x.emplace_back();
    out.edge_y.emplace_back();
    offset_line(l, out.edge_x.back(), out.edge_y.back());
  }
  for (double l : scenario.road.lane_lines()) {
    out.lane_x.emplace_back();
    out.lane_y.emplace_back();
    offset_line(l, out.lane_x.back(), out.lane_y.back());
  }
  return out;
}

}  // namespace apfplan::render
