#pragma once

// The ST graph's layers of one planning cycle, drawn by st_sampling_figure and
// speed_st_figure (paper_figures.h). Internal to core/render, in render::paper like
// paper_style.h.

#include <vector>

#include "core/render/axes.h"
#include "core/render/run_data.h"

namespace apfplan::render::paper {

/// The obstacles' ST regions, filled; a gap in time breaks a region's polygon.
void draw_st_regions(Axes& ax, const std::vector<StRegion>& regions);

/// Each region's name at its middle; after the samples, so that the names stay on top.
void label_st_regions(Axes& ax, const std::vector<StRegion>& regions);

/// The cycle's DP and QP speed profiles against t: value is &SpeedSeries::s on an ST graph,
/// &SpeedSeries::v on a speed panel.
void draw_speed_profiles(Axes& ax, const CycleLayers& c, std::vector<double> SpeedSeries::*value);

}  // namespace apfplan::render::paper
