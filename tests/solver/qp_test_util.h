#pragma once

// Shared helpers of the solver tests: a direct dense KKT solve (the closed form the back ends
// are checked against) and a generator of random piecewise-jerk specs.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/solver/piecewise_jerk.h"
#include "core/solver/qp_solver.h"

namespace apfplan::testing {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// x and y of  min 1/2 x'Px + q'x  s.t.  A x = b  from the KKT system
/// [P A'; A 0] [x; y] = [-q; b] (the stationarity convention P x + q + A'y = 0 of QpSolution).
struct KktSolution {
  Eigen::VectorXd x, y;
};

inline KktSolution solve_kkt_dense(const Eigen::SparseMatrix<double>& P, const Eigen::VectorXd& q,
                                   const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = q.size(), m = b.size();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = Eigen::MatrixXd(P);
  K.topRightCorner(n, m) = Eigen::MatrixXd(A).transpose();
  K.bottomLeftCorner(m, n) = Eigen::MatrixXd(A);
  Eigen::VectorXd rhs(n + m);
  rhs << -q, b;
  const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);
  return {sol.head(n), sol.tail(m)};
}

inline double inf_norm(const Eigen::VectorXd& v) { return v.lpNorm<Eigen::Infinity>(); }

/// How far a primal-dual pair is from the KKT conditions of the convex QP (which are also
/// sufficient): constraint violation, stationarity P x + q + A_eq'y + A_in'y_in + z = 0,
/// multipliers of the right sign (positive only on a finite upper side, negative only on a
/// finite lower side), and complementarity |multiplier| * distance to its bound.
struct KktReport {
  double violation = 0, stationarity = 0, wrong_sign = 0, complementarity = 0;
  double worst() const { return std::max({violation, stationarity, wrong_sign, complementarity}); }
};

inline void check_multiplier(double value, double multiplier, double lower, double upper,
                             KktReport& r) {
  if (multiplier > 0) {
    if (!std::isfinite(upper)) r.wrong_sign = std::max(r.wrong_sign, multiplier);
    else r.complementarity = std::max(r.complementarity, multiplier * std::abs(upper - value));
  } else if (multiplier < 0) {
    if (!std::isfinite(lower)) r.wrong_sign = std::max(r.wrong_sign, -multiplier);
    else r.complementarity = std::max(r.complementarity, -multiplier * std::abs(value - lower));
  }
}

inline KktReport kkt_report(const QpProblem& p, const QpSolution& s) {
  KktReport r;
  const Eigen::VectorXd& x = s.x;
  const Eigen::VectorXd g = p.A_in * x;
  r.violation = std::max(0.0, (p.A_eq * x - p.b_eq).lpNorm<Eigen::Infinity>());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    r.violation = std::max({r.violation, p.x_lower[j] - x[j], x[j] - p.x_upper[j]});
    check_multiplier(x[j], s.z_box[j], p.x_lower[j], p.x_upper[j], r);
  }
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    r.violation = std::max({r.violation, p.in_lower[i] - g[i], g[i] - p.in_upper[i]});
    check_multiplier(g[i], s.y_in[i], p.in_lower[i], p.in_upper[i], r);
  }
  const Eigen::VectorXd px = p.P * x;
  const Eigen::VectorXd residual = px + p.q + Eigen::SparseMatrix<double>(p.A_eq.transpose()) * s.y_eq +
                                   Eigen::SparseMatrix<double>(p.A_in.transpose()) * s.y_in + s.z_box;
  r.stationarity = inf_norm(residual) / (1.0 + std::max(inf_norm(px), inf_norm(p.q)));
  return r;
}

/// A spec with every bound infinite and a smooth reference, n points.
inline PiecewiseJerkSpec unbounded_spec(int n, double delta) {
  PiecewiseJerkSpec spec;
  spec.n = n;
  spec.delta = delta;
  const auto un = static_cast<size_t>(n);
  spec.x_lower.assign(un, -kInf);
  spec.x_upper.assign(un, kInf);
  spec.dx_lower.assign(un, -kInf);
  spec.dx_upper.assign(un, kInf);
  spec.ddx_lower.assign(un, -kInf);
  spec.ddx_upper.assign(un, kInf);
  spec.dddx_max = kInf;
  spec.x_ref.assign(un, 0.0);
  spec.w_x_ref.assign(un, 1.0);
  return spec;
}

struct RandomSpecOptions {
  int n_min = 20, n_max = 400;
};

/// A random piecewise-jerk problem, feasible by construction unless `infeasible`: a random
/// trajectory is simulated first (a noisy acceleration controller under jerk limits), the
/// derivative limits are set just above what it uses, and a corridor with random, partly zero,
/// margins is put around it, so that the optimum (pulled to a random reference) presses on
/// bounds in stretches. `infeasible` then demands at one point a value beyond what the start
/// state can reach under the velocity and acceleration limits.
inline PiecewiseJerkSpec random_spec(std::mt19937_64& rng, const RandomSpecOptions& opt,
                                     bool infeasible) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  const int n = std::uniform_int_distribution<int>(opt.n_min, opt.n_max)(rng);
  const auto un = static_cast<size_t>(n);
  const double delta = uniform(0.05, 0.8);
  PiecewiseJerkSpec spec = unbounded_spec(n, delta);
  const double x_scale = uniform(0.5, 5.0);
  spec.init = {uniform(-0.5, 0.5) * x_scale, uniform(-0.5, 0.5), uniform(-0.3, 0.3)};

  // The feasible trajectory: a stable third-order loop (triple pole at -p) driven by random
  // jerk, integrated with the continuity equations of the spec, then scaled (everything is
  // linear) so that |x| stays within x_scale.
  const double jerk_cap = uniform(0.2, 3.0);
  const double pole = std::min(0.8, 0.3 / delta);
  std::vector<double> x(un), v(un), a(un);
  x[0] = spec.init[0];
  v[0] = spec.init[1];
  a[0] = spec.init[2];
  for (size_t i = 0; i + 1 < un; ++i) {
    const double jerk = -3 * pole * a[i] - 3 * pole * pole * v[i] - pole * pole * pole * x[i] +
                        uniform(-1.0, 1.0) * jerk_cap;
    const double a_next = a[i] + delta * std::clamp(jerk, -jerk_cap, jerk_cap);
    a[i + 1] = a_next;
    v[i + 1] = v[i] + 0.5 * delta * (a[i] + a_next);
    x[i + 1] = x[i] + delta * v[i] + delta * delta / 3.0 * a[i] + delta * delta / 6.0 * a_next;
  }
  double max_x = 1e-9;
  for (double e : x) max_x = std::max(max_x, std::abs(e));
  const double scale = std::min(1.0, x_scale / max_x);
  double max_v = 0.0, max_a = 0.0, max_jerk = 0.0;
  for (size_t i = 0; i < un; ++i) {
    x[i] *= scale;
    v[i] *= scale;
    a[i] *= scale;
    max_v = std::max(max_v, std::abs(v[i]));
    max_a = std::max(max_a, std::abs(a[i]));
    if (i > 0) max_jerk = std::max(max_jerk, std::abs(a[i] - a[i - 1]) / delta);
  }
  spec.init = {x[0], v[0], a[0]};
  const double dx_max = max_v * uniform(1.0, 1.5) + 1e-3;
  const double ddx_max = max_a * uniform(1.0, 1.5) + 1e-3;
  spec.dddx_max = u01(rng) < 0.2 ? kInf : max_jerk * uniform(1.0, 1.5) + 1e-3;

  // Smooth random reference: the trajectory plus two sines, so that it leaves the corridor in
  // places but stays at the scale of the problem.
  const double f1 = uniform(0.01, 0.2), f2 = uniform(0.05, 0.5);
  const double a1 = uniform(0.0, 2.0) * x_scale, a2 = uniform(0.0, 0.5) * x_scale;
  const double phase = uniform(0.0, 6.0);
  const double w_ref = std::pow(10.0, uniform(-1.0, 1.5));
  double margin_lo = x_scale, margin_hi = x_scale;
  for (size_t k = 0; k < un; ++k) {
    const double s = static_cast<double>(k) * delta;
    spec.x_ref[k] = x[k] + a1 * std::sin(f1 * s + phase) + a2 * std::sin(f2 * s);
    spec.w_x_ref[k] = u01(rng) < 0.1 ? 0.0 : w_ref * uniform(0.5, 1.5);
    // A zero margin on one side at a time: a corridor of zero width over a stretch would fix
    // the positions there, and x'' recovered from fixed positions through the continuity rows
    // grows like (2 + sqrt 3)^k, an ill-posed problem rather than a test of the solvers.
    if (u01(rng) < 0.05) margin_lo = u01(rng) < 0.3 && margin_hi > 0 ? 0.0 : x_scale * uniform(0.01, 1.0);
    if (u01(rng) < 0.05) margin_hi = u01(rng) < 0.3 && margin_lo > 0 ? 0.0 : x_scale * uniform(0.01, 1.0);
    spec.x_lower[k] = u01(rng) < 0.03 ? -kInf : x[k] - margin_lo;
    spec.x_upper[k] = u01(rng) < 0.03 ? kInf : x[k] + margin_hi;
    spec.dx_lower[k] = -dx_max;
    spec.dx_upper[k] = dx_max;
    spec.ddx_lower[k] = -ddx_max;
    spec.ddx_upper[k] = ddx_max;
  }
  if (u01(rng) < 0.05) {
    // A fixed point (lower == upper) somewhere.
    const size_t k = std::uniform_int_distribution<size_t>(1, un - 1)(rng);
    spec.x_lower[k] = spec.x_upper[k] = x[k];
  }
  spec.w_dx = std::pow(10.0, uniform(-2.0, 1.0));
  spec.w_ddx = std::pow(10.0, uniform(-2.0, 1.0));
  spec.w_dddx = std::pow(10.0, uniform(-2.0, 1.0));
  if (u01(rng) < 0.3) {
    spec.dx_ref = uniform(-0.5, 0.5) * dx_max;
    spec.w_dx_ref = uniform(0.1, 2.0);
  }
  if (infeasible) {
    // |x_{i+1} - x_i| <= delta dx_max + delta^2 ddx_max / 2 by the position continuity row.
    const int k = std::uniform_int_distribution<int>(1, std::min(n - 1, 10))(rng);
    const auto kk = static_cast<size_t>(k);
    const double reach =
        std::abs(spec.init[0]) + k * (delta * dx_max + 0.5 * delta * delta * ddx_max);
    const double beyond = reach + uniform(0.05, 1.0) * x_scale;
    if (u01(rng) < 0.5) {
      spec.x_lower[kk] = beyond;
      spec.x_upper[kk] = beyond + x_scale;
    } else {
      spec.x_upper[kk] = -beyond;
      spec.x_lower[kk] = -beyond - x_scale;
    }
  }
  return spec;
}

/// x -> -x: bounds swapped and negated, references and start state negated.
inline PiecewiseJerkSpec mirrored(const PiecewiseJerkSpec& spec) {
  PiecewiseJerkSpec m = spec;
  for (size_t i = 0; i < spec.x_lower.size(); ++i) {
    m.x_lower[i] = -spec.x_upper[i];
    m.x_upper[i] = -spec.x_lower[i];
    m.dx_lower[i] = -spec.dx_upper[i];
    m.dx_upper[i] = -spec.dx_lower[i];
    m.ddx_lower[i] = -spec.ddx_upper[i];
    m.ddx_upper[i] = -spec.ddx_lower[i];
    m.x_ref[i] = -spec.x_ref[i];
  }
  for (double& v : m.init) v = -v;
  m.dx_ref = -spec.dx_ref;
  return m;
}

}  // namespace apfplan::testing
