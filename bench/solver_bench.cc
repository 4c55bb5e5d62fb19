// The two QPs of a planning cycle at the planner's sizes, each with both back ends, cold (no
// warm start; the IPM's symbolic analysis cached from an earlier solve, as in the planner's
// loop), warm (started from the previous cycle's solution of a slightly moved problem) and, for
// the IPM, fresh (a new solver object: the first solve of a pattern, ordering and elimination
// tree included).
//
//   <build>/bench/apfplan_bench --benchmark_filter=Qp --benchmark_repetitions=10
//                               --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/solver/piecewise_jerk.h"
#include "core/solver/qp_solver.h"

namespace apfplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

PiecewiseJerkSpec empty_spec(int n, double delta) {
  PiecewiseJerkSpec spec;
  spec.n = n;
  spec.delta = delta;
  const auto un = static_cast<size_t>(n);
  for (auto* v : {&spec.x_lower, &spec.x_upper, &spec.dx_lower, &spec.dx_upper, &spec.ddx_lower,
                  &spec.ddx_upper, &spec.x_ref, &spec.w_x_ref}) {
    v->assign(un, 0.0);
  }
  return spec;
}

double bump(double s, double centre, double half_width) {
  const double u = (s - centre) / half_width;
  return std::abs(u) >= 1.0 ? 0.0 : 0.5 * (1.0 + std::cos(std::numbers::pi * u));
}

/// Path QP (Eq. 21): N = 200 stations 0.4 m apart, a 3.5 m lane narrowed by two obstacles
/// (a stretch with l >= 0.5 on one side, one with l <= -0.3 on the other), |l'| <= 0.5,
/// |l''| <= 0.2 1/m, |l'''| <= 0.1 1/m^2, a guide line that swerves around both obstacles but
/// cuts the corners of the corridor (so that the bounds bind there), Apollo-like weights.
PiecewiseJerkSpec path_spec(double guide_shift) {
  PiecewiseJerkSpec spec = empty_spec(200, 0.4);
  spec.init = {0.2, 0.0, 0.0};
  for (int i = 0; i < spec.n; ++i) {
    const auto k = static_cast<size_t>(i);
    const double s = i * spec.delta;
    spec.x_lower[k] = -1.75;
    spec.x_upper[k] = 1.75;
    if (s >= 20.0 && s <= 30.0) spec.x_lower[k] = 0.5;
    if (s >= 50.0 && s <= 58.0) spec.x_upper[k] = -0.3;
    spec.dx_lower[k] = -0.5;
    spec.dx_upper[k] = 0.5;
    spec.ddx_lower[k] = -0.2;
    spec.ddx_upper[k] = 0.2;
    spec.x_ref[k] = guide_shift + 0.4 * bump(s, 25.0, 12.0) - 0.5 * bump(s, 54.0, 10.0);
    spec.w_x_ref[k] = 1.0;
  }
  spec.dddx_max = 0.1;
  spec.w_dx = 20.0;
  spec.w_ddx = 1000.0;
  spec.w_dddx = 50000.0;
  return spec;
}

/// Speed QP (Eq. 26): N = 80 steps of 0.1 s from 10 m/s, s bounded above by a leading vehicle
/// (yield 5 m behind a car 30 m ahead at 8 m/s) and, for t in [2.5, 3.5] s, by a crossing
/// pedestrian at s = 30 m (so the ego has to slow down); 0 <= v <= 15 m/s, -4 <= a <= 2 m/s^2,
/// |jerk| <= 4 m/s^3; a DP-like s reference and a cruise speed of 12 m/s.
PiecewiseJerkSpec speed_spec(double ref_shift) {
  PiecewiseJerkSpec spec = empty_spec(80, 0.1);
  spec.init = {0.0, 10.0, 0.0};
  for (int i = 0; i < spec.n; ++i) {
    const auto k = static_cast<size_t>(i);
    const double t = i * spec.delta;
    spec.x_lower[k] = 0.0;
    spec.x_upper[k] = 30.0 + 8.0 * t - 5.0;
    if (t >= 2.5 && t <= 3.5) spec.x_upper[k] = std::min(spec.x_upper[k], 30.0);
    spec.dx_lower[k] = 0.0;
    spec.dx_upper[k] = 15.0;
    spec.ddx_lower[k] = -4.0;
    spec.ddx_upper[k] = 2.0;
    spec.x_ref[k] = std::min(10.0 * t, spec.x_upper[k] - 1.0) + ref_shift;
    spec.w_x_ref[k] = 10.0;
  }
  spec.dddx_max = 4.0;
  spec.w_ddx = 1.0;
  spec.w_dddx = 3.0;
  spec.dx_ref = 12.0;
  spec.w_dx_ref = 10.0;
  return spec;
}

SolverParams bench_params() {
  SolverParams p;
  p.backend = QpBackend::kIpm;
  p.max_iterations = 100;
  p.tolerance = 1e-8;
  return p;
}

enum class Start { kCold, kWarm, kFresh };

template <class MakeSpec>
void run(benchmark::State& state, MakeSpec make_spec, QpBackend backend, Start start) {
  const QpProblem previous = build_piecewise_jerk_qp(make_spec(0.0));
  const QpProblem problem = build_piecewise_jerk_qp(make_spec(0.05));
  auto solver = make_qp_solver(backend, bench_params());
  const QpSolution prev = solver->solve(previous, nullptr);
  const QpWarmStart warm{prev.x, prev.y_eq, prev.y_in, prev.z_box};
  int iterations = 0;
  bool optimal = true;
  for (auto _ : state) {
    QpSolution sol;
    if (start == Start::kFresh) {
      sol = make_qp_solver(backend, bench_params())->solve(problem, nullptr);
    } else {
      sol = solver->solve(problem, start == Start::kWarm ? &warm : nullptr);
    }
    iterations = sol.iterations;
    optimal = optimal && sol.status == QpStatus::kOptimal && prev.status == QpStatus::kOptimal;
    benchmark::DoNotOptimize(sol.x.data());
  }
  state.counters["qp_iterations"] = iterations;
  if (!optimal) state.SkipWithError("a solve was not optimal");
}

void BM_PathQp(benchmark::State& state, QpBackend backend, Start start) {
  run(state, path_spec, backend, start);
}
void BM_SpeedQp(benchmark::State& state, QpBackend backend, Start start) {
  run(state, speed_spec, backend, start);
}

BENCHMARK_CAPTURE(BM_PathQp, ipm_cold_n200, QpBackend::kIpm, Start::kCold)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PathQp, ipm_warm_n200, QpBackend::kIpm, Start::kWarm)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PathQp, ipm_fresh_n200, QpBackend::kIpm, Start::kFresh)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PathQp, ipopt_cold_n200, QpBackend::kIpopt, Start::kCold)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PathQp, ipopt_warm_n200, QpBackend::kIpopt, Start::kWarm)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpeedQp, ipm_cold_n80, QpBackend::kIpm, Start::kCold)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpeedQp, ipm_warm_n80, QpBackend::kIpm, Start::kWarm)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpeedQp, ipm_fresh_n80, QpBackend::kIpm, Start::kFresh)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpeedQp, ipopt_cold_n80, QpBackend::kIpopt, Start::kCold)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SpeedQp, ipopt_warm_n80, QpBackend::kIpopt, Start::kWarm)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace apfplan
