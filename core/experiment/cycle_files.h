#pragma once

#include <filesystem>

#include "core/common/result.h"
#include "core/planner/planner.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// Writes one planning cycle's layers (what `apfplan plan` produces and the cycle figures
/// draw) into `dir`, each file whole or not at all:
///   cycle.json     status, reason, sources, QP statuses, start state, timings [ms], sample
///                  counts, obstacles seen
///   path.csv       station [m], l [m], l' [-], l'' [1/m], x, y [m], heading [rad], curvature [1/m]
///   dp_path.csv    station, l, l', l'' of the DP path every path_qp.ds; dp_knots.csv its knots
///   corridor.csv   station, l_min, l_max [m]
///   guide.csv      station, ref [m], weight [-]  (and rrt_path.csv: s, l of the tree path)
///   samples.csv    the SL grid: s, l [m], t [s], u [-], state (kept | outside_band | ...)
///   field.csv      U_APF on a fine SL grid (s every 0.5 m, l every 0.1 m) for heat maps
///   st_graph.csv   obstacle id, t [s], s_lo, s_hi [m] where its region exists
///   st_samples.csv the ST grid: t [s], s [m], u [-], state
///   speed.csv      t [s], s [m], v [m/s], a [m/s^2], source (dp | qp | final)
///   trajectory.csv the combined trajectory: t, x, y, heading, kappa, v, a, s, l
Status write_cycle_files(const std::filesystem::path& dir, const Scenario& scenario,
                         const PlanningResult& result, const PlanningInput& input);

}  // namespace apfplan
