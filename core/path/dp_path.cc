#include "core/path/dp_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// An obstacle footprint (grown by half the ego width) near one evaluation station.
struct NearBox {
  OrientedBox box;
};

// The evaluation points between two consecutive columns: their stations and the obstacles
// that can come within d_safe there (a cheap longitudinal filter before any exact distance).
struct Interval {
  std::vector<double> s;                   // absolute station of each point
  std::vector<std::vector<NearBox>> near;  // per point
};

Interval make_interval(const PotentialField& field, const TimeMapping& time, double s_from,
                       double length, double eval_ds, double d_safe) {
  Interval iv;
  const int m = std::max(1, static_cast<int>(std::lround(length / eval_ds)));
  iv.s.resize(static_cast<std::size_t>(m));
  iv.near.resize(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    const double s = s_from + length * (k + 1) / m;
    const double t = time.at(s);
    iv.s[static_cast<std::size_t>(k)] = s;
    for (const auto& ob : field.obstacles()) {
      if (ob.crossing) continue;  // left to the speed planner
      const double tt = ob.dynamic ? t : 0.0;
      const double reach = 0.5 * (ob.length + ob.width) + field.ego_half_width() + d_safe;
      if (std::abs(s - ob.s_at(tt)) > reach) continue;
      iv.near[static_cast<std::size_t>(k)].push_back({ob.sl_box(tt, field.ego_half_width())});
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
  DpPathResult result;
  const int columns = grid.num_stations();
  if (columns == 0) return result;
  const auto& p = params_;
  const TimeMapping& time = grid.spec().time;

  // Cost of one quintic edge from (s_from, poly) over `iv`; +inf when infeasible.
  auto edge_cost = [&](const QuinticPolynomial& poly, double s_from, const Interval& iv) {
    double cost = 0.0;
    for (std::size_t k = 0; k < iv.s.size(); ++k) {
      const double u = iv.s[k] - s_from;
      const double l = poly.eval(u, 0);
      if (!field.in_band(l)) return kInf;
      double d_min = kInf;
      for (const NearBox& nb : iv.near[k]) {
        d_min = std::min(d_min, point_box_distance(nb.box, iv.s[k], l));
      }
      if (d_min <= 0.0) return kInf;
      const double d1 = poly.eval(u, 1), d2 = poly.eval(u, 2), d3 = poly.eval(u, 3);
      cost += p.w1 * d1 * d1 + p.w2 * d2 * d2 + p.w3 * d3 * d3;  // Eq. 15
      if (d_min <= p.d_safe) cost += p.w4 / d_min;                 // Eq. 16
      cost += p.w5 * l * l;                                        // Eq. 17
    }
    return cost;
  };

  const auto& laterals = grid.laterals();
  const auto n_lat = static_cast<std::size_t>(grid.num_laterals());
  std::vector<std::vector<double>> cost(static_cast<std::size_t>(columns),
                                        std::vector<double>(n_lat, kInf));
  std::vector<std::vector<int>> parent(static_cast<std::size_t>(columns),
                                       std::vector<int>(n_lat, -1));

  // Column 0: from the start state.
  {
    const double s1 = grid.stations()[0];
    const Interval iv = make_interval(field, time, start.s, s1 - start.s, p.eval_ds, p.d_safe);
    for (const int j : grid.kept(0)) {
      const QuinticPolynomial poly(start.l, start.dl, start.ddl, laterals[static_cast<std::size_t>(j)],
                                   0.0, 0.0, s1 - start.s);
      ++result.edges_evaluated;
      const double c = edge_cost(poly, start.s, iv);
      if (c < kInf) ++result.edges_feasible;
      cost[0][static_cast<std::size_t>(j)] = c;
    }
  }
  int last_reached = std::any_of(cost[0].begin(), cost[0].end(), [](double c) { return c < kInf; })
                         ? 0
                         : -1;
  // Columns 1..: edges between grid points (l' = l'' = 0 at both ends).
  for (int col = 1; col < columns && last_reached == col - 1; ++col) {
    const double s_from = grid.stations()[static_cast<std::size_t>(col - 1)];
    const double s_to = grid.stations()[static_cast<std::size_t>(col)];
    const Interval iv = make_interval(field, time, s_from, s_to - s_from, p.eval_ds, p.d_safe);
    auto& col_cost = cost[static_cast<std::size_t>(col)];
    auto& col_parent = parent[static_cast<std::size_t>(col)];
    const auto& prev_cost = cost[static_cast<std::size_t>(col - 1)];
    for (const int i : grid.kept(col - 1)) {
      const double base = prev_cost[static_cast<std::size_t>(i)];
      if (!(base < kInf)) continue;
      for (const int j : grid.kept(col)) {
        const QuinticPolynomial poly(laterals[static_cast<std::size_t>(i)], 0.0, 0.0,
                                     laterals[static_cast<std::size_t>(j)], 0.0, 0.0,
                                     s_to - s_from);
        ++result.edges_evaluated;
        const double c = edge_cost(poly, s_from, iv);
        if (!(c < kInf)) continue;
        ++result.edges_feasible;
        if (base + c < col_cost[static_cast<std::size_t>(j)]) {
          col_cost[static_cast<std::size_t>(j)] = base + c;
          col_parent[static_cast<std::size_t>(j)] = i;
        }
      }
    }
    if (std::any_of(col_cost.begin(), col_cost.end(), [](double c) { return c < kInf; })) {
      last_reached = col;
    }
  }
  if (last_reached < 0) return result;

  // Backtrack from the cheapest point of the last reached column.
  const auto& final_cost = cost[static_cast<std::size_t>(last_reached)];
  int j = static_cast<int>(std::distance(
      final_cost.begin(), std::min_element(final_cost.begin(), final_cost.end())));
  std::vector<int> chain(static_cast<std::size_t>(last_reached + 1));
  for (int col = last_reached; col >= 0; --col) {
    chain[static_cast<std::size_t>(col)] = j;
    j = parent[static_cast<std::size_t>(col)][static_cast<std::size_t>(j)];
  }
  DpPath& path = result.path;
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
  result.status = DpPathStatus::kOk;
  return result;
}

}  // namespace apfplan
