#include "core/solver/ipm_qp_solver.h"

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/solver/qp_check.h"
#include "core/solver/sparse_ldlt.h"

namespace apfplan {
namespace {

// Quasi-definite regularisation of the KKT matrix: +delta on the primal, -delta on the dual
// block (Vanderbei 1995: a quasi-definite matrix has an LDL' factorisation for any symmetric
// permutation). Refinement against the unregularised matrix removes its effect; the dual one is
// small because a step's error in the equality rows is about kRegDual |dy|, and multipliers of
// 1e5 occur (a position pinned between stiff jerk terms).
constexpr double kRegPrimal = 1e-9;
constexpr double kRegDual = 1e-11;
constexpr double kPivotFloor = 1e-13;
constexpr double kPivotReplacement = 1e-8;
constexpr int kMaxRefinementSteps = 4;
// Inexact Newton: the KKT solve must leave, per block, a residual well below what the step is
// meant to remove (the iterate's dual residual for the x rows, its equality residual for the
// E rows) and below kRefinementRelative of that block's right-hand side, down to the rounding
// floor of the factor; refinement also stops when a step no longer halves the residual.
constexpr double kRefinementContraction = 1e-3;
constexpr double kRefinementRelative = 1e-9;
constexpr double kRefinementFloor = 1e-13;
// Fraction of the step to the boundary of s, z >= 0 that is taken.
constexpr double kStepFraction = 0.995;
// Not converged after this many iterations: check feasibility with the elastic LP once.
constexpr int kPhaseOneIteration = 30;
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
// |x| beyond this (relative to the data) means the iterates diverge.
constexpr double kDivergence = 1e14;

using Index = int;

double inf_norm(const std::vector<double>& v) {
  double m = 0.0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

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

enum BoundCode : int { kNone = 0, kLower = 1, kUpper = 2, kBoth = 3, kFixed = 4 };

int bound_code(double lower, double upper) {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  if (has_lower && has_upper && lower == upper) return kFixed;
  return (has_lower ? kLower : 0) | (has_upper ? kUpper : 0);
}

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

struct Scratch {  // per-solve buffers of the standard-form build (capacity reused)
  std::vector<Index> ptr, idx;
  std::vector<double> val;
  std::vector<char> flags, singleton;
  std::vector<Index> fill;
};

// Relative agreement demanded of two values that both fix one variable, or of a row left with
// no free variable and its right-hand side.
constexpr double kPresolveTolerance = 1e-9;

bool agree(double a, double b) {
  return std::abs(a - b) <= kPresolveTolerance * (1.0 + std::max(std::abs(a), std::abs(b)));
}

void build_standard_form(const QpProblem& p, StandardForm& sf, Scratch& rows) {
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
  // Singleton rows a x_j = b of A_eq (the start state of a piecewise-jerk problem) fix x_j.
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
  sf.column.assign(static_cast<size_t>(n0), -1);
  sf.original.clear();
  for (Index j = 0; j < n0; ++j) {
    if (fixed[j]) continue;
    sf.column[j] = static_cast<Index>(sf.original.size());
    sf.original.push_back(j);
  }
  sf.n = static_cast<Index>(sf.original.size());

  // P on the free variables; its coupling to the fixed ones moves into q.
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

  // Row r of m over the free variables, appended to idx/val; the fixed ones go into `shift`.
  // False for a row with no free variable.
  const auto free_part = [&sf](const Scratch& m, Index r, std::vector<Index>& idx,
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
  };

  sf.e_ptr.assign(1, 0);
  sf.e_idx.clear();
  sf.e_val.clear();
  sf.e_rhs.clear();
  sf.e_kind.clear();
  sf.e_src.clear();
  for (Index r = 0; r < m_eq; ++r) {
    if (singleton[r]) continue;
    double shift = 0.0;
    if (!free_part(rows, r, sf.e_idx, sf.e_val, shift)) {
      if (!agree(shift, p.b_eq[r])) sf.presolve_infeasible = true;
      continue;
    }
    sf.e_ptr.push_back(static_cast<Index>(sf.e_idx.size()));
    sf.e_rhs.push_back(p.b_eq[r] - shift);
    sf.e_kind.push_back(0);
    sf.e_src.push_back(r);
  }

  to_rows(p.A_in, rows.ptr, rows.idx, rows.val, rows.fill);
  sf.c_ptr.assign(1, 0);
  sf.c_idx.clear();
  sf.c_val.clear();
  sf.c_src.clear();
  sf.bvar.clear();
  sf.k_row.clear();
  sf.k_sigma.clear();
  sf.k_beta.clear();
  sf.row_count.clear();
  sf.row_first.clear();
  const auto add_constraints = [&sf](Index g_row, int code, double lower, double upper) {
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
  };
  for (Index r = 0; r < static_cast<Index>(p.A_in.rows()); ++r) {
    const int code = bound_code(p.in_lower[r], p.in_upper[r]);
    if (code == kNone) continue;
    double shift = 0.0;
    if (code == kFixed) {
      if (!free_part(rows, r, sf.e_idx, sf.e_val, shift)) {
        if (!agree(shift, p.in_lower[r])) sf.presolve_infeasible = true;
        continue;
      }
      sf.e_ptr.push_back(static_cast<Index>(sf.e_idx.size()));
      sf.e_rhs.push_back(p.in_lower[r] - shift);
      sf.e_kind.push_back(1);
      sf.e_src.push_back(r);
      continue;
    }
    if (!free_part(rows, r, sf.c_idx, sf.c_val, shift)) {
      const double slack = kPresolveTolerance * (1.0 + std::abs(shift));
      if (shift < p.in_lower[r] - slack || shift > p.in_upper[r] + slack) {
        sf.presolve_infeasible = true;
      }
      continue;
    }
    sf.c_ptr.push_back(static_cast<Index>(sf.c_idx.size()));
    add_constraints(sf.mc(), code, p.in_lower[r] - shift, p.in_upper[r] - shift);
    sf.c_src.push_back(r);
  }
  for (Index c = 0; c < sf.n; ++c) {
    const Index j = sf.original[c];
    const int code = bound_code(p.x_lower[j], p.x_upper[j]);
    if (code == kNone) continue;
    add_constraints(sf.mc() + static_cast<Index>(sf.bvar.size()), code, p.x_lower[j], p.x_upper[j]);
    sf.bvar.push_back(c);
  }
}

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

void build_kkt_structure(const StandardForm& sf, Kkt& kkt) {
  const Index n = sf.n, mc = sf.mc(), me = sf.me();
  kkt.dim = n + mc + me;
  // Contributions as (row, col) in original numbering, upper triangle.
  struct Entry {
    Index row, col;
  };
  std::vector<Entry> entries;
  entries.reserve(static_cast<size_t>(kkt.dim) + sf.p_idx.size() + sf.e_idx.size() +
                  sf.c_idx.size());
  for (Index i = 0; i < kkt.dim; ++i) entries.push_back({i, i});
  kkt.p_slot.assign(sf.p_idx.size(), -1);
  for (Index c = 0; c < n; ++c) {
    for (Index a = sf.p_ptr[c]; a < sf.p_ptr[c + 1]; ++a) {
      const Index r = sf.p_idx[a];
      if (r < c) entries.push_back({r, c});
      if (r == c) kkt.p_slot[a] = -2;
    }
  }
  for (Index r = 0; r < mc; ++r) {
    for (Index a = sf.c_ptr[r]; a < sf.c_ptr[r + 1]; ++a) {
      entries.push_back({sf.c_idx[a], n + r});
    }
  }
  for (Index e = 0; e < me; ++e) {
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      entries.push_back({sf.e_idx[a], n + mc + e});
    }
  }
  // Fill-reducing order (approximate minimum degree) of the symmetric pattern.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(2 * entries.size());
  for (const Entry& en : entries) {
    triplets.emplace_back(en.row, en.col, 1.0);
    if (en.row != en.col) triplets.emplace_back(en.col, en.row, 1.0);
  }
  Eigen::SparseMatrix<double> pattern(kkt.dim, kkt.dim);
  pattern.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
  Eigen::AMDOrdering<int>()(pattern, order);  // order.indices()[new] = old
  kkt.new_of_old.assign(static_cast<size_t>(kkt.dim), 0);
  for (Index k = 0; k < kkt.dim; ++k) kkt.new_of_old[static_cast<size_t>(order.indices()[k])] = k;

  // Permuted upper triangle; every contribution mapped to its slot.
  const auto dim = static_cast<size_t>(kkt.dim);
  struct Keyed {
    Index col, row, entry;
  };
  std::vector<Keyed> keyed(entries.size());
  for (size_t t = 0; t < entries.size(); ++t) {
    const Index a = kkt.new_of_old[entries[t].row];
    const Index b = kkt.new_of_old[entries[t].col];
    keyed[t] = {std::max(a, b), std::min(a, b), static_cast<Index>(t)};
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& x, const Keyed& y) {
    return x.col != y.col ? x.col < y.col : x.row < y.row;
  });
  std::vector<Index> slot_of_entry(entries.size());
  kkt.col_ptr.assign(dim + 1, 0);
  kkt.row_idx.clear();
  for (size_t t = 0; t < keyed.size(); ++t) {
    if (t == 0 || keyed[t].col != keyed[t - 1].col || keyed[t].row != keyed[t - 1].row) {
      kkt.row_idx.push_back(keyed[t].row);
      ++kkt.col_ptr[keyed[t].col + 1];
    }
    slot_of_entry[keyed[t].entry] = static_cast<Index>(kkt.row_idx.size()) - 1;
  }
  for (size_t k = 0; k < dim; ++k) kkt.col_ptr[k + 1] += kkt.col_ptr[k];

  size_t t = 0;
  kkt.diag_slot.resize(dim);
  for (size_t i = 0; i < dim; ++i) kkt.diag_slot[i] = slot_of_entry[t++];
  for (size_t a = 0; a < kkt.p_slot.size(); ++a) {
    const Index c = static_cast<Index>(
        std::upper_bound(sf.p_ptr.begin(), sf.p_ptr.end(), static_cast<Index>(a)) -
        sf.p_ptr.begin() - 1);
    if (sf.p_idx[a] < c) kkt.p_slot[a] = slot_of_entry[t++];
  }
  kkt.c_slot.resize(sf.c_idx.size());
  for (size_t a = 0; a < sf.c_idx.size(); ++a) kkt.c_slot[a] = slot_of_entry[t++];
  kkt.e_slot.resize(sf.e_idx.size());
  for (size_t a = 0; a < sf.e_idx.size(); ++a) kkt.e_slot[a] = slot_of_entry[t++];

  kkt.base.assign(kkt.row_idx.size(), 0.0);
  kkt.val.assign(kkt.row_idx.size(), 0.0);
  kkt.reg.assign(dim, 0.0);
  kkt.sign.assign(dim, 0.0);
  kkt.block.assign(dim, 0);
  for (size_t i = 0; i < dim; ++i) {
    const auto k = static_cast<size_t>(kkt.new_of_old[i]);
    const bool primal = i < static_cast<size_t>(n);
    kkt.reg[k] = primal ? kRegPrimal : -kRegDual;
    kkt.sign[k] = primal ? 1.0 : -1.0;
    kkt.block[k] = primal ? 0 : i < static_cast<size_t>(n + mc) ? 1 : 2;
  }
  kkt.ldlt.analyze(kkt.dim, kkt.col_ptr, kkt.row_idx);
}

// The values that do not change during one solve: P, E and the static regularisation.
void fill_kkt_base(const StandardForm& sf, Kkt& kkt) {
  std::fill(kkt.base.begin(), kkt.base.end(), 0.0);
  for (Index i = 0; i < kkt.dim; ++i) {
    kkt.base[kkt.diag_slot[i]] = kkt.reg[kkt.new_of_old[i]];
  }
  for (Index c = 0; c < sf.n; ++c) {
    for (Index a = sf.p_ptr[c]; a < sf.p_ptr[c + 1]; ++a) {
      const Index slot = kkt.p_slot[a];
      if (slot == -2) {
        kkt.base[kkt.diag_slot[c]] += sf.p_val[a];
      } else if (slot >= 0) {
        kkt.base[slot] += sf.p_val[a];
      }
    }
  }
  for (size_t a = 0; a < sf.c_idx.size(); ++a) {
    kkt.base[kkt.c_slot[a]] += sf.c_val[a];
  }
  for (size_t a = 0; a < sf.e_idx.size(); ++a) {
    kkt.base[kkt.e_slot[a]] += sf.e_val[a];
  }
}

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

// y = P x
void multiply_p(const StandardForm& sf, const std::vector<double>& x, std::vector<double>& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (Index c = 0; c < sf.n; ++c) {
    const double xc = x[c];
    for (Index a = sf.p_ptr[c]; a < sf.p_ptr[c + 1]; ++a) {
      y[sf.p_idx[a]] += sf.p_val[a] * xc;
    }
  }
}

// y = E x
void multiply_e(const StandardForm& sf, const double* x, double* y) {
  for (Index e = 0; e < sf.me(); ++e) {
    double sum = 0.0;
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      sum += sf.e_val[a] * x[sf.e_idx[a]];
    }
    y[e] = sum;
  }
}

// out += factor E' y
void add_e_transpose(const StandardForm& sf, const std::vector<double>& y, double factor,
                     std::vector<double>& out) {
  for (Index e = 0; e < sf.me(); ++e) {
    const double ye = factor * y[e];
    for (Index a = sf.e_ptr[e]; a < sf.e_ptr[e + 1]; ++a) {
      out[sf.e_idx[a]] += sf.e_val[a] * ye;
    }
  }
}

// y = G x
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

// out += factor G' w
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

// y = K0 x for the permuted upper triangle, K0 = K without the static regularisation.
void multiply_kkt(const Kkt& kkt, const std::vector<double>& x, std::vector<double>& y) {
  const auto dim = static_cast<size_t>(kkt.dim);
  for (size_t i = 0; i < dim; ++i) y[i] = -kkt.reg[i] * x[i];
  for (size_t c = 0; c < dim; ++c) {
    const double xc = x[c];
    double yc = 0.0;
    for (Index a = kkt.col_ptr[c]; a < kkt.col_ptr[c + 1]; ++a) {
      const auto r = static_cast<size_t>(kkt.row_idx[a]);
      const double v = kkt.val[a];
      if (r == c) {
        yc += v * xc;
      } else {
        y[r] += v * xc;
        yc += v * x[r];
      }
    }
    y[c] += yc;
  }
}

}  // namespace

// One problem structure with its cached analysis and workspace.
struct IpmCore {
  StandardForm sf;
  Scratch scratch;
  Structure structure;  // of the last analysis
  Kkt kkt;
  Workspace ws;
  bool analysed = false;
  int analyses = 0;
  int regularized = 0;
  long factor_nonzeros = 0;
  double q_norm = 0.0, scale_eq = 1.0, scale_in = 1.0;  // constants of the loaded problem
  double tolerance = 1e-8;                              // of the current solve
  double scale_dual = 1.0;                              // of the current iterate
  double dual_residual = 0.0, slack_residual = 0.0, equality_residual = 0.0;  // inf-norms

  // Loads the problem, re-running the symbolic analysis only on a new pattern (of the
  // presolved problem: which variables are fixed, which bounds finite, the sparsity).
  void load(const QpProblem& problem) {
    build_standard_form(problem, sf, scratch);
    if (sf.n == 0) return;  // everything fixed by the presolve: no system to solve
    if (!analysed || !structure.matches(sf)) {
      structure.assign(sf);
      build_kkt_structure(sf, kkt);
      ws.resize(sf, kkt.dim);
      analysed = true;
      ++analyses;
    }
    fill_kkt_base(sf, kkt);
    factor_nonzeros = kkt.ldlt.nonzeros_l();
    q_norm = inf_norm(sf.q);
    scale_eq = 1.0 + inf_norm(sf.e_rhs);
    scale_in = 1.0 + inf_norm(sf.k_beta);
  }

  // Factorises K with D = diag(d_row) on the G rows: -1/D on the diagonal of the A_in rows
  // (kept in the system: a huge D of an active row eliminated into the primal block would
  // cancel catastrophically), +D on the diagonal of bounded variables.
  bool factorize() {
    Kkt& k = kkt;
    std::copy(k.base.begin(), k.base.end(), k.val.begin());
    const Index n = sf.n, mc = sf.mc();
    for (Index r = 0; r < mc; ++r) {
      k.val[k.diag_slot[n + r]] -= 1.0 / ws.d_row[r];
    }
    for (size_t t = 0; t < sf.bvar.size(); ++t) {
      k.val[static_cast<size_t>(k.diag_slot[sf.bvar[t]])] += ws.d_row[static_cast<size_t>(mc) + t];
    }
    int replaced = 0;
    const bool ok = k.ldlt.factorize(k.col_ptr, k.row_idx, k.val, k.sign, kPivotFloor,
                                     kPivotReplacement, replaced);
    regularized += replaced;
    return ok;
  }

  // ws.sol = K0^{-1} ws.rhs (original order) by the regularised factor plus refinement, to the
  // per-block residual targets `aim` (x, u, y rows) on top of the relative ones.
  void solve_kkt(const std::array<double, 3>& aim) {
    Workspace& w = ws;
    const auto dim = static_cast<size_t>(kkt.dim);
    const Index* const new_of_old = kkt.new_of_old.data();
    // The blocks are contiguous in the original order: [x | u | y].
    const std::array<size_t, 4> edge{0, static_cast<size_t>(sf.n),
                                     static_cast<size_t>(sf.n + sf.mc()), dim};
    const auto block_max = [&edge](const std::vector<double>& v, size_t b) {
      double m = 0.0;
      for (size_t i = edge[b]; i < edge[b + 1]; ++i) m = std::max(m, std::abs(v[i]));
      return m;
    };
    std::array<double, 3> target{};
    for (size_t b = 0; b < 3; ++b) {
      target[b] = kRefinementRelative * block_max(w.rhs, b) + aim[b] + kRefinementFloor;
    }
    for (size_t i = 0; i < dim; ++i) w.px_perm[new_of_old[i]] = w.rhs[i];
    kkt.ldlt.solve(w.px_perm.data());
    for (size_t i = 0; i < dim; ++i) w.sol[i] = w.px_perm[new_of_old[i]];
    // The regularised factor solves K0 + diag(reg) to near machine precision, so the residual
    // against K0 is about reg .* x (reg constant per block): when that is inside the targets,
    // no check is needed.
    const bool refine = kRegPrimal * block_max(w.sol, 0) > target[0] ||
                        kRegDual * block_max(w.sol, 1) > target[1] ||
                        kRegDual * block_max(w.sol, 2) > target[2];
    if (!refine) return;
    for (size_t i = 0; i < dim; ++i) w.pb[new_of_old[i]] = w.rhs[i];
    double last = HUGE_VAL;
    for (int step = 0; step < kMaxRefinementSteps; ++step) {
      multiply_kkt(kkt, w.px_perm, w.pk);
      double excess = 0.0;  // largest residual relative to its block's target
      for (size_t i = 0; i < dim; ++i) {
        w.pr[i] = w.pb[i] - w.pk[i];
        excess = std::max(excess, std::abs(w.pr[i]) / target[static_cast<size_t>(kkt.block[i])]);
      }
      if (!(excess > 1.0) || excess > 0.5 * last) break;
      last = excess;
      kkt.ldlt.solve(w.pr.data());
      for (size_t i = 0; i < dim; ++i) w.px_perm[i] += w.pr[i];
    }
    for (size_t i = 0; i < dim; ++i) w.sol[i] = w.px_perm[new_of_old[i]];
  }

  // Solves the KKT system for the right-hand side [rhs_x + G_b' h_b; h_c / D_c; rhs_y] and
  // returns dx, dy, and u (the A_in part) in ws.sol.
  void solve_reduced(const double* rhs_x, const double* rhs_y, const std::array<double, 3>& aim) {
    Workspace& w = ws;
    const auto n = static_cast<size_t>(sf.n), mc = static_cast<size_t>(sf.mc());
    const auto me = static_cast<size_t>(sf.me());
    for (size_t i = 0; i < n; ++i) w.rhs[i] = rhs_x[i];
    for (size_t t = 0; t < sf.bvar.size(); ++t) {
      w.rhs[sf.bvar[t]] += w.h_row[mc + t];
    }
    for (size_t r = 0; r < mc; ++r) w.rhs[n + r] = w.h_row[r] / w.d_row[r];
    for (size_t e = 0; e < me; ++e) w.rhs[n + mc + e] = rhs_y[e];
    solve_kkt(aim);
    std::copy(w.sol.begin(), w.sol.begin() + static_cast<long>(n), w.dx.begin());
    std::copy(w.sol.begin() + static_cast<long>(n + mc), w.sol.end(), w.dy.begin());
  }

  // Newton direction for the complementarity residual ws.rc (s z - target), given the
  // residuals rd, rp, rs of the current iterate and a factorisation with D = z / s.
  // Per G row r with constraints k: dw_r = sum sigma_k dz_k = h_r - D_r g_r'dx, where
  // h_r = sum sigma_k (-rc_k - z_k rs_k) / s_k; the A_in rows carry u = -dw in the system.
  void newton(std::vector<double>& ds, std::vector<double>& dz) {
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
    solve_reduced(
        w.rhs_x.data(), w.dy.data(),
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

  struct Residuals {
    double primal_eq = 0, primal_in = 0, dual = 0, gap = 0;
    double scale_eq = 1, scale_in = 1, scale_dual = 1, max_complementarity = 0;
    double objective = 0;
    double farkas_gap = 0, farkas_residual = 0, dual_norm = 0;
  };

  Residuals evaluate() {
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
  bool initialize_cold() {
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
  void initialize_warm(const QpWarmStart& warm) {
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
      const double multiplier =
          row < static_cast<size_t>(mc)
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
};

struct IpmQpSolver::Impl {
  SolverParams params;
  IpmCore main;
  std::unique_ptr<IpmCore> phase_one;  // elastic LP, created on first use
  bool phase_one_ran = false;

  enum class Feasibility { kFeasible, kInfeasible, kUnknown };
  Feasibility check_feasibility(const IpmCore& core, Eigen::VectorXd& least_violation_x);

  QpSolution run(IpmCore& core, const QpProblem& problem, const QpWarmStart* warm, double tolerance,
                 bool allow_phase_one);
};

namespace {

bool warm_start_fits(const QpProblem& p, const QpWarmStart* w) {
  const Eigen::Index n = p.num_variables();
  return w != nullptr && w->x.size() == n && w->z_box.size() == n &&
         w->y_eq.size() == p.A_eq.rows() && w->y_in.size() == p.A_in.rows() && w->x.allFinite() &&
         w->z_box.allFinite() && w->y_eq.allFinite() && w->y_in.allFinite();
}

// The elastic LP of a standard form: min sum t + sum (e+ + e-) + proximal ||x||^2 over
// [x; t; e+; e-] with E x + e+ - e- = b, sigma_k (g_k(x) - beta_k) + t_k >= 0, t, e+, e- >= 0.
QpProblem elastic_problem(const StandardForm& sf) {
  const Index n = sf.n, mk = sf.mk(), me = sf.me(), mc = sf.mc();
  const Index total = n + mk + 2 * me;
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
    t.emplace_back(e, n + mk + e, 1.0);
    t.emplace_back(e, n + mk + me + e, -1.0);
  }
  lp.A_eq.resize(me, total);
  lp.A_eq.setFromTriplets(t.begin(), t.end());
  lp.b_eq = Eigen::Map<const Eigen::VectorXd>(sf.e_rhs.data(), me);
  t.clear();
  lp.in_lower.resize(mk);
  lp.in_upper = Eigen::VectorXd::Constant(mk, HUGE_VAL);
  for (Index k = 0; k < mk; ++k) {
    const auto kk = static_cast<size_t>(k);
    const Index row = sf.k_row[kk];
    const double sigma = sf.k_sigma[kk];
    if (row < mc) {
      for (Index a = sf.c_ptr[row]; a < sf.c_ptr[row + 1]; ++a) {
        t.emplace_back(k, sf.c_idx[a], sigma * sf.c_val[a]);
      }
    } else {
      t.emplace_back(k, sf.bvar[row - mc], sigma);
    }
    t.emplace_back(k, n + k, 1.0);
    lp.in_lower[k] = sigma * sf.k_beta[kk];
  }
  lp.A_in.resize(mk, total);
  lp.A_in.setFromTriplets(t.begin(), t.end());
  lp.x_lower = Eigen::VectorXd::Zero(total);
  lp.x_lower.head(n).setConstant(-HUGE_VAL);
  lp.x_upper = Eigen::VectorXd::Constant(total, HUGE_VAL);
  return lp;
}

// l1 violation of the standard-form constraints at x, and the data scale it is judged against.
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

double data_scale(const StandardForm& sf) {
  return 1.0 + std::max(inf_norm(sf.e_rhs), inf_norm(sf.k_beta));
}

// The solution in the problem's own terms: fixed variables put back, multipliers mapped
// (stationarity P x + q + A_eq'y_eq + A_in'y_in + z_box = 0 against ours, P x + q + E'y - G'w
// with w_r = sum sigma_k z_k), and those of the presolved variables and singleton rows
// recovered from the stationarity rows of the original problem.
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

}  // namespace

IpmQpSolver::Impl::Feasibility IpmQpSolver::Impl::check_feasibility(
    const IpmCore& core, Eigen::VectorXd& least_violation_x) {
  phase_one_ran = true;
  if (!phase_one) phase_one = std::make_unique<IpmCore>();
  QpProblem lp = elastic_problem(core.sf);
  const double tolerance = std::max(params.tolerance, kPhaseOneTolerance);
  const double threshold = std::max(kInfeasibleShare, 10.0 * params.tolerance) * data_scale(core.sf);
  const Index n = core.sf.n;
  std::vector<double> g(static_cast<size_t>(core.sf.mg()));
  QpSolution sol = run(*phase_one, lp, nullptr, tolerance, false);
  double last_violation = HUGE_VAL;
  for (int pass = 0;; ++pass) {
    if (sol.x.size() != lp.num_variables() || !sol.x.allFinite()) return Feasibility::kUnknown;
    least_violation_x = sol.x.head(n);
    const double violation = l1_violation(core.sf, least_violation_x.data(), g);
    if (violation <= threshold) return Feasibility::kFeasible;
    if (sol.status != QpStatus::kOptimal) return Feasibility::kUnknown;
    if (pass == kPhaseOneRecentring || violation > 0.5 * last_violation) break;
    last_violation = violation;
    // Re-centre the proximal term, (kPhaseOneProximal / 2) |x - c|^2 with c the last x.
    lp.q.head(n) = -kPhaseOneProximal * least_violation_x;
    sol = run(*phase_one, lp, nullptr, tolerance, false);
  }
  // The LP minimises this violation (up to the proximal term, centred at its own answer), so
  // at its optimum it is the least there is.
  return Feasibility::kInfeasible;
}

QpSolution IpmQpSolver::Impl::run(IpmCore& core, const QpProblem& problem, const QpWarmStart* warm,
                                  double tolerance, bool allow_phase_one) {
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
  const double tol = tolerance;
  const bool has_constraints = sf.mk() > 0;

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
    if (!std::isfinite(r.dual) || !std::isfinite(r.primal_eq) || !std::isfinite(r.primal_in) ||
        !std::isfinite(r.gap) || inf_norm(w.x) > x_limit) {
      status = QpStatus::kNumericalError;
      break;
    }
    if (r.primal_eq <= tol * r.scale_eq && r.primal_in <= tol * r.scale_in &&
        r.dual <= tol * r.scale_dual && r.max_complementarity <= tol) {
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
      if (check_feasibility(core, least_violation_x) == Feasibility::kInfeasible) {
        status = QpStatus::kInfeasible;
        break;
      }
    }

    for (size_t r_i = 0; r_i < w.d_row.size(); ++r_i) w.d_row[r_i] = 0.0;
    for (size_t k = 0; k < w.s.size(); ++k) {
      w.inv_s[k] = 1.0 / w.s[k];
      w.d_row[sf.k_row[k]] += w.z[k] * w.inv_s[k];
    }
    if (!core.factorize()) {
        status = QpStatus::kNumericalError;
      break;
    }
    // Predictor (affine scaling) direction.
    const double mu = has_constraints ? r.gap / static_cast<double>(sf.mk()) : 0.0;
    for (size_t k = 0; k < w.s.size(); ++k) w.rc[k] = w.s[k] * w.z[k];
    core.newton(w.ds_aff, w.dz_aff);
    double alpha = 1.0;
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
      core.newton(w.ds, w.dz);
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
  write_solution(problem, core,
                 status == QpStatus::kInfeasible && least_violation_x.size() == sf.n
                     ? least_violation_x.data()  // the point of least l1 violation
                     : w.x.data(),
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
  return out;
}

IpmQpSolver::IpmQpSolver(const SolverParams& params) : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
}

IpmQpSolver::~IpmQpSolver() = default;

QpSolution IpmQpSolver::solve(const QpProblem& problem, const QpWarmStart* warm_start) {
  QpSolution out;
  impl_->phase_one_ran = false;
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
  return impl_->run(impl_->main, problem, warm_start, impl_->params.tolerance, true);
}

IpmQpSolver::Stats IpmQpSolver::stats() const {
  Stats s;
  s.symbolic_analyses = impl_->main.analyses;
  s.phase_one_ran = impl_->phase_one_ran;
  s.factor_nonzeros = impl_->main.factor_nonzeros;
  s.regularized_pivots = impl_->main.regularized;
  return s;
}

}  // namespace apfplan
