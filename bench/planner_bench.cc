// The planner's stages and whole cycles on fixed cycles of paper_static and paper_dynamic
// (issue "Performance"). tools/bench.sh runs this and writes results/bench/bench.{json,md}.
//
// A fixed cycle is the planning input of the closed-loop apf run at a given time (obs_1 and
// the pedestrian obs_3 20 m ahead): every stage is timed on the same input each iteration.
// The whole-cycle benchmarks replay the inputs of a run in order through one planner (so
// stitching and warm starts work as in a run) and report the per-cycle median and p99.
// dense_cycle/* is the sampling-density experiment of `apfplan reproduce`: the inputs of the
// closed-loop apf run with adaptive sampling (calibrated grid) replayed on the dense grid of
// eval.density_* with adaptive and with uniform sampling, the same inputs for both.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "core/eval/metrics.h"
#include "core/experiment/timing_study.h"
#include "core/path/corridor.h"
#include "core/path/dp_path.h"
#include "core/path/guide_line.h"
#include "core/path/path_qp.h"
#include "core/planner/planner.h"
#include "core/scenario/scenario.h"
#include "core/sim/simulator.h"
#include "core/speed/dp_speed.h"
#include "core/speed/speed_qp.h"
#include "core/speed/st_graph.h"

namespace apfplan {
namespace {

const Scenario& scenario(const std::string& name) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    auto s = load_scenario(std::string(APFPLAN_SOURCE_DIR) + "/scenarios/" + name + ".json");
    if (!s) throw std::runtime_error(s.error().message);
    it = cache.emplace(name, std::move(s).value()).first;
  }
  return it->second;
}

// One planning cycle with all its layers, planned once.
struct FixedCycle {
  const Scenario* scenario = nullptr;
  PlanningInput input;
  PlanningResult result;  // with debug layers
  std::vector<double> kappa_ref;
};

const FixedCycle& fixed_cycle(const std::string& name, SamplingMode sampling) {
  static std::map<std::pair<std::string, int>, std::unique_ptr<FixedCycle>> cache;
  auto& slot = cache[{name, static_cast<int>(sampling)}];
  if (!slot) {
    slot = std::make_unique<FixedCycle>();
    slot->scenario = &scenario(name);
    const double t = name == "paper_static" ? 4.0 : 2.5;  // obs_1 / obs_3 about 20 m ahead
    PlannerConfig config;
    config.guide = Guide::kApf;
    config.sampling = sampling;
    Simulator sim(*slot->scenario, slot->scenario->params, config);
    slot->result = sim.run_until(t, slot->input);
    for (const double s : slot->result.debug->corridor.s) {
      slot->kappa_ref.push_back(slot->scenario->reference_line.at(s).kappa);
    }
  }
  return *slot;
}

SlGridSpec grid_spec(const FixedCycle& c, SamplingMode mode) {
  const Params& p = c.scenario->params;
  SlGridSpec spec;
  spec.s0 = c.result.start.s;
  spec.horizon = p.sampling.horizon;
  spec.ds = p.sampling.ds;
  spec.dl = p.sampling.dl;
  spec.u_max = p.sampling.u_max;
  spec.mode = mode;
  spec.time = TimeMapping{c.result.start.s, std::max(c.result.start.s_dot, 0.0), p.st.horizon,
                          p.planner.time_speed_min};
  spec.margin = eq4_margin(std::max(c.result.start.s_dot, 0.0));
  return spec;
}

PathStart path_start(const FixedCycle& c) {
  return {c.result.start.s, c.result.start.l, c.result.start.dl, c.result.start.ddl};
}

void BM_FieldEvaluation(benchmark::State& state, std::string name) {
  const FixedCycle& c = fixed_cycle(name, SamplingMode::kAdaptive);
  const PotentialField& f = *c.result.debug->field;
  const double s0 = c.result.start.s;
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < 100; ++i) {
      for (int j = 0; j < 29; ++j) sum += f.u_apf(s0 + 0.8 * i, -1.75 + 0.25 * j, 0.08 * i);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["points"] = 2900;
}

void BM_SlSampling(benchmark::State& state, std::string name, SamplingMode mode) {
  const FixedCycle& c = fixed_cycle(name, mode);
  const PotentialField& f = *c.result.debug->field;
  const SlGridSpec spec = grid_spec(c, mode);
  int kept = 0;
  for (auto _ : state) {
    const SamplingGrid g = SamplingGrid::build(f, spec);
    kept = g.kept_count();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["kept"] = kept;
}

void BM_DpPath(benchmark::State& state, std::string name, SamplingMode mode) {
  const FixedCycle& c = fixed_cycle(name, mode);
  const PotentialField& f = *c.result.debug->field;
  const SamplingGrid g = SamplingGrid::build(f, grid_spec(c, mode));
  const DpPathSearch search(c.scenario->params.dp_path, c.scenario->ego.length);
  int edges = 0;
  for (auto _ : state) {
    const DpPathResult r = search.search(f, g, path_start(c));
    edges = r.edges_evaluated;
    benchmark::DoNotOptimize(r.path.cost);
  }
  state.counters["kept"] = g.kept_count();
  state.counters["edges"] = edges;
}

void BM_Corridor(benchmark::State& state, std::string name) {
  const FixedCycle& c = fixed_cycle(name, SamplingMode::kAdaptive);
  const PlanningDebug& d = *c.result.debug;
  const Params& p = c.scenario->params;
  CorridorSpec spec;
  spec.stations = d.corridor.s;
  spec.ego_length = c.scenario->ego.length;
  spec.ego_width = c.scenario->ego.width;
  spec.buffer = p.corridor.buffer;
  spec.lane_edges = {c.scenario->road.l_lb()};
  for (const double l : c.scenario->road.lane_lines()) spec.lane_edges.push_back(l);
  spec.lane_edges.push_back(c.scenario->road.l_ub());
  spec.lane_window = p.corridor.lane_window_stations * p.sampling.ds;
  spec.time = TimeMapping{c.result.start.s, c.result.start.s_dot, p.st.horizon, p.planner.time_speed_min};
  spec.band = safe_band(c.result.start.s_dot, p.safety.gap_max, p.safety.band_min_width);
  spec.band_lead = p.apf.band_lead + p.apf.band_ramp;
  for (auto _ : state) benchmark::DoNotOptimize(build_corridor(*d.field, d.dp_path, spec).l_min.data());
}

// form: the APF guide line's (apf.guide), for kind apf.
void BM_GuideLine(benchmark::State& state, std::string name, Guide kind, ApfGuideForm form) {
  const FixedCycle& c = fixed_cycle(name, SamplingMode::kAdaptive);
  const PlanningDebug& d = *c.result.debug;
  Params p = c.scenario->params;
  p.apf.guide = form;
  std::vector<double> edges = {c.scenario->road.l_lb()};
  for (const double l : c.scenario->road.lane_lines()) edges.push_back(l);
  edges.push_back(c.scenario->road.l_ub());
  const GuideParams gp = guide_params(p);
  const GuideLineInput in{
      d.corridor,
      d.dp_path,
      *d.field,
      path_start(c),
      TimeMapping{c.result.start.s, c.result.start.s_dot, p.st.horizon, p.planner.time_speed_min},
      gp,
      cycle_seed(1, 40),
      edges,
      p.corridor.lane_window_stations * p.sampling.ds,
      c.result.start.s_dot};
  const auto guide = make_guide_line(kind);
  for (auto _ : state) benchmark::DoNotOptimize(guide->build(in).ref.data());
}

void BM_PathQpCycle(benchmark::State& state, std::string name, QpBackend backend) {
  const FixedCycle& c = fixed_cycle(name, SamplingMode::kAdaptive);
  const PlanningDebug& d = *c.result.debug;
  const PathQp qp(c.scenario->params.path_qp);
  auto solver = make_qp_solver(backend, c.scenario->params.solver);
  for (auto _ : state) {
    const PathQpResult r = qp.solve(*solver, d.corridor, d.guide, path_start(c), c.kappa_ref, nullptr);
    benchmark::DoNotOptimize(r.path.l.data());
  }
  state.counters["n"] = d.corridor.size();
}

void BM_StGraph(benchmark::State& state, std::string name) {
  const FixedCycle& c = fixed_cycle(name, SamplingMode::kAdaptive);
  const PlanningDebug& d = *c.result.debug;
  const Params& p = c.scenario->params;
  StGraphSpec spec;
  spec.horizon = p.st.horizon;
  spec.dt = p.st.dt;
  spec.buffer = p.st.buffer;
  spec.ego_length = c.scenario->ego.length;
  spec.ego_width = c.scenario->ego.width;
  spec.path_step = p.st.path_step;
  for (auto _ : state) benchmark::DoNotOptimize(build_st_graph(d.obstacles, d.path, spec).boundaries.size());
}

void BM_StSampling(benchmark::State& state, std::string name, SamplingMode mode) {
  const FixedCycle& c = fixed_cycle(name, mode);
  const PlanningDebug& d = *c.result.debug;
  for (auto _ : state) {
    const StSamplingGrid g = StSamplingGrid::build(d.st_graph, *d.field, d.path,
                                                   c.scenario->params.st_sampling, mode);
    benchmark::DoNotOptimize(g.kept_count());
  }
}

SpeedLimits limits_of(const FixedCycle& c) {
  const Params& p = c.scenario->params;
  SpeedLimits limits;
  limits.v_ref = c.scenario->ego.target_speed;
  limits.v_max = p.speed_qp.v_max;
  limits.a_max = p.speed_qp.a_max;
  limits.a_min = p.speed_qp.a_min;
  limits.jerk_max = p.speed_qp.jerk_max;
  return limits;
}

void BM_DpSpeed(benchmark::State& state, std::string name, SamplingMode mode) {
  const FixedCycle& c = fixed_cycle(name, mode);
  const PlanningDebug& d = *c.result.debug;
  const SpeedStart start{c.result.start.s, std::max(c.result.start.s_dot, 0.0), c.result.start.s_ddot};
  DpSpeedSearch search(c.scenario->params.dp_speed);
  for (auto _ : state) benchmark::DoNotOptimize(search.search(*d.st_grid, d.st_graph, start, limits_of(c)).cost);
}

void BM_SpeedQpCycle(benchmark::State& state, std::string name, QpBackend backend) {
  const FixedCycle& c = fixed_cycle(name, SamplingMode::kAdaptive);
  const PlanningDebug& d = *c.result.debug;
  const SpeedStart start{c.result.start.s, std::max(c.result.start.s_dot, 0.0), c.result.start.s_ddot};
  const SpeedQp qp(c.scenario->params.speed_qp, c.scenario->params.st);
  auto solver = make_qp_solver(backend, c.scenario->params.solver);
  for (auto _ : state) {
    benchmark::DoNotOptimize(qp.solve(*solver, d.dp_speed, d.st_graph, start, limits_of(c), nullptr).profile.s.data());
  }
}

// The inputs of every cycle of a closed-loop run (ideal tracking), replayed in order.
const std::vector<PlanningInput>& run_inputs(const std::string& name, Guide kind,
                                             SamplingMode mode) {
  static std::map<std::tuple<std::string, int, int>, std::vector<PlanningInput>> cache;
  auto& inputs = cache[{name, static_cast<int>(kind), static_cast<int>(mode)}];
  if (inputs.empty()) {
    const Scenario& sc = scenario(name);
    PlannerConfig config;
    config.guide = kind;
    config.sampling = mode;
    Simulator(sc, sc.params, config).run(&inputs);
  }
  return inputs;
}

// Replays `inputs` in order through one planner (a fresh one after the last input, outside the
// timing), handing each cycle's result and its wall time [ms] to `each`.
template <class Each>
void replay(benchmark::State& state, const Scenario& sc, const Params& params, const PlannerConfig& config,
            const std::vector<PlanningInput>& inputs, Each each) {
  auto planner = std::make_unique<Planner>(sc, params, config);
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == inputs.size()) {
      state.PauseTiming();
      planner = std::make_unique<Planner>(sc, params, config);
      k = 0;
      state.ResumeTiming();
    }
    const auto t0 = std::chrono::steady_clock::now();
    const PlanningResult r = planner->plan(inputs[k++]);
    each(r, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(r.trajectory.points.data());
  }
}

void BM_Cycle(benchmark::State& state, std::string name, Guide kind, SamplingMode mode) {
  const Scenario& sc = scenario(name);
  PlannerConfig config;
  config.guide = kind;
  config.sampling = mode;
  std::vector<double> ms;
  replay(state, sc, sc.params, config, run_inputs(name, kind, mode),
         [&](const PlanningResult&, double wall_ms) { ms.push_back(wall_ms); });
  state.counters["median_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["max_ms"] = quantile(ms, 1.0);
}

// The sampling-density experiment: the calibrated closed loop's inputs on the dense grid.
void BM_DenseCycle(benchmark::State& state, std::string name, SamplingMode mode) {
  const Scenario& sc = scenario(name);
  const Params dense = density_params(sc.params);
  PlannerConfig config;
  config.guide = Guide::kApf;
  config.sampling = mode;
  std::vector<double> ms, dp_path, dp_speed;
  replay(state, sc, dense, config, run_inputs(name, Guide::kApf, SamplingMode::kAdaptive),
         [&](const PlanningResult& r, double) {
           ms.push_back(r.ms.total);
           dp_path.push_back(r.ms.dp_path);
           dp_speed.push_back(r.ms.dp_speed);
         });
  state.counters["median_ms"] = quantile(ms, 0.5);
  state.counters["p99_ms"] = quantile(ms, 0.99);
  state.counters["max_ms"] = quantile(ms, 1.0);
  state.counters["dp_path_median_ms"] = quantile(dp_path, 0.5);
  state.counters["dp_speed_median_ms"] = quantile(dp_speed, 0.5);
  state.SetLabel(density_grid_text(sc.params));
}

// The cost as the work grows: a straight three-lane road (lanes of 3.5 m, 600 m) with n moving
// cars following their lanes, spread over the 400 m ahead of and behind the ego at 6-14 m/s (a
// fixed pattern, the same cars for every n up to it), the ego in the middle lane at 15 m/s.
// The closed loop's inputs (10 s, apf, adaptive) are replayed as BM_Cycle does, with the
// per-cycle median of every stage as counters, so that bench_table.py can name the stage whose
// cost grows fastest and fit the slope in ms per obstacle.
const Scenario& traffic_scenario(int n) {
  static std::map<int, Scenario> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  nlohmann::json doc = {
      {"schema", "apfplan.scenario/1"},
      {"name", "traffic_" + std::to_string(n)},
      {"road", {{"origin", {{"x", 0.0}, {"y", 0.0}, {"heading", 0.0}}},
                {"segments", nlohmann::json::array({{{"length", 600.0}, {"curvature", 0.0}}})},
                {"lane_width", 3.5}, {"lanes_left", 1}, {"lanes_right", 1}}},
      {"ego", {{"s", 100.0}, {"l", 0.0}, {"heading", 0.0}, {"speed", 15.0}, {"accel", 0.0},
               {"length", 4.8}, {"width", 1.9}, {"mass", 1500.0}, {"target_speed", 15.0}}},
      {"simulation", {{"duration", 10.0}, {"dt", 0.1}, {"tracking", "ideal"}, {"seed", 1}}},
      {"obstacles", nlohmann::json::array()}};
  for (int k = 0; k < n; ++k) {
    const int lane = k % 3 - 1;  // -1, 0, +1
    // Stations in a fixed low-discrepancy order over [0, 500] m, kept 12 m from the ego's start.
    double s = std::fmod(37.0 + 500.0 * 0.6180339887 * k, 500.0);
    if (lane == 0 && std::abs(s - 100.0) < 12.0) s += 24.0;
    doc["obstacles"].push_back({{"id", "car_" + std::to_string(k)}, {"kind", "vehicle"}, {"length", 4.5},
                                {"width", 1.8}, {"mass", 1500.0}, {"s", s}, {"l", 3.5 * lane},
                                {"heading", 0.0}, {"speed", 6.0 + (k * 7) % 9}, {"accel", 0.0},
                                {"motion", "lane_follow"}});
  }
  auto sc = parse_scenario(doc.dump(), "traffic_" + std::to_string(n) + ".json");
  if (!sc) throw std::runtime_error(sc.error().message);
  return cache.emplace(n, std::move(sc).value()).first->second;
}

void BM_TrafficCycle(benchmark::State& state, int n) {
  const Scenario& sc = traffic_scenario(n);
  static std::map<int, std::vector<PlanningInput>> inputs_of;
  PlannerConfig config;
  config.guide = Guide::kApf;
  config.sampling = SamplingMode::kAdaptive;
  auto& inputs = inputs_of[n];
  if (inputs.empty()) Simulator(sc, sc.params, config).run(&inputs);
  constexpr std::pair<const char*, double StageTimings::*> kStages[] = {
      {"total", &StageTimings::total},       {"predict", &StageTimings::predict},
      {"sampling", &StageTimings::sampling},
      {"dp_path", &StageTimings::dp_path},   {"corridor", &StageTimings::corridor},
      {"guide", &StageTimings::guide},       {"qp_path", &StageTimings::qp_path},
      {"st_graph", &StageTimings::st_graph}, {"dp_speed", &StageTimings::dp_speed},
      {"qp_speed", &StageTimings::qp_speed}};
  std::map<std::string, std::vector<double>> stage;
  replay(state, sc, sc.params, config, inputs, [&](const PlanningResult& r, double) {
    for (const auto& [name, field] : kStages) stage[name].push_back(r.ms.*field);
  });
  state.counters["median_ms"] = quantile(stage["total"], 0.5);
  state.counters["p99_ms"] = quantile(stage["total"], 0.99);
  for (const auto& [name, ms] : stage) {
    if (name != "total") state.counters[name + "_median_ms"] = quantile(ms, 0.5);
  }
  state.counters["obstacles"] = n;
}

void register_all() {
  for (const int n : {0, 5, 10, 20, 50, 100}) {
    benchmark::RegisterBenchmark(("traffic_cycle/obstacles:" + std::to_string(n)).c_str(), BM_TrafficCycle, n)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(202);
  }
  for (const std::string name : {"paper_static", "paper_dynamic"}) {
    const std::string n = name + "/";
    benchmark::RegisterBenchmark(("field/" + n + "2900_points").c_str(), BM_FieldEvaluation, name)->Unit(benchmark::kMicrosecond);
    for (const SamplingMode m : {SamplingMode::kUniform, SamplingMode::kAdaptive}) {
      const std::string mode(to_string(m));
      benchmark::RegisterBenchmark(("sl_sampling/" + n + mode).c_str(), BM_SlSampling, name, m)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("dp_path/" + n + mode).c_str(), BM_DpPath, name, m)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("st_sampling/" + n + mode).c_str(), BM_StSampling, name, m)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("dp_speed/" + n + mode).c_str(), BM_DpSpeed, name, m)->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("corridor/" + n).c_str(), BM_Corridor, name)->Unit(benchmark::kMicrosecond);
    for (const Guide g : kAllGuides) {
      benchmark::RegisterBenchmark(("guide/" + n + std::string(to_string(g))).c_str(), BM_GuideLine, name, g,
                                   ApfGuideForm::kBand)->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("guide/" + n + "apf_field").c_str(), BM_GuideLine, name,
                                 Guide::kApf, ApfGuideForm::kField)
        ->Unit(benchmark::kMicrosecond);
    for (const QpBackend b : {QpBackend::kIpm, QpBackend::kIpopt}) {
      const std::string back = b == QpBackend::kIpm ? "ipm" : "ipopt";
      benchmark::RegisterBenchmark(("path_qp/" + n + back).c_str(), BM_PathQpCycle, name, b)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("speed_qp/" + n + back).c_str(), BM_SpeedQpCycle, name, b)->Unit(benchmark::kMicrosecond);
    }
    benchmark::RegisterBenchmark(("st_graph/" + n).c_str(), BM_StGraph, name)->Unit(benchmark::kMicrosecond);
    for (const Guide g : kAllGuides) {
      for (const SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
        if (m == SamplingMode::kUniform && g != Guide::kApf) continue;
        benchmark::RegisterBenchmark(("cycle/" + n + std::string(to_string(g)) + "/" + std::string(to_string(m))).c_str(),
                                     BM_Cycle, name, g, m)
            ->Unit(benchmark::kMillisecond)
            ->Iterations(402);
      }
    }
    for (const SamplingMode m : {SamplingMode::kAdaptive, SamplingMode::kUniform}) {
      benchmark::RegisterBenchmark(("dense_cycle/" + n + "apf/" + std::string(to_string(m))).c_str(),
                                   BM_DenseCycle, name, m)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(402);
    }
  }
}

const int kRegistered = (register_all(), 0);

}  // namespace
}  // namespace apfplan
