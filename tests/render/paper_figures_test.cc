// The paper figures from a run folder: reading the files back (against the writers of
// core/eval and closed forms of the road geometry), every figure written at the configured
// size and not blank, --only, missing inputs skipped, bad folders rejected. The run folder is
// made by the library itself: a short closed-loop run of a small scenario for two guides x
// two samplings (run_jobs) and two planning cycles (write_cycle_files).
#include "core/render/paper_figures.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/experiment/batch.h"
#include "core/experiment/cycle_files.h"
#include "core/experiment/run_files.h"
#include "core/render/image_stats.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"

namespace apfplan::render {
namespace {

namespace fs = std::filesystem;

// A straight two-lane road: a parked car 20 m ahead of the ego (passed at about t = 2-3 s) and
// a slow car further on in the ego lane; 4 s of driving.
constexpr const char* kScenario = R"({
  "schema": "apfplan.scenario/1",
  "name": "mini",
  "description": "render test: one static and one moving obstacle",
  "road": {"origin": {"x": 0.0, "y": 0.0, "heading": 0.0},
           "segments": [{"length": 200.0, "curvature": 0.0}],
           "lane_width": 3.5, "lanes_left": 1, "lanes_right": 0},
  "ego": {"s": 10.0, "l": 0.0, "speed": 8.0, "length": 4.8, "width": 1.9, "mass": 1500.0,
          "target_speed": 8.0},
  "obstacles": [
    {"id": "parked", "kind": "vehicle", "length": 4.8, "width": 1.9, "mass": 1500.0,
     "s": 30.0, "l": 0.5, "motion": "static"},
    {"id": "slow", "kind": "vehicle", "length": 4.8, "width": 1.9, "mass": 1500.0,
     "s": 60.0, "l": 0.3, "speed": 3.0, "motion": "lane_follow"}
  ],
  "simulation": {"duration": 4.0, "dt": 0.1, "tracking": "ideal", "seed": 1}
})";

const RenderOptions kSmall{640, 360, 0.5};

std::string dir_prefix() { return "apfplan_paper_figures_" + std::to_string(::getpid()) + "_"; }

// Removes this process's folders after the last test.
class RemoveFolders : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(fs::temp_directory_path(), ec)) {
      if (entry.path().filename().string().starts_with(dir_prefix()))
        fs::remove_all(entry.path(), ec);
    }
  }
};
[[maybe_unused]] const ::testing::Environment* const kRemoveFolders =
    ::testing::AddGlobalTestEnvironment(new RemoveFolders);

// Per process: ctest runs each test in a process of its own, several at a time.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (dir_prefix() + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const Scenario& mini_scenario() {
  static const Scenario scenario = [] {
    auto s = parse_scenario(kScenario, "mini.json");
    if (!s) ADD_FAILURE() << s.error().message;
    return s ? std::move(s).value() : Scenario{};
  }();
  return scenario;
}

// The run folder as `apfplan run` + `apfplan plan` write it; built once, copied per test.
const fs::path& mini_run() {
  static const fs::path dir = [] {
    const fs::path out = fresh_dir("run");
    const Scenario& scenario = mini_scenario();
    EXPECT_TRUE(write_file_atomic(out / "mini" / "scenario.json", kScenario).ok());
    std::vector<RunJob> jobs;
    for (Guide v : {Guide::kTraditional, Guide::kApf}) {
      for (SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
        jobs.push_back({&scenario, v, m});
      }
    }
    for (const RunOutcome& o : run_jobs(jobs, 2, out)) EXPECT_TRUE(o.written.ok());
    for (SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
      PlannerConfig config;
      config.guide = Guide::kApf;
      config.sampling = m;
      config.keep_debug = true;
      Simulator sim(scenario, scenario.params, config);
      PlanningInput input;
      const PlanningResult result = sim.run_until(1.0, input);
      const fs::path cycle = out / "cycles" / "mini" / guide_folder("apf", to_string(m));
      EXPECT_TRUE(write_cycle_files(cycle, scenario, result, input).ok());
    }
    return out;
  }();
  return dir;
}

fs::path copy_of_run(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  fs::copy(mini_run(), dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return dir;
}

std::set<std::string> file_names(const std::vector<std::string>& paths) {
  std::set<std::string> names;
  for (const std::string& p : paths) names.insert(fs::path(p).filename().string());
  return names;
}

void expect_figure(const fs::path& path, const RenderOptions& options) {
  SCOPED_TRACE(path.string());
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, options.width);
  EXPECT_EQ(image.rows, options.height);
  const ImageStats stats = image_stats(image);
  EXPECT_GT(stats.distinct_colors, 50u);
  EXPECT_LT(stats.top_color_share, 0.98);
  EXPECT_LT(fs::file_size(path), 400u * 1024u);
}

// ---- reading a run folder

TEST(RunData, ReadsBackWhatTheRunWrote) {
  const auto scenarios = read_run_dir(mini_run());
  ASSERT_EQ(scenarios.size(), 1u);
  const ScenarioRuns& sr = scenarios.front();
  EXPECT_EQ(sr.name, "mini");
  ASSERT_TRUE(sr.scenario.has_value()) << sr.scenario_error;
  std::vector<std::string> folders;
  for (const RunSeries& r : sr.runs) folders.push_back(r.folder);
  EXPECT_EQ(folders,
            (std::vector<std::string>{"traditional", "traditional-uniform", "apf", "apf-uniform"}));
  // Against an independent read of the same file.
  const CsvData ego = parse_csv(*read_file(mini_run() / "mini" / "apf" / "ego.csv", 1 << 24));
  const RunSeries& apf = *sr.run("apf");
  EXPECT_EQ(apf.guide, "apf");
  EXPECT_FALSE(apf.uniform);
  EXPECT_TRUE(sr.run("apf-uniform")->uniform);
  ASSERT_EQ(apf.ego.t.size(), ego.rows.size());
  EXPECT_EQ(apf.ego.s, ego.numbers("s"));
  EXPECT_EQ(apf.ego.plan_ms, ego.numbers("plan_ms"));
  // obstacles.csv: one track per obstacle, each as long as the ego series.
  ASSERT_EQ(apf.obstacles.size(), 2u);
  EXPECT_EQ(apf.obstacles[0].id, "parked");
  EXPECT_EQ(apf.obstacles[1].id, "slow");
  for (const ObstacleTrack& o : apf.obstacles) {
    EXPECT_EQ(o.t.size(), apf.ego.t.size());
    for (std::size_t i = 0; i < o.t.size(); ++i) {
      EXPECT_EQ(std::isnan(o.lateral_gap_m[i]), o.overlap[i] != 1.0) << o.id << " row " << i;
    }
  }
  EXPECT_FALSE(apf.obstacles[0].moving());
  EXPECT_TRUE(apf.obstacles[1].moving());
  // The parked car is passed in 4 s; the slow one 50 m ahead is not.
  EXPECT_EQ(passed_obstacles(sr.runs), std::vector<std::string>{"parked"});
  EXPECT_EQ(paired_guides(sr.runs), (std::vector<std::string>{"traditional", "apf"}));
  // Straight road along x: heading relative to the road is the heading itself.
  ASSERT_EQ(apf.ego.heading_rel_rad.size(), apf.ego.t.size());
  for (std::size_t i = 0; i < apf.ego.t.size(); ++i) {
    EXPECT_NEAR(apf.ego.heading_rel_rad[i], apf.ego.heading_rad[i], 1e-12);
  }
}

TEST(RunData, ReadsTheCycleLayers) {
  const auto cycle = read_cycle(mini_run() / "cycles" / "mini" / "apf");
  ASSERT_TRUE(cycle.has_value());
  EXPECT_EQ(cycle->guide, "apf");
  EXPECT_FALSE(cycle->uniform);
  EXPECT_NEAR(cycle->time_s, 1.0, 1e-9);
  EXPECT_EQ(cycle->l_lb, -1.75);
  EXPECT_EQ(cycle->l_ub, 5.25);
  EXPECT_EQ(cycle->lane_lines, std::vector<double>{1.75});
  EXPECT_EQ(cycle->obstacles.size(), 2u);
  EXPECT_EQ(static_cast<int>(cycle->samples.x.size()), cycle->samples_total);
  EXPECT_EQ(static_cast<int>(cycle->samples.count("kept")), cycle->samples_kept);
  EXPECT_EQ(static_cast<int>(cycle->st_samples.count("kept")), cycle->st_samples_kept);
  EXPECT_FALSE(cycle->path.empty());
  EXPECT_FALSE(cycle->dp_path.empty());
  EXPECT_FALSE(cycle->qp_speed.empty());
  EXPECT_FALSE(cycle->dp_speed.empty());
  EXPECT_EQ(cycle->corridor_s.size(), cycle->corridor_l_max.size());
  // field.csv holds a full grid (s every 0.5 m, l every 0.1 m across the band): every node
  // found again, the grid spacing as written.
  const FieldGrid& f = cycle->field;
  ASSERT_GE(f.s.size(), 2u);
  ASSERT_GE(f.l.size(), 2u);
  EXPECT_NEAR(f.s[1] - f.s[0], 0.5, 1e-6);
  EXPECT_NEAR(f.l[1] - f.l[0], 0.1, 1e-6);
  EXPECT_NEAR(f.l.front(), -1.75, 1e-6);
  EXPECT_NEAR(f.l.back(), 5.25, 1e-6);
  const CsvData field =
      parse_csv(*read_file(mini_run() / "cycles" / "mini" / "apf" / "field.csv", 1 << 26));
  EXPECT_EQ(field.rows.size(), f.u.size());
  EXPECT_FALSE(read_cycle(mini_run() / "cycles" / "mini" / "dp").has_value());
}

TEST(RunData, FieldGridPlacesEachNode) {
  const fs::path dir = fresh_dir("field");
  // u = 10 s + l on a 3 x 2 grid, rows in scrambled order, one node missing.
  const std::string text = "s,l,u\n1,0.5,10.5\n0,0,0\n2,0,20\n0,0.5,0.5\n1,0,10\n";
  ASSERT_TRUE(write_file_atomic(dir / "field.csv", text).ok());
  ASSERT_TRUE(write_file_atomic(dir / "cycle.json", "{}").ok());
  const auto cycle = read_cycle(dir);
  ASSERT_TRUE(cycle.has_value());
  const FieldGrid& f = cycle->field;
  ASSERT_EQ(f.s, (std::vector<double>{0, 1, 2}));
  ASSERT_EQ(f.l, (std::vector<double>{0, 0.5}));
  for (std::size_t il = 0; il < 2; ++il) {
    for (std::size_t is = 0; is < 3; ++is) {
      const double u = f.u[il * 3 + is];
      if (is == 2 && il == 1) {
        EXPECT_TRUE(std::isnan(u));
      } else {
        EXPECT_DOUBLE_EQ(u, 10.0 * f.s[is] + f.l[il]);
      }
    }
  }
}

TEST(RunData, RelativeHeadingWrapsOnAnyRoad) {
  // An arc of radius 50 m from heading 3 rad: the road tangent at s is 3 + s / 50, so a
  // heading of that plus d is d relative to the road, for d on both sides of +-pi.
  auto s = parse_scenario(R"({"schema": "apfplan.scenario/1", "name": "arc",
    "road": {"origin": {"x": 0, "y": 0, "heading": 3.0},
             "segments": [{"length": 100.0, "curvature": 0.02}],
             "lane_width": 3.5, "lanes_left": 1, "lanes_right": 0},
    "ego": {"s": 0, "l": 0, "speed": 5, "length": 4.8, "width": 1.9, "mass": 1500, "target_speed": 5},
    "obstacles": [], "simulation": {"duration": 1.0, "dt": 0.1}})",
                          "arc.json");
  ASSERT_TRUE(s) << s.error().message;
  EgoSeries ego;
  for (double d : {-3.0, -0.5, 0.0, 0.5, 3.0}) {
    for (double station : {0.0, 40.0, 90.0}) {
      ego.t.push_back(0.0);
      ego.s.push_back(station);
      ego.heading_rad.push_back(3.0 + station / 50.0 + d + 2.0 * std::numbers::pi);
    }
  }
  relative_heading(ego, s->reference_line);
  std::size_t k = 0;
  for (double d : {-3.0, -0.5, 0.0, 0.5, 3.0}) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(ego.heading_rel_rad[k++], d, 1e-9);
  }
  // Road edges of an arc: circles of radius R -+ l about the arc's centre.
  const RoadLines road = road_lines(*s, 5.0, 95.0);
  const double r = 50.0, cx = -r * std::sin(3.0), cy = r * std::cos(3.0);  // left of the start
  ASSERT_EQ(road.edge_x.size(), 2u);
  ASSERT_EQ(road.lane_x.size(), 1u);
  const double offsets[] = {-1.75, 5.25};
  for (std::size_t e = 0; e < 2; ++e) {
    ASSERT_GT(road.edge_x[e].size(), 80u);
    for (std::size_t i = 0; i < road.edge_x[e].size(); ++i) {
      EXPECT_NEAR(std::hypot(road.edge_x[e][i] - cx, road.edge_y[e][i] - cy), r - offsets[e], 1e-6);
    }
  }
  for (std::size_t i = 0; i < road.lane_x[0].size(); ++i) {
    EXPECT_NEAR(std::hypot(road.lane_x[0][i] - cx, road.lane_y[0][i] - cy), r - 1.75, 1e-6);
  }
  EXPECT_TRUE(road_lines(*s, 50.0, 40.0).edge_x.empty());
}

// ---- looks

TEST(PaperFigures, EachGuideHasItsOwnNameColourDashAndMarker) {
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"traditional", "traditional"}, {"dp", "DP"}, {"rrt", "RRT"}, {"apf", "improved APF"}};
  std::set<std::tuple<int, int, int>> colours;
  std::set<Dash> dashes;
  std::set<Marker> markers;
  for (const auto& [guide, label] : expected) {
    const GuideLook look = guide_look(guide);
    EXPECT_EQ(look.label, label);
    colours.insert({look.line.color.r, look.line.color.g, look.line.color.b});
    dashes.insert(look.line.dash);
    markers.insert(look.line.marker);
  }
  EXPECT_EQ(colours.size(), 4u);
  EXPECT_EQ(dashes.size(), 4u);
  EXPECT_EQ(markers.size(), 4u);
  EXPECT_EQ(guide_look("other").label, "other");
}

TEST(PaperFigures, GapFigureFromSyntheticSeriesIsNotBlank) {
  // A passing window of 1 s with a gap rising from 0.6 to 1.2 m, for two guides.
  std::vector<RunSeries> runs(2);
  runs[0].guide = runs[0].folder = "traditional";
  runs[1].guide = runs[1].folder = "apf";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    ObstacleTrack o;
    o.id = "obs";
    for (int i = 0; i < 30; ++i) {
      const bool overlap = i >= 10 && i < 20;
      o.t.push_back(0.1 * i);
      o.overlap.push_back(overlap ? 1.0 : 0.0);
      o.lateral_gap_m.push_back(overlap ? 0.6 + 0.06 * (i - 10) + 0.1 * double(k) : std::nan(""));
    }
    runs[k].obstacles.push_back(o);
  }
  const Figure fig = gap_figure("synthetic", "obs", runs, 0.87, 1.25, kSmall);
  ASSERT_TRUE(fig.status().ok()) << fig.status().error().message;
  const cv::Mat image = fig.render();
  EXPECT_EQ(image.cols, kSmall.width);
  const ImageStats stats = image_stats(image);
  EXPECT_GT(stats.distinct_colors, 50u);
  EXPECT_LT(stats.top_color_share, 0.98);
}

// The cycle figure draws a scenario's goal areas in the SL plane (dashed, the goal colour): an
// area 20 m long across the left lane, ahead of the mini run's cycle at 1 s.
TEST(PaperFigures, TheCycleFigureDrawsTheGoalsAreas) {
  const auto cycle = read_cycle(mini_run() / "cycles" / "mini" / "apf");
  ASSERT_TRUE(cycle.has_value());
  Scenario sc = mini_scenario();
  GoalSpec goal;
  goal.t_from = 0.0;
  goal.t_to = 5.0;
  GoalArea area;
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  frenet_to_xy(sc.reference_line, cycle->start_s + 20.0, 2.0, x0, y0);
  frenet_to_xy(sc.reference_line, cycle->start_s + 40.0, 5.0, x1, y1);
  area.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  goal.areas.push_back(area);
  sc.goal = goal;
  // Pixels of the goal's colour (0, 158, 115; BGR in the image), which the APF guide line
  // shares: more of them with the goal.
  const auto goal_pixels = [&](const Scenario* with) {
    const cv::Mat image = cycle_figure("mini", *cycle, kSmall, with).render();
    int n = 0;
    for (int r = 0; r < image.rows; ++r) {
      for (int c = 0; c < image.cols; ++c) {
        const cv::Vec3b px = image.at<cv::Vec3b>(r, c);
        n += px[0] == 115 && px[1] == 158 && px[2] == 0;
      }
    }
    return n;
  };
  EXPECT_GT(goal_pixels(&sc), goal_pixels(nullptr) + 100);
}

TEST(PaperFigures, OutsideLegendNarrowsThePlotAndSitsRightOfIt) {
  // LegendLoc::OutsideRight (added for these figures): the plot gives up the legend's width
  // and the legend is drawn in the freed strip, top-aligned with the plot.
  const auto make = [](LegendLoc loc) {
    Figure fig({.width_px = 800, .height_px = 400, .scale = 1.0, .title = ""});
    fig.add_subplot(1, 1, 0, 0)
        .plot({0.0, 1.0}, {0.0, 1.0}, "a fairly long legend label")
        .x_label("t [s]")
        .legend(loc);
    return fig;
  };
  const Figure inside = make(LegendLoc::Hidden), outside = make(LegendLoc::OutsideRight);
  const cv::Rect a = inside.layout().front().plot, b = outside.layout().front().plot;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.height, b.height);
  EXPECT_LT(b.width, a.width - 200);
  const cv::Mat image = outside.render();
  const cv::Mat strip =
      image(cv::Rect(b.x + b.width + 5, 0, image.cols - b.x - b.width - 5, b.y + 60));
  EXPECT_GT(image_stats(strip).distinct_colors, 5u);
  const cv::Mat below = image(cv::Rect(b.x + b.width + 5, b.y + 120, 50, b.height - 130));
  EXPECT_EQ(image_stats(below).distinct_colors, 1u);  // white: the legend keeps to the top
}

// ---- render_run

TEST(RenderRun, WritesEveryFigureAtTheConfiguredSize) {
  const fs::path run = copy_of_run("all");
  auto report = render_run(run, kSmall);
  ASSERT_TRUE(report) << report.error().message;
  const std::set<std::string> expected = {"xy_mini.png",           "heading_mini.png",
                                          "gap_mini_parked.png",   "plan_time_mini.png",
                                          "longitudinal_mini.png", "speed_mini.png",
                                          "sl_sampling_mini.png",  "st_sampling_mini.png",
                                          "cycle_mini_apf.png",    "cycle_mini_apf-uniform.png",
                                          "speed_st_mini.png"};
  EXPECT_EQ(file_names(report->written), expected);
  EXPECT_TRUE(report->skipped.empty()) << report->skipped.front();
  for (const std::string& path : report->written) {
    EXPECT_EQ(fs::path(path).parent_path(), run / "figures");
    expect_figure(path, kSmall);
  }
}

TEST(RenderRun, DefaultSizeFigure) {
  const fs::path run = copy_of_run("default");
  auto report = render_run(run, {}, "xy_");
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report->written.size(), 1u);
  expect_figure(report->written.front(), RenderOptions{});
}

TEST(RenderRun, OnlyFiltersByFileName) {
  const fs::path run = copy_of_run("only");
  auto report = render_run(run, kSmall, "cycle_");
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(file_names(report->written),
            (std::set<std::string>{"cycle_mini_apf.png", "cycle_mini_apf-uniform.png"}));
  EXPECT_FALSE(fs::exists(run / "figures" / "xy_mini.png"));
  auto none = render_run(run, kSmall, "no such figure");
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->written.empty());
  EXPECT_TRUE(none->skipped.empty());
}

TEST(RenderRun, MissingCyclesAndScenarioSkipTheirFigures) {
  const fs::path run = copy_of_run("missing");
  fs::remove_all(run / "cycles");
  fs::remove(run / "mini" / "scenario.json");
  fs::remove(run / "mini" / "traditional-uniform" / "ego.csv");
  fs::remove(run / "mini" / "apf-uniform" / "ego.csv");
  auto report = render_run(run, kSmall);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(file_names(report->written),
            (std::set<std::string>{"longitudinal_mini.png", "speed_mini.png"}));
  std::set<std::string> skipped;
  for (const std::string& s : report->skipped) skipped.insert(s.substr(0, s.find(':')));
  EXPECT_EQ(skipped, (std::set<std::string>{"xy_mini.png", "heading_mini.png", "gap_mini_*.png",
                                            "plan_time_mini.png", "sl_sampling_mini.png",
                                            "st_sampling_mini.png", "cycle_mini_*.png",
                                            "speed_st_mini.png"}));
  for (const std::string& path : report->written) expect_figure(path, kSmall);
}

TEST(RenderRun, BadFoldersAndOptionsAreErrors) {
  const fs::path empty = fresh_dir("empty");
  fs::create_directories(empty / "tables");
  fs::create_directories(empty / "some_scenario" / "apf");  // no ego.csv
  for (const fs::path& dir : {empty, empty / "does_not_exist"}) {
    auto report = render_run(dir, kSmall);
    ASSERT_FALSE(report);
    EXPECT_NE(report.error().message.find(dir.string()), std::string::npos);
    EXPECT_EQ(report.error().message.find('\n'), std::string::npos);
  }
  EXPECT_TRUE(scenario_folders(empty).empty());
  EXPECT_EQ(scenario_folders(mini_run()), std::vector<std::string>{"mini"});
  EXPECT_FALSE(render_run(mini_run(), {8, 8, 1.0}));
  EXPECT_FALSE(render_run(mini_run(), {640, 360, 0.0}));
}

}  // namespace
}  // namespace apfplan::render
