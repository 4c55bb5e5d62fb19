#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/eval/feasibility.h"
#include "core/scenario/scenario.h"

namespace apfplan {

/// The ego's states of a run as KS states (KsState, core/eval/feasibility.h), from the columns
/// of ego.csv (t [s], x, y [m], heading [rad], speed [m/s], curvature [1/m], steer [rad]; steer
/// empty with ideal tracking), each through ks2_state, the function the KS2 feasibility check
/// of summary.json uses: x, y the footprint centre as recorded (CommonRoad's checker takes a KS
/// solution's position l_r ahead of the rear axle), the steering angle the recorded one
/// (kinematic_bicycle tracking) or, with ideal tracking, atan(l_wb * curvature) for vehicle 2.
/// A missing curvature column counts as 0. time_step = initial_time_step + round(t / dt).
std::vector<KsState> ks_states(const std::vector<double>& t, const std::vector<double>& x,
                               const std::vector<double>& y, const std::vector<double>& heading,
                               const std::vector<double>& speed,
                               const std::vector<double>& curvature,
                               const std::vector<double>& steer, double dt,
                               int initial_time_step);

/// CommonRoadSolution XML (CommonRoadSolution_schema.xsd) with one ksTrajectory for the
/// planning problem, benchmark id "KS2:SM1:<benchmark_id>:<version>". Numbers print as the
/// shortest text that reads back exactly; no date or computation time (the file is a function of the run).
std::string solution_xml(const CommonRoadSource& source, const std::vector<KsState>& states);

/// Reads RUN_DIR/<scenario>/<guide folder>/ego.csv and writes its first `steps` rows as
/// solution.xml beside it (to a temporary name, then renamed): RunMetrics::solution.steps, the
/// states up to the first step in the goal (reading 59), or every step.
Status write_solution(const std::filesystem::path& run_folder, const Scenario& scenario,
                      std::size_t steps);

}  // namespace apfplan
