#include "core/render/paper_style.h"

#include <cstdio>

namespace apfplan::render::paper {

FigureOptions figure_options(const RenderOptions& o, std::string title) {
  return {.width_px = o.width, .height_px = o.height, .scale = o.scale, .title = std::move(title)};
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

LineStyle solid(Color color, double width_px) { return {.color = color, .width_px = width_px}; }

LineStyle dashed(Color color, double width_px, Dash dash) {
  return {.color = color, .width_px = width_px, .dash = dash};
}

FillStyle fill(Color color, double alpha, std::optional<Color> edge, double edge_px) {
  return {.color = color, .alpha = alpha, .edge = edge, .edge_px = edge_px};
}

MarkerStyle marker(Marker m, double size_px, Color color, bool filled, std::optional<Color> edge) {
  return {.marker = m, .size_px = size_px, .color = color, .filled = filled, .edge = edge};
}

TextStyle text_style(double height_px, HAlign h, VAlign v, Color color) {
  return {.color = color, .height_px = height_px, .h = h, .v = v};
}

std::string sampling_name(bool uniform) { return uniform ? "uniform" : "adaptive"; }

}  // namespace apfplan::render::paper
