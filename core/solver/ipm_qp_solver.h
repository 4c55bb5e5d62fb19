#pragma once

#include <memory>

#include "core/solver/qp_solver.h"

namespace apfplan {

/// The fast default back end: a primal-dual interior-point method (Mehrotra predictor-
/// corrector) for QpProblem.
///
/// Every finite side of a bound or A_in row is a one-sided constraint sigma (g(x) - beta) >= 0
/// with slack s > 0 and dual z > 0 (sigma = +1 for a lower, -1 for an upper side). Rows and
/// variables whose lower and upper bounds coincide become equality rows; rows with both sides
/// infinite are dropped. Eliminating s and z leaves the quasi-definite KKT system
///   [ P + G' D G + delta I   E'        ] [dx]   [r_x]
///   [ E                      -delta I  ] [dy] = [r_y],   D = diag(z / s) summed per row,
/// E = [A_eq; fixed rows], G = [inequality rows of A_in; identity rows of bounded variables].
/// It is factorised by SparseLdlt in an approximate-minimum-degree order (for the banded
/// piecewise-jerk problems the fill stays banded) with dynamic pivot regularisation and
/// iterative refinement against the unregularised matrix. The ordering, the elimination tree
/// and all workspace are computed once per sparsity pattern and reused across iterations and
/// across solves while the pattern (including which bounds are finite or fixed) is unchanged;
/// the iteration loop allocates nothing.
///
/// Infeasibility: crossed bounds are rejected up front; when the iterates look infeasible
/// (a Farkas-type test on the growing dual iterates) or after kPhaseOneIteration iterations or
/// at the iteration cap, the minimal l1 constraint violation is computed by an elastic LP
/// (solved by this same method, whose pattern is cached separately); the problem is reported
/// kInfeasible only when that violation exceeds the feasibility tolerance, and kOptimal only
/// when primal and dual residuals and the complementarity gap are below the tolerance, so an
/// infeasible problem is never kOptimal. Non-finite iterates give kNumericalError, never NaN.
///
/// Warm start: a QpWarmStart of the right shape supplies the initial x and multipliers; the
/// slacks and duals are pushed into the interior (interior-point methods gain little from a
/// warm point; the reuse of the symbolic analysis is where repeated solves save).
class IpmQpSolver final : public QpSolver {
 public:
  explicit IpmQpSolver(const SolverParams& params);
  ~IpmQpSolver() override;
  IpmQpSolver(const IpmQpSolver&) = delete;
  IpmQpSolver& operator=(const IpmQpSolver&) = delete;

  QpSolution solve(const QpProblem& problem, const QpWarmStart* warm_start) override;
  std::string_view name() const override { return "ipm"; }

  /// Diagnostics of the solver object and of its last solve.
  struct Stats {
    int symbolic_analyses = 0;      ///< orderings + elimination trees computed so far (main problem)
    bool phase_one_ran = false;     ///< last solve ran the elastic feasibility LP
    long factor_nonzeros = 0;       ///< nonzeros of L of the last main KKT factorisation
    int regularized_pivots = 0;     ///< dynamically regularised pivots in the last solve
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apfplan
