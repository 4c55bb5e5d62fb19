// Fig. 13 (paper_figures.h): plan time per cycle, adaptive against uniform sampling.

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/render/paper_figures.h"
#include "core/render/paper_style.h"

namespace apfplan::render::paper {
namespace {

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNan;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::vector<std::string> paired_guides(const std::vector<RunSeries>& runs) {
  std::vector<std::string> out;
  for (const RunSeries& a : runs) {
    if (a.uniform) continue;
    for (const RunSeries& b : runs) {
      if (b.uniform && b.guide == a.guide) {
        out.push_back(a.guide);
        break;
      }
    }
  }
  return out;
}

Figure plan_time_figure(const std::string& scenario, const std::vector<RunSeries>& runs,
                        const RenderOptions& options) {
  Figure fig(figure_options(
      options, "Plan time per cycle (points) and its 1 s running mean (" + scenario + ")"));
  const std::vector<std::string> guides = paired_guides(runs);
  const int n = static_cast<int>(guides.size());
  const int cols = n <= 1 ? 1 : 2, rows = (n + cols - 1) / cols;
  double lo = std::numeric_limits<double>::infinity();
  for (const RunSeries& r : runs) {
    for (double v : r.ego.plan_ms) {
      if (v > 0.0) lo = std::min(lo, v);
    }
  }
  // A log axis shows both the few-ms cycles and the limit; the decade above the limit holds
  // the legend.
  const double y_lo = std::isfinite(lo) ? std::pow(10.0, std::floor(std::log10(lo * 0.8))) : 0.1;
  for (int k = 0; k < n; ++k) {
    Axes& ax = fig.add_subplot(rows, cols, k / cols, k % cols);
    const GuideLook look = guide_look(guides[std::size_t(k)]);
    ax.title(look.label).x_label("t [s]").y_label("plan time [ms]");
    ax.y_scale(Scale::Log).y_limits(y_lo, 10.0 * kRealTimeLimitMs).legend(LegendLoc::UpperRight);
    ax.hline(kRealTimeLimitMs, dashed(colors::kBlack, 2.0, Dash::DashDot),
             fixed(kRealTimeLimitMs, 0) + " ms real-time limit");
    for (const bool uniform : {true, false}) {
      for (const RunSeries& r : runs) {
        if (r.guide != guides[std::size_t(k)] || r.uniform != uniform) continue;
        const Color color = uniform ? Color{90, 90, 90} : look.line.color;
        MarkerStyle m =
            uniform ? marker(Marker::Plus, 7.0, color, false) : marker(Marker::Circle, 5.0, color);
        m.edge_px = 1.4;
        ax.scatter(r.ego.t, r.ego.plan_ms, m,
                   sampling_name(uniform) + " (median " + fixed(median(r.ego.plan_ms), 1) + " ms)");
        // Running mean over 1 s (11 cycles at 0.1 s): the level under the alternation of short
        // and long cycles (a running median would jump between the two).
        std::vector<double> level(r.ego.plan_ms.size(), kNan);
        for (std::size_t i = 0; i < level.size(); ++i) {
          const std::size_t from = i >= 5 ? i - 5 : 0, to = std::min(level.size(), i + 6);
          double sum = 0.0;
          int count = 0;
          for (std::size_t j = from; j < to; ++j) {
            if (!std::isfinite(r.ego.plan_ms[j])) continue;
            sum += r.ego.plan_ms[j];
            ++count;
          }
          if (count > 0) level[i] = sum / count;
        }
        LineStyle line = uniform ? dashed(color, 2.5) : solid(color, 3.0);
        ax.plot(r.ego.t, level, "", line);
      }
    }
  }
  return fig;
}

}  // namespace apfplan::render::paper
