#include "core/experiment/generalisation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "core/common/csv.h"
#include "core/experiment/run_files.h"

namespace apfplan {

namespace {

// A column of generalisation_passes.csv: its name and the field it reads and writes.
struct Column {
  const char* name;
  std::string PassRow::*text = nullptr;
  int PassRow::*integer = nullptr;
  double PassRow::*real = nullptr;
};

const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
      {"scenario", &PassRow::scenario},
      {"guide", &PassRow::guide},
      {"obstacle", &PassRow::obstacle},
      {"group", &PassRow::group},
      {"kind", &PassRow::kind},
      {"motion", &PassRow::motion},
      {"pass", &PassRow::pass},
      {"filter", &PassRow::filter},
      {"side", nullptr, &PassRow::side},
      {"steps", nullptr, &PassRow::steps},
      {"in_band_steps", nullptr, &PassRow::in_band},
      {"below_steps", nullptr, &PassRow::below},
      {"above_steps", nullptr, &PassRow::above},
      {"below_5cm_steps", nullptr, &PassRow::below_5cm},
      {"gap_min_m", nullptr, nullptr, &PassRow::gap_min_m},
      {"gap_mean_m", nullptr, nullptr, &PassRow::gap_mean_m},
      {"gap_max_m", nullptr, nullptr, &PassRow::gap_max_m},
      {"margin_eq4_min_m", nullptr, nullptr, &PassRow::margin_min_m},
      {"margin_eq4_max_m", nullptr, nullptr, &PassRow::margin_max_m},
      {"centre_gap_m", nullptr, nullptr, &PassRow::centre_gap_m},
      {"room_min_m", nullptr, nullptr, &PassRow::room_min_m},
      {"room_excess_min_m", nullptr, nullptr, &PassRow::room_excess_min_m},
      {"lane_centre_gap_m", nullptr, nullptr, &PassRow::lane_centre_gap_m},
      {"obstacle_collision_steps", nullptr, &PassRow::obstacle_collision_steps},
      {"run_collision_steps", nullptr, &PassRow::run_collision_steps},
      {"run_yaw_rate_rms_radps", nullptr, nullptr, &PassRow::run_yaw_rate_rms_radps},
      {"run_progress_m", nullptr, nullptr, &PassRow::run_progress_m},
  };
  return table;
}

bool parse_int(const std::string& text, int& out) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size() && !text.empty();
}

bool parse_real(const std::string& text, double& out) {
  if (text == "nan") {
    out = kNaN;
    return true;
  }
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size() && !text.empty() &&
         std::isfinite(out);
}

double ratio(long long part, long long whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : kNaN;
}

double min_or(double current, double value) {
  if (!std::isfinite(value)) return current;
  return std::isfinite(current) ? std::min(current, value) : value;
}

// The aggregate of `rows` (all of one guide, and of one group unless group is "all").
GroupAggregate aggregate(const std::string& guide, const std::string& group,
                         const std::vector<const PassRow*>& rows) {
  GroupAggregate a;
  a.guide = guide;
  a.group = group;
  std::map<std::string, const PassRow*> runs;  // scenario -> a row of that run
  std::set<std::string> collided;
  std::vector<double> x, y;
  for (const PassRow* r : rows) {
    runs.emplace(r->scenario, r);
    ++a.obstacles;
    if (group == "all" ? r->run_collision_steps > 0 : r->obstacle_collision_steps > 0) {
      collided.insert(r->scenario);
    }
    if (r->pass == to_string(PassKind::kCrossing)) ++a.crossing;
    if (r->pass == to_string(PassKind::kNotPassed)) ++a.not_passed;
    if (r->pass != to_string(PassKind::kPass)) continue;
    ++a.passes;
    a.least_gap_passes_m = min_or(a.least_gap_passes_m, r->gap_min_m);
    if (r->filter == to_string(PassFilter::kNotInWay)) ++a.not_in_way;
    if (r->filter == to_string(PassFilter::kNoRoom)) ++a.no_room;
    if (r->filter != to_string(PassFilter::kCounted)) continue;
    ++a.counted;
    a.counted_steps += r->steps;
    a.in_band += r->in_band;
    a.below += r->below;
    a.above += r->above;
    a.below_5cm += r->below_5cm;
    // in_band / steps >= 0.8 in integers.
    if (5LL * r->in_band >= 4LL * r->steps && r->steps > 0) ++a.mostly_in_band;
    a.least_gap_counted_m = min_or(a.least_gap_counted_m, r->gap_min_m);
    if (std::isfinite(r->lane_centre_gap_m) && std::isfinite(r->gap_mean_m)) {
      x.push_back(r->lane_centre_gap_m);
      y.push_back(r->gap_mean_m);
    }
  }
  a.runs = static_cast<int>(runs.size());
  a.runs_collided = static_cast<int>(collided.size());
  if (!runs.empty()) {
    double yaw = 0.0, progress = 0.0;
    for (const auto& [name, r] : runs) {
      yaw += r->run_yaw_rate_rms_radps;
      progress += r->run_progress_m;
    }
    a.yaw_rate_rms_mean_radps = yaw / static_cast<double>(runs.size());
    a.progress_mean_m = progress / static_cast<double>(runs.size());
  }
  a.fit = fit_line(x, y);
  return a;
}

std::string integer(long long v) { return std::to_string(v); }

}  // namespace

double GroupAggregate::in_band_share() const { return ratio(in_band, counted_steps); }
double GroupAggregate::below_share() const { return ratio(below, counted_steps); }
double GroupAggregate::above_share() const { return ratio(above, counted_steps); }
double GroupAggregate::mostly_in_band_share() const { return ratio(mostly_in_band, counted); }

std::vector<PassRow> pass_rows(const Scenario& scenario, const RunMetrics& m) {
  std::vector<PassRow> out;
  const std::string guide = guide_folder(m.guide, m.sampling);
  for (std::size_t i = 0; i < m.obstacles.size() && i < scenario.obstacles.size(); ++i) {
    const ClearanceMetrics& c = m.obstacles[i];
    const ObstacleSpec& spec = scenario.obstacles[i];
    const PassMetrics& p = c.pass;
    PassRow r;
    r.scenario = m.scenario;
    r.guide = guide;
    r.obstacle = c.id;
    r.group = std::string(to_string(obstacle_group(spec)));
    r.kind = std::string(to_string(spec.kind));
    r.motion = std::string(to_string(spec.motion));
    r.pass = std::string(to_string(p.kind));
    r.filter = std::string(to_string(p.filter));
    r.side = p.side;
    r.steps = p.steps;
    r.in_band = p.in_band;
    r.below = p.below;
    r.above = p.above;
    r.below_5cm = p.below_5cm;
    r.gap_min_m = c.gap_min;
    r.gap_mean_m = c.gap_mean;
    r.gap_max_m = c.gap_max;
    r.margin_min_m = p.margin_min_m;
    r.margin_max_m = p.margin_max_m;
    r.centre_gap_m = p.centre_gap_m;
    r.room_min_m = p.room_min_m;
    r.room_excess_min_m = p.room_excess_min_m;
    r.lane_centre_gap_m = p.lane_centre_gap_m;
    r.obstacle_collision_steps = c.collision_steps;
    r.run_collision_steps = m.collision_steps;
    r.run_yaw_rate_rms_radps = m.smoothness.yaw_rate_rms;
    r.run_progress_m = m.progress;
    out.push_back(std::move(r));
  }
  return out;
}

const std::vector<std::string>& pass_row_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Column& c : columns()) out.emplace_back(c.name);
    return out;
  }();
  return names;
}

std::string pass_rows_csv(const std::vector<PassRow>& rows) {
  CsvTable table(pass_row_columns());
  for (const PassRow& r : rows) {
    for (const Column& c : columns()) {
      if (c.text) {
        table.add(std::string_view(r.*c.text));
      } else if (c.integer) {
        table.add(r.*c.integer);
      } else {
        table.add(r.*c.real);
      }
    }
    table.end_row();
  }
  return table.text();
}

Result<std::vector<PassRow>> parse_pass_rows(std::string_view csv_text, std::string_view source) {
  const CsvData data = parse_csv(csv_text);
  const std::string where(source);
  if (data.header != pass_row_columns()) {
    return Error{where + ": the header is not that of generalisation_passes.csv (expected " +
                 std::to_string(pass_row_columns().size()) + " columns starting 'scenario,guide')"};
  }
  std::vector<PassRow> out;
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const auto& cells = data.rows[i];
    const std::string row = "row " + std::to_string(i + 2);
    if (cells.size() != columns().size()) {
      return Error{where + ": " + row + ": " + std::to_string(cells.size()) + " cells, expected " +
                   std::to_string(columns().size())};
    }
    PassRow r;
    for (std::size_t k = 0; k < columns().size(); ++k) {
      const Column& c = columns()[k];
      const std::string& cell = cells[k];
      bool ok = true;
      if (c.text) {
        r.*c.text = cell;
      } else if (c.integer) {
        ok = parse_int(cell, r.*c.integer);
      } else {
        ok = parse_real(cell, r.*c.real);
      }
      if (!ok) {
        return Error{where + ": " + row + ": column " + c.name + ": not a number ('" +
                     cell.substr(0, 40) + "')"};
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<GroupAggregate> aggregate_passes(const std::vector<PassRow>& rows) {
  std::vector<std::string> guides;
  for (const PassRow& r : rows) {
    if (std::find(guides.begin(), guides.end(), r.guide) == guides.end()) {
      guides.push_back(r.guide);
    }
  }
  std::vector<GroupAggregate> out;
  for (const std::string& v : guides) {
    std::vector<const PassRow*> of;
    for (const PassRow& r : rows) {
      if (r.guide == v) of.push_back(&r);
    }
    out.push_back(aggregate(v, "all", of));
  }
  for (const std::string& v : guides) {
    for (const ObstacleGroup g : kAllObstacleGroups) {
      std::vector<const PassRow*> of;
      for (const PassRow& r : rows) {
        if (r.guide == v && r.group == to_string(g)) of.push_back(&r);
      }
      if (!of.empty()) out.push_back(aggregate(v, std::string(to_string(g)), of));
    }
  }
  return out;
}

Table generalisation_table(const std::vector<GroupAggregate>& aggregates) {
  Table t;
  t.title = "Lateral gap against the band of Eq. 4 over the suite";
  t.columns = {"guide",
               "group",
               "runs",
               "obstacles",
               "passes",
               "crossing",
               "not passed",
               "counted passes",
               "not counted: not in the way",
               "not counted: no room",
               "counted steps",
               "in band [%]",
               "below [%]",
               "above [%]",
               "windows >= 80 % in band [%]",
               "least gap, counted [m]",
               "least gap, all passes [m]",
               "steps below e - 0.05 m",
               "runs with a collision",
               "yaw-rate RMS mean [rad/s]",
               "progress mean [m]",
               "slope of gap vs lane-centre gap",
               "slope SE",
               "slope points"};
  for (const GroupAggregate& a : aggregates) {
    t.rows.push_back({a.guide,
                      a.group,
                      integer(a.runs),
                      integer(a.obstacles),
                      integer(a.passes),
                      integer(a.crossing),
                      integer(a.not_passed),
                      integer(a.counted),
                      integer(a.not_in_way),
                      integer(a.no_room),
                      integer(a.counted_steps),
                      percent(a.in_band_share()),
                      percent(a.below_share()),
                      percent(a.above_share()),
                      percent(a.mostly_in_band_share()),
                      fixed(a.least_gap_counted_m, 3),
                      fixed(a.least_gap_passes_m, 3),
                      integer(a.below_5cm),
                      integer(a.runs_collided),
                      fixed(a.yaw_rate_rms_mean_radps, 4),
                      fixed(a.progress_mean_m, 1),
                      fixed(a.fit.slope, 3),
                      fixed(a.fit.slope_se, 3),
                      integer(a.fit.n)});
  }
  return t;
}

std::string generalisation_definitions(double gap_max_m, double crossing_speed_mps) {
  const std::string gmax = fixed(gap_max_m, 2), vc = fixed(crossing_speed_mps, 2);
  return "Definitions (core/eval/passes.h):\n\n"
         "- A *pass* is an obstacle with passing steps (the ego's and its longitudinal extents "
         "overlap) that is not crossing: its lateral speed |l_dot| stays at or below "
         "planner.crossing_speed = " +
         vc +
         " m/s at every passing step. Obstacles with passing "
         "steps that cross are listed as *crossing*, those without as *not passed*; neither "
         "enters the band shares.\n"
         "- Per passing step k: e_k = 0.94 + (3.6 v_k - 40)/200 m (Eq. 4, v_k the ego speed in "
         "m/s); band [e_k, safety.gap_max = " +
         gmax +
         " m]; the step is *in band*, *below* "
         "(gap < e_k) or *above* (gap > " +
         gmax +
         " m). *Steps below e - 0.05 m* are counted "
         "apart.\n"
         "- A pass is *counted* (the road has room for the band) when (a) the obstacle is in "
         "the way: at some passing step its lateral gap to an ego at the ego-lane centre (l = 0) "
         "is below " +
         gmax +
         " m, and (b) on the side the ego passes (the sign of l_ego - l_obs "
         "at the step of least gap), at every passing step the free lateral room between the "
         "obstacle's edge and the drivable band's edge, or the nearest other non-crossing "
         "obstacle overlapping the ego longitudinally on that side, is at least W_ego + e_k. "
         "Only counted passes enter the band shares; *not counted: not in the way* fails (a), "
         "*no room* fails (b).\n"
         "- *Lane-centre gap* of a pass: among the lane centres on the passing side at which an "
         "ego would clear the obstacle (gap >= 0), the smallest such gap (geometry only); none "
         "if no lane centre clears.\n"
         "- Shares of counted passing steps are pooled over steps; *windows >= 80 % in band* is "
         "the share of counted passes with at least 80 % of their steps in band; the least gaps "
         "are over the counted passes and over all passes; *runs with a collision* counts runs "
         "with a collision step (group rows: with an obstacle of that group); yaw-rate RMS and "
         "progress are means over the runs (group rows: the runs holding such an obstacle); the "
         "slope is the OLS slope (with its standard error and number of points) of a counted "
         "pass's mean gap against its lane-centre gap, over the counted passes (of the group) "
         "that have one.\n"
         "- Groups: car = static vehicle, slow_car = moving vehicle, truck, cyclist (bicycle), "
         "pedestrian, other.\n";
}

std::string generalisation_markdown(const std::string& heading,
                                    const std::vector<GroupAggregate>& aggregates, double gap_max_m,
                                    double crossing_speed_mps) {
  const Table all = generalisation_table(aggregates);
  Table guides = all, groups = all;
  guides.rows.clear();
  groups.rows.clear();
  for (const auto& row : all.rows) (row[1] == "all" ? guides : groups).rows.push_back(row);
  guides.title = "Per guide (all counted passes)";
  groups.title = "Per guide and obstacle group";
  return heading + "\n" + generalisation_definitions(gap_max_m, crossing_speed_mps) + "\n" +
         guides.markdown() + "\n" + groups.markdown();
}

}  // namespace apfplan
