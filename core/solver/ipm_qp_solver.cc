#include "core/solver/ipm_qp_solver.h"

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>
#ifdef APFPLAN_IPM_TRACE
#include <cstdio>
#endif

#include "core/solver/qp_check.h"
#include "core/solver/sparse_ldlt.h"

namespace apfplan {
namespace {

// Quasi-definite regularisation of the KKT matrix: +delta on the primal, -delta on the dual
// block (Vanderbei 1995: a quasi-definite matrix has an LDL' factorisation for any symmetric
// permutation). Iterative refinement against the unregularised matrix removes its effect.
constexpr double kRegPrimal = 1e-9;
constexpr double kRegDual = 1e-9;
constexpr double kPivotFloor = 1e-13;
constexpr double kPivotReplacement = 1e-8;
constexpr int kMaxRefinementSteps = 4;
// Refinement stops at a residual of kRefinementRelative |rhs| + kRefinementFloor (the factor's
// rounding floor is near 1e-13) or when a step no longer halves the residual.
constexpr double kRefinementRelative = 1e-7;
constexpr double kRefinementFloor = 1e-13;
// Fraction of the step to the boundary of s, z >= 0 that is taken.
constexpr double kStepFraction = 0.995;
// Not converged after this many iterations: check feasibility with the elastic LP once.
constexpr int kPhaseOneIteration = 30;
// Proximal weight on x in the elastic LP: keeps x bounded (the LP's x is otherwise free in
// the directions no constraint sees) and is far below the exact-penalty threshold.
constexpr double kPhaseOneProximal = 1e-8;
// The elastic LP only has to tell a violation above the feasibility threshold (>= 1e-6 of
// the data scale) from zero; a tighter tolerance only meets its degeneracy.
constexpr double kPhaseOneTolerance = 1e-7;
// |x| beyond this (relative to the data) means the iterates diverge.
constexpr double kDivergence = 1e14;

using Index = int;

double inf_norm(const std::vector<double>& v) {
  double m = 0.0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// Longest step alpha in (0, 1] with v + alpha dv >= 0.
double max_step(const std::vector<double>& v, const std::vector<double>& dv) {
  double alpha = 1.0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (dv[i] < 0.0) alpha = std::min(alpha, -v[i] / dv[i]);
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
  std::vector<int> e_kind;  // 0: A_eq row, 1: A_in row, 2: variable
  std::vector<Index> e_src;
  // Inequality rows G: the first mc are A_in rows (row-compressed), then bounded variables.
  std::vector<Index> c_ptr, c_idx, c_src;
  std::vector<double> c_val;
  std::vector<Index> bvar;
  // One-sided constraints sigma_k (g_{row_k}(x) - beta_k) >= 0.
  std::vector<Index> k_row;
  std::vector<double> k_sigma, k_beta;
  std::vector<int> row_count;   // constraints per G row (1 or 2)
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

void append_pattern(const Eigen::SparseMatrix<double>& m, std::vector<int>& sig) {
  sig.push_back(static_cast<int>(m.rows()));
  sig.push_back(static_cast<int>(m.cols()));
  for (Eigen::Index c = 0; c < m.outerSize(); ++c) {
    sig.push_back(-1);  // column separator
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it) {
      sig.push_back(static_cast<int>(it.row()));
    }
  }
}

// Row-compressed copy of a column-compressed matrix, into reused vectors.
void to_rows(const Eigen::SparseMatrix<double>& m, std::vector<Index>& ptr,
             std::vector<Index>& idx, std::vector<double>& val) {
  const auto rows = static_cast<size_t>(m.rows());
  ptr.assign(rows + 1, 0);
  for_each_entry(m, [&](Index r, Index, double) { ++ptr[static_cast<size_t>(r) + 1]; });
  for (size_t r = 0; r < rows; ++r) ptr[r + 1] += ptr[r];
  idx.resize(static_cast<size_t>(ptr[rows]));
  val.resize(static_cast<size_t>(ptr[rows]));
  std::vector<Index> fill(ptr.begin(), ptr.end() - 1);
  for_each_entry(m, [&](Index r, Index c, double v) {
    const auto at = static_cast<size_t>(fill[static_cast<size_t>(r)]++);
    idx[at] = c;
    val[at] = v;
  });
}

// Signature of everything the symbolic analysis depends on.
void pattern_signature(const QpProblem& p, std::vector<int>& sig) {
  sig.clear();
  append_pattern(p.P, sig);
  append_pattern(p.A_eq, sig);
  append_pattern(p.A_in, sig);
  for (Eigen::Index j = 0; j < p.x_lower.size(); ++j) {
    sig.push_back(bound_code(p.x_lower[j], p.x_upper[j]));
  }
  for (Eigen::Index r = 0; r < p.in_lower.size(); ++r) {
    sig.push_back(bound_code(p.in_lower[r], p.in_upper[r]));
  }
}

struct Scratch {  // per-solve buffers of the standard-form build (capacity reused)
  std::vector<Index> ptr, idx;
  std::vector<double> val;
};

void build_standard_form(const QpProblem& p, StandardForm& sf, Scratch& in_rows) {
  sf.n = static_cast<Index>(p.q.size());
  sf.p_ptr.assign(static_cast<size_t>(sf.n) + 1, 0);
  sf.p_idx.clear();
  sf.p_val.clear();
  for (Eigen::Index c = 0; c < p.P.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(p.P, c); it; ++it) {
      sf.p_idx.push_back(static_cast<Index>(it.row()));
      sf.p_val.push_back(it.value());
    }
    sf.p_ptr[static_cast<size_t>(c) + 1] = static_cast<Index>(sf.p_idx.size());
  }
  sf.q.assign(p.q.data(), p.q.data() + p.q.size());

  to_rows(p.A_eq, sf.e_ptr, sf.e_idx, sf.e_val);
  sf.e_rhs.assign(p.b_eq.data(), p.b_eq.data() + p.b_eq.size());
  sf.e_kind.assign(sf.e_rhs.size(), 0);
  sf.e_src.resize(sf.e_rhs.size());
  std::iota(sf.e_src.begin(), sf.e_src.end(), 0);

  to_rows(p.A_in, in_rows.ptr, in_rows.idx, in_rows.val);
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
    const auto begin = static_cast<size_t>(in_rows.ptr[static_cast<size_t>(r)]);
    const auto end = static_cast<size_t>(in_rows.ptr[static_cast<size_t>(r) + 1]);
    if (code == kFixed) {
      for (size_t a = begin; a < end; ++a) {
        sf.e_idx.push_back(in_rows.idx[a]);
        sf.e_val.push_back(in_rows.val[a]);
      }
      sf.e_ptr.push_back(static_cast<Index>(sf.e_idx.size()));
      sf.e_rhs.push_back(p.in_lower[r]);
      sf.e_kind.push_back(1);
      sf.e_src.push_back(r);
    } else if (code != kNone) {
      for (size_t a = begin; a < end; ++a) {
        sf.c_idx.push_back(in_rows.idx[a]);
        sf.c_val.push_back(in_rows.val[a]);
      }
      sf.c_ptr.push_back(static_cast<Index>(sf.c_idx.size()));
      add_constraints(sf.mc(), code, p.in_lower[r], p.in_upper[r]);
      sf.c_src.push_back(r);
    }
  }
  for (Index j = 0; j < sf.n; ++j) {
    const int code = bound_code(p.x_lower[j], p.x_upper[j]);
    if (code == kFixed) {
      sf.e_idx.push_back(j);
      sf.e_val.push_back(1.0);
      sf.e_ptr.push_back(static_cast<Index>(sf.e_idx.size()));
      sf.e_rhs.push_back(p.x_lower[j]);
      sf.e_kind.push_back(2);
      sf.e_src.push_back(j);
    } else if (code != kNone) {
      add_constraints(sf.mc() + static_cast<Index>(sf.bvar.size()), code, p.x_lower[j],
                      p.x_upper[j]);
      sf.bvar.push_back(j);
    }
  }
}

// The KKT matrix in elimination order: pattern, value slots of every contribution, factor.
// Unknowns (original order): [dx (n) | u (mc), one per inequality row of A_in | dy (me)].
struct Kkt {
  Index dim = 0;
  std::vector<Index> new_of_old;
  std::vector<Index> col_ptr, row_idx;   // upper triangle, permuted, column-compressed
  std::vector<double> base, val, reg;    // reg: the static regularisation per permuted index
  std::vector<double> sign;              // expected pivot sign per permuted index
  std::vector<Index> diag_slot;          // per original index
  std::vector<Index> p_slot;             // per P entry (-1: lower triangle, -2: diagonal)
  std::vector<Index> c_slot;             // per entry of the A_in inequality rows
  std::vector<Index> e_slot;             // per E entry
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
    for (Index a = sf.p_ptr[static_cast<size_t>(c)]; a < sf.p_ptr[static_cast<size_t>(c) + 1]; ++a) {
      const Index r = sf.p_idx[static_cast<size_t>(a)];
      if (r < c) entries.push_back({r, c});
      if (r == c) kkt.p_slot[static_cast<size_t>(a)] = -2;
    }
  }
  for (Index r = 0; r < mc; ++r) {
    for (Index a = sf.c_ptr[static_cast<size_t>(r)]; a < sf.c_ptr[static_cast<size_t>(r) + 1]; ++a) {
      entries.push_back({sf.c_idx[static_cast<size_t>(a)], n + r});
    }
  }
  for (Index e = 0; e < me; ++e) {
    for (Index a = sf.e_ptr[static_cast<size_t>(e)]; a < sf.e_ptr[static_cast<size_t>(e) + 1]; ++a) {
      entries.push_back({sf.e_idx[static_cast<size_t>(a)], n + mc + e});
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
    const Index a = kkt.new_of_old[static_cast<size_t>(entries[t].row)];
    const Index b = kkt.new_of_old[static_cast<size_t>(entries[t].col)];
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
      ++kkt.col_ptr[static_cast<size_t>(keyed[t].col) + 1];
    }
    slot_of_entry[static_cast<size_t>(keyed[t].entry)] = static_cast<Index>(kkt.row_idx.size()) - 1;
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
  for (size_t i = 0; i < dim; ++i) {
    const auto k = static_cast<size_t>(kkt.new_of_old[i]);
    const bool primal = i < static_cast<size_t>(n);
    kkt.reg[k] = primal ? kRegPrimal : -kRegDual;
    kkt.sign[k] = primal ? 1.0 : -1.0;
  }
  kkt.ldlt.analyze(kkt.dim, kkt.col_ptr, kkt.row_idx);
}

// The values that do not change during one solve: P, E and the static regularisation.
void fill_kkt_base(const StandardForm& sf, Kkt& kkt) {
  std::fill(kkt.base.begin(), kkt.base.end(), 0.0);
  for (Index i = 0; i < kkt.dim; ++i) {
    kkt.base[static_cast<size_t>(kkt.diag_slot[static_cast<size_t>(i)])] =
        kkt.reg[static_cast<size_t>(kkt.new_of_old[static_cast<size_t>(i)])];
  }
  for (Index c = 0; c < sf.n; ++c) {
    for (Index a = sf.p_ptr[static_cast<size_t>(c)]; a < sf.p_ptr[static_cast<size_t>(c) + 1]; ++a) {
      const Index slot = kkt.p_slot[static_cast<size_t>(a)];
      if (slot == -2) {
        kkt.base[static_cast<size_t>(kkt.diag_slot[static_cast<size_t>(c)])] += sf.p_val[static_cast<size_t>(a)];
      } else if (slot >= 0) {
        kkt.base[static_cast<size_t>(slot)] += sf.p_val[static_cast<size_t>(a)];
      }
    }
  }
  for (size_t a = 0; a < sf.c_idx.size(); ++a) {
    kkt.base[static_cast<size_t>(kkt.c_slot[a])] += sf.c_val[a];
  }
  for (size_t a = 0; a < sf.e_idx.size(); ++a) {
    kkt.base[static_cast<size_t>(kkt.e_slot[a])] += sf.e_val[a];
  }
}

// Iterates and workspace, sized once per pattern.
struct Workspace {
  std::vector<double> x, y, s, z;
  std::vector<double> dx, dy, ds, dz, ds_aff, dz_aff;
  std::vector<double> g, dg, d_row, h_row, w_row, dw_row;
  std::vector<double> stationarity;  // P dx + E' dy + C' u
  std::vector<double> rd, rp, rs, rc, px;
  std::vector<double> rhs, sol, pb, px_perm, pr, pk;

  void resize(const StandardForm& sf, Index dim) {
    const auto n = static_cast<size_t>(sf.n), me = static_cast<size_t>(sf.me());
    const auto mg = static_cast<size_t>(sf.mg()), mk = static_cast<size_t>(sf.mk());
    for (auto* v : {&x, &dx, &rd, &px, &stationarity}) v->assign(n, 0.0);
    for (auto* v : {&y, &dy, &rp}) v->assign(me, 0.0);
    for (auto* v : {&s, &z, &ds, &dz, &ds_aff, &dz_aff, &rs, &rc}) v->assign(mk, 0.0);
    for (auto* v : {&g, &dg, &d_row, &h_row, &w_row, &dw_row}) v->assign(mg, 0.0);
    for (auto* v : {&rhs, &sol, &pb, &px_perm, &pr, &pk}) v->assign(static_cast<size_t>(dim), 0.0);
  }
};

// y = P x
void multiply_p(const StandardForm& sf, const std::vector<double>& x, std::vector<double>& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (Index c = 0; c < sf.n; ++c) {
    const double xc = x[static_cast<size_t>(c)];
    for (Index a = sf.p_ptr[static_cast<size_t>(c)]; a < sf.p_ptr[static_cast<size_t>(c) + 1]; ++a) {
      y[static_cast<size_t>(sf.p_idx[static_cast<size_t>(a)])] += sf.p_val[static_cast<size_t>(a)] * xc;
    }
  }
}

// y = E x
void multiply_e(const StandardForm& sf, const double* x, double* y) {
  for (Index e = 0; e < sf.me(); ++e) {
    double sum = 0.0;
    for (Index a = sf.e_ptr[static_cast<size_t>(e)]; a < sf.e_ptr[static_cast<size_t>(e) + 1]; ++a) {
      sum += sf.e_val[static_cast<size_t>(a)] * x[sf.e_idx[static_cast<size_t>(a)]];
    }
    y[e] = sum;
  }
}

// out += factor E' y
void add_e_transpose(const StandardForm& sf, const std::vector<double>& y, double factor,
                     std::vector<double>& out) {
  for (Index e = 0; e < sf.me(); ++e) {
    const double ye = factor * y[static_cast<size_t>(e)];
    for (Index a = sf.e_ptr[static_cast<size_t>(e)]; a < sf.e_ptr[static_cast<size_t>(e) + 1]; ++a) {
      out[static_cast<size_t>(sf.e_idx[static_cast<size_t>(a)])] += sf.e_val[static_cast<size_t>(a)] * ye;
    }
  }
}

// y = G x
void multiply_g(const StandardForm& sf, const double* x, std::vector<double>& y) {
  const Index mc = sf.mc();
  for (Index r = 0; r < mc; ++r) {
    double sum = 0.0;
    for (Index a = sf.c_ptr[static_cast<size_t>(r)]; a < sf.c_ptr[static_cast<size_t>(r) + 1]; ++a) {
      sum += sf.c_val[static_cast<size_t>(a)] * x[sf.c_idx[static_cast<size_t>(a)]];
    }
    y[static_cast<size_t>(r)] = sum;
  }
  for (size_t t = 0; t < sf.bvar.size(); ++t) y[static_cast<size_t>(mc) + t] = x[sf.bvar[t]];
}

// out += factor G' w
void add_g_transpose(const StandardForm& sf, const std::vector<double>& w, double factor,
                     std::vector<double>& out) {
  const Index mc = sf.mc();
  for (Index r = 0; r < mc; ++r) {
    const double wr = factor * w[static_cast<size_t>(r)];
    for (Index a = sf.c_ptr[static_cast<size_t>(r)]; a < sf.c_ptr[static_cast<size_t>(r) + 1]; ++a) {
      out[static_cast<size_t>(sf.c_idx[static_cast<size_t>(a)])] += sf.c_val[static_cast<size_t>(a)] * wr;
    }
  }
  for (size_t t = 0; t < sf.bvar.size(); ++t) {
    out[static_cast<size_t>(sf.bvar[t])] += factor * w[static_cast<size_t>(mc) + t];
  }
}

// out += C' u over the A_in inequality rows only (u has at least mc entries)
void add_g_transpose_rows(const StandardForm& sf, const std::vector<double>& u,
                          std::vector<double>& out) {
  for (Index r = 0; r < sf.mc(); ++r) {
    const double ur = u[static_cast<size_t>(r)];
    for (Index a = sf.c_ptr[static_cast<size_t>(r)]; a < sf.c_ptr[static_cast<size_t>(r) + 1]; ++a) {
      out[static_cast<size_t>(sf.c_idx[static_cast<size_t>(a)])] += sf.c_val[static_cast<size_t>(a)] * ur;
    }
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
      const auto r = static_cast<size_t>(kkt.row_idx[static_cast<size_t>(a)]);
      const double v = kkt.val[static_cast<size_t>(a)];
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
  std::vector<int> signature, next_signature;
  Kkt kkt;
  Workspace ws;
  bool analysed = false;
  int analyses = 0;
  int regularized = 0;
  long factor_nonzeros = 0;

  // Loads the problem, re-running the symbolic analysis only on a new pattern.
  void load(const QpProblem& problem) {
    pattern_signature(problem, next_signature);
    build_standard_form(problem, sf, scratch);
    if (!analysed || next_signature != signature) {
      signature.swap(next_signature);
      build_kkt_structure(sf, kkt);
      ws.resize(sf, kkt.dim);
      analysed = true;
      ++analyses;
    }
    fill_kkt_base(sf, kkt);
    factor_nonzeros = kkt.ldlt.nonzeros_l();
  }

  // Factorises K with D = diag(d_row) on the G rows: -1/D on the diagonal of the A_in rows
  // (kept in the system: a huge D of an active row eliminated into the primal block would
  // cancel catastrophically), +D on the diagonal of bounded variables.
  bool factorize() {
    Kkt& k = kkt;
    std::copy(k.base.begin(), k.base.end(), k.val.begin());
    const Index n = sf.n, mc = sf.mc();
    for (Index r = 0; r < mc; ++r) {
      k.val[static_cast<size_t>(k.diag_slot[static_cast<size_t>(n + r)])] -=
          1.0 / ws.d_row[static_cast<size_t>(r)];
    }
    for (size_t t = 0; t < sf.bvar.size(); ++t) {
      k.val[static_cast<size_t>(k.diag_slot[static_cast<size_t>(sf.bvar[t])])] +=
          ws.d_row[static_cast<size_t>(mc) + t];
    }
    int replaced = 0;
    const bool ok = k.ldlt.factorize(k.col_ptr, k.row_idx, k.val, k.sign, kPivotFloor,
                                     kPivotReplacement, replaced);
    regularized += replaced;
#ifdef APFPLAN_IPM_TRACE
    std::fprintf(stderr, "   factor: %d pivots replaced\n", replaced);
#endif
    return ok;
  }

  // ws.sol = K0^{-1} ws.rhs (original order) by the regularised factor plus refinement.
  void solve_kkt() {
    Workspace& w = ws;
    const auto dim = static_cast<size_t>(kkt.dim);
    for (size_t i = 0; i < dim; ++i) w.pb[static_cast<size_t>(kkt.new_of_old[i])] = w.rhs[i];
    std::copy(w.pb.begin(), w.pb.end(), w.px_perm.begin());
    kkt.ldlt.solve(w.px_perm.data());
    // Inexact Newton: the direction needs an accuracy relative to the right-hand side (which
    // shrinks with the residuals of the iterate), down to the rounding floor of the factor.
    const double target = kRefinementRelative * inf_norm(w.pb) + kRefinementFloor;
    double last = HUGE_VAL;
    for (int step = 0; step < kMaxRefinementSteps; ++step) {
      multiply_kkt(kkt, w.px_perm, w.pk);
      for (size_t i = 0; i < dim; ++i) w.pr[i] = w.pb[i] - w.pk[i];
      const double residual = inf_norm(w.pr);
#ifdef APFPLAN_IPM_TRACE
      double reg_res = 0.0;
      for (size_t i = 0; i < dim; ++i) reg_res = std::max(reg_res, std::abs(w.pr[i] - kkt.reg[i] * w.px_perm[i]));
      std::fprintf(stderr, "   refine %d: %.3e (vs K_reg %.3e, target %.3e)\n", step, residual, reg_res, target);
#endif
      if (!(residual > target) || residual > 0.5 * last) break;
      last = residual;
      kkt.ldlt.solve(w.pr.data());
      for (size_t i = 0; i < dim; ++i) w.px_perm[i] += w.pr[i];
    }
    for (size_t i = 0; i < dim; ++i) w.sol[i] = w.px_perm[static_cast<size_t>(kkt.new_of_old[i])];
  }

  // Solves the KKT system for the right-hand side [rhs_x + G_b' h_b; h_c / D_c; rhs_y] and
  // returns dx, dy, and u (the A_in part) in ws.sol.
  void solve_reduced(const double* rhs_x, const double* rhs_y) {
    Workspace& w = ws;
    const auto n = static_cast<size_t>(sf.n), mc = static_cast<size_t>(sf.mc());
    const auto me = static_cast<size_t>(sf.me());
    for (size_t i = 0; i < n; ++i) w.rhs[i] = rhs_x[i];
    for (size_t t = 0; t < sf.bvar.size(); ++t) {
      w.rhs[static_cast<size_t>(sf.bvar[t])] += w.h_row[mc + t];
    }
    for (size_t r = 0; r < mc; ++r) w.rhs[n + r] = w.h_row[r] / w.d_row[r];
    for (size_t e = 0; e < me; ++e) w.rhs[n + mc + e] = rhs_y[e];
    solve_kkt();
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
      w.h_row[static_cast<size_t>(sf.k_row[k])] +=
          sf.k_sigma[k] * (-w.rc[k] - w.z[k] * w.rs[k]) / w.s[k];
    }
    for (size_t i = 0; i < n; ++i) w.stationarity[i] = -w.rd[i];  // scratch rhs
    for (size_t e = 0; e < w.rp.size(); ++e) w.dy[e] = -w.rp[e];
    solve_reduced(w.stationarity.data(), w.dy.data());

    // Multiplier steps: of the A_in rows from the system, of the bounds from the linearised
    // stationarity row itself, so that the dual residual shrinks exactly with the step.
    for (size_t r = 0; r < mc; ++r) w.dw_row[r] = -w.sol[n + r];
    multiply_p(sf, w.dx, w.stationarity);
    add_e_transpose(sf, w.dy, 1.0, w.stationarity);
    for (size_t r = 0; r < mc; ++r) w.h_row[r] = w.sol[n + r];  // u, as scratch
    add_g_transpose_rows(sf, w.h_row, w.stationarity);
    for (size_t t = 0; t < sf.bvar.size(); ++t) {
      const auto j = static_cast<size_t>(sf.bvar[t]);
      w.dw_row[mc + t] = w.stationarity[j] + w.rd[j];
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
        const size_t a = w.z[first] * w.s[first + 1] < w.z[first + 1] * w.s[first] ? first : first + 1;
        const size_t b = a == first ? first + 1 : first;
        dz[a] = (-w.rc[a] - w.z[a] * ds[a]) / w.s[a];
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
    multiply_p(sf, w.x, w.px);
    r.objective = 0.5 * dot(w.x, w.px) + dot(sf.q, w.x);
    std::fill(w.w_row.begin(), w.w_row.end(), 0.0);
    for (size_t k = 0; k < w.s.size(); ++k) {
      w.w_row[static_cast<size_t>(sf.k_row[k])] += sf.k_sigma[k] * w.z[k];
    }
    // rd = P x + q + E' y - G' w, with the Farkas residual E'y - G'w on the way.
    std::fill(w.rd.begin(), w.rd.end(), 0.0);
    add_e_transpose(sf, w.y, 1.0, w.rd);
    add_g_transpose(sf, w.w_row, -1.0, w.rd);
    r.farkas_residual = inf_norm(w.rd);
    for (size_t i = 0; i < w.rd.size(); ++i) w.rd[i] += w.px[i] + sf.q[i];
    r.dual = inf_norm(w.rd);
    // Scaled like Ipopt's optimality test: by the data, and by the mean multiplier once that
    // exceeds 100 (cancellation in E'y - G'w then limits the attainable residual).
    double multipliers_l1 = 0.0;
    for (double e : w.y) multipliers_l1 += std::abs(e);
    for (double e : w.z) multipliers_l1 += e;
    const double mean_multiplier =
        multipliers_l1 / std::max<double>(1.0, static_cast<double>(w.y.size() + w.z.size()));
    r.scale_dual = (1.0 + std::max(inf_norm(w.px), inf_norm(sf.q))) *
                   std::max(1.0, mean_multiplier / 100.0);

    multiply_e(sf, w.x.data(), w.rp.data());
    for (size_t e = 0; e < w.rp.size(); ++e) w.rp[e] -= sf.e_rhs[e];
    r.primal_eq = inf_norm(w.rp);
    r.scale_eq = 1.0 + inf_norm(sf.e_rhs);

    multiply_g(sf, w.x.data(), w.g);
    double beta_norm = 0.0;
    r.farkas_gap = dot(sf.e_rhs, w.y);
    for (size_t k = 0; k < w.s.size(); ++k) {
      const double gk = w.g[static_cast<size_t>(sf.k_row[k])];
      w.rs[k] = sf.k_sigma[k] * (gk - sf.k_beta[k]) - w.s[k];
      beta_norm = std::max(beta_norm, std::abs(sf.k_beta[k]));
      r.farkas_gap -= sf.k_sigma[k] * sf.k_beta[k] * w.z[k];
    }
    r.primal_in = inf_norm(w.rs);
    r.scale_in = 1.0 + beta_norm;
    r.gap = dot(w.s, w.z);
    for (size_t k = 0; k < w.s.size(); ++k) {
      r.max_complementarity = std::max(r.max_complementarity, w.s[k] * w.z[k]);
    }
    r.dual_norm = std::max(inf_norm(w.y), inf_norm(w.z));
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
    for (size_t k = 0; k < w.s.size(); ++k) w.h_row[static_cast<size_t>(sf.k_row[k])] += sf.k_beta[k];
    for (size_t i = 0; i < n; ++i) w.stationarity[i] = -sf.q[i];
    solve_reduced(w.stationarity.data(), sf.e_rhs.data());
    std::copy(w.dx.begin(), w.dx.end(), w.x.begin());
    std::copy(w.dy.begin(), w.dy.end(), w.y.begin());
    multiply_g(sf, w.x.data(), w.g);
    double min_s = HUGE_VAL, min_z = HUGE_VAL;
    for (size_t k = 0; k < w.s.size(); ++k) {
      w.s[k] = sf.k_sigma[k] * (w.g[static_cast<size_t>(sf.k_row[k])] - sf.k_beta[k]);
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
    std::copy(warm.x.data(), warm.x.data() + warm.x.size(), w.x.begin());
    for (Index e = 0; e < sf.me(); ++e) {
      const auto src = static_cast<Eigen::Index>(sf.e_src[static_cast<size_t>(e)]);
      const int kind = sf.e_kind[static_cast<size_t>(e)];
      w.y[static_cast<size_t>(e)] = kind == 0 ? warm.y_eq[src] : kind == 1 ? warm.y_in[src] : warm.z_box[src];
    }
    multiply_g(sf, w.x.data(), w.g);
    const Index mc = sf.mc();
    double mu = 0.0;
    for (size_t k = 0; k < w.s.size(); ++k) {
      const auto row = static_cast<size_t>(sf.k_row[k]);
      const double multiplier = row < static_cast<size_t>(mc)
                                    ? warm.y_in[sf.c_src[row]]
                                    : warm.z_box[sf.bvar[row - static_cast<size_t>(mc)]];
      // y_in, z_box are positive on an active upper side: z_k = -sigma_k multiplier.
      w.s[k] = sf.k_sigma[k] * (w.g[row] - sf.k_beta[k]);
      w.z[k] = -sf.k_sigma[k] * multiplier;
      mu += std::abs(w.s[k] * w.z[k]);
    }
    const double floor = std::max(1e-4, std::sqrt(mu / std::max<double>(1.0, static_cast<double>(w.s.size()))));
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

  QpSolution run(IpmCore& core, const QpProblem& problem, const QpWarmStart* warm,
                 double tolerance, bool allow_phase_one);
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
    for (Index a = sf.e_ptr[static_cast<size_t>(e)]; a < sf.e_ptr[static_cast<size_t>(e) + 1]; ++a) {
      t.emplace_back(e, sf.e_idx[static_cast<size_t>(a)], sf.e_val[static_cast<size_t>(a)]);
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
      for (Index a = sf.c_ptr[static_cast<size_t>(row)]; a < sf.c_ptr[static_cast<size_t>(row) + 1]; ++a) {
        t.emplace_back(k, sf.c_idx[static_cast<size_t>(a)], sigma * sf.c_val[static_cast<size_t>(a)]);
      }
    } else {
      t.emplace_back(k, sf.bvar[static_cast<size_t>(row - mc)], sigma);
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
    double sum = -sf.e_rhs[static_cast<size_t>(e)];
    for (Index a = sf.e_ptr[static_cast<size_t>(e)]; a < sf.e_ptr[static_cast<size_t>(e) + 1]; ++a) {
      sum += sf.e_val[static_cast<size_t>(a)] * x[sf.e_idx[static_cast<size_t>(a)]];
    }
    v += std::abs(sum);
  }
  multiply_g(sf, x, g_buffer);
  for (size_t k = 0; k < sf.k_row.size(); ++k) {
    v += std::max(0.0, -sf.k_sigma[k] * (g_buffer[static_cast<size_t>(sf.k_row[k])] - sf.k_beta[k]));
  }
  return v;
}

double data_scale(const StandardForm& sf) {
  return 1.0 + std::max(inf_norm(sf.e_rhs), inf_norm(sf.k_beta));
}

}  // namespace

IpmQpSolver::Impl::Feasibility IpmQpSolver::Impl::check_feasibility(
    const IpmCore& core, Eigen::VectorXd& least_violation_x) {
  phase_one_ran = true;
  if (!phase_one) phase_one = std::make_unique<IpmCore>();
  const QpProblem lp = elastic_problem(core.sf);
  const QpSolution sol =
      run(*phase_one, lp, nullptr, std::max(params.tolerance, kPhaseOneTolerance), false);
  if (sol.x.size() != lp.num_variables() || !sol.x.allFinite()) return Feasibility::kUnknown;
  least_violation_x = sol.x.head(core.sf.n);
  std::vector<double> g(static_cast<size_t>(core.sf.mg()));
  const double violation = l1_violation(core.sf, least_violation_x.data(), g);
  const double threshold = std::max(1e-6, 100.0 * params.tolerance) * data_scale(core.sf);
  if (violation <= threshold) return Feasibility::kFeasible;
  // The LP minimises exactly this violation, so at its optimum it is the least there is.
  return sol.status == QpStatus::kOptimal ? Feasibility::kInfeasible : Feasibility::kUnknown;
}

QpSolution IpmQpSolver::Impl::run(IpmCore& core, const QpProblem& problem, const QpWarmStart* warm,
                                  double tolerance, bool allow_phase_one) {
  QpSolution out;
  core.regularized = 0;
  core.load(problem);
  const StandardForm& sf = core.sf;
  Workspace& w = core.ws;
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
#ifdef APFPLAN_IPM_TRACE
    std::fprintf(stderr, "it %2d pe %.2e pi %.2e d %.2e gap %.2e obj %.6e fg %.2e fr %.2e yz %.2e\n",
                 iteration, r.primal_eq / r.scale_eq, r.primal_in / r.scale_in,
                 r.dual / r.scale_dual, r.gap, r.objective, r.farkas_gap, r.farkas_residual,
                 r.dual_norm);
#endif
    if (iteration == params.max_iterations) break;
    // Farkas: for any feasible x, b'y - sum sigma beta z = (E'y - G'w)'x + sum z s >= -|E'y - G'w| |x|,
    // so a negative gap much larger than the residual times |x| says "no feasible point".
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
      w.d_row[static_cast<size_t>(sf.k_row[k])] += w.z[k] / w.s[k];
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
      const double alpha_aff = std::min(max_step(w.s, w.ds_aff), max_step(w.z, w.dz_aff));
      double mu_aff = 0.0;
      for (size_t k = 0; k < w.s.size(); ++k) {
        mu_aff += (w.s[k] + alpha_aff * w.ds_aff[k]) * (w.z[k] + alpha_aff * w.dz_aff[k]);
      }
      mu_aff /= static_cast<double>(sf.mk());
      const double sigma = std::clamp(std::pow(mu_aff / mu, 3.0), 0.0, 1.0);
      // Corrector: centring plus the second-order term of the complementarity.
      for (size_t k = 0; k < w.s.size(); ++k) {
        w.rc[k] = w.s[k] * w.z[k] + w.ds_aff[k] * w.dz_aff[k] - sigma * mu;
      }
      core.newton(w.ds, w.dz);
      alpha = std::min(1.0, kStepFraction * std::min(max_step(w.s, w.ds), max_step(w.z, w.dz)));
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
  const Eigen::Index n = problem.num_variables();
  if (status == QpStatus::kInfeasible && least_violation_x.size() == n) {
    out.x = least_violation_x;  // the point of least l1 violation
  } else {
    out.x = Eigen::Map<const Eigen::VectorXd>(w.x.data(), n);
  }
  out.y_eq = Eigen::VectorXd::Zero(problem.A_eq.rows());
  out.y_in = Eigen::VectorXd::Zero(problem.A_in.rows());
  out.z_box = Eigen::VectorXd::Zero(n);
  // Stationarity P x + q + A_eq' y_eq + A_in' y_in + z_box = 0 against ours,
  // P x + q + E' y - G' w with w_r = sum sigma_k z_k.
  for (Index e = 0; e < sf.me(); ++e) {
    const double ye = w.y[static_cast<size_t>(e)];
    const Eigen::Index src = sf.e_src[static_cast<size_t>(e)];
    switch (sf.e_kind[static_cast<size_t>(e)]) {
      case 0: out.y_eq[src] = ye; break;
      case 1: out.y_in[src] = ye; break;
      default: out.z_box[src] = ye; break;
    }
  }
  std::fill(w.w_row.begin(), w.w_row.end(), 0.0);
  for (size_t k = 0; k < w.s.size(); ++k) w.w_row[static_cast<size_t>(sf.k_row[k])] += sf.k_sigma[k] * w.z[k];
  for (Index r = 0; r < sf.mc(); ++r) out.y_in[sf.c_src[static_cast<size_t>(r)]] = -w.w_row[static_cast<size_t>(r)];
  for (size_t t = 0; t < sf.bvar.size(); ++t) {
    out.z_box[sf.bvar[t]] = -w.w_row[static_cast<size_t>(sf.mc()) + t];
  }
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
