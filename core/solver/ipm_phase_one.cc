// The elastic phase one of IpmQpSolver (ipm_qp_solver.h): the LP of least l1 constraint
// violation, solved by the same method, that decides whether a problem is infeasible.

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/solver/ipm_detail.h"

namespace apfplan {
namespace ipm_detail {
namespace {

// Proximal weight on x in the elastic LP: keeps x bounded (the LP's x is otherwise free in
// the directions no constraint sees) and is far below the exact-penalty threshold.
constexpr double kPhaseOneProximal = 1e-8;
// A least l1 violation above this share of the data scale (or 10 tol, if larger) is
// infeasible: an order of magnitude below a violation of 1e-6 of the scale, which must be
// called infeasible, and above what the elastic LP leaves on a feasible problem.
constexpr double kInfeasibleShare = 1e-7;
// The elastic LP only has to tell a violation above the feasibility threshold from zero; a
// tighter tolerance only meets its degeneracy.
constexpr double kPhaseOneTolerance = 1e-7;
// The proximal term pulls x towards its centre and so adds violation wherever the feasible
// points lie far from it (|x| in the thousands against bounds of order ten: the violation
// it adds can exceed the threshold on a problem feasible with a sliver of 1e-6). A verdict
// "infeasible" is therefore confirmed by re-solving with the term centred at the last answer
// (a proximal-point step), until the violation stops halving (then it is the problem's own),
// at most this many times.
constexpr int kPhaseOneRecentring = 12;

// The least l1 violation above which a problem is infeasible (kInfeasibleShare).
double infeasible_threshold(const StandardForm& sf, double tolerance) {
  return std::max(kInfeasibleShare, 10.0 * tolerance) * data_scale(sf);
}

// sum_j max(lo_j^2, hi_j^2) over the variables: a bound on |x|^2 at any feasible point, or
// +inf when a variable lacks a finite lower or upper bound.
double box_radius_squared(const StandardForm& sf) {
  std::vector<double> lo(static_cast<size_t>(sf.n), -HUGE_VAL), hi(static_cast<size_t>(sf.n), HUGE_VAL);
  for (size_t k = 0; k < sf.k_row.size(); ++k) {
    const Index row = sf.k_row[k];
    if (row < sf.mc()) continue;
    const auto j = static_cast<size_t>(sf.bvar[static_cast<size_t>(row - sf.mc())]);
    if (sf.k_sigma[k] > 0.0) {
      lo[j] = std::max(lo[j], sf.k_beta[k]);
    } else {
      hi[j] = std::min(hi[j], sf.k_beta[k]);
    }
  }
  double r2 = 0.0;
  for (size_t j = 0; j < lo.size(); ++j) r2 += std::max(lo[j] * lo[j], hi[j] * hi[j]);
  return r2;
}

}  // namespace

// min sum t + sum (e+ + e-) + proximal ||x||^2 over [x; t; e+; e-] with E x + e+ - e- = b,
// sigma_k (g_k(x) - beta_k) + t_k >= 0 for the constraints of the A_in rows, t, e+, e- >= 0,
// and the variables' own bounds kept as bounds. Those bounds are consistent (QpSolver's
// input check refuses a crossed box), so the LP is feasible, and the original problem is
// feasible exactly when the LP's least violation is 0. Kept hard, the bounds need no elastic
// variable and no row: on a piecewise-jerk problem, whose constraints are mostly bounds, the
// LP's KKT system is then less than half the size.
QpProblem elastic_problem(const StandardForm& sf) {
  const Index n = sf.n, mk = sf.mk(), me = sf.me(), mc = sf.mc();
  // One elastic variable and one LP row per constraint of an A_in row (k_row < mc).
  const auto mt = static_cast<Index>(
      std::count_if(sf.k_row.begin(), sf.k_row.end(), [mc](Index row) { return row < mc; }));
  const Index total = n + mt + 2 * me;
  QpProblem lp;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(n));
  for (Index j = 0; j < n; ++j) t.emplace_back(j, j, kPhaseOneProximal);
  lp.P.resize(total, total);
  lp.P.setFromTriplets(t.begin(), t.end());
  lp.q = Eigen::VectorXd::Ones(total);
  lp.q.head(n).setZero();
  t.clear();
  for (Index e = 0; e < me; ++e) {
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      t.emplace_back(e, sf.e_idx[a], sf.e_val[a]);
    }
    t.emplace_back(e, n + mt + e, 1.0);
    t.emplace_back(e, n + mt + me + e, -1.0);
  }
  lp.A_eq.resize(me, total);
  lp.A_eq.setFromTriplets(t.begin(), t.end());
  lp.b_eq = Eigen::Map<const Eigen::VectorXd>(sf.e_rhs.data(), me);
  t.clear();
  lp.in_lower.resize(mt);
  lp.in_upper = Eigen::VectorXd::Constant(mt, HUGE_VAL);
  lp.x_lower = Eigen::VectorXd::Zero(total);
  lp.x_lower.head(n).setConstant(-HUGE_VAL);
  lp.x_upper = Eigen::VectorXd::Constant(total, HUGE_VAL);
  Index r = 0;  // the LP row (and elastic variable) of the next A_in constraint
  for (Index k = 0; k < mk; ++k) {
    const auto kk = static_cast<size_t>(k);
    const Index row = sf.k_row[kk];
    const double sigma = sf.k_sigma[kk];
    if (row >= mc) {  // a bound of variable j
      const Index j = sf.bvar[static_cast<size_t>(row - mc)];
      if (sigma > 0.0) {
        lp.x_lower[j] = sf.k_beta[kk];
      } else {
        lp.x_upper[j] = sf.k_beta[kk];
      }
      continue;
    }
    for (Index a = sf.c_ptr[row]; a < sf.c_ptr[row + 1]; ++a) {
      t.emplace_back(r, sf.c_idx[a], sigma * sf.c_val[a]);
    }
    t.emplace_back(r, n + r, 1.0);
    lp.in_lower[r] = sigma * sf.k_beta[kk];
    ++r;
  }
  lp.A_in.resize(mt, total);
  lp.A_in.setFromTriplets(t.begin(), t.end());
  return lp;
}

double l1_violation(const StandardForm& sf, const double* x, std::vector<double>& g_buffer) {
  double v = 0.0;
  for (Index e = 0; e < sf.me(); ++e) {
    double sum = -sf.e_rhs[e];
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      sum += sf.e_val[a] * x[sf.e_idx[a]];
    }
    v += std::abs(sum);
  }
  multiply_g(sf, x, g_buffer);
  for (size_t k = 0; k < sf.k_row.size(); ++k) {
    v += std::max(0.0, -sf.k_sigma[k] * (g_buffer[sf.k_row[k]] - sf.k_beta[k]));
  }
  return v;
}

}  // namespace ipm_detail

bool IpmQpSolver::Impl::iterate_feasible(const ipm_detail::IpmCore& core) {
  using namespace ipm_detail;
  std::vector<double> g(static_cast<size_t>(core.sf.mg()));
  return l1_violation(core.sf, core.ws.x.data(), g) <= infeasible_threshold(core.sf, params.tolerance);
}

IpmQpSolver::Impl::Feasibility IpmQpSolver::Impl::check_feasibility(
    const ipm_detail::IpmCore& core, Eigen::VectorXd& least_violation_x) {
  using namespace ipm_detail;
  phase_one_ran = true;
  if (!phase_one) phase_one = std::make_unique<IpmCore>();
  QpProblem lp = elastic_problem(core.sf);
  const double tolerance = std::max(params.tolerance, kPhaseOneTolerance);
  const double threshold = infeasible_threshold(core.sf, params.tolerance);
  const Index n = core.sf.n;
  std::vector<double> g(static_cast<size_t>(core.sf.mg()));
  QpSolution sol = run(*phase_one, lp, nullptr, tolerance, false);
  ++phase_one_solves;
  // No re-centring needed when the violation exceeds what the term can add: on a feasible
  // problem, a feasible x* with |x*|^2 <= R^2 (every variable boxed) has elastic objective
  // (kPhaseOneProximal / 2) |x*|^2, so the optimum's violation is at most that, plus the
  // solver's optimality gap (each of the mk complementarity products within the tolerance,
  // counted tenfold).
  const double certain = threshold + 0.5 * kPhaseOneProximal * box_radius_squared(core.sf) +
                         10.0 * tolerance * static_cast<double>(core.sf.mk());
  double last_violation = HUGE_VAL;
  for (int pass = 0;; ++pass) {
    if (sol.x.size() != lp.num_variables() || !sol.x.allFinite()) return Feasibility::kUnknown;
    least_violation_x = sol.x.head(n);
    const double violation = l1_violation(core.sf, least_violation_x.data(), g);
    if (violation <= threshold) return Feasibility::kFeasible;
    if (sol.status != QpStatus::kOptimal) return Feasibility::kUnknown;
    if (pass == 0 && violation > certain) break;
    if (pass == kPhaseOneRecentring || violation > 0.5 * last_violation) break;
    last_violation = violation;
    // Re-centre the proximal term, (kPhaseOneProximal / 2) |x - c|^2 with c the last x.
    lp.q.head(n) = -kPhaseOneProximal * least_violation_x;
    sol = run(*phase_one, lp, nullptr, tolerance, false);
    ++phase_one_solves;
  }
  // The LP minimises this violation (up to the proximal term, centred at its own answer), so
  // at its optimum it is the least there is.
  return Feasibility::kInfeasible;
}

}  // namespace apfplan
