// Presolve and standard form of IpmQpSolver (ipm_qp_solver.h): fixed variables substituted
// out, the rows sorted into equalities E and one-sided constraints on G, the products with
// P, E and G, and the way back to the problem's own variables and multipliers.

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/solver/ipm_detail.h"

namespace apfplan::ipm_detail {
namespace {

// Relative agreement demanded of two values that both fix one variable, or of a row left with
// no free variable and its right-hand side.
constexpr double kPresolveTolerance = 1e-9;

bool agree(double a, double b) {
  return std::abs(a - b) <= kPresolveTolerance * (1.0 + std::max(std::abs(a), std::abs(b)));
}

template <class F>
void for_each_entry(const Eigen::SparseMatrix<double>& m, F&& f) {
  for (Eigen::Index c = 0; c < m.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it) {
      f(static_cast<Index>(it.row()), static_cast<Index>(it.col()), it.value());
    }
  }
}

// Row-compressed copy of a column-compressed matrix, into reused vectors.
void to_rows(const Eigen::SparseMatrix<double>& m, std::vector<Index>& ptr, std::vector<Index>& idx,
             std::vector<double>& val, std::vector<Index>& fill) {
  const auto rows = static_cast<size_t>(m.rows());
  ptr.assign(rows + 1, 0);
  for_each_entry(m, [&](Index r, Index, double) { ++ptr[r + 1]; });
  for (size_t r = 0; r < rows; ++r) ptr[r + 1] += ptr[r];
  idx.resize(static_cast<size_t>(ptr[rows]));
  val.resize(static_cast<size_t>(ptr[rows]));
  fill.assign(ptr.begin(), ptr.end() - 1);
  for_each_entry(m, [&](Index r, Index c, double v) {
    const auto at = static_cast<size_t>(fill[r]++);
    idx[at] = c;
    val[at] = v;
  });
}

// Marks in rows.flags the variables fixed by equal bounds or by a singleton row a x_j = b of
// A_eq (the start state of a piecewise-jerk problem), and those rows in rows.singleton; leaves
// A_eq row-compressed in rows.
void fix_variables(const QpProblem& p, StandardForm& sf, Scratch& rows) {
  const auto n0 = static_cast<Index>(p.q.size());
  sf.n_original = n0;
  sf.presolve_infeasible = false;
  sf.fixed_value.assign(static_cast<size_t>(n0), 0.0);
  sf.fixed_by_row.assign(static_cast<size_t>(n0), -1);
  std::vector<char>& fixed = rows.flags;
  fixed.assign(static_cast<size_t>(n0), 0);
  for (Index j = 0; j < n0; ++j) {
    if (bound_code(p.x_lower[j], p.x_upper[j]) == kFixed) {
      fixed[j] = 1;
      sf.fixed_value[j] = p.x_lower[j];
    }
  }
  to_rows(p.A_eq, rows.ptr, rows.idx, rows.val, rows.fill);
  const auto m_eq = static_cast<Index>(p.A_eq.rows());
  std::vector<char>& singleton = rows.singleton;
  singleton.assign(static_cast<size_t>(m_eq), 0);
  for (Index r = 0; r < m_eq; ++r) {
    if (rows.ptr[r + 1] - rows.ptr[r] != 1 || rows.val[rows.ptr[r]] == 0.0)
      continue;  // a stored zero stays an ordinary row
    singleton[r] = 1;
    const Index j = rows.idx[rows.ptr[r]];
    const double value = p.b_eq[r] / rows.val[rows.ptr[r]];
    if (fixed[j]) {
      if (!agree(value, sf.fixed_value[j])) sf.presolve_infeasible = true;
      if (sf.fixed_by_row[j] < 0 && bound_code(p.x_lower[j], p.x_upper[j]) != kFixed) {
        sf.fixed_by_row[j] = r;
      }
      continue;
    }
    const double slack = kPresolveTolerance * (1.0 + std::abs(value));
    if (value < p.x_lower[j] - slack || value > p.x_upper[j] + slack) sf.presolve_infeasible = true;
    fixed[j] = 1;
    sf.fixed_value[j] = value;
    sf.fixed_by_row[j] = r;
  }
}

// The free variables renumbered 0..n-1.
void number_free_variables(const std::vector<char>& fixed, StandardForm& sf) {
  const Index n0 = sf.n_original;
  sf.column.assign(static_cast<size_t>(n0), -1);
  sf.original.clear();
  for (Index j = 0; j < n0; ++j) {
    if (fixed[j]) continue;
    sf.column[j] = static_cast<Index>(sf.original.size());
    sf.original.push_back(j);
  }
  sf.n = static_cast<Index>(sf.original.size());
}

// P on the free variables; its coupling to the fixed ones moves into q.
void restrict_objective(const QpProblem& p, StandardForm& sf) {
  sf.q.assign(static_cast<size_t>(sf.n), 0.0);
  for (Index c = 0; c < sf.n; ++c) sf.q[c] = p.q[sf.original[c]];
  sf.p_ptr.assign(static_cast<size_t>(sf.n) + 1, 0);
  sf.p_idx.clear();
  sf.p_val.clear();
  for (Eigen::Index c0 = 0; c0 < p.P.outerSize(); ++c0) {
    const Index c = sf.column[c0];
    for (Eigen::SparseMatrix<double>::InnerIterator it(p.P, c0); it; ++it) {
      const Index r = sf.column[it.row()];
      if (r < 0) continue;
      if (c < 0) {
        sf.q[r] += it.value() * sf.fixed_value[c0];
      } else {
        sf.p_idx.push_back(r);
        sf.p_val.push_back(it.value());
      }
    }
    if (c >= 0) sf.p_ptr[c + 1] = static_cast<Index>(sf.p_idx.size());
  }
}

// Row r of m over the free variables, appended to idx/val; the fixed ones go into `shift`.
// False for a row with no free variable.
bool free_part(const StandardForm& sf, const Scratch& m, Index r, std::vector<Index>& idx,
               std::vector<double>& val, double& shift) {
  shift = 0.0;
  bool any = false;
  for (Index a = m.ptr[r]; a < m.ptr[r + 1]; ++a) {
    const Index c = sf.column[m.idx[a]];
    if (c < 0) {
      shift += m.val[a] * sf.fixed_value[m.idx[a]];
    } else {
      idx.push_back(c);
      val.push_back(m.val[a]);
      any = true;
    }
  }
  return any;
}

// The rows of E and G of the last problem dropped (their capacity kept).
void clear_rows(StandardForm& sf) {
  sf.e_ptr.assign(1, 0);
  sf.c_ptr.assign(1, 0);
  for (auto* v : {&sf.e_idx, &sf.e_kind, &sf.e_src, &sf.c_idx, &sf.c_src, &sf.bvar, &sf.k_row,
                  &sf.row_count, &sf.row_first}) {
    v->clear();
  }
  for (auto* v : {&sf.e_val, &sf.e_rhs, &sf.c_val, &sf.k_sigma, &sf.k_beta}) v->clear();
}

// Row r of `rows` = rhs as a row of E (kind 0: of A_eq, 1: of A_in), or, when no free variable
// is left in it, only checked against rhs.
void add_e_row(StandardForm& sf, const Scratch& rows, Index r, double rhs, int kind) {
  double shift = 0.0;
  if (!free_part(sf, rows, r, sf.e_idx, sf.e_val, shift)) {
    if (!agree(shift, rhs)) sf.presolve_infeasible = true;
    return;
  }
  sf.e_ptr.push_back(static_cast<Index>(sf.e_idx.size()));
  sf.e_rhs.push_back(rhs - shift);
  sf.e_kind.push_back(kind);
  sf.e_src.push_back(r);
}

// The rows of A_eq (row-compressed in `rows`) that fix no variable, as the first rows of E.
void add_equality_rows(const QpProblem& p, const Scratch& rows, StandardForm& sf) {
  for (Index r = 0; r < static_cast<Index>(p.A_eq.rows()); ++r) {
    if (!rows.singleton[r]) add_e_row(sf, rows, r, p.b_eq[r], 0);
  }
}

// The one-sided constraints of G row g_row, its finite sides `code`.
void add_one_sided(StandardForm& sf, Index g_row, int code, double lower, double upper) {
  int count = 0;
  sf.row_first.push_back(static_cast<Index>(sf.k_row.size()));
  if (code & kLower) {
    sf.k_row.push_back(g_row);
    sf.k_sigma.push_back(1.0);
    sf.k_beta.push_back(lower);
    ++count;
  }
  if (code & kUpper) {
    sf.k_row.push_back(g_row);
    sf.k_sigma.push_back(-1.0);
    sf.k_beta.push_back(upper);
    ++count;
  }
  sf.row_count.push_back(count);
}

// The rows of A_in (row-compressed in `rows`): equal sides append a row to E, others become
// the A_in rows of G.
void add_inequality_rows(const QpProblem& p, const Scratch& rows, StandardForm& sf) {
  for (Index r = 0; r < static_cast<Index>(p.A_in.rows()); ++r) {
    const int code = bound_code(p.in_lower[r], p.in_upper[r]);
    if (code == kNone) continue;
    if (code == kFixed) {
      add_e_row(sf, rows, r, p.in_lower[r], 1);
      continue;
    }
    double shift = 0.0;
    if (!free_part(sf, rows, r, sf.c_idx, sf.c_val, shift)) {
      const double slack = kPresolveTolerance * (1.0 + std::abs(shift));
      if (shift < p.in_lower[r] - slack || shift > p.in_upper[r] + slack) {
        sf.presolve_infeasible = true;
      }
      continue;
    }
    sf.c_ptr.push_back(static_cast<Index>(sf.c_idx.size()));
    add_one_sided(sf, sf.mc(), code, p.in_lower[r] - shift, p.in_upper[r] - shift);
    sf.c_src.push_back(r);
  }
}

// The bounds of the free variables, as the last rows of G.
void add_variable_bounds(const QpProblem& p, StandardForm& sf) {
  for (Index c = 0; c < sf.n; ++c) {
    const Index j = sf.original[c];
    const int code = bound_code(p.x_lower[j], p.x_upper[j]);
    if (code == kNone) continue;
    add_one_sided(sf, sf.mc() + static_cast<Index>(sf.bvar.size()), code, p.x_lower[j],
                  p.x_upper[j]);
    sf.bvar.push_back(c);
  }
}

}  // namespace

double inf_norm(const std::vector<double>& v) {
  double m = 0.0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

int bound_code(double lower, double upper) {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  if (has_lower && has_upper && lower == upper) return kFixed;
  return (has_lower ? kLower : 0) | (has_upper ? kUpper : 0);
}

void build_standard_form(const QpProblem& p, StandardForm& sf, Scratch& rows) {
  fix_variables(p, sf, rows);
  number_free_variables(rows.flags, sf);
  restrict_objective(p, sf);
  clear_rows(sf);
  add_equality_rows(p, rows, sf);
  to_rows(p.A_in, rows.ptr, rows.idx, rows.val, rows.fill);
  add_inequality_rows(p, rows, sf);
  add_variable_bounds(p, sf);
}

void multiply_p(const StandardForm& sf, const std::vector<double>& x, std::vector<double>& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (Index c = 0; c < sf.n; ++c) {
    const double xc = x[c];
    for (Index a = sf.p_ptr[c]; a < sf.p_ptr[c + 1]; ++a) {
      y[sf.p_idx[a]] += sf.p_val[a] * xc;
    }
  }
}

void multiply_e(const StandardForm& sf, const double* x, double* y) {
  for (Index e = 0; e < sf.me(); ++e) {
    double sum = 0.0;
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      sum += sf.e_val[a] * x[sf.e_idx[a]];
    }
    y[e] = sum;
  }
}

void add_e_transpose(const StandardForm& sf, const std::vector<double>& y, double factor,
                     std::vector<double>& out) {
  for (Index e = 0; e < sf.me(); ++e) {
    const double ye = factor * y[e];
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      out[sf.e_idx[a]] += sf.e_val[a] * ye;
    }
  }
}

void multiply_g(const StandardForm& sf, const double* x, std::vector<double>& y) {
  const Index mc = sf.mc();
  for (Index r = 0; r < mc; ++r) {
    double sum = 0.0;
    for (Index a = sf.c_ptr[r]; a < sf.c_ptr[r + 1]; ++a) {
      sum += sf.c_val[a] * x[sf.c_idx[a]];
    }
    y[r] = sum;
  }
  for (size_t t = 0; t < sf.bvar.size(); ++t) y[static_cast<size_t>(mc) + t] = x[sf.bvar[t]];
}

void add_g_transpose(const StandardForm& sf, const std::vector<double>& w, double factor,
                     std::vector<double>& out) {
  const Index mc = sf.mc();
  for (Index r = 0; r < mc; ++r) {
    const double wr = factor * w[r];
    for (Index a = sf.c_ptr[r]; a < sf.c_ptr[r + 1]; ++a) {
      out[sf.c_idx[a]] += sf.c_val[a] * wr;
    }
  }
  for (size_t t = 0; t < sf.bvar.size(); ++t) {
    out[sf.bvar[t]] += factor * w[static_cast<size_t>(mc) + t];
  }
}

double data_scale(const StandardForm& sf) {
  return 1.0 + std::max(inf_norm(sf.e_rhs), inf_norm(sf.k_beta));
}

// Fixed variables put back, multipliers mapped (stationarity P x + q + A_eq'y_eq + A_in'y_in +
// z_box = 0 against ours, P x + q + E'y - G'w with w_r = sum sigma_k z_k), and those of the
// presolved variables and singleton rows recovered from the stationarity rows of the original
// problem.
void write_solution(const QpProblem& problem, const IpmCore& core, const double* x,
                    QpSolution& out) {
  const StandardForm& sf = core.sf;
  const Workspace& w = core.ws;
  const Eigen::Index n = problem.num_variables();
  out.x.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    out.x[j] = sf.column[j] < 0 ? sf.fixed_value[j] : x[sf.column[j]];
  }
  out.y_eq = Eigen::VectorXd::Zero(problem.A_eq.rows());
  out.y_in = Eigen::VectorXd::Zero(problem.A_in.rows());
  out.z_box = Eigen::VectorXd::Zero(n);
  for (Index e = 0; e < sf.me(); ++e) {
    (sf.e_kind[e] == 0 ? out.y_eq : out.y_in)[sf.e_src[e]] = w.y[e];
  }
  std::vector<double> w_row(static_cast<size_t>(sf.mg()), 0.0);
  for (size_t k = 0; k < w.s.size(); ++k) w_row[sf.k_row[k]] += sf.k_sigma[k] * w.z[k];
  for (Index r = 0; r < sf.mc(); ++r) out.y_in[sf.c_src[r]] = -w_row[r];
  for (size_t t = 0; t < sf.bvar.size(); ++t) {
    out.z_box[sf.original[sf.bvar[t]]] = -w_row[static_cast<size_t>(sf.mc()) + t];
  }
  if (sf.n == n) return;
  const Eigen::VectorXd residual = problem.P * out.x + problem.q +
                                   problem.A_eq.transpose() * out.y_eq +
                                   problem.A_in.transpose() * out.y_in + out.z_box;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (sf.column[j] >= 0) continue;
    const Index row = sf.fixed_by_row[j];
    if (row >= 0) {
      out.y_eq[row] -= residual[j] / problem.A_eq.coeff(row, j);
    } else {
      out.z_box[j] -= residual[j];
    }
  }
}

}  // namespace apfplan::ipm_detail
