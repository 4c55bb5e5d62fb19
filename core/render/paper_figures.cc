#include "core/render/paper_figures.h"

#include <algorithm>
#include <limits>
#include <system_error>

#include "core/render/commonroad_figure.h"
#include "core/render/paper_series.h"
#include "core/render/paper_style.h"

namespace apfplan::render {
namespace {

namespace fs = std::filesystem;

}  // namespace

GuideLook guide_look(std::string_view guide) {
  LineStyle s;
  s.width_px = 2.5;
  s.marker_px = 11.0;
  s.marker_every_px = 120.0;
  std::string label(guide);
  if (guide == "traditional") {
    s.color = colors::kBlue;
    s.dash = Dash::Dashed;
    s.marker = Marker::Square;
  } else if (guide == "dp") {
    label = "DP";
    s.color = colors::kOrange;
    s.dash = Dash::DashDot;
    s.marker = Marker::Triangle;
  } else if (guide == "rrt") {
    label = "RRT";
    s.color = colors::kReddishPurple;
    s.dash = Dash::Dotted;
    s.marker = Marker::Diamond;
    s.width_px = 3.0;  // dots of a thin line fade out
  } else if (guide == "apf") {
    label = "improved APF";
    s.color = colors::kVermillion;
    s.dash = Dash::Solid;
    s.marker = Marker::Circle;
    s.width_px = 3.0;
  } else {
    s.color = colors::kGrey;
    s.dash = Dash::LongDash;
    s.marker = Marker::Plus;
  }
  return {label, s};
}

// =============================================================================================

namespace {

/// Writes the figures render_run decides on, honouring `only`, and keeps the report.
class FigureWriter {
 public:
  FigureWriter(fs::path dir, std::string only, RenderReport& report)
      : dir_(std::move(dir)), only_(std::move(only)), report_(report) {}

  bool wanted(const std::string& name) const {
    return only_.empty() || name.find(only_) != std::string::npos;
  }
  void skip(const std::string& name, const std::string& why) {
    if (wanted(name)) report_.skipped.push_back(name + ": " + why);
  }
  /// missing: why the figure cannot be drawn, empty when it can; build() makes it.
  template <class Build>
  Status add(const std::string& name, const std::string& missing, Build&& build) {
    if (!wanted(name)) return Status::Ok();
    if (!missing.empty()) {
      skip(name, missing);
      return Status::Ok();
    }
    const Figure figure = build();
    if (const Status st = figure.status(); !st.ok()) {
      skip(name, st.error().message);
      return Status::Ok();
    }
    const fs::path path = dir_ / name;
    if (Status st = figure.save_png(path); !st.ok()) return st;
    report_.written.push_back(path.string());
    return Status::Ok();
  }

 private:
  fs::path dir_;
  std::string only_;
  RenderReport& report_;
};

// The figures of the planning cycles in run_dir/cycles/<scenario>/: SL and ST sampling, each
// cycle's layers, the speed planning of one cycle.
Status render_cycle_figures(const fs::path& run_dir, const ScenarioRuns& sr,
                            const std::optional<double>& v_ref, const RenderOptions& options,
                            FigureWriter& out) {
  const std::string& name = sr.name;
  Status st;
  const fs::path cycles = run_dir / "cycles" / name;
  const auto missing_cycle = [&](const std::string& folder) {
    return sr.cycle(folder) ? std::string() : "no " + (cycles / folder / "cycle.json").string();
  };
  const std::string no_pair =
      !missing_cycle("apf-uniform").empty() ? missing_cycle("apf-uniform") : missing_cycle("apf");
  st = out.add("sl_sampling_" + name + ".png", no_pair, [&] {
    return sl_sampling_figure(name, *sr.cycle("apf-uniform"), *sr.cycle("apf"), options);
  });
  if (!st) return st;
  st = out.add("st_sampling_" + name + ".png", no_pair, [&] {
    return st_sampling_figure(name, *sr.cycle("apf-uniform"), *sr.cycle("apf"), options);
  });
  if (!st) return st;
  if (sr.cycles.empty()) out.skip("cycle_" + name + "_*.png", "no " + cycles.string());
  for (const CycleLayers& c : sr.cycles) {
    st = out.add("cycle_" + name + "_" + c.folder + ".png", "", [&] {
      return cycle_figure(name, c, options, sr.scenario ? &*sr.scenario : nullptr);
    });
    if (!st) return st;
  }
  // The improved APF cycle, else the first adaptive one, else any.
  const CycleLayers* speed_cycle = sr.cycle("apf");
  for (const CycleLayers& c : sr.cycles) {
    if (speed_cycle == nullptr && !c.uniform) speed_cycle = &c;
  }
  if (speed_cycle == nullptr && !sr.cycles.empty()) speed_cycle = &sr.cycles.front();
  return out.add("speed_st_" + name + ".png", speed_cycle ? "" : "no " + cycles.string(),
                 [&] { return speed_st_figure(name, *speed_cycle, v_ref, options); });
}

Status render_scenario(const ScenarioRuns& sr, const fs::path& run_dir,
                       const RenderOptions& options, FigureWriter& out) {
  const std::string& name = sr.name;
  std::vector<RunSeries> adaptive;
  for (const RunSeries& r : sr.runs) {
    if (!r.uniform) adaptive.push_back(r);
  }
  const std::string no_adaptive = adaptive.empty() ? "no adaptive-sampling run" : "";
  const std::string no_scenario = sr.scenario ? "" : sr.scenario_error;
  const std::string need_both = !no_adaptive.empty() ? no_adaptive : no_scenario;
  const bool any_obstacles = std::any_of(adaptive.begin(), adaptive.end(),
                                         [](const RunSeries& r) { return !r.obstacles.empty(); });

  Status st = out.add("xy_" + name + ".png", need_both, [&] {
    if (sr.scenario->commonroad) return commonroad_xy_figure(name, *sr.scenario, adaptive, options);
    double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
    for (const RunSeries& r : adaptive) paper::add_range(s_lo, s_hi, r.ego.s);
    const RoadLines road = road_lines(*sr.scenario, s_lo - 10.0, s_hi + 10.0);
    return xy_figure(name, road, sr.scenario->ego.length, sr.scenario->ego.width, adaptive,
                     options);
  });
  if (!st) return st;
  st = out.add("heading_" + name + ".png", need_both,
               [&] { return heading_figure(name, adaptive, options); });
  if (!st) return st;
  if (!any_obstacles || !sr.scenario) {
    out.skip("gap_" + name + "_*.png",
             !sr.scenario ? sr.scenario_error : "no obstacles.csv in the adaptive runs");
  } else {
    const std::vector<std::string> passed = passed_obstacles(adaptive);
    if (passed.empty()) out.skip("gap_" + name + "_*.png", "no guide passes an obstacle");
    for (const std::string& id : passed) {
      st = out.add("gap_" + name + "_" + id + ".png", "", [&] {
        return gap_figure(name, id, adaptive, sr.scenario->params.safety.gap_min,
                          sr.scenario->params.safety.gap_max, options);
      });
      if (!st) return st;
    }
  }
  st = out.add(
      "plan_time_" + name + ".png",
      paired_guides(sr.runs).empty() ? "no guide has both an adaptive and a uniform run" : "",
      [&] { return plan_time_figure(name, sr.runs, options); });
  if (!st) return st;
  st = out.add("longitudinal_" + name + ".png", no_adaptive,
               [&] { return longitudinal_figure(name, adaptive, options); });
  if (!st) return st;
  const std::optional<double> v_ref =
      sr.scenario ? std::optional<double>(sr.scenario->ego.target_speed) : std::nullopt;
  st = out.add("speed_" + name + ".png", no_adaptive,
               [&] { return speed_figure(name, adaptive, v_ref, options); });
  if (!st) return st;

  return render_cycle_figures(run_dir, sr, v_ref, options, out);
}

}  // namespace

Status check_options(const RenderOptions& options) {
  if (options.width < 16 || options.height < 16 || options.width > 20000 ||
      options.height > 20000) {
    return Error{"figure size " + std::to_string(options.width) + " x " +
                 std::to_string(options.height) + " px, expected 16..20000 each"};
  }
  if (!(options.scale > 0.05 && options.scale < 20.0)) {
    return Error{"figure scale " + paper::fixed(options.scale, 3) + ", expected 0.05..20"};
  }
  return Status::Ok();
}

Result<RenderReport> render_run(const fs::path& run_dir, const RenderOptions& options,
                                const std::string& only) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) return Error{run_dir.string() + ": not a folder"};
  if (Status st = check_options(options); !st) return st.error();
  const std::vector<ScenarioRuns> scenarios = read_run_dir(run_dir);
  if (scenarios.empty()) {
    return Error{run_dir.string() +
                 ": no scenario folders (expected RUN_DIR/<scenario>/<guide>/ego.csv)"};
  }
  RenderReport report;
  FigureWriter out(run_dir / "figures", only, report);
  for (const ScenarioRuns& sr : scenarios) {
    if (Status st = render_scenario(sr, run_dir, options, out); !st) return st.error();
  }
  return report;
}

}  // namespace apfplan::render
