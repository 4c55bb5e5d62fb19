#pragma once

#include <memory>

#include "core/solver/qp_solver.h"

namespace apfplan {

/// The fast default back end: a primal-dual interior-point method (Mehrotra predictor-
/// corrector) for QpProblem.
///
/// Every finite side of a bound or A_in row is a one-sided constraint
/// sigma_k (g_k(x) - beta_k) = s_k >= 0 with dual z_k >= 0 (sigma = +1 for a lower, -1 for an
/// upper side). Rows and variables whose lower and upper bounds coincide become equality rows;
/// rows with both sides infinite are dropped. Eliminating s and z leaves, with D = z / s summed
/// per row, the quasi-definite KKT system
///   [ P + D_b + delta I   C'                  E'       ] [dx]
///   [ C                   -D_c^-1 - delta I   0        ] [u ]  = rhs,
///   [ E                   0                   -delta I ] [dy]
/// E = [A_eq; fixed rows], C the inequality rows of A_in (kept in the system: eliminating an
/// active row, whose z/s grows without bound, into the primal block cancels catastrophically),
/// D_b on the diagonal of the bounded variables. SparseLdlt factorises it in an approximate-
/// minimum-degree order (banded fill for the piecewise-jerk problems) with dynamic pivot
/// regularisation; iterative refinement against the unregularised matrix runs when the
/// regularisation could matter, to per-block targets (an inexact Newton step: each residual it
/// corrects must shrink a thousandfold, down to a tenth of the tolerance). Variables fixed by
/// equal bounds or by a singleton row of A_eq (the start state) are substituted out first;
/// their multipliers come from the original stationarity rows. The ordering, the
/// elimination tree, the pattern of L and all workspace are computed once per sparsity pattern
/// (including which bounds are finite or fixed) and reused across iterations and solves, for
/// the last four patterns met (a planner's problems alternate between a few); the iteration
/// loop allocates nothing (the feasibility check below aside).
///
/// Termination, like Ipopt's optimality test: primal residuals <= tol (1 + |data|), dual
/// residual <= tol (1 + max(|Px|, |q|)) (scaled up once the mean multiplier exceeds 100), and
/// every s_k z_k <= tol. Only then kOptimal, so an infeasible problem is never kOptimal.
///
/// Infeasibility: crossed bounds are rejected up front; when the iterates look infeasible (a
/// Farkas-type test on the growing dual iterates), after kPhaseOneIteration iterations, or at
/// the iteration cap, an elastic LP (solved by this same method, its pattern cached apart)
/// computes the least l1 constraint violation, and the problem is kInfeasible when that exceeds
/// max(1e-7, 10 tol) times the data scale (confirmed with the LP's small proximal term
/// re-centred at its own answer, so that the term cannot add violation where the feasible
/// points are far from the origin, unless every variable is boxed and the violation exceeds
/// what the term can add within the box); x is then the least-violation point. Non-finite
/// iterates give kNumericalError and a zero x, never NaN.
///
/// Warm start: a QpWarmStart of the right shape supplies the initial x and multipliers; slacks
/// and duals are pushed into the interior. Interior-point methods gain little from a warm point
/// (one or two iterations here); the reuse of the symbolic analysis is where repeated solves
/// save most.
class IpmQpSolver final : public QpSolver {
 public:
  explicit IpmQpSolver(const SolverParams& params);
  ~IpmQpSolver() override;
  IpmQpSolver(const IpmQpSolver&) = delete;
  IpmQpSolver& operator=(const IpmQpSolver&) = delete;

  std::string_view name() const override { return "ipm"; }

  /// Diagnostics of the solver object and of its last solve.
  struct Stats {
    int symbolic_analyses = 0;   ///< orderings + elimination trees computed so far (main problem;
                                 ///< a pattern still kept is not analysed again)
    bool phase_one_ran = false;  ///< last solve ran the elastic feasibility LP
    int phase_one_solves = 0;    ///< elastic LP solves of the last solve (re-centrings included)
    long factor_nonzeros = 0;    ///< nonzeros of L of the last main KKT factorisation
    int regularized_pivots = 0;  ///< dynamically regularised pivots in the last solve
  };
  Stats stats() const;

 private:
  void begin_solve() override;
  QpSolution solve_checked(const QpProblem& problem, const QpWarmStart* warm_start) override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apfplan
