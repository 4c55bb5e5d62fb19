#pragma once

#include <memory>

#include "core/solver/qp_solver.h"

namespace apfplan {

/// The reference back end: the QP handed to Ipopt 3.11 as an NLP with an exact, constant
/// Hessian (the lower triangle of P), constant Jacobian [A_eq; A_in], MUMPS as linear solver.
/// Slow (tens of ms at the planner's sizes) but independent of IpmQpSolver, so the two
/// cross-check each other. Solves of all instances are serialised by one process-wide mutex
/// (see ipopt_qp_solver.cc: MUMPS is not thread-safe).
class IpoptQpSolver final : public QpSolver {
 public:
  explicit IpoptQpSolver(const SolverParams& params);
  ~IpoptQpSolver() override;
  IpoptQpSolver(const IpoptQpSolver&) = delete;
  IpoptQpSolver& operator=(const IpoptQpSolver&) = delete;

  std::string_view name() const override { return "ipopt"; }

 private:
  QpSolution solve_checked(const QpProblem& problem, const QpWarmStart* warm_start) override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace apfplan
