// Figs. 9 and 12 (paper_figures.h): the lateral gap to one obstacle over its passing window.

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/render/paper_figures.h"
#include "core/render/paper_series.h"
#include "core/render/paper_style.h"

namespace apfplan::render::paper {

std::vector<std::string> passed_obstacles(const std::vector<RunSeries>& runs) {
  std::vector<std::string> ids;
  for (const RunSeries& r : runs) {
    for (const ObstacleTrack& o : r.obstacles) {
      const bool passed =
          std::any_of(o.overlap.begin(), o.overlap.end(), [](double v) { return v == 1.0; });
      if (passed && std::find(ids.begin(), ids.end(), o.id) == ids.end()) ids.push_back(o.id);
    }
  }
  // File order of the first run that has the obstacles.
  const RunSeries* ref = reference_run(runs);
  if (ref != nullptr) {
    std::vector<std::string> ordered;
    for (const ObstacleTrack& o : ref->obstacles) {
      if (std::find(ids.begin(), ids.end(), o.id) != ids.end()) ordered.push_back(o.id);
    }
    for (const std::string& id : ids) {
      if (std::find(ordered.begin(), ordered.end(), id) == ordered.end()) ordered.push_back(id);
    }
    ids = std::move(ordered);
  }
  return ids;
}

Figure gap_figure(const std::string& scenario, const std::string& obstacle_id,
                  const std::vector<RunSeries>& runs, double gap_min_m, double gap_max_m,
                  const RenderOptions& options) {
  Figure fig(figure_options(
      options, "Lateral gap to " + obstacle_id + " on its passing window (" + scenario + ")"));
  Axes& ax = fig.add_subplot(1, 1, 0, 0);
  ax.x_label("t [s]").y_label("lateral gap [m]");
  ax.band(gap_min_m, gap_max_m, fill(colors::kBluishGreen, 0.18, colors::kBluishGreen, 1.5),
          "safe band", fixed(gap_min_m, 2) + " m", fixed(gap_max_m, 2) + " m");
  ax.legend(LegendLoc::UpperLeft);  // the band's limits are written at the right
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  double g_lo = gap_min_m, g_hi = gap_max_m;
  for (const RunSeries& r : runs) {
    const ObstacleTrack* o = find_track(r, obstacle_id);
    if (o == nullptr || o->overlap.size() != o->t.size() ||
        o->lateral_gap_m.size() != o->t.size()) {
      continue;
    }
    std::vector<double> t(o->t.size(), kNan), gap(o->t.size(), kNan), window;
    for (std::size_t i = 0; i < o->t.size(); ++i) {
      if (o->overlap[i] != 1.0) continue;
      t[i] = o->t[i];
      gap[i] = o->lateral_gap_m[i];
      window.push_back(gap[i]);
    }
    if (window.empty()) continue;
    add_range(t_lo, t_hi, t);
    add_range(g_lo, g_hi, window);
    double sum = 0.0, least = std::numeric_limits<double>::infinity();
    for (double g : window) {
      sum += g;
      least = std::min(least, g);
    }
    GuideLook look = guide_look(r.guide);
    look.line.marker_every_px = 0.0;  // passing windows are short: a marker on every step
    look.line.marker_px = 9.0;
    ax.plot(t, gap,
            look.label + " (mean " + fixed(sum / double(window.size()), 2) + " m, min " +
                fixed(least, 2) + " m)",
            look.line);
  }
  if (t_hi >= t_lo) ax.x_limits(t_lo - 0.3, t_hi + 0.3);
  // Head room above the data for the legend, so that it covers neither data nor band.
  const double span = std::max(g_hi - g_lo, 0.1);
  ax.y_limits(g_lo - 0.08 * span, g_hi + 0.55 * span);
  return fig;
}

}  // namespace apfplan::render::paper
