#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/render/figure.h"
#include "core/render/paper_figures.h"
#include "core/render/run_data.h"
#include "core/scenario/scenario.h"

namespace apfplan::render {

/// The XY figure of a run from CommonRoad input (xy_<scenario>.png in place of Fig. 8's): the
/// map's lanelets (bounds drawn, the route's lanelets shaded), the goal's areas, the recorded
/// obstacles' footprints every `footprint_every_s` (fading from light at t = 0 to dark at the
/// end, with their tracks dotted and their ids at the last footprint), and the guides' ego
/// trajectories with the improved-APF ego footprint at the same times. runs: the adaptive
/// runs; obstacles come from the improved APF run (or the first that has them).
Figure commonroad_xy_figure(const std::string& scenario, const Scenario& sc,
                            const std::vector<RunSeries>& runs, const RenderOptions& options,
                            double footprint_every_s = 1.0);

/// The goal's areas as closed outlines (a circle as 48 points), dashed in the goal colour, with
/// one legend entry "goal, t = a-b s"; to_plot maps a map point (x, y) to the axes' coordinates
/// (the identity for the map, the Frenet frame for the SL plane).
void draw_goal_areas(Axes& ax, const GoalSpec& goal,
                     const std::function<std::array<double, 2>(double, double)>& to_plot);

}  // namespace apfplan::render
