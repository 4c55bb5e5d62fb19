#include "core/path/corridor.h"

#include <algorithm>
#include <cmath>

namespace apfplan {

namespace {

struct Footprint {  // the ego's half extents at the DP path's heading
  double half_s, half_l;
};

Footprint ego_footprint(const DpPath& dp, double s, double length, double width) {
  const double heading = std::atan(dp.eval(s, 1));
  const double c = std::cos(heading), sn = std::abs(std::sin(heading));
  return {0.5 * length * c + 0.5 * width * sn, 0.5 * length * sn + 0.5 * width * c};
}

}  // namespace

Corridor build_corridor(const PotentialField& field, const DpPath& dp, const CorridorSpec& spec) {
  Corridor cor;
  const auto& obstacles = field.obstacles();
  const std::size_t n = spec.stations.size();
  std::vector<Footprint> ego(n);
  for (std::size_t i = 0; i < n; ++i) {
    ego[i] = ego_footprint(dp, spec.stations[i], spec.ego_length, spec.ego_width);
  }

  // Each obstacle's lateral extent at each station where it overlaps the ego along s.
  struct Overlap {
    std::size_t station;
    double lo, hi;  // obstacle's lateral extent (not grown)
  };
  std::vector<std::vector<Overlap>> overlaps(obstacles.size());
  cor.side.assign(obstacles.size(), 0);
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const auto& ob = obstacles[k];
    double vote = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = spec.stations[i];
      const double t = ob.dynamic ? spec.time.at(s) : 0.0;
      const OrientedBox box = ob.sl_box(t, 0.0);
      double half_s = 0.0, half_l = 0.0;
      box_half_extents(box, half_s, half_l);
      const double gap_s = std::abs(s - box.cx) - half_s - ego[i].half_s;
      if (gap_s > 0.0) continue;
      overlaps[k].push_back({i, box.cy - half_l, box.cy + half_l});
      // Weight the vote by how deep the overlap is, so the stations beside the obstacle
      // decide rather than those where the footprints barely touch.
      vote += (dp.eval(s) >= box.cy ? 1.0 : -1.0) * (-gap_s);
    }
    if (!overlaps[k].empty()) cor.side[k] = vote >= 0.0 ? 1 : -1;
  }

  cor.s = spec.stations;
  cor.l_min.resize(n);
  cor.l_max.resize(n);
  // The lanes each station's DP footprint touches, then widened to what is touched within one
  // ego length along s, so a lane change is not squeezed at its ends.
  const std::vector<double>& edges = spec.lane_edges;
  std::vector<double> lane_lo(n, field.l_lb()), lane_hi(n, field.l_ub());
  if (edges.size() >= 2) {
    for (std::size_t i = 0; i < n; ++i) {
      const double l = dp.eval(spec.stations[i]);
      const double a = l - ego[i].half_l, b = l + ego[i].half_l;
      // The ego lane (the one holding the reference line, l = 0) always belongs to the
      // corridor: a borrowed lane is added to it, as Apollo's lane-borrow bounds do.
      lane_lo[i] = edges.back();
      lane_hi[i] = edges.front();
      for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        if (edges[k] <= 0.0 && edges[k + 1] >= 0.0) {
          lane_lo[i] = edges[k];
          lane_hi[i] = edges[k + 1];
        }
      }
      for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
        if (b > edges[k] && a < edges[k + 1]) {
          lane_lo[i] = std::min(lane_lo[i], edges[k]);
          lane_hi[i] = std::max(lane_hi[i], edges[k + 1]);
        }
      }
      if (lane_lo[i] > lane_hi[i]) {  // the footprint is off the road: the whole band
        lane_lo[i] = edges.front();
        lane_hi[i] = edges.back();
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    double band_lo = lane_lo[i], band_hi = lane_hi[i];
    const auto first = std::lower_bound(spec.stations.begin(), spec.stations.end(),
                                        spec.stations[i] - spec.ego_length);
    const auto last = std::upper_bound(spec.stations.begin(), spec.stations.end(),
                                       spec.stations[i] + spec.ego_length);
    for (auto j = static_cast<std::size_t>(first - spec.stations.begin());
         j < static_cast<std::size_t>(last - spec.stations.begin()); ++j) {
      band_lo = std::min(band_lo, lane_lo[j]);
      band_hi = std::max(band_hi, lane_hi[j]);
    }
    cor.l_min[i] = std::max(band_lo, field.l_lb()) + ego[i].half_l;
    cor.l_max[i] = std::min(band_hi, field.l_ub()) - ego[i].half_l;
  }
  // Static obstacles cut first; a moving one cuts only where room is left after the cut, since
  // where it fills the road the speed planner yields to it instead (it will have moved on).
  for (const bool moving : {false, true}) {
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (obstacles[k].dynamic != moving) continue;
      for (const Overlap& ov : overlaps[k]) {
        const std::size_t i = ov.station;
        const double grow = ego[i].half_l + spec.buffer;
        double lo = cor.l_min[i], hi = cor.l_max[i];
        if (cor.side[k] > 0) {
          lo = std::max(lo, ov.hi + grow);
        } else {
          hi = std::min(hi, ov.lo - grow);
        }
        if (moving && lo > hi) continue;
        cor.l_min[i] = lo;
        cor.l_max[i] = hi;
      }
    }
  }
  // Station 0 is the start state, fixed by the QP whatever its bounds; beyond it, stop at the
  // first station with no room.
  for (std::size_t i = 1; i < n; ++i) {
    if (cor.l_min[i] > cor.l_max[i]) {
      cor.blocked_at = static_cast<int>(i);
      cor.s.resize(i);
      cor.l_min.resize(i);
      cor.l_max.resize(i);
      break;
    }
  }
  return cor;
}

}  // namespace apfplan
