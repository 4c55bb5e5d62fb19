#pragma once

// The paper's figures from the files of a run folder (run_data.h), one PNG each in
// RUN_DIR/figures/. Per scenario:
//   xy_<scenario>.png              Fig. 8: XY trajectories, road, obstacles, zooms at obstacles
//   heading_<scenario>.png         Fig. 7: heading relative to the road vs t
//   gap_<scenario>_<obstacle>.png  Figs. 9, 12: lateral gap over the passing window, safe band
//   plan_time_<scenario>.png       Fig. 13: plan time per cycle, adaptive vs uniform sampling
//   longitudinal_<scenario>.png    Fig. 14: s vs t with a zoom at the end
//   speed_<scenario>.png           speed vs t
// and from RUN_DIR/cycles/<scenario>/ when it exists:
//   sl_sampling_<scenario>.png     Fig. 5 a-d: U_APF and the SL samples, uniform vs adaptive
//   st_sampling_<scenario>.png     Fig. 5 e/f: ST samples and regions, uniform vs adaptive
//   cycle_<scenario>_<folder>.png  one cycle's layers in the SL plane (per cycle folder)
//   speed_st_<scenario>.png        ST graph with the DP and QP speed profiles, and v vs t
//
// Each figure is a function of plain series, so that tests can draw synthetic data; render_run
// reads a folder, decides which figures its files allow and writes them.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/result.h"
#include "core/render/figure.h"
#include "core/render/run_data.h"

namespace apfplan::render {

struct RenderOptions {
  int width = 1600, height = 900;  ///< [px]
  double scale = 1.0;              ///< fonts, lines and margins (FigureOptions::scale)
};

/// Ok, or a one-line error for a size outside 16..20000 px or a scale outside 0.05..20.
Status check_options(const RenderOptions& options);

struct RenderReport {
  std::vector<std::string> written;  ///< paths of the PNGs written
  std::vector<std::string> skipped;  ///< "NAME.png: why" for figures whose inputs are missing
};

/// Renders every figure the run folder allows into run_dir/figures/ (only those whose file
/// name contains `only`, when it is not empty). Missing inputs skip a figure; an error is a
/// folder without scenario folders, bad options, or a PNG that cannot be written.
Result<RenderReport> render_run(const std::filesystem::path& run_dir, const RenderOptions& options,
                                const std::string& only = "");

/// How a planner guide is drawn in every figure: its legend name ("traditional", "DP",
/// "RRT", "improved APF") and a colour, dash and marker of its own. Unknown guides are grey
/// and keep their folder name.
struct GuideLook {
  std::string label;
  LineStyle line;
};
GuideLook guide_look(std::string_view guide);

/// The planning period the plan time is measured against [ms] (the 0.1 s cycle).
inline constexpr double kRealTimeLimitMs = 100.0;

// The figures live in render::paper beside the helpers they share (paper_style.h,
// paper_series.h, st_layers.h), one file per family; the using-declarations at the end name
// them in render.
namespace paper {

/// Fig. 8. runs: the adaptive runs; obstacles are taken from the improved APF run (or the
/// first that has them); zoom panels below the overview for each static obstacle near the
/// trajectories and each moving one that is overtaken (at most four).
Figure xy_figure(const std::string& scenario, const RoadLines& road, double ego_length_m,
                 double ego_width_m, const std::vector<RunSeries>& runs,
                 const RenderOptions& options);

/// Fig. 7: ego.heading_rel_rad in degrees.
Figure heading_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                      const RenderOptions& options);

/// Obstacle ids that some run passes (has overlap steps with), in file order.
std::vector<std::string> passed_obstacles(const std::vector<RunSeries>& runs);

/// Figs. 9, 12: the lateral gap to one obstacle on its passing window, per run, with the safe
/// band [gap_min_m, gap_max_m].
Figure gap_figure(const std::string& scenario, const std::string& obstacle_id,
                  const std::vector<RunSeries>& runs, double gap_min_m, double gap_max_m,
                  const RenderOptions& options);

/// Guides that have both an adaptive and a uniform run, in guide order.
std::vector<std::string> paired_guides(const std::vector<RunSeries>& runs);

/// Fig. 13: one panel per paired guide (adaptive vs uniform plan_ms, log axis) with the
/// kRealTimeLimitMs line. runs: all runs of the scenario.
Figure plan_time_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                        const RenderOptions& options);

/// Fig. 14: s vs t, with an inset on the last second.
Figure longitudinal_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                           const RenderOptions& options);

/// Speed vs t; target_speed_mps (when given) drawn as V_ref.
Figure speed_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                    std::optional<double> target_speed_mps, const RenderOptions& options);

/// Fig. 5 a-d: two panels (uniform above, adaptive below): U_APF heat map (log colours, inf as
/// "no value"), kept samples and dropped ones by reason, obstacle footprints, the ego start.
Figure sl_sampling_figure(const std::string& scenario, const CycleLayers& uniform,
                          const CycleLayers& adaptive, const RenderOptions& options);

/// Fig. 5 e/f: ST samples kept and dropped, the ST regions and the DP and QP speed profiles.
Figure st_sampling_figure(const std::string& scenario, const CycleLayers& uniform,
                          const CycleLayers& adaptive, const RenderOptions& options);

/// One cycle's layers in the SL plane: samples, corridor, DP path, guide line (and the RRT
/// tree path), QP path, obstacles and the ego at the start; with `sc`, its goal's areas
/// (dashed, in the SL plane of its reference line).
Figure cycle_figure(const std::string& scenario, const CycleLayers& cycle,
                    const RenderOptions& options, const Scenario* sc = nullptr);

/// The ST graph with the DP and QP s(t) of one cycle, and v(t) in a second panel.
Figure speed_st_figure(const std::string& scenario, const CycleLayers& cycle,
                       std::optional<double> target_speed_mps, const RenderOptions& options);

}  // namespace paper

using paper::cycle_figure;
using paper::gap_figure;
using paper::heading_figure;
using paper::longitudinal_figure;
using paper::paired_guides;
using paper::passed_obstacles;
using paper::plan_time_figure;
using paper::sl_sampling_figure;
using paper::speed_figure;
using paper::speed_st_figure;
using paper::st_sampling_figure;
using paper::xy_figure;

}  // namespace apfplan::render
