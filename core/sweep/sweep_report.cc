#include "core/sweep/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "core/common/file_io.h"
#include "core/experiment/tables.h"
#include "core/render/figure.h"

namespace apfplan::sweep {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxDistinctLevels = 12;
constexpr int kBins = 6;
constexpr std::size_t kMaxHeatMaps = 6;
constexpr std::size_t kMaxFailedListed = 20;

double metric_of(const ResultRow& row, const std::string& name) {
  const auto it = row.metrics.find(name);
  return it == row.metrics.end() ? kNan : it->second;
}

std::string short_number(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string cell(std::string text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

void table_row(std::string& out, const std::vector<std::string>& cells) {
  out += "|";
  // Appended piecewise: g++ 12 gives a false -Wrestrict on " " + std::string&& (GCC PR 105651).
  for (const auto& c : cells) {
    out += ' ';
    out += cell(c);
    out += " |";
  }
  out += "\n";
}

void table_header(std::string& out, const std::vector<std::string>& cells, std::size_t left = 1) {
  table_row(out, cells);
  out += "|";
  for (std::size_t i = 0; i < cells.size(); ++i) out += i < left ? "---|" : "---:|";
  out += "\n";
}

std::string format_metric(const ReportMetric& m, double v) {
  if (m.name == "summary.in_band_share") return percent(v, 1);
  return fixed(v, m.decimals);
}

Factor categorical(const SweepResults& results, const std::string& name,
                   const std::function<std::string(const ResultRow&)>& label) {
  Factor f;
  f.name = name;
  for (const ResultRow& row : results.runs) {
    const std::string l = label(row);
    auto it = std::find(f.labels.begin(), f.labels.end(), l);
    if (it == f.labels.end()) {
      f.labels.push_back(l);
      it = f.labels.end() - 1;
    }
    f.level.push_back(static_cast<int>(it - f.labels.begin()));
  }
  f.coordinates.assign(f.labels.size(), kNan);
  return f;
}

Factor numeric(const SweepResults& results, std::size_t column) {
  Factor f;
  f.name = results.params[column];
  f.is_parameter = true;
  const ParamSpec* spec = find_param(f.name);
  if (spec != nullptr && spec->type == ParamType::kChoice) {
    // Levels in the registry's order of the choices.
    std::vector<int> present(spec->choices.size(), 0);
    for (const ResultRow& row : results.runs) {
      const double v = row.values[column];
      if (std::isfinite(v)) present[static_cast<std::size_t>(v)] = 1;
    }
    std::vector<int> level_of(spec->choices.size(), -1);
    for (std::size_t c = 0; c < spec->choices.size(); ++c) {
      if (!present[c]) continue;
      level_of[c] = static_cast<int>(f.labels.size());
      f.labels.emplace_back(spec->choices[c]);
      f.coordinates.push_back(static_cast<double>(c));
    }
    for (const ResultRow& row : results.runs) {
      const double v = row.values[column];
      f.level.push_back(std::isfinite(v) ? level_of[static_cast<std::size_t>(v)] : -1);
    }
    return f;
  }
  std::vector<double> distinct;
  for (const ResultRow& row : results.runs) {
    if (std::isfinite(row.values[column])) distinct.push_back(row.values[column]);
  }
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() <= kMaxDistinctLevels) {
    for (const double v : distinct) {
      f.labels.push_back(spec != nullptr ? canonical_value(*spec, v) : short_number(v));
      f.coordinates.push_back(v);
    }
    for (const ResultRow& row : results.runs) {
      const double v = row.values[column];
      const auto it = std::lower_bound(distinct.begin(), distinct.end(), v);
      f.level.push_back(std::isfinite(v) ? static_cast<int>(it - distinct.begin()) : -1);
    }
    return f;
  }
  const double lo = distinct.front(), hi = distinct.back();
  f.log_bins = lo > 0.0 && hi / lo >= 100.0;
  const auto t = [&](double v) { return f.log_bins ? std::log10(v) : v; };
  const auto inv = [&](double x) { return f.log_bins ? std::pow(10.0, x) : x; };
  const double a = t(lo), b = t(hi), w = (b - a) / kBins;
  for (int k = 0; k < kBins; ++k) {
    const double e0 = inv(a + k * w), e1 = inv(a + (k + 1) * w);
    f.labels.push_back("[" + short_number(e0) + ", " + short_number(e1) + (k + 1 == kBins ? "]" : ")"));
    f.coordinates.push_back(inv(a + (k + 0.5) * w));
  }
  for (const ResultRow& row : results.runs) {
    const double v = row.values[column];
    if (!std::isfinite(v)) {
      f.level.push_back(-1);
      continue;
    }
    const int k = static_cast<int>(std::floor((t(v) - a) / w));
    f.level.push_back(std::clamp(k, 0, kBins - 1));
  }
  return f;
}

std::vector<std::string> run_cells(const SweepResults& r, const ResultRow& row) {
  std::vector<std::string> cells = {"`" + row.run_id + "`", row.scenario, row.guide, row.sampling,
                                    std::to_string(row.seed)};
  for (const auto& label : row.labels) cells.push_back(label);
  (void)r;
  return cells;
}

std::vector<std::string> run_header(const SweepResults& r) {
  std::vector<std::string> cells = {"run id", "scenario", "guide", "sampling", "seed"};
  for (const auto& p : r.params) cells.push_back(p);
  return cells;
}

// ---- figures

struct Axis {
  std::vector<double> coordinate;  // per level
  std::string label;
  double half_step = 0.5;
};

// Heat-map cells need evenly spaced centres: the values when they are, their log10 when that
// is, else the level index.
Axis heat_axis(const Factor& f) {
  const std::string unit = [&] {
    const ParamSpec* p = find_param(f.name);
    return p != nullptr && p->unit != "1" && !p->unit.empty() ? " [" + std::string(p->unit) + "]"
                                                             : std::string();
  }();
  auto even = [](const std::vector<double>& c) {
    if (c.size() < 2) return false;
    const double d = c[1] - c[0];
    for (std::size_t i = 1; i + 1 < c.size(); ++i) {
      if (std::abs((c[i + 1] - c[i]) - d) > 1e-6 * std::abs(d)) return false;
    }
    return d != 0.0 && std::all_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); });
  };
  Axis axis;
  const bool categorical = !f.coordinates.empty() && !std::isfinite(f.coordinates.front());
  if (!categorical && !f.log_bins && even(f.coordinates)) {
    axis.coordinate = f.coordinates;
    axis.label = f.name + unit;
  } else {
    std::vector<double> logs;
    bool positive = !categorical;
    for (const double c : f.coordinates) {
      positive = positive && c > 0.0;
      logs.push_back(positive ? std::log10(c) : kNan);
    }
    if (positive && even(logs)) {
      axis.coordinate = logs;
      axis.label = "log10 " + f.name + unit;
    } else {
      for (std::size_t i = 0; i < f.labels.size(); ++i) axis.coordinate.push_back(static_cast<double>(i));
      axis.label = f.name + " (level index, see report.md)";
    }
  }
  axis.half_step =
      axis.coordinate.size() > 1 ? 0.5 * (axis.coordinate[1] - axis.coordinate[0]) : 0.5;
  return axis;
}

Status effect_figure(const SweepResults& results, const Factor& f, std::size_t column,
                     const std::filesystem::path& file) {
  render::Figure fig({.width_px = 1600, .height_px = 1100, .scale = 1.0,
                      .title = "Effect of " + f.name + " (" + results.info.at("name") + ")"});
  const bool categorical = !f.coordinates.empty() && !std::isfinite(f.coordinates.front());
  const ParamSpec* spec = find_param(f.name);
  const std::string unit = spec != nullptr && spec->unit != "1" && !spec->unit.empty()
                               ? " [" + std::string(spec->unit) + "]"
                               : "";
  const auto& metrics = report_metrics();
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    render::Axes& ax = fig.add_subplot(2, 2, static_cast<int>(m / 2), static_cast<int>(m % 2));
    ax.x_label(f.name + unit).y_label(metrics[m].label).margin(0.06);
    if (f.log_bins) ax.x_scale(render::Scale::Log);
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < results.runs.size(); ++i) {
      const double y = metric_of(results.runs[i], metrics[m].name);
      if (!std::isfinite(y) || f.level[i] < 0) continue;
      xs.push_back(categorical ? static_cast<double>(f.level[i]) : results.runs[i].values[column]);
      ys.push_back(y);
    }
    ax.scatter(xs, ys,
               render::MarkerStyle{.marker = render::Marker::Circle, .size_px = 7.0,
                                   .color = render::colors::kGrey, .filled = true},
               "runs");
    const LevelMeans means = level_means(results, f, metrics[m].name);
    std::vector<double> lx, ly;
    for (std::size_t k = 0; k < f.labels.size(); ++k) {
      if (means.count[k] == 0) continue;
      lx.push_back(categorical ? static_cast<double>(k) : f.coordinates[k]);
      ly.push_back(means.mean[k]);
    }
    ax.plot(lx, ly, "mean per level",
            render::LineStyle{.color = render::colors::kBlue, .width_px = 3.0,
                              .dash = render::Dash::Solid, .marker = render::Marker::Square});
  }
  return fig.save_png(file);
}

Status heat_figure(const SweepResults& results, const Factor& fx, const Factor& fy,
                   const std::filesystem::path& file) {
  render::Figure fig({.width_px = 1800, .height_px = 800, .scale = 1.0,
                      .title = fx.name + " x " + fy.name + " (" + results.info.at("name") +
                               ", means over the other factors)"});
  const Axis ax_x = heat_axis(fx), ax_y = heat_axis(fy);
  const std::vector<std::pair<std::string, std::string>> panels = {
      {"summary.in_band_share", "mean in-band share"}, {"summary.gap_min_m", "mean least gap [m]"}};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const std::size_t nx = fx.labels.size(), ny = fy.labels.size();
    std::vector<double> sum(nx * ny, 0.0);
    std::vector<std::size_t> count(nx * ny, 0);
    for (std::size_t i = 0; i < results.runs.size(); ++i) {
      const double v = metric_of(results.runs[i], panels[p].first);
      if (!std::isfinite(v) || fx.level[i] < 0 || fy.level[i] < 0) continue;
      const std::size_t c = static_cast<std::size_t>(fy.level[i]) * nx +
                            static_cast<std::size_t>(fx.level[i]);
      sum[c] += v;
      ++count[c];
    }
    render::Grid2D grid;
    grid.nx = static_cast<int>(nx);
    grid.ny = static_cast<int>(ny);
    grid.x0 = ax_x.coordinate.front() - ax_x.half_step;
    grid.x1 = ax_x.coordinate.back() + ax_x.half_step;
    grid.y0 = ax_y.coordinate.front() - ax_y.half_step;
    grid.y1 = ax_y.coordinate.back() + ax_y.half_step;
    for (std::size_t c = 0; c < nx * ny; ++c) {
      grid.values.push_back(count[c] > 0 ? sum[c] / static_cast<double>(count[c]) : kNan);
    }
    render::Axes& ax = fig.add_subplot(1, 2, 0, static_cast<int>(p));
    ax.title(panels[p].second).x_label(ax_x.label).y_label(ax_y.label).grid(false);
    ax.heat_map(std::move(grid)).color_bar(panels[p].second);
  }
  return fig.save_png(file);
}

std::string figure_name(std::string text) {
  for (char& c : text) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
          c == '_' || c == '.' || c == '-')) {
      c = '_';
    }
  }
  return text;
}

}  // namespace

const std::vector<ReportMetric>& report_metrics() {
  static const std::vector<ReportMetric> metrics = {
      {"summary.gap_min_m", "least lateral gap [m]", true, 3},
      {"summary.in_band_share", "in-band share", true, 3},
      {"smoothness.yaw_rate_rms_radps", "yaw-rate RMS [rad/s]", false, 4},
      {"timing.plan_ms_median", "plan time median [ms]", false, 2},
  };
  return metrics;
}

std::vector<Factor> sweep_factors(const SweepResults& results) {
  std::vector<Factor> out;
  Factor v = categorical(results, "guide", [](const ResultRow& r) { return r.guide; });
  if (v.labels.size() > 1) out.push_back(std::move(v));
  Factor s = categorical(results, "sampling", [](const ResultRow& r) { return r.sampling; });
  if (s.labels.size() > 1) out.push_back(std::move(s));
  for (std::size_t c = 0; c < results.params.size(); ++c) {
    Factor f = numeric(results, c);
    if (f.labels.size() > 1) out.push_back(std::move(f));
  }
  return out;
}

LevelMeans level_means(const SweepResults& results, const Factor& factor,
                       const std::string& metric) {
  LevelMeans out;
  out.mean.assign(factor.labels.size(), 0.0);
  out.count.assign(factor.labels.size(), 0);
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    const double v = metric_of(results.runs[i], metric);
    const int k = factor.level[i];
    if (k < 0 || !std::isfinite(v)) continue;
    out.mean[static_cast<std::size_t>(k)] += v;
    ++out.count[static_cast<std::size_t>(k)];
  }
  for (std::size_t k = 0; k < out.mean.size(); ++k) {
    out.mean[k] = out.count[k] > 0 ? out.mean[k] / static_cast<double>(out.count[k]) : kNan;
  }
  return out;
}

namespace {

std::vector<std::size_t> ranked(const SweepResults& results, const ReportMetric& metric,
                                bool best_first) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    if (std::isfinite(metric_of(results.runs[i], metric.name))) idx.push_back(i);
  }
  const bool descending = metric.higher_is_better == best_first;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    const double va = metric_of(results.runs[a], metric.name);
    const double vb = metric_of(results.runs[b], metric.name);
    if (va != vb) return descending ? va > vb : va < vb;
    return results.runs[a].run_index < results.runs[b].run_index;
  });
  return idx;
}

}  // namespace

std::vector<std::size_t> best_runs(const SweepResults& results, const ReportMetric& metric,
                                   std::size_t n) {
  auto idx = ranked(results, metric, true);
  if (idx.size() > n) idx.resize(n);
  return idx;
}

std::vector<std::size_t> worst_runs(const SweepResults& results, const ReportMetric& metric,
                                    std::size_t n) {
  auto idx = ranked(results, metric, false);
  if (idx.size() > n) idx.resize(n);
  return idx;
}

namespace {

struct StatusCounts {
  std::size_t ok = 0, collision = 0, error = 0;
};

StatusCounts status_counts(const SweepResults& results) {
  StatusCounts n;
  for (const ResultRow& row : results.runs) {
    if (row.status == "ok") ++n.ok;
    else if (row.status == "collision") ++n.collision;
    else ++n.error;
  }
  return n;
}

// The title, where the results come from, and how many runs they hold.
void append_heading(std::string& out, const SweepResults& results, const StatusCounts& n) {
  const auto info = [&](const char* key) {
    const auto it = results.info.find(key);
    return it == results.info.end() ? std::string("?") : it->second;
  };
  out += "# " + (info("kind") == "tune" ? std::string("Tune") : std::string("Sweep")) +
         " report: " + info("name") + "\n\n";
  out += "Source `" + info("source") + "` (sha256 `" + info("sha256").substr(0, 16) +
         "`), apfplan " + info("apfplan_version") + " (git " + info("git_revision") +
         "), created " + info("created_utc") + ".\n\n";
  out += "Runs recorded: " + std::to_string(results.runs.size()) + " of " + info("run_count") +
         " (ok " + std::to_string(n.ok) + ", collision " + std::to_string(n.collision) +
         ", error " + std::to_string(n.error) + ").";
  if (!results.params.empty()) {
    out += " Swept parameters:";
    for (std::size_t i = 0; i < results.params.size(); ++i) {
      out += (i == 0 ? " `" : ", `") + results.params[i] + "`";
    }
    out += ".";
  }
  out += "\n\n";
}

void append_best_and_worst(std::string& out, const SweepResults& results, std::size_t top) {
  out += "## Best and worst runs\n\n";
  for (const ReportMetric& m : report_metrics()) {
    out += "### " + m.label + " (" + (m.higher_is_better ? "higher" : "lower") +
           " is better)\n\n";
    std::vector<std::string> header = {"rank"};
    for (auto& c : run_header(results)) header.push_back(c);
    header.push_back(m.label);
    table_header(out, header, 5);  // rank, run id, scenario, guide, sampling
    const auto add = [&](const std::vector<std::size_t>& idx, const std::string& tag) {
      for (std::size_t r = 0; r < idx.size(); ++r) {
        std::vector<std::string> cells = {tag + " " + std::to_string(r + 1)};
        for (auto& c : run_cells(results, results.runs[idx[r]])) cells.push_back(c);
        cells.push_back(format_metric(m, metric_of(results.runs[idx[r]], m.name)));
        table_row(out, cells);
      }
    };
    add(best_runs(results, m, top), "best");
    add(worst_runs(results, m, top), "worst");
    out += "\n";
  }
}

// A factor's effect on a metric: the spread of its level means, with the best level.
std::string effect_cell(const SweepResults& results, const Factor& f, const ReportMetric& m) {
  const LevelMeans lm = level_means(results, f, m.name);
  int best = -1;
  double lo = kNan, hi = kNan;
  for (std::size_t k = 0; k < lm.mean.size(); ++k) {
    if (lm.count[k] == 0) continue;
    const double v = lm.mean[k];
    lo = std::isfinite(lo) ? std::min(lo, v) : v;
    hi = std::isfinite(hi) ? std::max(hi, v) : v;
    if (best < 0 || (m.higher_is_better ? v > lm.mean[static_cast<std::size_t>(best)]
                                        : v < lm.mean[static_cast<std::size_t>(best)])) {
      best = static_cast<int>(k);
    }
  }
  const double spread = hi - lo;
  return best < 0 ? "-"
                  : (m.name == "summary.in_band_share" ? fixed(100.0 * spread, 1) + " pp"
                                                       : fixed(spread, m.decimals)) +
                        " (best " + f.labels[static_cast<std::size_t>(best)] + ")";
}

// One factor's level means, and its effect figure where one was drawn.
void append_factor_levels(std::string& out, const SweepResults& results, const Factor& f,
                          const std::vector<std::string>& figures) {
  out += "### " + f.name + "\n\n";
  std::vector<std::string> h = {f.name + (f.log_bins ? " (log bins)" : ""), "runs"};
  for (const ReportMetric& m : report_metrics()) h.push_back(m.label);
  table_header(out, h);
  std::vector<LevelMeans> lms;
  for (const ReportMetric& m : report_metrics()) lms.push_back(level_means(results, f, m.name));
  std::vector<std::size_t> runs_at(f.labels.size(), 0);
  for (const int k : f.level) {
    if (k >= 0) ++runs_at[static_cast<std::size_t>(k)];
  }
  for (std::size_t k = 0; k < f.labels.size(); ++k) {
    std::vector<std::string> cells = {f.labels[k], std::to_string(runs_at[k])};
    for (std::size_t m = 0; m < lms.size(); ++m) {
      cells.push_back(format_metric(report_metrics()[m], lms[m].mean[k]));
    }
    table_row(out, cells);
  }
  out += "\n";
  const std::string fig = "effect_" + figure_name(f.name) + ".png";
  if (std::find(figures.begin(), figures.end(), fig) != figures.end()) {
    out += "![" + f.name + "](" + fig + ")\n\n";
  }
}

void append_effects(std::string& out, const SweepResults& results,
                    const std::vector<std::string>& figures) {
  const std::vector<Factor> factors = sweep_factors(results);
  if (factors.empty()) return;
  out += "## Effects\n\nMean of each metric per level of a factor, over every run at that "
         "level (all scenarios, seeds and values of the other factors). The effect size is "
         "the spread of the level means (largest minus smallest), with the best level.\n\n";
  std::vector<std::string> header = {"factor"};
  for (const ReportMetric& m : report_metrics()) header.push_back(m.label);
  table_header(out, header);
  for (const Factor& f : factors) {
    std::vector<std::string> cells = {f.name};
    for (const ReportMetric& m : report_metrics()) cells.push_back(effect_cell(results, f, m));
    table_row(out, cells);
  }
  out += "\n";
  for (const Factor& f : factors) append_factor_levels(out, results, f, figures);
}

void append_heat_maps(std::string& out, const std::vector<std::string>& figures) {
  bool heading = false;
  for (const auto& fig : figures) {
    if (!fig.starts_with("heatmap_")) continue;
    if (!heading) out += "## Heat maps\n\n";
    heading = true;
    out += "![" + fig + "](" + fig + ")\n\n";
  }
}

void append_failed_runs(std::string& out, const SweepResults& results, const StatusCounts& n) {
  if (n.collision + n.error == 0) return;
  out += "## Runs with a collision or an error\n\n";
  std::vector<std::string> header = run_header(results);
  header.push_back("status");
  header.push_back("error");
  table_header(out, header);
  std::size_t listed = 0;
  for (const ResultRow& row : results.runs) {
    if (row.status == "ok") continue;
    if (listed++ == kMaxFailedListed) break;
    auto cells = run_cells(results, row);
    cells.push_back(row.status);
    cells.push_back(row.error.empty() ? "-" : row.error);
    table_row(out, cells);
  }
  if (n.collision + n.error > kMaxFailedListed) {
    out += "\n(first " + std::to_string(kMaxFailedListed) + " of " +
           std::to_string(n.collision + n.error) + ")\n";
  }
  out += "\n";
}

}  // namespace

std::string report_markdown(const SweepResults& results, const std::vector<std::string>& figures,
                            std::size_t top) {
  const StatusCounts n = status_counts(results);
  std::string out;
  append_heading(out, results, n);
  append_best_and_worst(out, results, top);
  append_effects(out, results, figures);
  append_heat_maps(out, figures);
  append_failed_runs(out, results, n);
  return out;
}

Result<ReportFiles> write_report(const SweepResults& results, const std::filesystem::path& out_dir,
                                 std::size_t top, bool figures) {
  ReportFiles files;
  std::vector<std::string> names;
  if (figures) {
    const std::vector<Factor> factors = sweep_factors(results);
    std::vector<const Factor*> params;
    for (const Factor& f : factors) {
      if (!f.is_parameter) continue;
      params.push_back(&f);
      const auto column = static_cast<std::size_t>(
          std::find(results.params.begin(), results.params.end(), f.name) - results.params.begin());
      const std::string name = "effect_" + figure_name(f.name) + ".png";
      if (Status st = effect_figure(results, f, column, out_dir / name); !st) return st.error();
      names.push_back(name);
      files.figures.push_back(out_dir / name);
    }
    std::size_t maps = 0;
    for (std::size_t a = 0; a < params.size() && maps < kMaxHeatMaps; ++a) {
      for (std::size_t b = a + 1; b < params.size() && maps < kMaxHeatMaps; ++b, ++maps) {
        const std::string name =
            "heatmap_" + figure_name(params[a]->name) + "__" + figure_name(params[b]->name) + ".png";
        if (Status st = heat_figure(results, *params[a], *params[b], out_dir / name); !st) {
          return st.error();
        }
        names.push_back(name);
        files.figures.push_back(out_dir / name);
      }
    }
  }
  files.markdown = out_dir / "report.md";
  if (Status st = write_file_atomic(files.markdown, report_markdown(results, names, top)); !st) {
    return st.error();
  }
  return files;
}

}  // namespace apfplan::sweep
