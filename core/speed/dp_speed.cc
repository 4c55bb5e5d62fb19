#include "core/speed/dp_speed.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace apfplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kAccelTolerance = 1e-6;  // [m/s^2]
constexpr double kSpeedTolerance = 1e-6;  // [m/s]
constexpr double kStationEps = 1e-9;      // [m]
constexpr double kTimeEps = 1e-9;         // [s]

// Eq. 25: +inf below the hard gap, exp(soft - d_min) up to the soft gap, 0 beyond [m].
constexpr double kEq25HardGap = 0.5;
constexpr double kEq25SoftGap = 1.5;
double collision_cost(double d_min) {
  if (d_min < kEq25HardGap) return kInf;
  if (d_min <= kEq25SoftGap) return std::exp(kEq25SoftGap - d_min);
  return 0.0;
}

double distance_to(const StInterval& iv, double s) {
  if (s < iv.lo) return iv.lo - s;
  if (s > iv.hi) return s - iv.hi;
  return 0.0;
}

// The distance a stop from the start takes: the acceleration ramps to a_min at jerk_max and
// stays there until the speed is 0 (integrated every 10 ms, rounded up a step).
double comfortable_stop_distance(const SpeedStart& start, const SpeedLimits& limits) {
  constexpr double kStep = 0.01;  // [s]
  double v = std::max(start.v, 0.0), a = std::min(start.a, 0.0), d = 0.0;
  const double jerk = limits.jerk_max > 0.0 ? limits.jerk_max : kInf;
  for (int i = 0; v > 0.0 && i < 100000; ++i) {
    a = std::max(limits.a_min, a - jerk * kStep);
    const double v_next = std::max(0.0, v + a * kStep);
    d += v * kStep;  // the step's larger speed: never short
    v = v_next;
  }
  return d;
}

// One DP node: the cheapest chain reaching it.
// The regions of every boundary at every ST-graph step, with the steps' times.
class RegionTable {
 public:
  RegionTable(const StGraph& graph, const SpeedStart& start, const SpeedLimits& limits)
      : graph_(graph) {
    // A yield-only region bars the stations ahead of it too, when a comfortable stop (a_min
    // after a jerk_max ramp) still ends behind its lowest lower edge: then yielding costs
    // comfort at most. When it does not (the ego is already too near, or in or past the
    // zone), the region is an ordinary one and passing ahead stays possible: forcing a yield
    // there left only profiles whose bounds the speed QP relaxes, and the ego ran into the
    // pedestrian it could have passed.
    const double stop_end = start.s + comfortable_stop_distance(start, limits);
    barred_ahead_.reserve(graph.boundaries.size());
    for (const StBoundary& b : graph.boundaries) {
      double lowest = kInf;
      for (std::size_t k = 0; k < b.occupied.size(); ++k) {
        if (b.occupied[k]) lowest = std::min(lowest, b.s_lo[k]);
      }
      barred_ahead_.push_back(b.yield_only && stop_end < lowest - kStationEps);
    }
    // The stations each graph step has a cap at, to skip the cap look-ups away from them.
    for (const PassingCap& c : graph.caps) {
      if (zone_lo_.size() < c.cap.size()) {
        zone_lo_.resize(c.cap.size(), kInf);
        zone_hi_.resize(c.cap.size(), -kInf);
      }
      for (std::size_t k = 0; k < c.cap.size(); ++k) {
        if (c.cap[k].empty()) continue;
        zone_lo_[k] = std::min(zone_lo_[k], c.s0[k]);
        zone_hi_[k] = std::max(zone_hi_[k], c.s0[k] + c.ds * static_cast<double>(c.cap[k].size()));
      }
    }
  }

  // Whether the straight ST segment from (t0, s0) to (t1, s1), at speed v, is faster than a
  // pedestrian's or cyclist's Eq. 4 cap at a graph step after t0 up to t1.
  bool over_cap(double t0, double s0, double t1, double s1, double v) const {
    if (zone_lo_.empty() || !(graph_.dt > 0.0)) return false;
    const double span = t1 - t0;
    const auto first = static_cast<long>(std::floor(t0 / graph_.dt + kTimeEps)) + 1;
    const auto last = std::min(static_cast<long>(std::floor(t1 / graph_.dt + kTimeEps)),
                               static_cast<long>(zone_lo_.size()) - 1);
    for (long k = std::max(first, 1L); k <= last; ++k) {
      const auto idx = static_cast<std::size_t>(k);
      const double t = graph_.dt * static_cast<double>(k);
      const double f = span > 0.0 ? std::clamp((t - t0) / span, 0.0, 1.0) : 1.0;
      const double s = s0 + f * (s1 - s0);
      if (s < zone_lo_[idx] || s > zone_hi_[idx]) continue;
      if (v > graph_.speed_cap(k, s) + kSpeedTolerance) return true;
    }
    return false;
  }

  // Whether the straight ST segment from (t0, s0) to (t1, s1) meets a region at the graph steps
  // strictly between its ends or at its ends (t0 = 0 excepted when the start is inside), or
  // changes sides of one while it exists, or is ahead of a region barred ahead.
  bool blocked(double t0, double s0, double t1, double s1) const {
    if (!(graph_.dt > 0.0)) return false;
    const double span = t1 - t0;
    const auto first = static_cast<long>(std::ceil(t0 / graph_.dt - kTimeEps));
    const auto last = static_cast<long>(std::floor(t1 / graph_.dt + kTimeEps));
    for (std::size_t j = 0; j < graph_.boundaries.size(); ++j) {
      const StBoundary& b = graph_.boundaries[j];
      const bool barred_ahead = barred_ahead_[j];
      int side = 0;
      const long steps = static_cast<long>(b.t.size());
      for (long k = std::max(first, 0L); k <= std::min(last, steps - 1); ++k) {
        const auto idx = static_cast<std::size_t>(k);
        if (!b.occupied[idx]) {
          side = 0;
          continue;
        }
        const double t = b.t[idx];
        const double f = span > 0.0 ? std::clamp((t - t0) / span, 0.0, 1.0) : 1.0;
        const double s = s0 + f * (s1 - s0);
        if (s >= b.s_lo[idx] && s <= b.s_hi[idx]) {
          if (t <= kTimeEps) continue;  // the start is where it is
          return true;
        }
        const int now = s < b.s_lo[idx] ? -1 : 1;
        if (barred_ahead && now > 0) return true;
        // Below a leader's region: no nearer than its time gap (StBoundary::s_follow).
        if (now < 0 && !b.s_follow.empty() && s > b.s_follow[idx] + kStationEps && t > kTimeEps) {
          return true;
        }
        if (side != 0 && now != side) return true;
        side = now;
      }
    }
    return false;
  }

 private:
  const StGraph& graph_;
  std::vector<double> zone_lo_, zone_hi_;  // per graph step
  std::vector<bool> barred_ahead_;          // per boundary
};

// Whether the ego at (t, s) with speed v, braking at a_min, stays at least kTerminalGap below
// every region above it, each region's lower edge moving on at its last slope (never
// backwards: a region coming down towards the ego cannot be escaped by braking anyway).
constexpr double kTerminalGap = kEq25HardGap;  // [m] Eq. 25's hard d_min
bool can_stop_clear(const StGraph& graph, double t, double s, double v, double a_min) {
  for (const StBoundary& b : graph.boundaries) {
    const auto now = b.interval_at(t);
    if (!now || now->lo <= s) continue;
    double v_region = 0.0;
    if (const auto before = b.interval_at(t - graph.dt); before && graph.dt > 0.0) {
      v_region = std::max(0.0, (now->lo - before->lo) / graph.dt);
    }
    const double closing = v - v_region;
    const double travel = closing > 0.0 ? closing * closing / (2.0 * -a_min) : 0.0;
    if (s + travel > now->lo - kTerminalGap) return false;
  }
  return true;
}

std::vector<StDecision> decide(const StGraph& graph, const SpeedProfile& profile) {
  std::vector<StDecision> decisions;
  decisions.reserve(graph.boundaries.size());
  for (const StBoundary& b : graph.boundaries) {
    int above = 0, below = 0;
    for (std::size_t k = 0; k < b.t.size(); ++k) {
      if (!b.occupied[k]) continue;
      const double s = profile.eval(b.t[k]);
      if (s > b.s_hi[k]) {
        ++above;
      } else if (s < b.s_lo[k]) {
        ++below;
      }
    }
    decisions.push_back(above > 0 && below == 0 ? StDecision::kOvertake : StDecision::kYield);
  }
  return decisions;
}

// v and a of the profile from its s (central differences), the start's own at t = 0.
void differentiate(SpeedProfile& p, double v0, double a0, double dt) {
  const std::size_t n = p.s.size();
  p.v.assign(n, 0.0);
  p.a.assign(n, 0.0);
  if (n == 0) return;
  p.v[0] = v0;
  p.a[0] = a0;
  if (n == 1 || !(dt > 0.0)) return;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    p.v[i] = (p.s[i + 1] - p.s[i - 1]) / (2.0 * dt);
    p.a[i] = (p.s[i + 1] - 2.0 * p.s[i] + p.s[i - 1]) / (dt * dt);
  }
  p.v[n - 1] = (p.s[n - 1] - p.s[n - 2]) / dt;
  p.a[n - 1] = n > 2 ? p.a[n - 2] : (p.v[n - 1] - v0) / dt;
}

}  // namespace

double SpeedLimits::limit_at(double s) const {
  double cap = v_max;
  if (!stations.empty() && stations.size() == v_max_at.size()) {
    double curve = v_max_at.front();
    if (s >= stations.back()) {
      curve = v_max_at.back();
    } else if (s > stations.front()) {
      const auto it = std::upper_bound(stations.begin(), stations.end(), s);
      const auto i = static_cast<std::size_t>(std::distance(stations.begin(), it));
      const double span = stations[i] - stations[i - 1];
      const double f = span > 0.0 ? (s - stations[i - 1]) / span : 1.0;
      curve = v_max_at[i - 1] + f * (v_max_at[i] - v_max_at[i - 1]);
    }
    cap = std::min(cap, curve);
  }
  return std::max(cap, 0.0);
}

double SpeedLimits::reference_at(double s) const {
  if (!std::isfinite(stop_s)) return v_ref;
  if (!(s < stop_s)) return 0.0;
  return std::min(v_ref, std::sqrt(2.0 * stop_decel * (stop_s - s)));
}

SpeedLimits make_speed_limits(const SpeedQpParams& params, double v_ref,
                              const std::vector<double>& stations,
                              const std::vector<double>& kappa) {
  SpeedLimits limits;
  limits.v_ref = v_ref;
  limits.v_max = params.v_max;
  limits.a_max = params.a_max;
  limits.a_min = params.a_min;
  limits.jerk_max = params.jerk_max;
  if (stations.size() == kappa.size()) {
    limits.stations = stations;
    limits.v_max_at.reserve(kappa.size());
    for (double k : kappa) {
      const double magnitude = std::abs(k);
      limits.v_max_at.push_back(magnitude > kStraightCurvature
                                    ? std::sqrt(params.lat_acc_max / magnitude)
                                    : params.v_max);
    }
  }
  return limits;
}

// What the steps of one search share: its inputs, the grid's axes and steps, and the start.
struct DpSpeedSearch::Frame {
  const StSamplingGrid& grid;
  const StGraph& graph;
  const SpeedLimits& limits;
  const RegionTable& table;
  const std::vector<double>& times;
  const std::vector<double>& rows;
  int num_columns = 0;
  int num_rows = 0;
  double dt = 0.0;           // [s] the first column's time, the step between columns
  double dt2 = 0.0;          // dt * dt [s^2]
  double row_step = 0.0;     // [m]
  double start_s = 0.0;      // [m]
  double v0 = 0.0;           // the start's speed, not below 0 [m/s]
  double a0 = 0.0;           // [m/s^2]
  double start_limit = 0.0;  // the speed limit at start_s [m/s]

  std::size_t at(int c, int r) const { return static_cast<std::size_t>(c * num_rows + r); }
};

DpSpeedResult DpSpeedSearch::search(const StSamplingGrid& grid, const StGraph& graph,
                                    const SpeedStart& start, const SpeedLimits& limits) {
  DpSpeedResult result;
  result.decisions.assign(graph.boundaries.size(), StDecision::kYield);
  const auto& times = grid.times();
  const auto& rows = grid.stations();
  const int num_columns = static_cast<int>(times.size());
  const int num_rows = static_cast<int>(rows.size());
  if (num_columns == 0 || num_rows == 0) return result;
  if (!std::isfinite(start.s) || !std::isfinite(start.v) || !std::isfinite(start.a)) {
    return result;
  }
  const double dt = times.front();
  if (!(dt > 0.0)) return result;
  const RegionTable table(graph, start, limits);
  const Frame f{.grid = grid,
                .graph = graph,
                .limits = limits,
                .table = table,
                .times = times,
                .rows = rows,
                .num_columns = num_columns,
                .num_rows = num_rows,
                .dt = dt,
                .dt2 = dt * dt,
                .row_step = num_rows > 1 ? rows[1] - rows[0] : 0.0,
                .start_s = start.s,
                .v0 = std::max(start.v, 0.0),
                .a0 = start.a,
                .start_limit = limits.limit_at(start.s)};

  // The speed limit and V_ref at every row, looked up once (transitions test them millions of
  // times).
  row_limit_.resize(static_cast<std::size_t>(num_rows));
  row_reference_.resize(static_cast<std::size_t>(num_rows));
  for (int r = 0; r < num_rows; ++r) {
    const double s = rows[static_cast<std::size_t>(r)];
    row_limit_[static_cast<std::size_t>(r)] = limits.limit_at(s);
    row_reference_[static_cast<std::size_t>(r)] = limits.reference_at(s);
  }
  fill_node_obstacles(f);

  result.transitions_evaluated = forward_pass(f);
  const int last = farthest_column(f);
  if (last < 0) return result;
  const int best = choose_end(f, last);
  result.profile = build_profile(f, last, best);

  result.ok = true;
  result.cost = nodes_[f.at(last, best)].cost;
  result.columns_reached = last + 1;
  result.extended_by_stop = last + 1 < num_columns;
  result.decisions = decide(graph, result.profile);
  return result;
}

// Eq. 25 per node: the sum over the regions at the column's time; +inf for an unusable node.
void DpSpeedSearch::fill_node_obstacles(const Frame& f) {
  node_obstacle_.assign(static_cast<std::size_t>(f.num_columns * f.num_rows), kInf);
  std::vector<StInterval> regions;
  for (int c = 0; c < f.num_columns; ++c) {
    regions.clear();
    for (const StBoundary& b : f.graph.boundaries) {
      if (const auto iv = b.interval_at(f.times[static_cast<std::size_t>(c)])) {
        regions.push_back(*iv);
      }
    }
    for (int r : f.grid.kept(c)) {
      const double s = f.rows[static_cast<std::size_t>(r)];
      double sum = 0.0;
      for (const StInterval& iv : regions) sum += collision_cost(distance_to(iv, s));
      node_obstacle_[f.at(c, r)] = sum;
    }
  }
}

// Every column relaxed in turn, the first from the start, each later one from the reachable
// nodes of the column before; returns the node pairs whose kinematics were tested.
int DpSpeedSearch::forward_pass(const Frame& f) {
  nodes_.assign(static_cast<std::size_t>(f.num_columns * f.num_rows), Node{});
  // The start's earlier point by constant-acceleration extrapolation (see the header).
  const double ds_start = std::max(0.0, f.v0 * f.dt - 0.5 * f.a0 * f.dt2);
  int transitions = expand(f, 0, -1, 0.0, f.start_s, ds_start, f.a0, 0.0);
  for (int c = 1; c < f.num_columns; ++c) {
    for (int r : f.grid.kept(c - 1)) {
      const Node& p = nodes_[f.at(c - 1, r)];
      if (!std::isfinite(p.cost)) continue;
      transitions += expand(f, c, r, f.times[static_cast<std::size_t>(c - 1)],
                            f.rows[static_cast<std::size_t>(r)], p.ds, p.accel, p.cost);
    }
  }
  return transitions;
}

// Relaxes every node of column c reachable from a predecessor at (t_p, s_p) whose chain has
// step ds_p and acceleration a_p; returns the node pairs whose kinematics were tested.
int DpSpeedSearch::expand(const Frame& f, int c, int prev_row, double t_p, double s_p, double ds_p,
                          double a_p, double cost_p) {
  const SpeedLimits& limits = f.limits;
  const auto& rows = f.rows;
  const double dt = f.dt, dt2 = f.dt2, row_step = f.row_step;
  const double w11 = params_.w11, w12 = params_.w12, w13 = params_.w13, w14 = params_.w14;
  int transitions = 0;
  const double v_p = ds_p / dt;
  const double ds_lo = std::max(0.0, ds_p + (limits.a_min - kAccelTolerance) * dt2);
  const double ds_hi = std::min(
      ds_p + (limits.a_max + kAccelTolerance) * dt2,
      (std::max(limits.v_max, v_p + limits.a_min * dt + row_step / dt) + kSpeedTolerance) * dt);
  if (ds_hi < ds_lo) return transitions;
  int r_lo = 0, r_hi = 0;
  if (row_step > 0.0) {
    r_lo = static_cast<int>(std::ceil((s_p + ds_lo - rows.front()) / row_step - 1e-9));
    r_hi = static_cast<int>(std::floor((s_p + ds_hi - rows.front()) / row_step + 1e-9));
    r_lo = std::max(r_lo, 0);
    r_hi = std::min(r_hi, f.num_rows - 1);
  }
  const double t_c = f.times[static_cast<std::size_t>(c)];
  for (int r = r_lo; r <= r_hi; ++r) {
    const double obstacle = node_obstacle_[f.at(c, r)];
    if (!std::isfinite(obstacle)) continue;
    const double s = rows[static_cast<std::size_t>(r)];
    const double ds = s - s_p;
    if (ds < -kStationEps) continue;
    ++transitions;
    const double v = std::max(ds, 0.0) / dt;
    const double a = (ds - ds_p) / dt2;
    if (a < limits.a_min - kAccelTolerance || a > limits.a_max + kAccelTolerance) continue;
    // Above the limit only when already above it (a start faster than the limit), and then
    // braking as hard as the rows allow (one row short of a_min at most): a chain below the
    // limit may not speed past it and brake later.
    if (v > row_limit_[static_cast<std::size_t>(r)] + kSpeedTolerance) {
      const double v_brake = v_p + limits.a_min * dt + row_step / dt;
      const double limit_p =
          prev_row < 0 ? f.start_limit : row_limit_[static_cast<std::size_t>(prev_row)];
      const bool was_above = v_p > limit_p + kSpeedTolerance;
      if (!was_above || v > v_brake + kSpeedTolerance) continue;
    }
    const double jerk = (a - a_p) / dt;
    const double dv = v - row_reference_[static_cast<std::size_t>(r)];
    const double cost = cost_p + w11 * dv * dv + w12 * a * a + w13 * jerk * jerk +
                        (obstacle > 0.0 ? w14 * obstacle : 0.0);
    Node& node = nodes_[f.at(c, r)];
    if (!(cost < node.cost)) continue;
    if (f.table.blocked(t_p, s_p, t_c, s)) continue;
    // Eq. 4 read for speed: beside a pedestrian or cyclist at most its cap at every graph
    // step of the edge, unless the chain is over the cap already where the edge starts (a
    // start too fast for a cap that has just appeared) and the edge brakes as hard as the
    // rows allow; a chain below the caps may not speed past one and brake later.
    if (f.table.over_cap(t_p, s_p, t_c, s, v) &&
        (!(v_p > f.graph.speed_cap_at(t_p, s_p) + kSpeedTolerance) ||
         v > v_p + limits.a_min * dt + row_step / dt + kSpeedTolerance)) {
      continue;
    }
    node.cost = cost;
    node.prev = prev_row;
    node.ds = ds;
    node.accel = a;
  }
  return transitions;
}

// The farthest column the search reached; -1 when it reached none.
int DpSpeedSearch::farthest_column(const Frame& f) const {
  int last = -1;
  for (int c = f.num_columns - 1; c >= 0 && last < 0; --c) {
    for (int r : f.grid.kept(c)) {
      if (std::isfinite(nodes_[f.at(c, r)].cost)) {
        last = c;
        break;
      }
    }
  }
  return last;
}

// The row the chain ends at in column last. At the horizon, prefer the cheapest end from which
// a stop at a_min still keeps clear of the regions ahead; without such an end, the cheapest.
int DpSpeedSearch::choose_end(const Frame& f, int last) const {
  const bool full = last + 1 == f.num_columns;
  int best = -1, best_safe = -1;
  for (int r : f.grid.kept(last)) {
    const Node& node = nodes_[f.at(last, r)];
    if (!std::isfinite(node.cost)) continue;
    if (best < 0 || node.cost < nodes_[f.at(last, best)].cost) best = r;
    if (full && (best_safe < 0 || node.cost < nodes_[f.at(last, best_safe)].cost) &&
        can_stop_clear(f.graph, f.times.back(), f.rows[static_cast<std::size_t>(r)], node.ds / f.dt,
                       f.limits.a_min)) {
      best_safe = r;
    }
  }
  if (best_safe >= 0) best = best_safe;
  return best;
}

// The stations of the chain ending at (last, best), one per column up to last.
std::vector<double> DpSpeedSearch::backtrack(const Frame& f, int last, int best) const {
  std::vector<double> chain(static_cast<std::size_t>(last) + 1);
  int row = best;
  for (int c = last; c >= 0; --c) {
    chain[static_cast<std::size_t>(c)] = f.rows[static_cast<std::size_t>(row)];
    row = nodes_[f.at(c, row)].prev;
  }
  return chain;
}

// The profile of the chain ending at (last, best): the start, the chain, the stop extension to
// the last column when the chain ends before it, v and a by differences.
SpeedProfile DpSpeedSearch::build_profile(const Frame& f, int last, int best) const {
  const std::vector<double> chain = backtrack(f, last, best);
  const auto& times = f.times;
  const auto& rows = f.rows;
  SpeedProfile profile;
  profile.t.push_back(0.0);
  profile.s.push_back(f.start_s);
  for (int c = 0; c <= last; ++c) {
    profile.t.push_back(times[static_cast<std::size_t>(c)]);
    profile.s.push_back(chain[static_cast<std::size_t>(c)]);
  }
  // Stop extension: brake at a_min in the same finite differences, never backwards, never
  // beyond the last row.
  double ds = nodes_[f.at(last, best)].ds;
  for (int c = last + 1; c < f.num_columns; ++c) {
    ds = std::max(0.0, ds + f.limits.a_min * f.dt2);
    profile.t.push_back(times[static_cast<std::size_t>(c)]);
    profile.s.push_back(std::min(profile.s.back() + ds, std::max(rows.back(), profile.s.back())));
  }
  differentiate(profile, f.v0, f.a0, f.dt);
  return profile;
}

}  // namespace apfplan
