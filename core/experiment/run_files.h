#pragma once

#include <filesystem>
#include <string>

#include "core/common/csv.h"
#include "core/common/result.h"
#include "core/sim/simulator.h"

namespace apfplan {

/// ego.csv: one row per step. Units: t [s], x, y, s, l [m], heading [rad], speed [m/s],
/// accel [m/s^2], curvature [1/m], steer [rad], *_ms [ms], counts [-]; status (PlanStatus) and
/// reason (PlanReason, one word: `none` when ok) of the cycle planned at that step.
CsvTable ego_table(const SimulationResult& result);

/// obstacles.csv: one row per step and obstacle. Units as ego.csv; overlap 0/1;
/// lateral_gap [m] empty where there is no overlap; distance [m]; present 0/1 (0: the
/// obstacle does not exist at that step, ObstacleSpec::exists_at; its position and measures
/// are empty).
CsvTable obstacle_table(const SimulationResult& result);

/// Writes ego.csv and obstacles.csv into `dir` (each whole or not at all).
Status write_run_csv(const std::filesystem::path& dir, const SimulationResult& result);

/// The folder of one scenario x guide x sampling run: "<guide>" for adaptive sampling,
/// "<guide>-uniform" for uniform (DESIGN.md "Outputs of a run").
std::string guide_folder(std::string_view guide, std::string_view sampling);

}  // namespace apfplan
