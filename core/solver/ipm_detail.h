#pragma once

// Internals of IpmQpSolver (the method is described in ipm_qp_solver.h), shared by its sources:
//   ipm_standard_form.cc  presolve and the standard form, its products, the way back
//   ipm_kkt.cc            KKT pattern, ordering, assembly, factorisation and refined solves
//   ipm_phase_one.cc      the elastic LP that decides infeasibility
//   ipm_iteration.cc      the Mehrotra predictor-corrector iteration
//   ipm_qp_solver.cc      the public class
// Not part of the API: nothing outside these files includes it.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "core/solver/ipm_qp_solver.h"
#include "core/solver/sparse_ldlt.h"

namespace apfplan::ipm_detail {

using Index = int;

// Inexact Newton: the KKT solve must leave, per block, a residual well below what the step is
// meant to remove (the iterate's dual residual for the x rows, its equality residual for the
// E rows) and below kRefinementRelative of that block's right-hand side, down to the rounding
// floor of the factor; refinement also stops when a step no longer halves the residual.
constexpr double kRefinementContraction = 1e-3;
constexpr double kRefinementRelative = 1e-9;
constexpr double kRefinementFloor = 1e-13;

double inf_norm(const std::vector<double>& v);

enum BoundCode : int { kNone = 0, kLower = 1, kUpper = 2, kBoth = 3, kFixed = 4 };

int bound_code(double lower, double upper);

// ---- presolve and standard form (ipm_standard_form.cc) ----

// The problem in the form the iteration works on (see ipm_qp_solver.h).
struct StandardForm {
  Index n = 0;
  // P, all entries, column-compressed.
  std::vector<Index> p_ptr, p_idx;
  std::vector<double> p_val, q;
  // Equality rows E (row-compressed): A_eq, then fixed A_in rows, then fixed variables.
  std::vector<Index> e_ptr, e_idx;
  std::vector<double> e_val, e_rhs;
  std::vector<int> e_kind;  // 0: A_eq row, 1: A_in row (fixed by equal bounds)
  std::vector<Index> e_src;
  // Presolve: variables fixed by equal bounds or by a singleton row of A_eq are substituted
  // out; the rest are renumbered 0..n-1.
  Index n_original = 0;
  std::vector<Index> column;        // per original variable: its index, or -1 when fixed
  std::vector<Index> original;      // per variable: its original index
  std::vector<double> fixed_value;  // per original variable (meaningful where column < 0)
  std::vector<Index> fixed_by_row;  // per original variable: the A_eq row fixing it, or -1
  bool presolve_infeasible = false;
  // Inequality rows G: the first mc are A_in rows (row-compressed), then bounded variables.
  std::vector<Index> c_ptr, c_idx, c_src;
  std::vector<double> c_val;
  std::vector<Index> bvar;  // bounded variables (new numbering)
  // One-sided constraints sigma_k (g_{row_k}(x) - beta_k) >= 0.
  std::vector<Index> k_row;
  std::vector<double> k_sigma, k_beta;
  std::vector<int> row_count;    // constraints per G row (1 or 2)
  std::vector<Index> row_first;  // index of the first constraint of each G row

  Index me() const { return static_cast<Index>(e_rhs.size()); }
  Index mc() const { return static_cast<Index>(c_src.size()); }
  Index mg() const { return mc() + static_cast<Index>(bvar.size()); }
  Index mk() const { return static_cast<Index>(k_row.size()); }
};

struct Scratch {  // per-solve buffers of the standard-form build (capacity reused)
  std::vector<Index> ptr, idx;
  std::vector<double> val;
  std::vector<char> flags, singleton;
  std::vector<Index> fill;
};

void build_standard_form(const QpProblem& p, StandardForm& sf, Scratch& rows);

// y = P x
void multiply_p(const StandardForm& sf, const std::vector<double>& x, std::vector<double>& y);
// y = E x
void multiply_e(const StandardForm& sf, const double* x, double* y);
// out += factor E' y
void add_e_transpose(const StandardForm& sf, const std::vector<double>& y, double factor,
                     std::vector<double>& out);
// y = G x
void multiply_g(const StandardForm& sf, const double* x, std::vector<double>& y);
// out += factor G' w
void add_g_transpose(const StandardForm& sf, const std::vector<double>& w, double factor,
                     std::vector<double>& out);

// ---- KKT system (ipm_kkt.cc) ----

// The index arrays of a standard form, all that its KKT structure depends on.
struct Structure {
  Index n = -1;
  std::vector<Index> p_ptr, p_idx, e_ptr, e_idx, c_ptr, c_idx, bvar;
  std::vector<int> row_count;

  bool matches(const StandardForm& sf) const {
    return n == sf.n && p_ptr == sf.p_ptr && p_idx == sf.p_idx && e_ptr == sf.e_ptr &&
           e_idx == sf.e_idx && c_ptr == sf.c_ptr && c_idx == sf.c_idx && bvar == sf.bvar &&
           row_count == sf.row_count;
  }
  void assign(const StandardForm& sf) {
    n = sf.n;
    p_ptr = sf.p_ptr;
    p_idx = sf.p_idx;
    e_ptr = sf.e_ptr;
    e_idx = sf.e_idx;
    c_ptr = sf.c_ptr;
    c_idx = sf.c_idx;
    bvar = sf.bvar;
    row_count = sf.row_count;
  }
};

// The KKT matrix in elimination order: pattern, value slots of every contribution, factor.
// Unknowns (original order): [dx (n) | u (mc), one per inequality row of A_in | dy (me)].
struct Kkt {
  Index dim = 0;
  std::vector<Index> new_of_old;
  std::vector<Index> col_ptr, row_idx;  // upper triangle, permuted, column-compressed
  std::vector<double> base, val, reg;   // reg: the static regularisation per permuted index
  std::vector<double> sign;             // expected pivot sign per permuted index
  std::vector<int> block;               // per permuted index: 0 x, 1 u (A_in rows), 2 y (E rows)
  std::vector<Index> diag_slot;         // per original index
  std::vector<Index> p_slot;            // per P entry (-1: lower triangle, -2: diagonal)
  std::vector<Index> c_slot;            // per entry of the A_in inequality rows
  std::vector<Index> e_slot;            // per E entry
  SparseLdlt ldlt;
};

void build_kkt_structure(const StandardForm& sf, Kkt& kkt);
// The values that do not change during one solve: P, E and the static regularisation.
void fill_kkt_base(const StandardForm& sf, Kkt& kkt);

// ---- iterates (ipm_iteration.cc) ----

// Iterates and workspace, sized once per pattern.
struct Workspace {
  std::vector<double> x, y, s, z, inv_s;
  std::vector<double> dx, dy, ds, dz, ds_aff, dz_aff;
  std::vector<double> g, dg, d_row, h_row, w_row, dw_row;
  std::vector<double> rhs_x;  // the x part of a right-hand side
  std::vector<double> rd, rp, rs, rc, px;
  std::vector<double> rhs, sol, pb, px_perm, pr, pk;

  void resize(const StandardForm& sf, Index dim) {
    const auto n = static_cast<size_t>(sf.n), me = static_cast<size_t>(sf.me());
    const auto mg = static_cast<size_t>(sf.mg()), mk = static_cast<size_t>(sf.mk());
    for (auto* v : {&x, &dx, &rd, &px, &rhs_x}) v->assign(n, 0.0);
    for (auto* v : {&y, &dy, &rp}) v->assign(me, 0.0);
    for (auto* v : {&s, &z, &inv_s, &ds, &dz, &ds_aff, &dz_aff, &rs, &rc}) v->assign(mk, 0.0);
    for (auto* v : {&g, &dg, &d_row, &h_row, &w_row, &dw_row}) v->assign(mg, 0.0);
    for (auto* v : {&rhs, &sol, &pb, &px_perm, &pr, &pk}) v->assign(static_cast<size_t>(dim), 0.0);
  }
};

// One problem structure with its cached analysis and workspace.
struct IpmCore {
  StandardForm sf;
  Scratch scratch;
  Structure structure;  // of the loaded problem's analysis
  Kkt kkt;
  Workspace ws;
  // Analyses of patterns met before, the most recently set aside first: the planner's problems
  // alternate between a few patterns (a bound that turns finite, a stop row that comes and
  // goes), and an analysis is the costliest part of a solve on a new pattern. A pattern found
  // here is swapped in, not analysed again; its result is the same, bit for bit.
  struct Analysis {
    Structure structure;
    Kkt kkt;
    Workspace ws;
  };
  std::vector<Analysis> spare;  // at most kSpareAnalyses
  bool analysed = false;
  int analyses = 0;
  int regularized = 0;
  long factor_nonzeros = 0;
  double q_norm = 0.0, scale_eq = 1.0, scale_in = 1.0;  // constants of the loaded problem
  double tolerance = 1e-8;                              // of the current solve
  double scale_dual = 1.0;                              // of the current iterate
  double dual_residual = 0.0, slack_residual = 0.0, equality_residual = 0.0;  // inf-norms

  // ipm_kkt.cc:
  // Loads the problem, re-running the symbolic analysis only on a new pattern (of the
  // presolved problem: which variables are fixed, which bounds finite, the sparsity).
  void load(const QpProblem& problem);
  // Factorises K with D = diag(d_row) on the G rows: -1/D on the diagonal of the A_in rows
  // (kept in the system: a huge D of an active row eliminated into the primal block would
  // cancel catastrophically), +D on the diagonal of bounded variables.
  bool factorize();
  // ws.sol = K0^{-1} ws.rhs (original order) by the regularised factor plus refinement, to the
  // per-block residual targets `aim` (x, u, y rows) on top of the relative ones.
  void solve_kkt(const std::array<double, 3>& aim);
  // Solves the KKT system for the right-hand side [rhs_x + G_b' h_b; h_c / D_c; rhs_y] and
  // returns dx, dy, and u (the A_in part) in ws.sol.
  void solve_reduced(const double* rhs_x, const double* rhs_y, const std::array<double, 3>& aim);

  // ipm_iteration.cc:
  // Newton direction for the complementarity residual ws.rc (s z - target), given the
  // residuals rd, rp, rs of the current iterate and a factorisation with D = z / s.
  void newton(std::vector<double>& ds, std::vector<double>& dz);

  struct Residuals {
    double primal_eq = 0, primal_in = 0, dual = 0, gap = 0;
    double scale_eq = 1, scale_in = 1, scale_dual = 1, max_complementarity = 0;
    double objective = 0;
    double farkas_gap = 0, farkas_residual = 0, dual_norm = 0;
  };
  Residuals evaluate();
  // One Mehrotra predictor-corrector step from the iterate whose residuals are `r` (just
  // evaluated); false when the factorisation fails. `alpha` is the step length taken.
  bool take_step(const Residuals& r, double& alpha);

  // Initial iterate by least squares (false when its factorisation fails), or from a previous
  // solution.
  bool initialize_cold();
  void initialize_warm(const QpWarmStart& warm);
};

// ---- the way back and phase one ----

// The solution in the problem's own terms (ipm_standard_form.cc).
void write_solution(const QpProblem& problem, const IpmCore& core, const double* x,
                    QpSolution& out);

// The scale of the data the constraint residuals are judged against (ipm_standard_form.cc).
double data_scale(const StandardForm& sf);

// The elastic LP of a standard form and the l1 violation it minimises (ipm_phase_one.cc).
QpProblem elastic_problem(const StandardForm& sf);
double l1_violation(const StandardForm& sf, const double* x, std::vector<double>& g_buffer);

}  // namespace apfplan::ipm_detail

namespace apfplan {

struct IpmQpSolver::Impl {
  SolverParams params;
  ipm_detail::IpmCore main;
  std::unique_ptr<ipm_detail::IpmCore> phase_one;  // elastic LP, created on first use
  bool phase_one_ran = false;
  int phase_one_solves = 0;  // elastic LP solves of the last solve

  enum class Feasibility { kFeasible, kInfeasible, kUnknown };
  // ipm_phase_one.cc
  // The current iterate's l1 violation is within the elastic LP's feasibility threshold: the
  // problem is feasible, and the LP would say so.
  bool iterate_feasible(const ipm_detail::IpmCore& core);
  Feasibility check_feasibility(const ipm_detail::IpmCore& core,
                                Eigen::VectorXd& least_violation_x);

  // ipm_iteration.cc
  QpSolution run(ipm_detail::IpmCore& core, const QpProblem& problem, const QpWarmStart* warm,
                 double tolerance, bool allow_phase_one);
};

}  // namespace apfplan
