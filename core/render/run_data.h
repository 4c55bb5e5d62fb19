#pragma once

// The files of a run folder (written by `apfplan run`, `apfplan plan` and `apfplan reproduce`)
// read back into plain series for the paper figures. Every reader tolerates missing files and
// columns: what is absent stays empty, and the figure that needs it is skipped.
//
//   RUN_DIR/<scenario>/scenario.json
//   RUN_DIR/<scenario>/<guide>[-uniform]/ego.csv, obstacles.csv
//   RUN_DIR/cycles/<scenario>/<guide>[-uniform]/cycle.json, path.csv, ... (cycle_files.h)

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario/scenario.h"

namespace apfplan::render {

/// ego.csv: one entry per simulation step. heading_rel_rad (heading minus the road tangent at
/// s, wrapped to (-pi, pi]) is filled by relative_heading(), empty until then.
struct EgoSeries {
  std::vector<double> t, x, y, heading_rad, speed_mps, s, l, plan_ms;
  std::vector<double> heading_rel_rad;
  bool empty() const { return t.empty(); }
};

/// One obstacle's rows of obstacles.csv, in time order. lateral_gap_m is NaN on steps without
/// longitudinal overlap (outside the passing window).
struct ObstacleTrack {
  std::string id, kind;
  std::vector<double> t, x, y, heading_rad, speed_mps, length_m, width_m, s, l, overlap,
      lateral_gap_m, distance_m;
  bool empty() const { return t.empty(); }
  /// Moves at some step faster than 0.05 m/s.
  bool moving() const;
  /// Index of the step nearest to time t [s] (0 for an empty track).
  std::size_t index_at(double time_s) const;
};

/// One closed-loop run: RUN_DIR/<scenario>/<folder>.
struct RunSeries {
  std::string folder;   ///< "apf", "apf-uniform", ...
  std::string guide;    ///< folder without "-uniform"
  bool uniform = false;
  EgoSeries ego;
  std::vector<ObstacleTrack> obstacles;  ///< empty when obstacles.csv is missing
};

struct CycleObstacle {
  std::string id, kind;
  double s = 0.0, l = 0.0, heading_rad = 0.0, length_m = 0.0, width_m = 0.0;
  double s_dot_mps = 0.0, l_dot_mps = 0.0;
  bool dynamic = false;
};

/// U_APF on the regular SL grid of field.csv: value(is, il) = u[il * s.size() + is].
struct FieldGrid {
  std::vector<double> s, l, u;
  bool empty() const { return u.empty(); }
};

/// Points in a plane with a state string each (samples.csv, st_samples.csv): x is s for SL
/// samples and t for ST samples, y is l or s.
struct SampleSet {
  std::vector<double> x, y, u;
  std::vector<std::string> state;
  std::size_t count(std::string_view wanted) const;
};

/// One obstacle's ST region (st_graph.csv): s_lo..s_hi at the times it exists.
struct StRegion {
  std::string id;
  std::vector<double> t, s_lo, s_hi;
};

/// A speed profile of speed.csv.
struct SpeedSeries {
  std::vector<double> t, s, v;
  bool empty() const { return t.empty(); }
};

/// A lateral path l(s) (path.csv, dp_path.csv, guide.csv ref, rrt_path.csv).
struct PathSeries {
  std::vector<double> s, l;
  bool empty() const { return s.empty(); }
};

/// One planning cycle's layers: RUN_DIR/cycles/<scenario>/<folder>.
struct CycleLayers {
  std::string folder, guide;
  bool uniform = false;
  double time_s = 0.0;
  std::string status;
  double start_s = 0.0, start_l = 0.0, start_speed_mps = 0.0;
  double ego_length_m = 4.8, ego_width_m = 1.9;
  double l_lb = 0.0, l_ub = 0.0;
  std::vector<double> lane_lines;
  int samples_total = 0, samples_kept = 0, st_samples_total = 0, st_samples_kept = 0;
  std::vector<CycleObstacle> obstacles;
  PathSeries path, dp_path, guide_line, rrt_path;
  std::vector<double> corridor_s, corridor_l_min, corridor_l_max;
  SampleSet samples, st_samples;
  FieldGrid field;
  std::vector<StRegion> st_regions;
  SpeedSeries dp_speed, qp_speed;
};

/// A scenario folder of a run: its scenario (when scenario.json loads), runs and cycles.
struct ScenarioRuns {
  std::string name;
  std::optional<Scenario> scenario;
  std::string scenario_error;       ///< why scenario is empty
  std::vector<RunSeries> runs;      ///< guide order traditional, dp, rrt, apf, then others
  std::vector<CycleLayers> cycles;  ///< same order; empty without RUN_DIR/cycles/<name>
  const RunSeries* run(std::string_view folder) const;
  const CycleLayers* cycle(std::string_view folder) const;
};

/// "traditional" < "dp" < "rrt" < "apf" < anything else (alphabetical); adaptive before uniform.
bool guide_folder_less(const std::string& a, const std::string& b);

/// Reads ego.csv and obstacles.csv of one run folder; nullopt when ego.csv is missing or empty.
std::optional<RunSeries> read_run(const std::filesystem::path& dir);

/// Reads the cycle files of one folder; nullopt when cycle.json is missing or unreadable.
std::optional<CycleLayers> read_cycle(const std::filesystem::path& dir);

/// Names of the scenario folders of a run (those holding at least one <guide>/ego.csv),
/// sorted; empty when run_dir is not a run folder. Reads no file.
std::vector<std::string> scenario_folders(const std::filesystem::path& run_dir);

/// The scenario folders of a run (those holding at least one <guide>/ego.csv), sorted by
/// name, each with its scenario, runs and cycles. Empty when there is none.
std::vector<ScenarioRuns> read_run_dir(const std::filesystem::path& run_dir);

/// Fills ego.heading_rel_rad from the road's tangent at each s.
void relative_heading(EgoSeries& ego, const ReferenceLine& line);

/// Road edges and lane lines in XY, offset from the reference line at l.
struct RoadLines {
  std::vector<std::vector<double>> edge_x, edge_y;  ///< the two road edges
  std::vector<std::vector<double>> lane_x, lane_y;  ///< the lane lines
};

/// The road between stations s_from and s_to [m] (clamped to the reference line), a point
/// every 1 m or finer where the road curves.
RoadLines road_lines(const Scenario& scenario, double s_from, double s_to);

}  // namespace apfplan::render
