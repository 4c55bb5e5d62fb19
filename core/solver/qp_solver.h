#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string_view>

#include "core/params/params.h"

namespace apfplan {

/// A convex QP:
///   minimise   1/2 x' P x + q' x
///   subject to A_eq x = b_eq
///              in_lower <= A_in x <= in_upper     (entries may be -inf / +inf)
///              x_lower  <= x     <= x_upper       (entries may be -inf / +inf; equal = fixed)
/// P is symmetric positive semidefinite, stored with both triangles.
struct QpProblem {
  Eigen::SparseMatrix<double> P;
  Eigen::VectorXd q;
  Eigen::SparseMatrix<double> A_eq;
  Eigen::VectorXd b_eq;
  Eigen::SparseMatrix<double> A_in;
  Eigen::VectorXd in_lower, in_upper;
  Eigen::VectorXd x_lower, x_upper;

  Eigen::Index num_variables() const { return q.size(); }
  double objective(const Eigen::VectorXd& x) const { return 0.5 * x.dot(P * x) + q.dot(x); }
};

enum class QpStatus {
  kOptimal,         ///< converged to the tolerance
  kInfeasible,      ///< the constraints admit no point (detected, not looped on)
  kMaxIterations,   ///< iteration cap hit before convergence
  kNumericalError,  ///< factorisation failed or the iterates became non-finite
  kInvalidInput,    ///< sizes inconsistent or non-finite data
  kNotRun,          ///< no solve was attempted (the stage before it gave nothing to solve)
};

std::string_view to_string(QpStatus status);

struct QpSolution {
  QpStatus status = QpStatus::kNumericalError;
  /// Primal solution, meaningful when kOptimal; finite and of the problem's size (empty for
  /// kInvalidInput; for kInfeasible the IPM gives a point of least l1 constraint violation).
  Eigen::VectorXd x;
  Eigen::VectorXd y_eq;    ///< multipliers of A_eq x = b_eq
  Eigen::VectorXd y_in;    ///< multipliers of the A_in rows (positive: upper side active)
  Eigen::VectorXd z_box;   ///< multipliers of the variable bounds (positive: upper active)
  double objective = 0.0;  ///< 1/2 x'Px + q'x at x
  int iterations = 0;
};

/// Optional starting point: the previous cycle's solution of a problem of the same shape.
struct QpWarmStart {
  Eigen::VectorXd x, y_eq, y_in, z_box;
};

/// The QP back end behind one small interface (Apollo keeps its OSQP call behind
/// PiecewiseJerkProblem the same way). An instance may keep state between solves (symbolic
/// factorisations, an IpoptApplication) but is used by one thread at a time.
///
/// solve() checks the problem once for every back end (core/solver/qp_check.h): inconsistent
/// sizes or non-finite data give kInvalidInput and an empty x, a lower bound above its upper
/// one kInfeasible and a zero x; only a problem that passes reaches the back end's
/// solve_checked().
class QpSolver {
 public:
  virtual ~QpSolver() = default;
  QpSolution solve(const QpProblem& problem, const QpWarmStart* warm_start);
  virtual std::string_view name() const = 0;

 protected:
  /// Called by solve() before the check, so that a back end can reset per-solve diagnostics
  /// also for a problem the check rejects.
  virtual void begin_solve() {}

 private:
  virtual QpSolution solve_checked(const QpProblem& problem, const QpWarmStart* warm_start) = 0;
};

/// kIpm: IpmQpSolver (core/solver/ipm_qp_solver.h), the fast default; kIpopt: IpoptQpSolver
/// (core/solver/ipopt_qp_solver.h), the reference. Both take max_iterations and tolerance.
std::unique_ptr<QpSolver> make_qp_solver(QpBackend backend, const SolverParams& params);

}  // namespace apfplan
