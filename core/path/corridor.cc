#include "core/path/corridor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/path/guide_line.h"

namespace apfplan {

namespace {

struct Footprint {  // the ego's half extents at a heading relative to the road
  double half_s, half_l;
};

Footprint footprint_at(double heading, double length, double width) {
  const double c = std::cos(heading), sn = std::abs(std::sin(heading));
  return {0.5 * length * c + 0.5 * width * sn, 0.5 * length * sn + 0.5 * width * c};
}

// An obstacle's footprint at the time the ego reaches station s: its lateral extent, and
// whether it overlaps the ego footprint along s.
struct ObstacleSlice {
  bool overlaps = false;
  double depth = 0.0;  // how far the footprints overlap along s [m]
  double lo = 0.0, hi = 0.0;
};

// Every obstacle's footprint at every station, at the time the ego gets there (static ones at
// t = 0): looked up once for the passes below, which test it against different ego
// footprints (the same arithmetic as a lookup in each pass, so the same numbers bit for bit).
class FootprintTable {
 public:
  // reach_s: the largest half length along s of an ego footprint the table is asked about.
  FootprintTable(const std::vector<PredictedObstacle>& obstacles, const CorridorSpec& spec,
                 double reach_s)
      : n_(spec.stations.size()), stations_(spec.stations), boxes_(obstacles.size() * n_) {
    std::vector<double> t(n_);
    for (std::size_t i = 0; i < n_; ++i) t[i] = spec.time.at(spec.stations[i]);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const PredictedObstacle& ob = obstacles[k];
      // The footprint's half extent along s is at most half its length plus half its width;
      // beyond that plus reach_s (and a micrometre for the rounding) it overlaps no ego
      // footprint asked about, and its box is not needed.
      const double far = 0.5 * (ob.length + ob.width) + reach_s + 1e-6;
      double heading = std::numeric_limits<double>::quiet_NaN(), c = 0.0, sn = 0.0;
      for (std::size_t i = 0; i < n_; ++i) {
        Box& b = boxes_[k * n_ + i];
        // A static obstacle is where it is at every station.
        if (!ob.dynamic && i > 0) {
          b = boxes_[k * n_];
          continue;
        }
        const double tt = ob.dynamic ? t[i] : 0.0;
        if (ob.dynamic && std::abs(stations_[i] - ob.s_at(tt)) > far) continue;  // b.far
        const OrientedBox box = ob.sl_box(tt, 0.0);
        if (!(box.heading == heading)) {  // the same heading: the same cosine and sine
          heading = box.heading;
          c = std::cos(heading);
          sn = std::sin(heading);
        }
        b.far = false;
        b.cx = box.cx;
        b.cy = box.cy;
        box_half_extents(BoxFrame(box, c, sn), b.half_s, b.half_l);
      }
    }
  }

  // Obstacle k's footprint at station i against the ego footprint there.
  ObstacleSlice slice(std::size_t k, std::size_t i, const Footprint& ego) const {
    const Box& b = boxes_[k * n_ + i];
    ObstacleSlice out;
    if (b.far) return out;  // no overlap
    const double gap_s = std::abs(stations_[i] - b.cx) - b.half_s - ego.half_s;
    out.overlaps = gap_s <= 0.0;
    out.depth = -gap_s;
    out.lo = b.cy - b.half_l;
    out.hi = b.cy + b.half_l;
    return out;
  }

 private:
  struct Box {
    bool far = true;  // too far along s to overlap; the rest is unset
    double cx = 0.0, cy = 0.0, half_s = 0.0, half_l = 0.0;
  };
  std::size_t n_;
  const std::vector<double>& stations_;
  std::vector<Box> boxes_;  // [obstacle * stations + station]
};

// One side per obstacle: where the DP path passes it, weighted by how deep the footprints
// overlap, so the stations beside the obstacle decide rather than those barely touching.
std::vector<int> obstacle_sides(const std::vector<PredictedObstacle>& obstacles,
                                const FootprintTable& table, const DpPath& dp,
                                const CorridorSpec& spec, const std::vector<Footprint>& ego) {
  const std::size_t n = spec.stations.size();
  std::vector<int> side(obstacles.size(), 0);
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    if (obstacles[k].crossing) continue;  // left to the speed planner
    double vote = 0.0;
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      const ObstacleSlice sl = table.slice(k, i, ego[i]);
      if (!sl.overlaps) continue;
      any = true;
      vote += (dp.eval(spec.stations[i]) >= 0.5 * (sl.lo + sl.hi) ? 1.0 : -1.0) * sl.depth;
    }
    if (any) side[k] = vote >= 0.0 ? 1 : -1;
  }
  return side;
}

struct PassedSides {
  std::vector<Corridor::Passed> right, left;  // per station
};

// The obstacles being passed at each station, within band_lead along s, that are in the way
// of an ego at the ego-lane centre: the nearest on each side.
PassedSides passed_obstacles(const std::vector<PredictedObstacle>& obstacles,
                             const FootprintTable& table, const std::vector<int>& side,
                             const CorridorSpec& spec, const std::vector<Footprint>& ego) {
  const std::size_t n = spec.stations.size();
  PassedSides out;
  out.right.assign(n, {});
  out.left.assign(n, {});
  // The centre of the lane the planner keeps (it holds home_l, which is inside the road).
  const double l_ref = spec.lane_edges.size() >= 2 ? lane_centre_at(spec.lane_edges, spec.home_l) : spec.home_l;
  if (!(spec.band.hi > 0.0)) return out;
  for (std::size_t i = 0; i < n; ++i) {
    const Footprint lead{ego[i].half_s + spec.band_lead, ego[i].half_l};
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (side[k] == 0) continue;
      const ObstacleSlice sl = table.slice(k, i, lead);
      if (!sl.overlaps) continue;
      const double gap_ref = l_ref >= sl.hi   ? l_ref - ego[i].half_l - sl.hi
                             : l_ref <= sl.lo ? sl.lo - l_ref - ego[i].half_l
                                              : -ego[i].half_l;
      if (!(gap_ref < spec.band.hi)) continue;
      // The nearest edge on each side binds; the distance is the least of the side's.
      const double distance = std::max(0.0, spec.band_lead - sl.depth);
      auto& passed = side[k] > 0 ? out.right[i] : out.left[i];
      const double edge = side[k] > 0 ? sl.hi : sl.lo;
      if (passed.obstacle < 0) {
        passed = {static_cast<int>(k), edge, distance};
        continue;
      }
      if (side[k] * (edge - passed.edge) > 0.0) {
        passed.obstacle = static_cast<int>(k);
        passed.edge = edge;
      }
      passed.distance = std::min(passed.distance, distance);
    }
  }
  return out;
}

struct LateralBand {
  std::vector<double> lo, hi;  // per station [m]
};

// The lanes each station's DP footprint touches (the ego lane always); the whole road band
// without lane edges.
LateralBand lanes_touched(const PotentialField& field, const DpPath& dp, const CorridorSpec& spec,
                          const std::vector<Footprint>& ego) {
  const std::size_t n = spec.stations.size();
  const std::vector<double>& edges = spec.lane_edges;
  LateralBand lanes{std::vector<double>(n, field.l_lb()), std::vector<double>(n, field.l_ub())};
  if (edges.size() < 2) return lanes;
  double ego_lane_lo = edges.front(), ego_lane_hi = edges.back();
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    if (edges[k] <= spec.home_l && edges[k + 1] >= spec.home_l) {
      ego_lane_lo = edges[k];
      ego_lane_hi = edges[k + 1];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double l = dp.eval(spec.stations[i]);
    const double a = l - ego[i].half_l, b = l + ego[i].half_l;
    lanes.lo[i] = ego_lane_lo;
    lanes.hi[i] = ego_lane_hi;
    for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
      if (b > edges[k] && a < edges[k + 1]) {
        lanes.lo[i] = std::min(lanes.lo[i], edges[k]);
        lanes.hi[i] = std::max(lanes.hi[i], edges[k + 1]);
      }
    }
  }
  return lanes;
}

// The lanes touched, widened to what is touched within lane_window along s, so a lane change
// is not squeezed at its ends. The window [s - w, s + w] only moves up the stations, so the
// least lo and the largest hi in it are kept in two monotone queues (each station enters and
// leaves once): O(n) instead of O(n w), and the same numbers (a min or max is exact).
LateralBand within_lane_window(const CorridorSpec& spec, const LateralBand& lanes) {
  const std::size_t n = spec.stations.size();
  LateralBand band{std::vector<double>(n), std::vector<double>(n)};
  const double window = std::max(spec.lane_window, spec.ego_length);
  std::vector<std::size_t> lo_q, hi_q;  // station indices, their lo increasing / hi decreasing
  std::size_t lo_head = 0, hi_head = 0, next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto first = static_cast<std::size_t>(
        std::lower_bound(spec.stations.begin(), spec.stations.end(), spec.stations[i] - window) -
        spec.stations.begin());
    const auto last = static_cast<std::size_t>(
        std::upper_bound(spec.stations.begin(), spec.stations.end(), spec.stations[i] + window) -
        spec.stations.begin());
    for (; next < last; ++next) {
      while (lo_q.size() > lo_head && lanes.lo[lo_q.back()] >= lanes.lo[next]) lo_q.pop_back();
      lo_q.push_back(next);
      while (hi_q.size() > hi_head && lanes.hi[hi_q.back()] <= lanes.hi[next]) hi_q.pop_back();
      hi_q.push_back(next);
    }
    while (lo_q[lo_head] < first) ++lo_head;
    while (hi_q[hi_head] < first) ++hi_head;
    band.lo[i] = std::min(lanes.lo[i], lanes.lo[lo_q[lo_head]]);
    band.hi[i] = std::max(lanes.hi[i], lanes.hi[hi_q[hi_head]]);
  }
  return band;
}

// The lane being left (CorridorSpec::leaving_l) shut out at the stations where the DP
// footprint does not touch it.
void shut_lane_left(const CorridorSpec& spec, const LateralBand& touched, LateralBand& band) {
  const std::vector<double>& edges = spec.lane_edges;
  if (std::isnan(spec.leaving_l) || edges.size() < 2) return;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    if (!(edges[k] <= spec.leaving_l && edges[k + 1] >= spec.leaving_l)) continue;
    const bool below = edges[k + 1] <= spec.home_l;
    for (std::size_t i = 0; i < spec.stations.size(); ++i) {
      if (spec.stations[i] <= spec.stations.front() + spec.leaving_open) continue;
      if (below && touched.lo[i] > edges[k]) band.lo[i] = std::max(band.lo[i], edges[k + 1]);
      if (!below && touched.hi[i] < edges[k + 1]) band.hi[i] = std::min(band.hi[i], edges[k]);
    }
    return;
  }
}

// At the goal's stations where the DP path passes inside its interval, the ego centre's room
// is that interval, eased in over the taper before them (CorridorSpec::goal).
void gate_goal(const DpPath& dp, const CorridorSpec& spec, const std::vector<Footprint>& ego,
               LateralBand& band) {
  const CorridorSpec::GoalGate& g = spec.goal;
  if (!(g.s_lo <= g.s_hi) || spec.stations.empty()) return;
  const auto inside = [&](double s) {
    const double l = dp.eval(s);
    return s >= g.s_lo && s <= g.s_hi && l >= g.l_lo && l <= g.l_hi;
  };
  if (std::none_of(spec.stations.begin(), spec.stations.end(), inside)) return;
  const double taper_from = std::max(g.s_lo - g.taper, spec.stations.front());
  for (std::size_t i = 0; i < spec.stations.size(); ++i) {
    const double s = spec.stations[i];
    const double lo = g.room_lo - ego[i].half_l, hi = g.room_hi + ego[i].half_l;
    if (inside(s)) {
      band.lo[i] = std::max(band.lo[i], lo);
      band.hi[i] = std::min(band.hi[i], hi);
    } else if (s < g.s_lo && s > taper_from) {
      // 0 where the taper begins, 1 at the area.
      const double f = (s - taper_from) / (g.s_lo - taper_from);
      if (lo > band.lo[i]) band.lo[i] += f * (lo - band.lo[i]);
      if (hi < band.hi[i]) band.hi[i] -= f * (band.hi[i] - hi);
    }
  }
}

// Beside an obstacle being passed, room for every gap of the band on the side the DP chose,
// as far as the road goes (the obstacles' cuts in free_interval still apply).
void admit_safe_band(const PotentialField& field, const CorridorSpec& spec,
                     const std::vector<Footprint>& ego, const PassedSides& passed,
                     LateralBand& band) {
  for (std::size_t i = 0; i < spec.stations.size(); ++i) {
    const double reach = 2.0 * ego[i].half_l + spec.band.hi;
    if (passed.right[i].obstacle >= 0) {
      band.hi[i] = std::max(band.hi[i], passed.right[i].edge + reach);
    }
    if (passed.left[i].obstacle >= 0) {
      band.lo[i] = std::min(band.lo[i], passed.left[i].edge - reach);
    }
    band.lo[i] = std::max(band.lo[i], field.l_lb());
    band.hi[i] = std::min(band.hi[i], field.l_ub());
  }
}

// The free interval [lo, hi] at station i for an ego footprint: the band shrunk by half_l (and
// on a curve's outer side by outer_overhang: the drivable area holds the whole rectangle, its
// outer corners included), cut by each overlapping obstacle grown by half_l + buffer on the
// side the DP chose. Static
// obstacles cut first; a moving one cuts only where room is left after the cut, since where
// it fills the road the speed planner yields to it instead (it will have moved on).
void free_interval(const std::vector<PredictedObstacle>& obstacles, const FootprintTable& table,
                   const std::vector<int>& side, const CorridorSpec& spec, const LateralBand& band,
                   std::size_t i, const Footprint& fp, double& lo, double& hi) {
  lo = band.lo[i] + fp.half_l;
  hi = band.hi[i] - fp.half_l;
  const double kappa = i < spec.kappa.size() ? spec.kappa[i] : 0.0;
  if (kappa > 0.0) lo += outer_overhang(kappa, band.lo[i], 0.5 * spec.ego_length);
  if (kappa < 0.0) hi -= outer_overhang(kappa, band.hi[i], 0.5 * spec.ego_length);
  for (const bool moving : {false, true}) {
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (obstacles[k].dynamic != moving || side[k] == 0) continue;
      const ObstacleSlice sl = table.slice(k, i, fp);
      if (!sl.overlaps) continue;
      const double grow = fp.half_l + spec.buffer;
      double new_lo = lo, new_hi = hi;
      if (side[k] > 0) {
        new_lo = std::max(lo, sl.hi + grow);
      } else {
        new_hi = std::min(hi, sl.lo - grow);
      }
      if (moving && new_lo > new_hi) continue;
      lo = new_lo;
      hi = new_hi;
    }
  }
}

// Station 0 is the start state, fixed by the QP whatever its bounds; beyond it, stop at the
// first station with no room.
void stop_where_blocked(Corridor& cor) {
  for (std::size_t i = 1; i < cor.s.size(); ++i) {
    if (cor.l_min[i] > cor.l_max[i]) {
      cor.blocked_at = static_cast<int>(i);
      cor.s.resize(i);
      cor.l_min.resize(i);
      cor.l_max.resize(i);
      cor.passed_right.resize(i);
      cor.passed_left.resize(i);
      break;
    }
  }
}

}  // namespace

double outer_overhang(double kappa, double edge_l, double half_len) {
  if (kappa == 0.0) return 0.0;
  // The outer edge's radius: the centre of curvature is at l = 1 / kappa.
  const double r = kappa > 0.0 ? 1.0 / kappa - edge_l : edge_l - 1.0 / kappa;
  if (!(r > half_len)) return std::numeric_limits<double>::infinity();
  // R - sqrt(R^2 - a^2), written so that it does not cancel on a gentle curve.
  return half_len * half_len / (r + std::sqrt(r * r - half_len * half_len));
}

Corridor build_corridor(const PotentialField& field, const DpPath& dp, const CorridorSpec& spec) {
  Corridor cor;
  const auto& obstacles = field.obstacles();
  const std::size_t n = spec.stations.size();
  // The ego straight along the road (issue 14): the coarse DP path's heading is steeper than
  // the QP's path will be, and the footprint at that heading shut the band out beside
  // obstacles.
  const std::vector<Footprint> ego(n, footprint_at(0.0, spec.ego_length, spec.ego_width));

  const FootprintTable table(obstacles, spec,
                             ego.empty() ? 0.0 : ego[0].half_s + std::max(0.0, spec.band_lead));
  cor.side = obstacle_sides(obstacles, table, dp, spec, ego);
  PassedSides passed = passed_obstacles(obstacles, table, cor.side, spec, ego);
  const LateralBand touched = lanes_touched(field, dp, spec, ego);
  LateralBand band = within_lane_window(spec, touched);
  shut_lane_left(spec, touched, band);
  admit_safe_band(field, spec, ego, passed, band);
  gate_goal(dp, spec, ego, band);
  cor.passed_right = std::move(passed.right);
  cor.passed_left = std::move(passed.left);

  cor.s = spec.stations;
  cor.l_min.resize(n);
  cor.l_max.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    free_interval(obstacles, table, cor.side, spec, band, i, ego[i], cor.l_min[i], cor.l_max[i]);
  }
  stop_where_blocked(cor);
  return cor;
}

}  // namespace apfplan
