// The road of the imported document (importer_detail.h): the route's centre line as reference
// points and the smoothed line through them, and the lane edges beside the route along it.

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "core/commonroad/importer_detail.h"
#include "core/geometry/frenet.h"
#include "core/scenario/point_road.h"

namespace apfplan::importer_detail {

namespace {

// Centre-line points closer than this to the last one kept are dropped: map polylines come
// with near-duplicate vertices (NGSIM US-101: 1.4 cm apart) that carry no shape.
constexpr double kThinSpacing = 0.5;  // [m]
// Lane edges are sampled along the smoothed line this often, as often as the bounds are
// projected: linear between stations 1 m apart, an edge cut a bound that bends between them by
// its chord (up to 4.6 mm beyond the lanelet on USA_US101-5_1, found apart from the tool by
// tools/solution_check.py).
constexpr double kEdgeSpacing = 0.25;  // [m]
// The bounds are projected at points at most this far apart (below the edges' spacing) [m].
constexpr double kBoundStep = 0.25;
// Lanes on the inside of a turn reach at most kFoldMargin / |kappa| from the line.
constexpr double kFoldMargin = 0.75;

using EdgeSamples = std::vector<std::array<double, 2>>;  // (s, l), by s

Polyline thin(const Polyline& in) {
  Polyline out;
  for (const auto& p : in) {
    if (!out.empty() && std::hypot(p[0] - out.back()[0], p[1] - out.back()[1]) < kThinSpacing) continue;
    out.push_back(p);
  }
  // Keep the true end: it replaces the last kept point when that is too close.
  if (out.size() >= 2 && (out.back() != in.back())) {
    if (std::hypot(in.back()[0] - out.back()[0], in.back()[1] - out.back()[1]) < kThinSpacing) out.pop_back();
    out.push_back(in.back());
  }
  return out;
}

// A lane's far bound beside a spine lanelet; `own` false when the lane is not there and the
// bound inside it stands in (the lane has no width there).
struct SideBound {
  const Polyline* bound = nullptr;
  bool own = true;
};

// The far bounds of one side's lanes beside a spine lanelet, nearest first: same-direction
// lanes then oncoming ones, `same` and `oncoming` of them (the road's most on that side).
std::vector<SideBound> side_bounds(const Lanelet& spine, const std::vector<SideLane>& lanes, bool left,
                                   std::size_t same, std::size_t oncoming) {
  std::vector<SideBound> out;
  const Polyline* inner = left ? &spine.left : &spine.right;
  std::size_t k = 0;
  for (std::size_t j = 0; j < same + oncoming; ++j) {
    const bool want_oncoming = j >= same;
    SideBound b{out.empty() ? inner : out.back().bound, false};
    if (k < lanes.size() && lanes[k].oncoming == want_oncoming) {
      const Lanelet& l = *lanes[k].lanelet;
      // A lane driven the spine's way has its far bound on the spine's side; an oncoming one,
      // mirrored, on the other.
      b = {(left != lanes[k].oncoming) ? &l.left : &l.right, true};
      ++k;
    }
    out.push_back(b);
  }
  return out;
}

// The polyline with points inserted so that none of its pieces is longer than `step`: between
// two vertices far apart a straight piece is not linear in s and l of a line that bends (on
// USA_US101-5_1 that put the recorded start's footprint 6 mm beyond an edge it is 5 mm inside).
Polyline densified(const Polyline& in, double step) {
  Polyline out;
  for (std::size_t j = 0; j + 1 < in.size(); ++j) {
    const double dx = in[j + 1][0] - in[j][0], dy = in[j + 1][1] - in[j][1];
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / step)));
    for (int k = 0; k < pieces; ++k) {
      const double f = static_cast<double>(k) / static_cast<double>(pieces);
      out.push_back({in[j][0] + f * dx, in[j][1] + f * dy});
    }
  }
  if (!in.empty()) out.push_back(in.back());
  return out;
}

// Each edge's bound polylines (one per spine lanelet, the part beside it), projected onto the
// line; the edges right to left: the right lanes' far bounds (outermost first), the spine's two
// bounds, the left lanes' far bounds.
std::vector<EdgeSamples> project_edges(const Route& route, const ReferenceLine& line) {
  const std::size_t lanes_left = route.lanes_left(), lanes_right = route.lanes_right();
  const std::size_t edge_count = lanes_left + lanes_right + 2;
  std::vector<EdgeSamples> edge_sl(edge_count);
  for (std::size_t i = 0; i < route.spine.size(); ++i) {
    const Lanelet& spine = *route.spine[i];
    std::vector<SideBound> bounds(edge_count);
    bounds[lanes_right] = {&spine.right, true};
    bounds[lanes_right + 1] = {&spine.left, true};
    const auto right = side_bounds(spine, route.rights[i], false, route.same_right, route.oncoming_right);
    const auto left = side_bounds(spine, route.lefts[i], true, route.same_left, route.oncoming_left);
    for (std::size_t k = 0; k < lanes_right; ++k) bounds[lanes_right - 1 - k] = right[k];
    for (std::size_t k = 0; k < lanes_left; ++k) bounds[lanes_right + 2 + k] = left[k];
    // A bound standing in for a lane that is not there, only beside this spine lanelet: the
    // next lanelet's neighbour may be there.
    double s_from = 0.0, s_to = 0.0, l_unused = 0.0;
    xy_to_frenet(line, spine.centre.front()[0], spine.centre.front()[1], s_from, l_unused);
    xy_to_frenet(line, spine.centre.back()[0], spine.centre.back()[1], s_to, l_unused);
    for (std::size_t e = 0; e < edge_count; ++e) {
      for (const auto& p : densified(*bounds[e].bound, kBoundStep)) {
        double s = 0.0, l = 0.0;
        xy_to_frenet(line, p[0], p[1], s, l);
        if (!bounds[e].own && (s < s_from || s > s_to)) continue;
        edge_sl[e].push_back({s, l});
      }
    }
  }
  for (auto& samples : edge_sl) {
    std::stable_sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
  }
  return edge_sl;
}

double edge_at(const EdgeSamples& samples, double s) {
  auto it = std::lower_bound(samples.begin(), samples.end(), s,
                             [](const std::array<double, 2>& p, double v) { return p[0] < v; });
  if (it == samples.begin()) return samples.front()[1];
  if (it == samples.end()) return samples.back()[1];
  const auto& b = *it;
  const auto& a = *std::prev(it);
  return b[0] - a[0] > 1e-9 ? a[1] + (b[1] - a[1]) * (s - a[0]) / (b[0] - a[0]) : b[1];
}

}  // namespace

RouteLine route_line(const Route& route) {
  Polyline centre;
  for (const Lanelet* l : route.spine) {
    for (const auto& p : l->centre) {
      if (!centre.empty() && std::hypot(p[0] - centre.back()[0], p[1] - centre.back()[1]) < 1e-6) continue;
      centre.push_back(p);
    }
  }
  Polyline reference = thin(centre);
  auto line_result = smooth_reference_points(reference, kMapReferenceTolerance);
  if (!line_result) fail(route.spine.front()->node, "the route's centre line: " + line_result.error().message);
  return {std::move(reference), std::move(line_result).value()};
}

nlohmann::json lane_edges(const Route& route, const ReferenceLine& line) {
  const std::vector<EdgeSamples> edge_sl = project_edges(route, line);
  nlohmann::json edges = nlohmann::json::array();
  const auto stations = static_cast<std::size_t>(std::ceil(line.length() / kEdgeSpacing));
  for (std::size_t k = 0; k <= stations; ++k) {
    const double s = std::min(line.length(), static_cast<double>(k) * kEdgeSpacing);
    nlohmann::json l = nlohmann::json::array();
    double previous = -std::numeric_limits<double>::infinity();
    // On the inside of a sharp turn the lanes beside the spine end where the Frenet frame would
    // fold (1 - kappa l must stay >= 0.2, the loader's kMinFrenetScale; kept at 0.25 here): an
    // intersection's turn is the road's edge there, not its far lanes.
    // The sharpest turn each way within a spacing of the station (the edges are linear between
    // stations, the curvature is not).
    double kappa_left = 0.0, kappa_right = 0.0;
    for (double ds = -kEdgeSpacing; ds <= kEdgeSpacing + 1e-9; ds += 0.125 * kEdgeSpacing) {
      const double kappa = line.at(std::clamp(s + ds, 0.0, line.length())).kappa;
      kappa_left = std::max(kappa_left, kappa);
      kappa_right = std::max(kappa_right, -kappa);
    }
    const double inf = std::numeric_limits<double>::infinity();
    const double reach_left = kappa_left > 1e-9 ? kFoldMargin / kappa_left : inf;
    const double reach_right = kappa_right > 1e-9 ? kFoldMargin / kappa_right : inf;
    for (const auto& samples : edge_sl) {
      // An empty edge has no samples (a spine shorter than the spacing); the rounding of two
      // projections of one bound must not make a lane of no width negative.
      double v = samples.empty() ? previous : edge_at(samples, s);
      v = std::clamp(v, -reach_right, reach_left);
      v = std::max(previous, v);
      l.push_back(v);
      previous = v;
    }
    edges.push_back({{"s", s}, {"l", l}});
  }
  return edges;
}

}  // namespace apfplan::importer_detail
