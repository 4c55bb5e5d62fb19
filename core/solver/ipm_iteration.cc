// The interior-point iteration of IpmQpSolver (ipm_qp_solver.h): starting points, residuals,
// Mehrotra predictor-corrector steps, the termination tests and the hand-over to phase one.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/solver/ipm_detail.h"

namespace apfplan {
namespace ipm_detail {
namespace {

// Fraction of the step to the boundary of s, z >= 0 that is taken.
constexpr double kStepFraction = 0.995;
// Not converged after this many iterations: check feasibility with the elastic LP once.
// Calibrated on the real training split (../shared/commonroad/real, 4 guide lines, 7,332
// solves): 97 % of the solves that converge need fewer than 20 iterations, while an infeasible
// problem that the Farkas test misses iterates until this check. At 20 (30 before) such a
// solve is spared 10 iterations, and the LP runs on the other 3 % of slow solves, if their
// iterate is not yet feasible (total plan time on that split +0.6 %). The LP decides: a
// borderline problem that the iterations would have solved between 20 and 30 can be called
// infeasible (one cycle in 28,766 of a 40-scenario stress sample).
constexpr int kPhaseOneIteration = 20;
// |x| beyond this (relative to the data) means the iterates diverge.
constexpr double kDivergence = 1e14;

// Longest step alpha in (0, 1] with s + alpha ds >= 0 and z + alpha dz >= 0 (a division only
// where the current alpha would cross the boundary).
double max_step(const std::vector<double>& s, const std::vector<double>& ds,
                const std::vector<double>& z, const std::vector<double>& dz) {
  double alpha = 1.0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] + alpha * ds[i] < 0.0) alpha = -s[i] / ds[i];
    if (z[i] + alpha * dz[i] < 0.0) alpha = -z[i] / dz[i];
  }
  return alpha;
}

bool warm_start_fits(const QpProblem& p, const QpWarmStart* w) {
  const Eigen::Index n = p.num_variables();
  return w != nullptr && w->x.size() == n && w->z_box.size() == n &&
         w->y_eq.size() == p.A_eq.rows() && w->y_in.size() == p.A_in.rows() && w->x.allFinite() &&
         w->z_box.allFinite() && w->y_eq.allFinite() && w->y_in.allFinite();
}

}  // namespace

// Newton direction for the complementarity residual ws.rc (s z - target), given the
// residuals rd, rp, rs of the current iterate and a factorisation with D = z / s.
// Per G row r with constraints k: dw_r = sum sigma_k dz_k = h_r - D_r g_r'dx, where
// h_r = sum sigma_k (-rc_k - z_k rs_k) / s_k; the A_in rows carry u = -dw in the system.
void IpmCore::newton(std::vector<double>& ds, std::vector<double>& dz) {
  Workspace& w = ws;
  const auto n = static_cast<size_t>(sf.n), mc = static_cast<size_t>(sf.mc());
  std::fill(w.h_row.begin(), w.h_row.end(), 0.0);
  for (size_t k = 0; k < w.s.size(); ++k) {
    w.h_row[sf.k_row[k]] += sf.k_sigma[k] * (-w.rc[k] - w.z[k] * w.rs[k]) * w.inv_s[k];
  }
  for (size_t i = 0; i < n; ++i) w.rhs_x[i] = -w.rd[i];  // scratch rhs
  for (size_t e = 0; e < w.rp.size(); ++e) w.dy[e] = -w.rp[e];
  // Accuracy a step needs: to shrink the residual it corrects (dual for the x rows, slack
  // definition for the A_in rows, equality for the E rows), but not below a tenth of the
  // tolerance (refining further would cost solves and buy nothing).
  solve_reduced(w.rhs_x.data(), w.dy.data(),
                {std::max(kRefinementContraction * dual_residual, 0.1 * tolerance * scale_dual),
                 std::max(kRefinementContraction * slack_residual, 0.1 * tolerance * scale_in),
                 std::max(kRefinementContraction * equality_residual, 0.1 * tolerance * scale_eq)});

  // Multiplier steps: of the A_in rows from the system, of the bounds from their
  // elimination, dw = h - D dx (the x row of the system is P dx + C'u + E'dy + D dx = rhs).
  for (size_t r = 0; r < mc; ++r) w.dw_row[r] = -w.sol[n + r];
  for (size_t t = 0; t < sf.bvar.size(); ++t) {
    w.dw_row[mc + t] = w.h_row[mc + t] - w.d_row[mc + t] * w.dx[sf.bvar[t]];
  }
  // Slack steps from the linearised slack definitions; dual steps from dw (one side) or,
  // on two-sided rows, the less active side from its complementarity row, the other from dw.
  multiply_g(sf, w.dx.data(), w.dg);
  for (size_t r = 0; r < w.dw_row.size(); ++r) {
    const auto first = static_cast<size_t>(sf.row_first[r]);
    const int count = sf.row_count[r];
    for (size_t k = first; k < first + static_cast<size_t>(count); ++k) {
      ds[k] = sf.k_sigma[k] * w.dg[r] + w.rs[k];
    }
    if (count == 1) {
      dz[first] = sf.k_sigma[first] * w.dw_row[r];
    } else {
      const size_t a =
          w.z[first] * w.s[first + 1] < w.z[first + 1] * w.s[first] ? first : first + 1;
      const size_t b = a == first ? first + 1 : first;
      dz[a] = (-w.rc[a] - w.z[a] * ds[a]) * w.inv_s[a];
      dz[b] = sf.k_sigma[b] * (w.dw_row[r] - sf.k_sigma[a] * dz[a]);
    }
  }
}

IpmCore::Residuals IpmCore::evaluate() {
  Workspace& w = ws;
  Residuals r;
  const size_t n = w.x.size(), me = w.y.size(), mk = w.s.size();
  multiply_p(sf, w.x, w.px);
  double px_norm = 0.0, objective = 0.0;
  for (size_t i = 0; i < n; ++i) {
    objective += w.x[i] * (0.5 * w.px[i] + sf.q[i]);
    px_norm = std::max(px_norm, std::abs(w.px[i]));
    w.rd[i] = 0.0;
  }
  r.objective = objective;
  std::fill(w.w_row.begin(), w.w_row.end(), 0.0);
  double z_sum = 0.0, z_max = 0.0, gap = 0.0, max_complementarity = 0.0, beta_z = 0.0;
  for (size_t k = 0; k < mk; ++k) {
    const double zk = w.z[k];
    w.w_row[sf.k_row[k]] += sf.k_sigma[k] * zk;
    z_sum += zk;
    z_max = std::max(z_max, zk);
    const double sz = w.s[k] * zk;
    gap += sz;
    max_complementarity = std::max(max_complementarity, sz);
    beta_z += sf.k_sigma[k] * sf.k_beta[k] * zk;
  }
  r.gap = gap;
  r.max_complementarity = max_complementarity;
  // rd = P x + q + E' y - G' w, with the Farkas residual E'y - G'w on the way.
  add_e_transpose(sf, w.y, 1.0, w.rd);
  add_g_transpose(sf, w.w_row, -1.0, w.rd);
  double farkas = 0.0, dual = 0.0;
  for (size_t i = 0; i < n; ++i) {
    farkas = std::max(farkas, std::abs(w.rd[i]));
    w.rd[i] += w.px[i] + sf.q[i];
    dual = std::max(dual, std::abs(w.rd[i]));
  }
  r.farkas_residual = farkas;
  r.dual = dual;

  multiply_e(sf, w.x.data(), w.rp.data());
  double y_sum = 0.0, y_max = 0.0, primal_eq = 0.0, b_y = 0.0;
  for (size_t e = 0; e < me; ++e) {
    w.rp[e] -= sf.e_rhs[e];
    primal_eq = std::max(primal_eq, std::abs(w.rp[e]));
    y_sum += std::abs(w.y[e]);
    y_max = std::max(y_max, std::abs(w.y[e]));
    b_y += sf.e_rhs[e] * w.y[e];
  }
  r.primal_eq = primal_eq;
  r.scale_eq = scale_eq;
  r.farkas_gap = b_y - beta_z;
  r.dual_norm = std::max(y_max, z_max);
  // Scaled like Ipopt's optimality test: by the data, and by the mean multiplier once that
  // exceeds 100 (cancellation in E'y - G'w then limits the attainable residual).
  const double mean_multiplier =
      (y_sum + z_sum) / std::max<double>(1.0, static_cast<double>(me + mk));
  r.scale_dual = (1.0 + std::max(px_norm, q_norm)) * std::max(1.0, mean_multiplier / 100.0);
  scale_dual = r.scale_dual;

  multiply_g(sf, w.x.data(), w.g);
  double primal_in = 0.0;
  for (size_t k = 0; k < mk; ++k) {
    w.rs[k] = sf.k_sigma[k] * (w.g[sf.k_row[k]] - sf.k_beta[k]) - w.s[k];
    primal_in = std::max(primal_in, std::abs(w.rs[k]));
  }
  r.primal_in = primal_in;
  r.scale_in = scale_in;
  dual_residual = r.dual;
  slack_residual = r.primal_in;
  equality_residual = r.primal_eq;
  return r;
}

// Initial iterate: x, y from the regularised least-squares problem
// min 1/2 x'Px + q'x + 1/2 sum_k (g_k(x) - beta_k)^2 s.t. E x = b, then slacks and duals
// shifted into the interior (the rule of CVXOPT's coneqp).
bool IpmCore::initialize_cold() {
  Workspace& w = ws;
  const auto n = static_cast<size_t>(sf.n);
  for (size_t r = 0; r < w.d_row.size(); ++r) w.d_row[r] = sf.row_count[r];
  if (!factorize()) return false;
  std::fill(w.h_row.begin(), w.h_row.end(), 0.0);
  for (size_t k = 0; k < w.s.size(); ++k) w.h_row[sf.k_row[k]] += sf.k_beta[k];
  for (size_t i = 0; i < n; ++i) w.rhs_x[i] = -sf.q[i];
  solve_reduced(w.rhs_x.data(), sf.e_rhs.data(), {0.0, 0.0, 0.0});
  std::copy(w.dx.begin(), w.dx.end(), w.x.begin());
  std::copy(w.dy.begin(), w.dy.end(), w.y.begin());
  multiply_g(sf, w.x.data(), w.g);
  double min_s = HUGE_VAL, min_z = HUGE_VAL;
  for (size_t k = 0; k < w.s.size(); ++k) {
    w.s[k] = sf.k_sigma[k] * (w.g[sf.k_row[k]] - sf.k_beta[k]);
    w.z[k] = -w.s[k];
    min_s = std::min(min_s, w.s[k]);
    min_z = std::min(min_z, w.z[k]);
  }
  const double shift_s = min_s >= 0.0 ? 0.0 : 1.0 - min_s;
  const double shift_z = min_z >= 0.0 ? 0.0 : 1.0 - min_z;
  for (size_t k = 0; k < w.s.size(); ++k) {
    w.s[k] = std::max(w.s[k] + shift_s, 1e-8);
    w.z[k] = std::max(w.z[k] + shift_z, 1e-8);
  }
  return true;
}

// Initial iterate from a previous solution: x and multipliers as given, slacks and duals
// kept at least `floor` away from the boundary.
void IpmCore::initialize_warm(const QpWarmStart& warm) {
  Workspace& w = ws;
  for (Index c = 0; c < sf.n; ++c) w.x[c] = warm.x[sf.original[c]];
  for (Index e = 0; e < sf.me(); ++e) {
    const auto src = static_cast<Eigen::Index>(sf.e_src[e]);
    w.y[e] = sf.e_kind[e] == 0 ? warm.y_eq[src] : warm.y_in[src];
  }
  multiply_g(sf, w.x.data(), w.g);
  const Index mc = sf.mc();
  double mu = 0.0;
  for (size_t k = 0; k < w.s.size(); ++k) {
    const auto row = static_cast<size_t>(sf.k_row[k]);
    const double multiplier = row < static_cast<size_t>(mc)
                                  ? warm.y_in[sf.c_src[row]]
                                  : warm.z_box[sf.original[sf.bvar[row - static_cast<size_t>(mc)]]];
    // y_in, z_box are positive on an active upper side: z_k = -sigma_k multiplier.
    w.s[k] = sf.k_sigma[k] * (w.g[row] - sf.k_beta[k]);
    w.z[k] = -sf.k_sigma[k] * multiplier;
    mu += std::abs(w.s[k] * w.z[k]);
  }
  const double floor =
      std::max(1e-4, std::sqrt(mu / std::max<double>(1.0, static_cast<double>(w.s.size()))));
  for (size_t k = 0; k < w.s.size(); ++k) {
    w.s[k] = std::max(w.s[k], floor);
    w.z[k] = std::max(w.z[k], floor);
  }
}

bool IpmCore::take_step(const Residuals& r, double& alpha) {
  Workspace& w = ws;
  const bool has_constraints = sf.mk() > 0;
  for (size_t r_i = 0; r_i < w.d_row.size(); ++r_i) w.d_row[r_i] = 0.0;
  for (size_t k = 0; k < w.s.size(); ++k) {
    w.inv_s[k] = 1.0 / w.s[k];
    w.d_row[sf.k_row[k]] += w.z[k] * w.inv_s[k];
  }
  if (!factorize()) return false;
  // Predictor (affine scaling) direction.
  const double mu = has_constraints ? r.gap / static_cast<double>(sf.mk()) : 0.0;
  for (size_t k = 0; k < w.s.size(); ++k) w.rc[k] = w.s[k] * w.z[k];
  newton(w.ds_aff, w.dz_aff);
  alpha = 1.0;
  if (has_constraints) {
    const double alpha_aff = max_step(w.s, w.ds_aff, w.z, w.dz_aff);
    double mu_aff = 0.0;
    for (size_t k = 0; k < w.s.size(); ++k) {
      mu_aff += (w.s[k] + alpha_aff * w.ds_aff[k]) * (w.z[k] + alpha_aff * w.dz_aff[k]);
    }
    mu_aff /= static_cast<double>(sf.mk());
    // Mehrotra's centring parameter; mu > 0 while s, z > 0, but underflow must not give NaN.
    const double sigma = mu > 0.0 ? std::clamp(std::pow(mu_aff / mu, 3.0), 0.0, 1.0) : 0.0;
    // Corrector: centring plus the second-order term of the complementarity.
    for (size_t k = 0; k < w.s.size(); ++k) {
      w.rc[k] = w.s[k] * w.z[k] + w.ds_aff[k] * w.dz_aff[k] - sigma * mu;
    }
    newton(w.ds, w.dz);
    alpha = std::min(1.0, kStepFraction * max_step(w.s, w.ds, w.z, w.dz));
  } else {
    std::swap(w.ds, w.ds_aff);
    std::swap(w.dz, w.dz_aff);
  }
  for (size_t i = 0; i < w.x.size(); ++i) w.x[i] += alpha * w.dx[i];
  for (size_t e = 0; e < w.y.size(); ++e) w.y[e] += alpha * w.dy[e];
  for (size_t k = 0; k < w.s.size(); ++k) {
    w.s[k] += alpha * w.ds[k];
    w.z[k] += alpha * w.dz[k];
  }
  return true;
}

namespace {

// Non-finite residuals, or |x| beyond the divergence limit.
bool diverged(const IpmCore::Residuals& r, const std::vector<double>& x, double x_limit) {
  return !std::isfinite(r.dual) || !std::isfinite(r.primal_eq) || !std::isfinite(r.primal_in) ||
         !std::isfinite(r.gap) || inf_norm(x) > x_limit;
}

// The optimality test (ipm_qp_solver.h): primal and dual residuals and every s_k z_k within
// the tolerance.
bool converged(const IpmCore::Residuals& r, double tol) {
  return r.primal_eq <= tol * r.scale_eq && r.primal_in <= tol * r.scale_in &&
         r.dual <= tol * r.scale_dual && r.max_complementarity <= tol;
}

// The solution in the problem's own terms (the point of least l1 violation for an infeasible
// problem), its objective; a zero x and kNumericalError rather than anything non-finite.
void finish_solution(const QpProblem& problem, const IpmCore& core,
                     const Eigen::VectorXd& least_violation_x, QpSolution& out) {
  write_solution(problem, core,
                 out.status == QpStatus::kInfeasible && least_violation_x.size() == core.sf.n
                     ? least_violation_x.data()
                     : core.ws.x.data(),
                 out);
  if (!out.x.allFinite() || !out.y_eq.allFinite() || !out.y_in.allFinite() ||
      !out.z_box.allFinite()) {
    out.status = QpStatus::kNumericalError;
    out.x.setZero();
    out.y_eq.setZero();
    out.y_in.setZero();
    out.z_box.setZero();
  }
  out.objective = problem.objective(out.x);
}

}  // namespace
}  // namespace ipm_detail

QpSolution IpmQpSolver::Impl::run(ipm_detail::IpmCore& core, const QpProblem& problem,
                                  const QpWarmStart* warm, double tolerance, bool allow_phase_one) {
  using namespace ipm_detail;
  QpSolution out;
  core.regularized = 0;
  core.tolerance = tolerance;
  core.load(problem);
  const StandardForm& sf = core.sf;
  Workspace& w = core.ws;
  if (sf.presolve_infeasible || sf.n == 0) {
    // Contradicting fixings, or nothing left to optimise (every row already checked).
    out.status = sf.presolve_infeasible ? QpStatus::kInfeasible : QpStatus::kOptimal;
    write_solution(problem, core, w.x.data(), out);
    out.objective = problem.objective(out.x);
    return out;
  }
  bool started = true;
  if (warm_start_fits(problem, warm)) {
    core.initialize_warm(*warm);
  } else {
    started = core.initialize_cold();
  }

  QpStatus status = started ? QpStatus::kMaxIterations : QpStatus::kNumericalError;
  bool phase_one_done = !allow_phase_one;
  Eigen::VectorXd least_violation_x;
  int iteration = 0;
  int short_steps = 0;
  const double x_limit = kDivergence * data_scale(sf) * (1.0 + inf_norm(sf.q));
  for (; started && iteration <= params.max_iterations; ++iteration) {
    const IpmCore::Residuals r = core.evaluate();
    if (diverged(r, w.x, x_limit)) {
      status = QpStatus::kNumericalError;
      break;
    }
    if (converged(r, tolerance)) {
      status = QpStatus::kOptimal;
      break;
    }
    if (iteration == params.max_iterations) break;
    // Farkas: for any feasible x, b'y - sum sigma beta z = (E'y - G'w)'x + sum z s, which is
    // >= -|E'y - G'w| |x|; a negative left side far beyond that bound on growing duals points
    // to an infeasible problem (only a trigger: the elastic LP decides).
    const bool farkas = r.farkas_gap < 0.0 && r.dual_norm > 1e6 &&
                        r.farkas_residual * (1.0 + inf_norm(w.x)) < 1e-3 * -r.farkas_gap;
    if (!phase_one_done && (farkas || iteration == kPhaseOneIteration)) {
      phase_one_done = true;
      // A slow solve whose iterate already meets every constraint (within the LP's threshold)
      // is feasible: the LP, which minimises that violation, cannot call it infeasible.
      if (!iterate_feasible(core) &&
          check_feasibility(core, least_violation_x) == Feasibility::kInfeasible) {
        status = QpStatus::kInfeasible;
        break;
      }
    }

    double alpha = 1.0;
    if (!core.take_step(r, alpha)) {
      status = QpStatus::kNumericalError;
      break;
    }
    short_steps = alpha < 1e-8 ? short_steps + 1 : 0;
    if (short_steps >= 5) {
      status = QpStatus::kNumericalError;
      break;
    }
  }
  if ((status == QpStatus::kMaxIterations || status == QpStatus::kNumericalError) &&
      !phase_one_done) {
    if (check_feasibility(core, least_violation_x) == Feasibility::kInfeasible) {
      status = QpStatus::kInfeasible;
    }
  }

  out.status = status;
  out.iterations = std::min(iteration, params.max_iterations);
  finish_solution(problem, core, least_violation_x, out);
  return out;
}

}  // namespace apfplan
