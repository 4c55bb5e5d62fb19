#include "core/path/path_qp.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

namespace {

// The index of the first station above `station` (s.front() < station < s.back()).
std::size_t segment_of(const std::vector<double>& s, double station) {
  return static_cast<std::size_t>(
      std::distance(s.begin(), std::upper_bound(s.begin(), s.end(), station)));
}

// v linearly interpolated at `station` in [s[i-1], s[i]).
double interpolate(const std::vector<double>& s, const std::vector<double>& v, std::size_t i,
                   double station) {
  const double f = (station - s[i - 1]) / (s[i] - s[i - 1]);
  return v[i - 1] + f * (v[i] - v[i - 1]);
}

}  // namespace

double LateralPath::eval(double station, int order) const {
  const std::vector<double>& v = order == 0 ? l : order == 1 ? dl : ddl;
  if (s.empty()) return 0.0;
  if (station <= s.front()) return v.front();
  if (station >= s.back()) return order == 0 ? v.back() : 0.0;
  return interpolate(s, v, segment_of(s, station), station);
}

double LateralPath::eval_near(double station, std::size_t& segment) const {
  if (s.empty() || station <= s.front() || station >= s.back()) return eval(station, 0);
  // The interval eval() would find: the i with s[i-1] <= station < s[i].
  const std::size_t i = segment;
  const auto holds = [&](std::size_t k) {
    return k >= 1 && k < s.size() && s[k - 1] <= station && station < s[k];
  };
  // The interval is unique: the last one or the next (a sweep up the path), else a search.
  if (!holds(i)) segment = holds(i + 1) ? i + 1 : segment_of(s, station);
  return interpolate(s, l, segment, station);
}

namespace {

// The rest-to-rest move of bang-bang jerk (+J, -J, +J over a quarter, a half and a quarter of
// its length) as the share of the move made at u, the share of its length.
double move_share(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  if (u > 0.5) return 1.0 - move_share(1.0 - u);
  if (u <= 0.25) return 16.0 * u * u * u / 3.0;
  return 8.0 * u * u - 16.0 * u * u * u / 3.0 - 2.0 * u + 1.0 / 6.0;
}

}  // namespace

void widen_to_start(PiecewiseJerkSpec& spec, const Corridor& corridor, double start_l,
                    double ddl_max, double dddl_max) {
  const std::size_t n = spec.x_upper.size();
  if (n == 0) return;
  const double upper0 = spec.x_upper[0], lower0 = spec.x_lower[0];
  const double above = start_l - upper0, below = lower0 - start_l;
  const double excess = std::max(above, below);
  if (!(excess > 0.0)) return;
  // Slower than the fastest move within the bounds (stretched by 10 %), so the QP can follow.
  const double length = 1.1 * lateral_move_distance(excess, ddl_max, dddl_max);
  for (std::size_t i = 0; i < n; ++i) {
    const double left = excess * (1.0 - move_share((corridor.s[i] - corridor.s[0]) / length));
    if (!(left > 0.0)) break;
    if (above > 0.0)
      spec.x_upper[i] = std::max(spec.x_upper[i], upper0 + left);
    else
      spec.x_lower[i] = std::min(spec.x_lower[i], lower0 - left);
  }
}

PiecewiseJerkSpec PathQp::make_spec(const Corridor& corridor, const GuideReference& guide,
                                    const PathStart& start,
                                    const std::vector<double>& kappa_ref) const {
  const auto n = static_cast<std::size_t>(corridor.size());
  PiecewiseJerkSpec spec;
  spec.n = static_cast<int>(n);
  spec.delta = n > 1 ? corridor.s[1] - corridor.s[0] : params_.ds;
  spec.init = {start.l, start.dl, start.ddl};
  spec.x_lower = corridor.l_min;
  spec.x_upper = corridor.l_max;
  if (params_.start_funnel) {
    widen_to_start(spec, corridor, start.l, std::min(params_.kappa_max, ddl_comfort_),
                   params_.dddl_max);
  }
  spec.dx_lower.assign(n, -params_.dl_max);
  spec.dx_upper.assign(n, params_.dl_max);
  spec.ddx_lower.resize(n);
  spec.ddx_upper.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = i < kappa_ref.size() ? kappa_ref[i] : 0.0;
    spec.ddx_lower[i] = std::max(-params_.kappa_max - k, std::min(0.0, -ddl_comfort_ - k));
    spec.ddx_upper[i] = std::min(params_.kappa_max - k, std::max(0.0, ddl_comfort_ - k));
  }
  spec.dddx_max = params_.dddl_max;
  spec.x_ref = guide.ref;
  spec.w_x_ref = guide.weight;
  spec.w_dx = params_.w6;
  spec.w_ddx = params_.w7;
  spec.w_dddx = params_.w8;
  return spec;
}

PathQpResult PathQp::solve(QpSolver& solver, const Corridor& corridor, const GuideReference& guide,
                           const PathStart& start, const std::vector<double>& kappa_ref,
                           const QpWarmStart* warm_start) const {
  PathQpResult result;
  if (corridor.size() < 2 || guide.ref.size() != corridor.s.size()) {
    result.status = QpStatus::kInvalidInput;
    return result;
  }
  if (!corridor_traversable(corridor, start.l, params_.dl_max)) {
    result.status = QpStatus::kInfeasible;
    return result;
  }
  const PiecewiseJerkSpec spec = make_spec(corridor, guide, start, kappa_ref);
  // A corridor the start cannot reach within the jerk, curvature and heading bounds is
  // infeasible: said at once, not after the solver's iterations.
  if (!piecewise_jerk_reachable(spec)) {
    result.status = QpStatus::kInfeasible;
    return result;
  }
  const QpProblem problem = build_piecewise_jerk_qp(spec);
  const QpSolution sol = solver.solve(problem, warm_start);
  result.status = sol.status;
  result.iterations = sol.iterations;
  if (sol.status != QpStatus::kOptimal) return result;
  result.warm_start = QpWarmStart{sol.x, sol.y_eq, sol.y_in, sol.z_box};
  const PiecewiseJerkSolution pj = unpack_piecewise_jerk(spec, sol.x);
  result.path.s = corridor.s;
  result.path.l = pj.x;
  result.path.dl = pj.dx;
  result.path.ddl = pj.ddx;
  return result;
}

bool corridor_traversable(const Corridor& corridor, double start_l, double dl_max) {
  double lo = start_l, hi = start_l;
  for (std::size_t i = 1; i < corridor.s.size(); ++i) {
    const double reach = dl_max * (corridor.s[i] - corridor.s[i - 1]);
    lo = std::max(lo - reach, corridor.l_min[i]);
    hi = std::min(hi + reach, corridor.l_max[i]);
    if (lo > hi) return false;
  }
  return true;
}

LateralPath sample_dp_path(const DpPath& dp, const std::vector<double>& stations) {
  LateralPath path;
  path.s = stations;
  for (const double s : stations) {
    path.l.push_back(dp.eval(s, 0));
    path.dl.push_back(dp.eval(s, 1));
    path.ddl.push_back(dp.eval(s, 2));
  }
  return path;
}

double lateral_move_distance(double d, double ddl_max, double dddl_max) {
  d = std::abs(d);
  const double bang_bang = std::cbrt(32.0 * d / dddl_max);
  // Bang-bang jerk over D peaks at l'' = J D / 4; where that is within A it is the answer.
  if (!(ddl_max < dddl_max * bang_bang / 4.0)) return bang_bang;
  // Otherwise l'' ramps up over tau = A / J, is held, and ramps down while l' grows to its
  // peak A u (u = tau + hold), over u + tau; the second half mirrors the first. The move is
  // that peak times the time at it on average: d = A u (u + tau).
  const double tau = ddl_max / dddl_max;
  const double u = 0.5 * (std::sqrt(tau * tau + 4.0 * d / ddl_max) - tau);
  return 2.0 * (u + tau);
}

}  // namespace apfplan
