// The ST graph with the DP and QP speed profiles of one cycle, and v(t) (paper_figures.h).

#include "core/render/paper_figures.h"
#include "core/render/paper_style.h"
#include "core/render/st_layers.h"

namespace apfplan::render::paper {

void draw_st_regions(Axes& ax, const std::vector<StRegion>& regions) {
  bool first = true;
  for (const StRegion& r : regions) {
    if (r.t.empty()) continue;
    // A gap in time (the region vanishes and comes back) breaks the polygon.
    std::vector<double> t, lo, hi;
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      if (i > 0 && r.t[i] - r.t[i - 1] > 0.15 + 1.5 * (r.t.size() > 1 ? r.t[1] - r.t[0] : 0.0)) {
        t.push_back(kNan);
        lo.push_back(kNan);
        hi.push_back(kNan);
      }
      t.push_back(r.t[i]);
      lo.push_back(r.s_lo[i]);
      hi.push_back(r.s_hi[i]);
    }
    ax.fill_between(t, lo, hi, fill(kObstacleFill, 0.45, colors::kBlack),
                    first ? "obstacle ST region" : "");
    first = false;
  }
}

void label_st_regions(Axes& ax, const std::vector<StRegion>& regions) {
  for (const StRegion& r : regions) {
    if (r.t.empty()) continue;
    const std::size_t mid = r.t.size() / 2;
    ax.text(r.t[mid], 0.5 * (r.s_lo[mid] + r.s_hi[mid]), r.id, text_style(16.0));
  }
}

void draw_speed_profiles(Axes& ax, const CycleLayers& c, std::vector<double> SpeedSeries::*value) {
  if (!c.dp_speed.empty()) {
    LineStyle dp = dashed(colors::kBlack, 2.5);
    dp.marker = Marker::Square;
    dp.marker_px = 8.0;
    ax.plot(c.dp_speed.t, c.dp_speed.*value, "DP speed profile", dp);
  }
  if (!c.qp_speed.empty()) {
    ax.plot(c.qp_speed.t, c.qp_speed.*value, "QP speed profile", solid(colors::kVermillion, 3.0));
  }
}

Figure speed_st_figure(const std::string& scenario, const CycleLayers& c,
                       std::optional<double> target_speed_mps, const RenderOptions& options) {
  Figure fig(figure_options(options, "Speed planning at t = " + fixed(c.time_s, 1) + " s, " +
                                         guide_look(c.guide).label + " (" + scenario + ")"));
  Axes& st = fig.add_subplot(1, 2, 0, 0);
  st.title("ST graph, " + sampling_name(c.uniform) + " sampling")
      .x_label("t [s]")
      .y_label("s [m]")
      .legend(LegendLoc::Best);
  draw_st_regions(st, c.st_regions);
  label_st_regions(st, c.st_regions);
  draw_speed_profiles(st, c, &SpeedSeries::s);
  Axes& vt = fig.add_subplot(1, 2, 0, 1);
  vt.title("speed profile").x_label("t [s]").y_label("v [m/s]").legend(LegendLoc::Best);
  if (target_speed_mps) {
    vt.hline(*target_speed_mps, dashed(kLaneLine, 1.5),
             "V_ref " + fixed(*target_speed_mps, 2) + " m/s");
  }
  draw_speed_profiles(vt, c, &SpeedSeries::v);
  return fig;
}

}  // namespace apfplan::render::paper
