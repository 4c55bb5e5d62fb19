#include "core/solver/qp_solver.h"

#include <algorithm>
#include <cmath>

#include "core/solver/ipm_qp_solver.h"
#include "core/solver/ipopt_qp_solver.h"
#include "core/solver/qp_check.h"

namespace apfplan {

std::string_view to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kNumericalError:
      return "numerical_error";
    case QpStatus::kInvalidInput:
      return "invalid_input";
    case QpStatus::kNotRun:
      return "not_run";
  }
  return "unknown";
}

QpSolution QpSolver::solve(const QpProblem& problem, const QpWarmStart* warm_start) {
  begin_solve();
  QpSolution out;
  switch (qp_detail::check_qp_problem(problem)) {
    case qp_detail::QpCheck::kInvalid:
      out.status = QpStatus::kInvalidInput;
      return out;
    case qp_detail::QpCheck::kBoundsContradict:
      out.status = QpStatus::kInfeasible;
      out.x = Eigen::VectorXd::Zero(problem.num_variables());
      return out;
    case qp_detail::QpCheck::kOk:
      break;
  }
  return solve_checked(problem, warm_start);
}

std::unique_ptr<QpSolver> make_qp_solver(QpBackend backend, const SolverParams& params) {
  switch (backend) {
    case QpBackend::kIpopt:
      return std::make_unique<IpoptQpSolver>(params);
    case QpBackend::kIpm:
      break;
  }
  return std::make_unique<IpmQpSolver>(params);
}

namespace qp_detail {
namespace {

bool all_finite(const Eigen::SparseMatrix<double>& m) {
  const double* v = m.valuePtr();
  return std::all_of(v, v + m.nonZeros(), [](double e) { return std::isfinite(e); });
}

}  // namespace

QpCheck check_qp_problem(const QpProblem& p) {
  const Eigen::Index n = p.q.size();
  if (n == 0) return QpCheck::kInvalid;
  if (p.P.rows() != n || p.P.cols() != n || p.x_lower.size() != n || p.x_upper.size() != n) {
    return QpCheck::kInvalid;
  }
  if (p.A_eq.cols() != n || p.A_eq.rows() != p.b_eq.size()) return QpCheck::kInvalid;
  if (p.A_in.cols() != n || p.A_in.rows() != p.in_lower.size() ||
      p.A_in.rows() != p.in_upper.size()) {
    return QpCheck::kInvalid;
  }
  if (!p.q.allFinite() || !p.b_eq.allFinite() || !all_finite(p.P) || !all_finite(p.A_eq) ||
      !all_finite(p.A_in)) {
    return QpCheck::kInvalid;
  }
  if (p.x_lower.hasNaN() || p.x_upper.hasNaN() || p.in_lower.hasNaN() || p.in_upper.hasNaN()) {
    return QpCheck::kInvalid;
  }
  // A lower bound of +inf or an upper bound of -inf admits no point either.
  for (Eigen::Index j = 0; j < n; ++j) {
    if (p.x_lower[j] > p.x_upper[j] || p.x_lower[j] == HUGE_VAL || p.x_upper[j] == -HUGE_VAL) {
      return QpCheck::kBoundsContradict;
    }
  }
  for (Eigen::Index r = 0; r < p.in_lower.size(); ++r) {
    if (p.in_lower[r] > p.in_upper[r] || p.in_lower[r] == HUGE_VAL || p.in_upper[r] == -HUGE_VAL) {
      return QpCheck::kBoundsContradict;
    }
  }
  return QpCheck::kOk;
}

double constraint_violation(const QpProblem& p, const Eigen::VectorXd& x) {
  if (x.size() != p.q.size() || x.hasNaN()) return HUGE_VAL;
  double worst = 0.0;
  if (p.A_eq.rows() > 0) worst = (p.A_eq * x - p.b_eq).lpNorm<Eigen::Infinity>();
  if (p.A_in.rows() > 0) {
    const Eigen::VectorXd g = p.A_in * x;
    worst = std::max(worst, (p.in_lower - g).maxCoeff());
    worst = std::max(worst, (g - p.in_upper).maxCoeff());
  }
  worst = std::max(worst, (p.x_lower - x).maxCoeff());
  worst = std::max(worst, (x - p.x_upper).maxCoeff());
  return worst;
}

}  // namespace qp_detail
}  // namespace apfplan
