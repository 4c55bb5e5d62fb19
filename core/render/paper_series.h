#pragma once

// What several of the paper's figures look up in a scenario's runs (run_data.h). Internal to
// core/render, in render::paper like paper_style.h.

#include <string>
#include <vector>

#include "core/render/run_data.h"

namespace apfplan::render::paper {

/// Widens [lo, hi] to the finite values of v.
void add_range(double& lo, double& hi, const std::vector<double>& v);

/// The run's track of obstacle `id`, nullptr when it has none.
const ObstacleTrack* find_track(const RunSeries& run, const std::string& id);

/// The improved APF run if it has obstacle rows, else the first run that has; nullptr when
/// none has.
const RunSeries* obstacle_run(const std::vector<RunSeries>& runs);

/// The run whose obstacles and timing the XY and gap figures show: obstacle_run, else the
/// first run (nullptr when there is none).
const RunSeries* reference_run(const std::vector<RunSeries>& runs);

}  // namespace apfplan::render::paper
