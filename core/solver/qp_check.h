#pragma once

// Input checks of the QP back ends: QpSolver::solve runs check_qp_problem once for all of
// them, so that they report the same status for the same malformed or trivially infeasible
// problem.

#include "core/solver/qp_solver.h"

namespace apfplan::qp_detail {

enum class QpCheck {
  kOk,
  kInvalid,           ///< sizes inconsistent, NaN anywhere, a non-finite P/q/A/b entry
  kBoundsContradict,  ///< some lower bound exceeds its upper bound
};

QpCheck check_qp_problem(const QpProblem& problem);

/// Largest violation of the constraints of `problem` by x (0 when feasible).
double constraint_violation(const QpProblem& problem, const Eigen::VectorXd& x);

}  // namespace apfplan::qp_detail
