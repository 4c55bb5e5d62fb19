#include "core/path/dp_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The ego's footprint for the edge test: half extents, and the radius beyond which the
// footprint grown by half the ego width cannot meet the ego's rectangle.
struct EgoBox {
  double half_len, half_wid;
  double reach;  // circumradius - half width
};

// An obstacle footprint near one evaluation station, with its rotation precomputed (the exact
// tests run for every edge through the station): its distance to a point grown by half the
// ego width (the field's d, Eq. 16), and the separating-axis test against the ego's rectangle.
struct NearBox {
  double cx, cy, c, sn, half_len, half_wid;  // grown by half the ego width
  double ob_half_len, ob_half_wid;           // the footprint, grown by its least gap
  double reach;  // beyond this distance() the ego's rectangle cannot meet the grown footprint
  double ob_half_s, ob_half_l;  // the grown footprint's extents along and across the road
  // The box grown by half the ego width: its extents along and across the road, and the
  // distance beyond which it neither touches the ego nor adds J_safe (the larger of reach and
  // d_safe, and a nanometre for the rounding of distance()).
  double aabb_s, aabb_l, idle;
  // The point is farther from the box's bounding box than `idle`: distance() would be too.
  bool idle_at(double s, double l) const {
    return std::abs(l - cy) - aabb_l > idle || std::abs(s - cx) - aabb_s > idle;
  }
  double distance(double s, double l) const {
    const double ds = s - cx, dl = l - cy;
    const double eu = std::max(std::abs(ds * c + dl * sn) - half_len, 0.0);
    const double ev = std::max(std::abs(-ds * sn + dl * c) - half_wid, 0.0);
    return std::sqrt(eu * eu + ev * ev);
  }
  // Whether the ego's rectangle centred at (s, l) with slope l' (heading atan l' relative to
  // the road, in the SL plane) meets the footprint: separating axes (two rectangles are
  // disjoint iff one of their four edge normals separates them); touching counts as meeting.
  // (ce, se): cos and sin of the ego's heading atan(dl).
  bool meets(const EgoBox& ego, double s, double l, double ce, double se) const {
    const double ts = cx - s, tl = cy - l;
    const double a_se = ego.half_len * std::abs(se);
    // Their bounding boxes along the road and across it first (cheaper, and most often enough).
    if (std::abs(tl) > a_se + ego.half_wid * ce + ob_half_l) return false;
    if (std::abs(ts) > ego.half_len * ce + ego.half_wid * std::abs(se) + ob_half_s) return false;
    const double alpha = std::abs(ce * c + se * sn);  // |e1.f1| = |e2.f2|
    const double beta = std::abs(se * c - ce * sn);   // |e1.f2| = |e2.f1|
    const double a = ego.half_len, b = ego.half_wid, A = ob_half_len, B = ob_half_wid;
    if (std::abs(ts * ce + tl * se) > a + A * alpha + B * beta) return false;
    if (std::abs(-ts * se + tl * ce) > b + A * beta + B * alpha) return false;
    if (std::abs(ts * c + tl * sn) > a * alpha + b * beta + A) return false;
    if (std::abs(-ts * sn + tl * c) > a * beta + b * alpha + B) return false;
    return true;
  }
};

// The rectangle test, out of line: it runs for the few points near an obstacle, and inlined
// it would keep the cost of every other point from being inlined into the edge loops.
[[gnu::noinline]] bool rectangle_meets(const NearBox& nb, const EgoBox& ego, double s, double l,
                                       double dl) {
  const double ce = 1.0 / std::sqrt(1.0 + dl * dl);
  return nb.meets(ego, s, l, ce, dl * ce);
}

// The evaluation points between two consecutive columns: their stations, the obstacles that
// can come within d_safe there (a cheap longitudinal filter before any exact distance), and
// the quintic basis of an edge between grid points (zero slope and curvature at both ends):
// l(u) = l_a + (l_b - l_a) h(u / T), h = 10x^3 - 15x^4 + 6x^5, so every such edge of the
// interval shares h and its derivatives, and its smoothness cost is (l_b - l_a)^2 times one
// constant (Eq. 15).
struct Interval {
  std::vector<double> s;                   // absolute station of each point
  std::vector<std::vector<NearBox>> near;  // per point
  std::vector<double> h;                   // h(u_k / T)
  std::vector<double> h1;                  // dh/du at u_k (the edge's l' is (l_b - l_a) h1)
  double smooth = 0.0;                     // sum over k of w1 h1^2 + w2 h2^2 + w3 h3^2
};

Interval make_interval(const PotentialField& field, const TimeMapping& time, double s_from,
                       double length, const DpPathParams& p, const EgoBox& ego,
                       double vru_gap_min) {
  Interval iv;
  const int m = std::max(1, static_cast<int>(std::lround(length / p.eval_ds)));
  iv.s.resize(static_cast<std::size_t>(m));
  iv.near.resize(static_cast<std::size_t>(m));
  iv.h.resize(static_cast<std::size_t>(m));
  iv.h1.resize(static_cast<std::size_t>(m));
  // Beyond this longitudinal distance an obstacle neither touches the ego's rectangle nor
  // comes within d_safe of its centre (plus the obstacle's own half extents).
  const double ego_reach = std::max(ego.half_wid + p.d_safe, std::hypot(ego.half_len, ego.half_wid)) +
                           vru_gap_min;
  const double T = length;
  for (int k = 0; k < m; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const double s = s_from + length * (k + 1) / m;
    const double t = time.at(s);
    iv.s[kk] = s;
    const double x = static_cast<double>(k + 1) / m;
    iv.h[kk] = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
    const double h1 = 30.0 * x * x * (1.0 - x) * (1.0 - x) / T;            // dh/du
    iv.h1[kk] = h1;
    const double h2 = 60.0 * x * (1.0 + x * (-3.0 + 2.0 * x)) / (T * T);   // d2h/du2
    const double h3 = 60.0 * (1.0 + x * (-6.0 + 6.0 * x)) / (T * T * T);   // d3h/du3
    iv.smooth += p.w1 * h1 * h1 + p.w2 * h2 * h2 + p.w3 * h3 * h3;
    for (const auto& ob : field.obstacles()) {
      if (ob.crossing) continue;  // left to the speed planner
      const double tt = ob.dynamic ? t : 0.0;
      const double reach = 0.5 * (ob.length + ob.width) + ego_reach;
      if (std::abs(s - ob.s_at(tt)) > reach) continue;
      // A pedestrian or cyclist is passed at least vru_gap_min away (its ST region blocks
      // nearer), so the edge test grows its footprint by that; the rectangle grown with square
      // corners reaches at most sqrt(2) times as far.
      const double gap = is_vulnerable(ob.kind) ? vru_gap_min : 0.0;
      const OrientedBox at = ob.sl_box(tt, 0.0);  // one lookup along a known track
      const double c = std::cos(at.heading), sn = std::sin(at.heading);
      const double half_len = 0.5 * ob.length + gap, half_wid = 0.5 * ob.width + gap;
      const double grown_len = 0.5 * ob.length + field.ego_half_width();
      const double grown_wid = 0.5 * ob.width + field.ego_half_width();
      const double box_reach = ego.reach + std::sqrt(2.0) * gap;
      iv.near[kk].push_back({at.cx, at.cy, c, sn, grown_len, grown_wid, half_len, half_wid,
                             box_reach, half_len * std::abs(c) + half_wid * std::abs(sn),
                             half_len * std::abs(sn) + half_wid * std::abs(c),
                             grown_len * std::abs(c) + grown_wid * std::abs(sn),
                             grown_len * std::abs(sn) + grown_wid * std::abs(c),
                             std::max(box_reach, p.d_safe) + 1e-9});
    }
  }
  return iv;
}

}  // namespace

double DpPath::eval(double s, int order) const {
  if (edges.empty()) return order == 0 && !knot_l.empty() ? knot_l.front() : 0.0;
  if (s <= knot_s.front()) return edges.front().eval(0.0, order);
  if (s >= knot_s.back()) return order == 0 ? knot_l.back() : 0.0;
  const auto it = std::upper_bound(knot_s.begin(), knot_s.end(), s);
  const auto i = static_cast<std::size_t>(std::distance(knot_s.begin(), it) - 1);
  return edges[i].eval(s - knot_s[i], order);
}

DpPathResult DpPathSearch::search(const PotentialField& field, const SamplingGrid& grid,
                                  const PathStart& start) const {
  DpPathResult kept = search(field, grid, start, vru_gap_min_);
  const auto reach = [](const DpPathResult& r) {
    return r.status == DpPathStatus::kOk ? static_cast<int>(r.path.knot_s.size()) : 0;
  };
  const bool vulnerable = std::any_of(field.obstacles().begin(), field.obstacles().end(),
                                      [](const PredictedObstacle& ob) {
                                        return is_vulnerable(ob.kind) && !ob.crossing;
                                      });
  if (!(vru_gap_min_ > 0.0) || !vulnerable || reach(kept) == grid.num_stations() + 1) return kept;
  // No path keeps the least gap all the way: the one that goes farther without it (the speed
  // planner then follows, yields or slows beside them).
  DpPathResult plain = search(field, grid, start, 0.0);
  plain.edges_evaluated += kept.edges_evaluated;
  plain.edges_feasible += kept.edges_feasible;
  if (reach(plain) <= reach(kept)) {
    kept.edges_evaluated = plain.edges_evaluated;
    kept.edges_feasible = plain.edges_feasible;
    return kept;
  }
  return plain;
}

namespace {

// The cost of the search's edges (Eqs. 15-17).
struct EdgeCost {
  const PotentialField& field;
  const DpPathParams& p;
  const EgoBox& ego;
  const LateralRef& l_ref;

  // J_safe + J_ref of the point (s, l) of an edge with slope dl, or +inf when it leaves the
  // band or the ego's rectangle there touches an obstacle (Eqs. 16, 17). The rectangle
  // contains the disc of half the ego width, so d <= 0 is a hit at once, and beyond d > reach
  // the rectangle cannot touch.
  // Inlined into the edge loops on purpose: it is the DP's innermost call (measured: out of
  // line it doubles the search's time).
  // start_excess: how far outside the band the edge's start lies (0 for grid edges); a point
  // no further out than that is in it (below).
  [[gnu::always_inline]] inline double point(const std::vector<NearBox>& near, double s, double l,
                                             double dl, double start_excess = 0.0) const {
    if (!field.in_band(l) && !(start_excess > 0.0 && field.band_excess(l) <= start_excess)) {
      return kInf;
    }
    double d_min = kInf;
    for (const NearBox& nb : near) {
      // Too far to touch the ego or to add J_safe (were it the nearest, d_min > d_safe): skipped
      // without its distance.
      if (nb.idle_at(s, l)) continue;
      const double d = nb.distance(s, l);
      if (d <= 0.0 || (d <= nb.reach && rectangle_meets(nb, ego, s, l, dl))) return kInf;
      d_min = std::min(d_min, d);
    }
    const double off = l - l_ref.at(s);
    return (d_min <= p.d_safe ? p.w4 / d_min : 0.0) + p.w5 * off * off * l_ref.weight(s);
  }

  // The first edge, from the start state: a general quintic.
  // Reading 46: a start outside the band (a recorded initial state near the road's edge, a
  // cycle that begins beside it) may be left along the edge as long as the edge gets no
  // further out: else every edge from it leaves the band at once and no path exists
  // (USA_US101-5_1 from t = 0 with its ego 0.8 m left of its lane's centre).
  double start_edge(const QuinticPolynomial& poly, double s_from, const Interval& iv) const {
    double cost = 0.0;
    const double start_excess = field.band_excess(poly.eval(0.0, 0));
    for (std::size_t k = 0; k < iv.s.size(); ++k) {
      const double u = iv.s[k] - s_from;
      const double d1 = poly.eval(u, 1);
      const double c = point(iv.near[k], iv.s[k], poly.eval(u, 0), d1, start_excess);
      if (!(c < kInf)) return kInf;
      const double d2 = poly.eval(u, 2), d3 = poly.eval(u, 3);
      cost += c + p.w1 * d1 * d1 + p.w2 * d2 * d2 + p.w3 * d3 * d3;  // Eq. 15
    }
    return cost;
  }

  // An edge between grid points, on the interval's shared basis, reached at cost `base`: its
  // cost, or +inf when it is infeasible or once base + its cost so far cannot beat `best`: is
  // above it, or equal to it when the edge would not win a tie (`wins_tie`). Every term is >= 0
  // and a rounded sum never decreases, so the whole edge could not beat best either: the DP's
  // choice, bit for bit, is the same as without this cut.
  double grid_edge(double l_a, double l_b, const Interval& iv, double base, double best,
                   bool wins_tie) const {
    const auto beaten = [&](double cost) {
      return base + cost > best || (base + cost == best && !wins_tie);
    };
    const double delta = l_b - l_a;
    double cost = delta * delta * iv.smooth;  // Eq. 15
    if (beaten(cost)) return kInf;
    for (std::size_t k = 0; k < iv.s.size(); ++k) {
      const double c = point(iv.near[k], iv.s[k], l_a + delta * iv.h[k], delta * iv.h1[k]);
      if (!(c < kInf)) return kInf;
      cost += c;
      if (beaten(cost)) return kInf;
    }
    return cost;
  }
};

// Per column, per lateral index: the least cost of reaching the point, and the lateral index
// it is reached from in the previous column (-1: none).
using CostTable = std::vector<std::vector<double>>;
using ParentTable = std::vector<std::vector<int>>;

bool any_reached(const std::vector<double>& col_cost) {
  return std::any_of(col_cost.begin(), col_cost.end(), [](double c) { return c < kInf; });
}

// Column 0: from the start state.
void relax_start_column(const EdgeCost& edge_cost, const SamplingGrid& grid, const PathStart& start,
                        const Interval& iv, std::vector<double>& col_cost, DpPathResult& result) {
  const auto& laterals = grid.laterals();
  const double s1 = grid.stations()[0];
  for (const int j : grid.kept(0)) {
    const QuinticPolynomial poly(start.l, start.dl, start.ddl, laterals[static_cast<std::size_t>(j)],
                                 0.0, 0.0, s1 - start.s);
    ++result.edges_evaluated;
    const double c = edge_cost.start_edge(poly, start.s, iv);
    if (c < kInf) ++result.edges_feasible;
    col_cost[static_cast<std::size_t>(j)] = c;
  }
}

// Column col from column col - 1: edges between grid points (l' = l'' = 0 at both ends). The
// point reached is the one of least base + edge cost, on a tie the first in the column's order.
// The points of the previous column are taken cheapest first, so that the best cost to each
// point is low early and most edges are cut after a few terms (grid_edge); a tie then goes to
// the point first in the column's order, whenever it is taken, so the result is the same as
// taking them in order.
void relax_column(const EdgeCost& edge_cost, const SamplingGrid& grid, int col, const Interval& iv,
                  const std::vector<double>& prev_cost, std::vector<double>& col_cost,
                  std::vector<int>& col_parent, DpPathResult& result) {
  const auto& laterals = grid.laterals();
  std::vector<int> from;
  from.reserve(grid.kept(col - 1).size());
  for (const int i : grid.kept(col - 1)) {
    if (prev_cost[static_cast<std::size_t>(i)] < kInf) from.push_back(i);
  }
  // kept() is in increasing lateral index: a stable sort keeps that order among equal bases.
  std::stable_sort(from.begin(), from.end(), [&](int a, int b) {
    return prev_cost[static_cast<std::size_t>(a)] < prev_cost[static_cast<std::size_t>(b)];
  });
  for (const int i : from) {
    const double base = prev_cost[static_cast<std::size_t>(i)];
    for (const int j : grid.kept(col)) {
      ++result.edges_evaluated;
      double& best = col_cost[static_cast<std::size_t>(j)];
      int& parent = col_parent[static_cast<std::size_t>(j)];
      const bool wins_tie = parent < 0 || i < parent;
      const double c =
          edge_cost.grid_edge(laterals[static_cast<std::size_t>(i)],
                              laterals[static_cast<std::size_t>(j)], iv, base, best, wins_tie);
      if (!(c < kInf)) continue;  // infeasible, or cut
      ++result.edges_feasible;
      if (base + c < best || (base + c == best && wins_tie)) {
        best = base + c;
        parent = i;
      }
    }
  }
}

// Backtrack from the cheapest point of the last reached column.
DpPath backtrack(const SamplingGrid& grid, const PathStart& start, const CostTable& cost,
                 const ParentTable& parent, int last_reached) {
  const auto& laterals = grid.laterals();
  const auto& final_cost = cost[static_cast<std::size_t>(last_reached)];
  int j = static_cast<int>(std::distance(
      final_cost.begin(), std::min_element(final_cost.begin(), final_cost.end())));
  std::vector<int> chain(static_cast<std::size_t>(last_reached + 1));
  for (int col = last_reached; col >= 0; --col) {
    chain[static_cast<std::size_t>(col)] = j;
    j = parent[static_cast<std::size_t>(col)][static_cast<std::size_t>(j)];
  }
  DpPath path;
  path.cost = final_cost[static_cast<std::size_t>(chain.back())];
  path.knot_s.push_back(start.s);
  path.knot_l.push_back(start.l);
  for (int col = 0; col <= last_reached; ++col) {
    const int lat = chain[static_cast<std::size_t>(col)];
    const double s = grid.stations()[static_cast<std::size_t>(col)];
    const double l = laterals[static_cast<std::size_t>(lat)];
    const bool first = col == 0;
    path.edges.emplace_back(first ? start.l : path.knot_l.back(), first ? start.dl : 0.0,
                            first ? start.ddl : 0.0, l, 0.0, 0.0, s - path.knot_s.back());
    path.knot_s.push_back(s);
    path.knot_l.push_back(l);
    path.knot_lateral.push_back(lat);
  }
  return path;
}

}  // namespace

DpPathResult DpPathSearch::search(const PotentialField& field, const SamplingGrid& grid,
                                  const PathStart& start, double vru_gap_min) const {
  DpPathResult result;
  const int columns = grid.num_stations();
  if (columns == 0) return result;
  const auto& p = params_;
  const TimeMapping& time = grid.spec().time;

  const double half_wid = field.ego_half_width();
  const EgoBox ego{0.5 * ego_length_, half_wid,
                   std::hypot(0.5 * ego_length_, half_wid) - half_wid};
  const EdgeCost edge_cost{field, p, ego, l_ref_};

  const auto n_lat = static_cast<std::size_t>(grid.num_laterals());
  CostTable cost(static_cast<std::size_t>(columns), std::vector<double>(n_lat, kInf));
  ParentTable parent(static_cast<std::size_t>(columns), std::vector<int>(n_lat, -1));

  {
    const double s1 = grid.stations()[0];
    const Interval iv = make_interval(field, time, start.s, s1 - start.s, p, ego, vru_gap_min);
    relax_start_column(edge_cost, grid, start, iv, cost[0], result);
  }
  int last_reached = any_reached(cost[0]) ? 0 : -1;
  for (int col = 1; col < columns && last_reached == col - 1; ++col) {
    const double s_from = grid.stations()[static_cast<std::size_t>(col - 1)];
    const double s_to = grid.stations()[static_cast<std::size_t>(col)];
    const Interval iv = make_interval(field, time, s_from, s_to - s_from, p, ego, vru_gap_min);
    const auto c = static_cast<std::size_t>(col);
    relax_column(edge_cost, grid, col, iv, cost[c - 1], cost[c], parent[c], result);
    if (any_reached(cost[c])) last_reached = col;
  }
  if (last_reached < 0) return result;

  result.path = backtrack(grid, start, cost, parent, last_reached);
  result.status = DpPathStatus::kOk;
  return result;
}

}  // namespace apfplan
