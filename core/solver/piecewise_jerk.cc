#include "core/solver/piecewise_jerk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace apfplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Variable index of derivative `order` (0: x, 1: x', 2: x'') at point i.
Eigen::Index var(int i, int order) { return 3 * static_cast<Eigen::Index>(i) + order; }

bool sized(const std::vector<double>& v, int n) { return v.size() == static_cast<size_t>(n); }

}  // namespace

Status check_piecewise_jerk_spec(const PiecewiseJerkSpec& spec) {
  if (spec.n < 2)
    return Error{"piecewise-jerk spec: n = " + std::to_string(spec.n) + ", expected >= 2"};
  if (!(spec.delta > 0.0) || !std::isfinite(spec.delta)) {
    return Error{"piecewise-jerk spec: delta = " + std::to_string(spec.delta) +
                 ", expected finite and > 0"};
  }
  const std::vector<const std::vector<double>*> per_point = {
      &spec.x_lower,   &spec.x_upper,   &spec.dx_lower, &spec.dx_upper,
      &spec.ddx_lower, &spec.ddx_upper, &spec.x_ref,    &spec.w_x_ref};
  for (const auto* v : per_point) {
    if (!sized(*v, spec.n)) {
      return Error{"piecewise-jerk spec: a per-point vector has " + std::to_string(v->size()) +
                   " entries, expected n = " + std::to_string(spec.n)};
    }
  }
  for (int i = 0; i < spec.n; ++i) {
    if (!std::isfinite(spec.x_ref[i]) || !std::isfinite(spec.w_x_ref[i]) || spec.w_x_ref[i] < 0) {
      return Error{"piecewise-jerk spec: x_ref/w_x_ref[" + std::to_string(i) +
                   "] must be finite, weight >= 0"};
    }
  }
  for (double w : {spec.w_dx, spec.w_ddx, spec.w_dddx, spec.w_dx_ref}) {
    if (!std::isfinite(w) || w < 0) {
      return Error{"piecewise-jerk spec: weights must be finite and >= 0"};
    }
  }
  if (!std::isfinite(spec.dx_ref) || std::isnan(spec.dddx_max) || spec.dddx_max < 0 ||
      !std::isfinite(spec.init[0]) || !std::isfinite(spec.init[1]) ||
      !std::isfinite(spec.init[2])) {
    return Error{"piecewise-jerk spec: init and dx_ref must be finite, dddx_max >= 0"};
  }
  return Status::Ok();
}

namespace {

// An interval of one variable, tightened in place.
struct Range {
  double lo, hi;
};

// Rounding allowance of one projection: each new bound moves outwards by this share of its
// size (plus an absolute floor), so that rounding never cuts off a feasible value.
constexpr double kProjectionRounding = 1e-12;

// Tightens every range of the linear row lo <= sum_k c[k] y[k] <= hi to the values that some
// choice of the others allows (interval projection, as HC4 does it). false: a range is empty.
bool revise(const double* c, Range* const* y, int m, double lo, double hi, double slack) {
  // Each term's least and greatest value, and their sums (the others' sums are these less the
  // term's own: O(m) a row; an infinite term is counted apart so that no inf - inf arises).
  double term_lo[5], term_hi[5];
  double sum_lo = 0.0, sum_hi = 0.0;
  int inf_lo = 0, inf_hi = 0;
  for (int k = 0; k < m; ++k) {
    const double a = c[k] * y[k]->lo, b = c[k] * y[k]->hi;
    term_lo[k] = std::min(a, b);
    term_hi[k] = std::max(a, b);
    if (std::isfinite(term_lo[k])) sum_lo += term_lo[k]; else ++inf_lo;
    if (std::isfinite(term_hi[k])) sum_hi += term_hi[k]; else ++inf_hi;
  }
  for (int j = 0; j < m; ++j) {
    const bool own_lo_inf = !std::isfinite(term_lo[j]), own_hi_inf = !std::isfinite(term_hi[j]);
    const double others_lo =
        inf_lo > (own_lo_inf ? 1 : 0) ? -kInf : sum_lo - (own_lo_inf ? 0.0 : term_lo[j]);
    const double others_hi =
        inf_hi > (own_hi_inf ? 1 : 0) ? kInf : sum_hi - (own_hi_inf ? 0.0 : term_hi[j]);
    double r0 = (lo - others_hi) / c[j], r1 = (hi - others_lo) / c[j];
    if (c[j] < 0.0) std::swap(r0, r1);
    r0 -= kProjectionRounding * (1.0 + std::abs(r0));
    r1 += kProjectionRounding * (1.0 + std::abs(r1));
    Range& r = *y[j];
    if (r0 > r.lo) r.lo = r0;
    if (r1 < r.hi) r.hi = r1;
    if (r.lo > r.hi + slack) return false;
  }
  return true;
}

}  // namespace

bool piecewise_jerk_reachable(const PiecewiseJerkSpec& spec) {
  // Rounding of the rows the solver meets to its own tolerance: far below any bound's scale.
  constexpr double kSlack = 1e-9;
  if (spec.n < 2 || !(spec.delta > 0.0)) return true;
  const auto n = static_cast<std::size_t>(spec.n);
  const double d = spec.delta;
  const double jerk_step = std::isfinite(spec.dddx_max) ? spec.dddx_max * d : kInf;
  std::vector<Range> x(n), dx(n), ddx(n);
  for (std::size_t i = 1; i < n; ++i) {
    x[i] = {spec.x_lower[i], spec.x_upper[i]};
    dx[i] = {spec.dx_lower[i], spec.dx_upper[i]};
    ddx[i] = {spec.ddx_lower[i], spec.ddx_upper[i]};
  }
  x[0] = {spec.init[0], spec.init[0]};
  dx[0] = {spec.init[1], spec.init[1]};
  ddx[0] = {spec.init[2], spec.init[2]};
  // The rows of interval i (build_piecewise_jerk_qp): the jerk row, the velocity and the
  // position continuity.
  const double jerk_c[2] = {1.0, -1.0};
  const double velocity_c[4] = {1.0, -1.0, -0.5 * d, -0.5 * d};
  const double position_c[5] = {1.0, -1.0, -d, -d * d / 3.0, -d * d / 6.0};
  const auto rows = [&](std::size_t i) {
    Range* jerk[2] = {&ddx[i + 1], &ddx[i]};
    Range* velocity[4] = {&dx[i + 1], &dx[i], &ddx[i], &ddx[i + 1]};
    Range* position[5] = {&x[i + 1], &x[i], &dx[i], &ddx[i], &ddx[i + 1]};
    return revise(jerk_c, jerk, 2, -jerk_step, jerk_step, kSlack) &&
           revise(velocity_c, velocity, 4, 0.0, 0.0, kSlack) &&
           revise(position_c, position, 5, 0.0, 0.0, kSlack);
  };
  // One sweep forward (what the start can reach) and one backward (what can still meet the
  // bounds ahead): on the 94 path QPs of the real CommonRoad files that the forward sweep
  // alone let through to the solver, which then found them infeasible (after about 30
  // iterations and an elastic LP, 10 ms), the backward sweep finds 88.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (!rows(i)) return false;
  }
  for (std::size_t i = n - 1; i-- > 0;) {
    if (!rows(i)) return false;
  }
  return true;
}

namespace {

// Equality rows: the start state (3 rows), then per interval the velocity and the position
// continuity of a constant-jerk segment.
void add_continuity_rows(const PiecewiseJerkSpec& spec, QpProblem& qp) {
  using Triplet = Eigen::Triplet<double>;
  const int n = spec.n;
  const double d = spec.delta;
  const Eigen::Index num_eq = 3 + 2 * static_cast<Eigen::Index>(n - 1);
  std::vector<Triplet> eq_entries;
  eq_entries.reserve(static_cast<size_t>(3 + 9 * (n - 1)));
  qp.b_eq = Eigen::VectorXd::Zero(num_eq);
  for (int k = 0; k < 3; ++k) {
    eq_entries.emplace_back(k, var(0, k), 1.0);
    qp.b_eq[k] = spec.init[static_cast<size_t>(k)];
  }
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Index velocity_row = 3 + 2 * static_cast<Eigen::Index>(i);
    eq_entries.emplace_back(velocity_row, var(i + 1, 1), 1.0);
    eq_entries.emplace_back(velocity_row, var(i, 1), -1.0);
    eq_entries.emplace_back(velocity_row, var(i, 2), -0.5 * d);
    eq_entries.emplace_back(velocity_row, var(i + 1, 2), -0.5 * d);
    const Eigen::Index position_row = velocity_row + 1;
    eq_entries.emplace_back(position_row, var(i + 1, 0), 1.0);
    eq_entries.emplace_back(position_row, var(i, 0), -1.0);
    eq_entries.emplace_back(position_row, var(i, 1), -d);
    eq_entries.emplace_back(position_row, var(i, 2), -d * d / 3.0);
    eq_entries.emplace_back(position_row, var(i + 1, 2), -d * d / 6.0);
  }
  qp.A_eq.resize(num_eq, 3 * static_cast<Eigen::Index>(n));
  qp.A_eq.setFromTriplets(eq_entries.begin(), eq_entries.end());
}

}  // namespace

QpProblem build_piecewise_jerk_qp(const PiecewiseJerkSpec& spec) {
  if (!check_piecewise_jerk_spec(spec).ok()) return QpProblem{};
  const int n = spec.n;
  const double d = spec.delta;
  const Eigen::Index num_vars = 3 * static_cast<Eigen::Index>(n);
  using Triplet = Eigen::Triplet<double>;

  // P is the Hessian of the cost (so the cost is 1/2 x'Px + q'x + const, the constant dropped).
  // The jerk term w_dddx ((x''_{i+1} - x''_i)/delta)^2 couples neighbouring x'' entries.
  QpProblem qp;
  std::vector<Triplet> p_entries;
  p_entries.reserve(static_cast<size_t>(5 * n));
  qp.q = Eigen::VectorXd::Zero(num_vars);
  const double w_jerk = spec.w_dddx / (d * d);
  for (int i = 0; i < n; ++i) {
    p_entries.emplace_back(var(i, 0), var(i, 0), 2.0 * spec.w_x_ref[i]);
    p_entries.emplace_back(var(i, 1), var(i, 1), 2.0 * (spec.w_dx + spec.w_dx_ref));
    const int jerk_terms = (i > 0 ? 1 : 0) + (i < n - 1 ? 1 : 0);
    p_entries.emplace_back(var(i, 2), var(i, 2), 2.0 * spec.w_ddx + 2.0 * w_jerk * jerk_terms);
    if (i < n - 1) {
      p_entries.emplace_back(var(i, 2), var(i + 1, 2), -2.0 * w_jerk);
      p_entries.emplace_back(var(i + 1, 2), var(i, 2), -2.0 * w_jerk);
    }
    qp.q[var(i, 0)] = -2.0 * spec.w_x_ref[i] * spec.x_ref[i];
    qp.q[var(i, 1)] = -2.0 * spec.w_dx_ref * spec.dx_ref;
  }
  qp.P.resize(num_vars, num_vars);
  qp.P.setFromTriplets(p_entries.begin(), p_entries.end());

  add_continuity_rows(spec, qp);

  // Jerk rows: |x''_{i+1} - x''_i| <= dddx_max delta.
  const Eigen::Index num_in = n - 1;
  std::vector<Triplet> in_entries;
  in_entries.reserve(static_cast<size_t>(2 * (n - 1)));
  for (int i = 0; i + 1 < n; ++i) {
    in_entries.emplace_back(i, var(i + 1, 2), 1.0);
    in_entries.emplace_back(i, var(i, 2), -1.0);
  }
  qp.A_in.resize(num_in, num_vars);
  qp.A_in.setFromTriplets(in_entries.begin(), in_entries.end());
  const double jerk_step = std::isfinite(spec.dddx_max) ? spec.dddx_max * d : kInf;
  qp.in_lower = Eigen::VectorXd::Constant(num_in, -jerk_step);
  qp.in_upper = Eigen::VectorXd::Constant(num_in, jerk_step);

  qp.x_lower = Eigen::VectorXd::Constant(num_vars, -kInf);
  qp.x_upper = Eigen::VectorXd::Constant(num_vars, kInf);
  for (int i = 1; i < n; ++i) {
    qp.x_lower[var(i, 0)] = spec.x_lower[i];
    qp.x_upper[var(i, 0)] = spec.x_upper[i];
    qp.x_lower[var(i, 1)] = spec.dx_lower[i];
    qp.x_upper[var(i, 1)] = spec.dx_upper[i];
    qp.x_lower[var(i, 2)] = spec.ddx_lower[i];
    qp.x_upper[var(i, 2)] = spec.ddx_upper[i];
  }
  return qp;
}

PiecewiseJerkSolution unpack_piecewise_jerk(const PiecewiseJerkSpec& spec,
                                            const Eigen::VectorXd& solution) {
  PiecewiseJerkSolution out;
  if (spec.n <= 0 || solution.size() != 3 * static_cast<Eigen::Index>(spec.n)) return out;
  const auto n = static_cast<size_t>(spec.n);
  out.x.resize(n);
  out.dx.resize(n);
  out.ddx.resize(n);
  for (int i = 0; i < spec.n; ++i) {
    out.x[static_cast<size_t>(i)] = solution[var(i, 0)];
    out.dx[static_cast<size_t>(i)] = solution[var(i, 1)];
    out.ddx[static_cast<size_t>(i)] = solution[var(i, 2)];
  }
  return out;
}

double piecewise_jerk_violation(const PiecewiseJerkSpec& spec, const PiecewiseJerkSolution& sol) {
  const auto n = static_cast<size_t>(std::max(spec.n, 0));
  if (n < 2 || sol.x.size() != n || sol.dx.size() != n || sol.ddx.size() != n) return kInf;
  const double d = spec.delta;
  double worst = 0.0;
  const auto excess = [&worst](double value, double lower, double upper) {
    // NaN compares false everywhere, so it is caught explicitly.
    if (std::isnan(value)) worst = kInf;
    worst = std::max({worst, lower - value, value - upper});
  };
  excess(sol.x[0], spec.init[0], spec.init[0]);
  excess(sol.dx[0], spec.init[1], spec.init[1]);
  excess(sol.ddx[0], spec.init[2], spec.init[2]);
  for (size_t i = 1; i < n; ++i) {
    excess(sol.x[i], spec.x_lower[i], spec.x_upper[i]);
    excess(sol.dx[i], spec.dx_lower[i], spec.dx_upper[i]);
    excess(sol.ddx[i], spec.ddx_lower[i], spec.ddx_upper[i]);
    const double velocity_gap = sol.dx[i] - sol.dx[i - 1] - 0.5 * d * (sol.ddx[i - 1] + sol.ddx[i]);
    const double position_gap = sol.x[i] - sol.x[i - 1] - d * sol.dx[i - 1] -
                                d * d / 3.0 * sol.ddx[i - 1] - d * d / 6.0 * sol.ddx[i];
    excess(velocity_gap, 0.0, 0.0);
    excess(position_gap, 0.0, 0.0);
    excess(sol.ddx[i] - sol.ddx[i - 1], -spec.dddx_max * d, spec.dddx_max * d);
  }
  return worst;
}

}  // namespace apfplan
