#pragma once

// The look the paper's figures (paper_figures.h) share: colours, the figure options, line,
// fill, marker and text styles, and how numbers are written in titles and legends.
// Internal to core/render: its names live in render::paper, so that the figure files of one
// unity build (the asan preset) keep them apart from their siblings' file-local names.

#include <limits>
#include <optional>
#include <string>

#include "core/render/figure.h"
#include "core/render/paper_figures.h"

namespace apfplan::render::paper {

inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

inline constexpr Color kObstacleFill{105, 105, 105};
inline constexpr Color kLaneLine{130, 130, 130};

FigureOptions figure_options(const RenderOptions& o, std::string title);

/// v with `decimals` digits after the point ("%.*f").
std::string fixed(double v, int decimals);

LineStyle solid(Color color, double width_px);
LineStyle dashed(Color color, double width_px, Dash dash = Dash::Dashed);
FillStyle fill(Color color, double alpha, std::optional<Color> edge, double edge_px = 1.5);
MarkerStyle marker(Marker m, double size_px, Color color, bool filled = true,
                   std::optional<Color> edge = std::nullopt);
TextStyle text_style(double height_px, HAlign h = HAlign::Center, VAlign v = VAlign::Center,
                     Color color = colors::kBlack);

/// "uniform" or "adaptive".
std::string sampling_name(bool uniform);

}  // namespace apfplan::render::paper
