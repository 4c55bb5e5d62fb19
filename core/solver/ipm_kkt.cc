// The KKT system of IpmQpSolver (ipm_qp_solver.h): its pattern in a fill-reducing order, the
// value slot of every contribution, assembly, factorisation by SparseLdlt and the refined solve.

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/solver/ipm_detail.h"

namespace apfplan::ipm_detail {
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
// Analyses kept besides the loaded problem's (IpmCore::spare).
constexpr std::size_t kSpareAnalyses = 3;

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

// A contribution to the KKT matrix: (row, col) in the original numbering, upper triangle.
struct Entry {
  Index row, col;
};

// new_of_old of an approximate-minimum-degree order of the symmetric pattern of `entries`
// (every diagonal among them). AMD is given the pattern as Eigen's AMDOrdering hands it: both
// triangles, each column's rows ascending and unique; the pattern is symmetric already, so
// A' + A (what AMDOrdering forms first) is the pattern itself and the ordering routine is
// called on it directly. Counting sorts build it: the analysis runs in a planning cycle
// whenever a pattern is new.
std::vector<Index> fill_reducing_order(const std::vector<Entry>& entries, Index dim_index) {
  const auto dim = static_cast<size_t>(dim_index);
  std::vector<Index> ptr(dim + 1, 0);
  for (const Entry& en : entries) {
    ++ptr[static_cast<size_t>(en.col) + 1];
    if (en.row != en.col) ++ptr[static_cast<size_t>(en.row) + 1];
  }
  for (size_t k = 0; k < dim; ++k) ptr[k + 1] += ptr[k];
  std::vector<Index> idx(static_cast<size_t>(ptr[dim]));
  std::vector<Index> next(ptr.begin(), ptr.end() - 1);
  for (const Entry& en : entries) {
    idx[static_cast<size_t>(next[static_cast<size_t>(en.col)]++)] = en.row;
    if (en.row != en.col) idx[static_cast<size_t>(next[static_cast<size_t>(en.row)]++)] = en.col;
  }
  std::vector<Index> outer(dim + 1, 0), inner;
  inner.reserve(idx.size());
  for (size_t c = 0; c < dim; ++c) {
    const auto begin = idx.begin() + ptr[c], end = idx.begin() + ptr[c + 1];
    std::sort(begin, end);
    inner.insert(inner.end(), begin, std::unique(begin, end));
    outer[c + 1] = static_cast<Index>(inner.size());
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, Index> pattern(dim_index, dim_index);
  pattern.resizeNonZeros(static_cast<Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), pattern.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), pattern.innerIndexPtr());
  std::fill(pattern.valuePtr(), pattern.valuePtr() + inner.size(), 1.0);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, Index> order;
  Eigen::internal::minimum_degree_ordering(pattern, order);  // order.indices()[new] = old
  std::vector<Index> new_of_old(dim, 0);
  for (Index k = 0; k < dim_index; ++k) new_of_old[static_cast<size_t>(order.indices()[k])] = k;
  return new_of_old;
}

// The KKT matrix's contributions as (row, col) in original numbering, upper triangle: every
// diagonal, then P's strict upper part, C', E' (P's diagonal entries marked -2 in p_slot).
std::vector<Entry> kkt_entries(const StandardForm& sf, Kkt& kkt) {
  const Index n = sf.n, mc = sf.mc(), me = sf.me();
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
  return entries;
}

// The permuted upper triangle into kkt.col_ptr / row_idx, each column's rows ascending and
// unique; the slot of every contribution (a counting sort by column, then each column sorted by
// row).
std::vector<Index> permuted_pattern(const std::vector<Entry>& entries, Kkt& kkt) {
  const auto dim = static_cast<size_t>(kkt.dim);
  struct Keyed {
    Index row, entry;
  };
  std::vector<Index> by_col(dim + 1, 0);
  for (const Entry& en : entries) {
    const Index a = kkt.new_of_old[static_cast<size_t>(en.row)];
    const Index b = kkt.new_of_old[static_cast<size_t>(en.col)];
    ++by_col[static_cast<size_t>(std::max(a, b)) + 1];
  }
  for (size_t k = 0; k < dim; ++k) by_col[k + 1] += by_col[k];
  std::vector<Keyed> keyed(entries.size());
  {
    std::vector<Index> next(by_col.begin(), by_col.end() - 1);
    for (size_t t = 0; t < entries.size(); ++t) {
      const Index a = kkt.new_of_old[static_cast<size_t>(entries[t].row)];
      const Index b = kkt.new_of_old[static_cast<size_t>(entries[t].col)];
      keyed[static_cast<size_t>(next[static_cast<size_t>(std::max(a, b))]++)] = {
          std::min(a, b), static_cast<Index>(t)};
    }
  }
  std::vector<Index> slot_of_entry(entries.size());
  kkt.col_ptr.assign(dim + 1, 0);
  kkt.row_idx.clear();
  kkt.row_idx.reserve(entries.size());
  for (size_t c = 0; c < dim; ++c) {
    const auto begin = keyed.begin() + by_col[c], end = keyed.begin() + by_col[c + 1];
    std::sort(begin, end, [](const Keyed& x, const Keyed& y) { return x.row < y.row; });
    for (auto it = begin; it != end; ++it) {
      if (it == begin || it->row != (it - 1)->row) kkt.row_idx.push_back(it->row);
      slot_of_entry[static_cast<size_t>(it->entry)] = static_cast<Index>(kkt.row_idx.size()) - 1;
    }
    kkt.col_ptr[c + 1] = static_cast<Index>(kkt.row_idx.size());
  }

  return slot_of_entry;
}

}  // namespace

void build_kkt_structure(const StandardForm& sf, Kkt& kkt) {
  const Index n = sf.n, mc = sf.mc(), me = sf.me();
  kkt.dim = n + mc + me;
  const std::vector<Entry> entries = kkt_entries(sf, kkt);
  const auto dim = static_cast<size_t>(kkt.dim);
  kkt.new_of_old = fill_reducing_order(entries, kkt.dim);

  const std::vector<Index> slot_of_entry = permuted_pattern(entries, kkt);

  size_t t = 0;
  kkt.diag_slot.resize(dim);
  for (size_t i = 0; i < dim; ++i) kkt.diag_slot[i] = slot_of_entry[t++];
  for (Index c = 0; c < n; ++c) {
    for (Index a = sf.p_ptr[c]; a < sf.p_ptr[c + 1]; ++a) {
      if (sf.p_idx[a] < c) kkt.p_slot[a] = slot_of_entry[t++];
    }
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

void IpmCore::load(const QpProblem& problem) {
  build_standard_form(problem, sf, scratch);
  if (sf.n == 0) return;  // everything fixed by the presolve: no system to solve
  if (!analysed || !structure.matches(sf)) {
    const auto hit = std::find_if(spare.begin(), spare.end(), [this](const Analysis& a) {
      return a.structure.matches(sf);
    });
    if (hit != spare.end()) {
      std::swap(structure, hit->structure);
      std::swap(kkt, hit->kkt);
      std::swap(ws, hit->ws);
    } else {
      if (analysed) {
        spare.insert(spare.begin(), Analysis{std::move(structure), std::move(kkt), std::move(ws)});
        if (spare.size() > kSpareAnalyses) spare.pop_back();
      }
      structure.assign(sf);
      build_kkt_structure(sf, kkt);
      ws.resize(sf, kkt.dim);
      ++analyses;
    }
    analysed = true;
  }
  fill_kkt_base(sf, kkt);
  factor_nonzeros = kkt.ldlt.nonzeros_l();
  q_norm = inf_norm(sf.q);
  scale_eq = 1.0 + inf_norm(sf.e_rhs);
  scale_in = 1.0 + inf_norm(sf.k_beta);
}

bool IpmCore::factorize() {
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

void IpmCore::solve_kkt(const std::array<double, 3>& aim) {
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

void IpmCore::solve_reduced(const double* rhs_x, const double* rhs_y,
                            const std::array<double, 3>& aim) {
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

}  // namespace apfplan::ipm_detail
