#include "core/render/generalisation_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace apfplan::render {

namespace {

constexpr double kBin = 0.05;                  // [m] histogram bin
constexpr double kGapLo = -0.5, kGapHi = 4.0;  // [m] histogram range; outside: end bins
constexpr Color kBandColor = colors::kBluishGreen;

std::string fixed2(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pct(long long part, long long whole) {
  return whole > 0
             ? fixed2(100.0 * static_cast<double>(part) / static_cast<double>(whole), 1) + " %"
             : "-";
}

FillStyle fill_style(Color color, double alpha, std::optional<Color> edge = std::nullopt) {
  FillStyle f;
  f.color = color;
  f.alpha = alpha;
  f.edge = edge;
  return f;
}

LineStyle line_style(Color color, Dash dash, double width = 2.0) {
  LineStyle s;
  s.color = color;
  s.dash = dash;
  s.width_px = width;
  s.marker = Marker::None;
  return s;
}

// The guide's legend name and colour; a "-uniform" folder keeps its suffix.
GuideLook look_of(const std::string& folder) {
  const auto dash = folder.find('-');
  GuideLook look = guide_look(folder.substr(0, dash));
  if (dash != std::string::npos) look.label += " (" + folder.substr(dash + 1) + ")";
  return look;
}

// The gap axis shown: the data's, within [kGapLo, kGapHi], on whole bins; and the range of
// e(v) over the steps.
struct GapRange {
  double lo, hi, e_lo, e_hi;
};

GapRange gap_range(const std::vector<GuideGapSteps>& runs, double gap_max_m) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double e_lo = lo, e_hi = -lo;
  for (const GuideGapSteps& r : runs) {
    for (const double g : r.gap_m) {
      lo = std::min(lo, g);
      hi = std::max(hi, g);
    }
    for (const double e : r.margin_m) {
      e_lo = std::min(e_lo, e);
      e_hi = std::max(e_hi, e);
    }
  }
  if (!(hi >= lo)) lo = 0.0, hi = 2.0;
  if (!(e_hi >= e_lo)) e_lo = e_hi = 0.87;
  lo = std::floor(std::max(kGapLo, std::min(lo, e_lo - 0.1)) / kBin) * kBin;
  hi = std::ceil(std::min(kGapHi, std::max(hi, gap_max_m + 0.1)) / kBin) * kBin;
  return {lo, hi, e_lo, e_hi};
}

}  // namespace

Figure gap_distribution_figure(const std::string& suite, const std::vector<GuideGapSteps>& runs,
                               double gap_max_m, const RenderOptions& options) {
  const int panels = std::max<int>(1, static_cast<int>(runs.size()));
  FigureOptions fo{.width_px = options.width,
                   .height_px = std::max(options.height, 260 * panels),
                   .scale = options.scale,
                   .title = "Lateral gap on the counted passing steps, suite " + suite};
  Figure fig(fo);
  const GapRange range = gap_range(runs, gap_max_m);
  const double lo = range.lo, hi = range.hi, e_lo = range.e_lo, e_hi = range.e_hi;
  const int bins = std::max(1, static_cast<int>(std::lround((hi - lo) / kBin)));

  for (int p = 0; p < panels; ++p) {
    Axes& ax = fig.add_subplot(panels, 1, p, 0);
    if (runs.empty()) {
      ax.title("no counted passing steps");
      continue;
    }
    const GuideGapSteps& r = runs[static_cast<std::size_t>(p)];
    std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
    long long in = 0, below = 0, above = 0;
    for (std::size_t k = 0; k < r.gap_m.size(); ++k) {
      const double g = r.gap_m[k];
      const int b = std::clamp(static_cast<int>(std::floor((g - lo) / kBin)), 0, bins - 1);
      count[static_cast<std::size_t>(b)] += 1.0;
      const double e = k < r.margin_m.size() ? r.margin_m[k] : e_lo;
      if (g < e) {
        ++below;
      } else if (g > gap_max_m) {
        ++above;
      } else {
        ++in;
      }
    }
    const double n = static_cast<double>(r.gap_m.size());
    double top = 1.0;
    std::vector<double> xs, zero, ys;
    for (int b = 0; b < bins; ++b) {
      const double share = n > 0 ? 100.0 * count[static_cast<std::size_t>(b)] / n : 0.0;
      top = std::max(top, share);
      for (const double x : {lo + b * kBin, lo + (b + 1) * kBin}) {
        xs.push_back(x);
        ys.push_back(share);
        zero.push_back(0.0);
      }
    }
    top *= 1.15;
    const GuideLook look = look_of(r.guide);
    ax.x_limits(lo, hi).y_limits(0.0, top);
    ax.fill_between({e_lo, gap_max_m}, {0.0, 0.0}, {top, top}, fill_style(kBandColor, 0.18),
                    "band [e(v), " + fixed2(gap_max_m, 2) + " m]");
    if (e_hi > e_lo + 1e-6) {
      // Where the lower edge lies depends on the ego speed: e(v) of the slowest to the fastest
      // step.
      ax.fill_between({e_lo, e_hi}, {0.0, 0.0}, {top, top}, fill_style(kBandColor, 0.22),
                      "e(v) over the steps: " + fixed2(e_lo, 3) + "-" + fixed2(e_hi, 3) + " m");
    }
    ax.fill_between(xs, zero, ys, fill_style(look.line.color, 0.55, look.line.color),
                    look.label + ": " + std::to_string(r.gap_m.size()) + " steps");
    ax.title(look.label + ": in band " + pct(in, static_cast<long long>(n)) + ", below " +
             pct(below, static_cast<long long>(n)) + ", above " +
             pct(above, static_cast<long long>(n)));
    ax.y_label("steps [%]");
    if (p == panels - 1) ax.x_label("lateral gap [m] (bins of 0.05 m; outside the axis: end bins)");
    ax.legend(LegendLoc::OutsideRight);  // the same in every panel, so the x axes align
  }
  return fig;
}

Figure gap_vs_lane_centre_figure(const std::string& suite,
                                 const std::vector<GuideGapPoints>& guides, double margin_lo_m,
                                 double gap_max_m, const RenderOptions& options) {
  const int n = std::max<int>(1, static_cast<int>(guides.size()));
  const int cols = n >= 2 ? 2 : 1, rows = (n + cols - 1) / cols;
  FigureOptions fo{.width_px = options.width,
                   .height_px = std::max(options.height, 520 * rows),
                   .scale = options.scale,
                   .title = "Mean gap of each counted pass vs its lane-centre gap, suite " + suite};
  Figure fig(fo);
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = gap_max_m + 0.2;
  bool any = false;
  for (const GuideGapPoints& v : guides) {
    for (std::size_t i = 0; i < v.lane_centre_gap_m.size(); ++i) {
      const double x = v.lane_centre_gap_m[i], y = v.mean_gap_m[i];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (!any) x_lo = x_hi = x, y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
      any = true;
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
  }
  x_lo = std::min(x_lo, 0.0);
  const double x_pad = 0.05 * (x_hi - x_lo + 0.1), y_pad = 0.05 * (y_hi - y_lo + 0.1);
  for (int i = 0; i < n; ++i) {
    Axes& ax = fig.add_subplot(rows, cols, i / cols, i % cols);
    // Head room above the data for the legend, so that it covers no point.
    ax.x_limits(x_lo - x_pad, x_hi + x_pad).y_limits(y_lo - y_pad, y_hi + 1.0 * (y_hi - y_lo));
    ax.x_label("lane-centre gap [m]").y_label("mean gap over the pass [m]");
    if (guides.empty()) {
      ax.title("no counted passes with a lane-centre gap");
      continue;
    }
    const GuideGapPoints& v = guides[static_cast<std::size_t>(i)];
    const GuideLook look = look_of(v.guide);
    ax.band(margin_lo_m, gap_max_m, fill_style(kBandColor, 0.18, kBandColor),
            "band " + fixed2(margin_lo_m, 2) + "-" + fixed2(gap_max_m, 2) + " m (lowest e(v))");
    ax.plot({x_lo - x_pad, x_hi + x_pad}, {x_lo - x_pad, x_hi + x_pad}, "gap = lane-centre gap",
            line_style(colors::kGrey, Dash::Dotted, 1.5));
    MarkerStyle m;
    m.marker = look.line.marker == Marker::None ? Marker::Circle : look.line.marker;
    m.size_px = 8.0;
    m.color = look.line.color;
    m.filled = false;
    ax.scatter(v.lane_centre_gap_m, v.mean_gap_m, m,
               std::to_string(v.lane_centre_gap_m.size()) + " counted passes");
    if (std::isfinite(v.fit.slope)) {
      const double a = v.fit.intercept, b = v.fit.slope;
      ax.plot({x_lo, x_hi}, {a + b * x_lo, a + b * x_hi},
              "OLS: slope " + fixed2(b, 3) + " +- " + fixed2(v.fit.slope_se, 3),
              line_style(colors::kBlack, Dash::Solid, 2.5));
    }
    ax.title(look.label +
             (std::isfinite(v.fit.slope)
                  ? ": slope " + fixed2(v.fit.slope, 2) + " (n = " + std::to_string(v.fit.n) + ")"
                  : ": no slope (n = " + std::to_string(v.fit.n) + ")"));
    ax.legend(LegendLoc::UpperLeft);
  }
  return fig;
}

}  // namespace apfplan::render
