// The road of the imported document (importer_detail.h): the route's centre line as reference
// points and the smoothed line through them, and the lane edges beside the route along it.

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/commonroad/importer_detail.h"
#include "core/geometry/frenet.h"
#include "core/scenario/point_road.h"

namespace apfplan::importer_detail {

namespace {

// Centre-line points closer than this to the last one kept are dropped: map polylines come
// with near-duplicate vertices (NGSIM US-101: 1.4 cm apart) that carry no shape.
constexpr double kThinSpacing = 0.5;  // [m]
// Lane edges are sampled along the smoothed line this often.
constexpr double kEdgeSpacing = 1.0;  // [m]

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

// Each edge's bound polylines (one per route lanelet), projected onto the line; the edges
// right to left: the right lanes' right bounds, the route's two bounds, the left lanes' left
// bounds.
std::vector<EdgeSamples> project_edges(const Route& route, const ReferenceLine& line) {
  const std::size_t lanes_left = route.lanes_left, lanes_right = route.lanes_right;
  const std::size_t edge_count = lanes_left + lanes_right + 2;
  std::vector<EdgeSamples> edge_sl(edge_count);
  for (std::size_t i = 0; i < route.lanelets.size(); ++i) {
    std::vector<const Polyline*> bounds(edge_count);
    bounds[lanes_right] = &route.lanelets[i]->right;
    bounds[lanes_right + 1] = &route.lanelets[i]->left;
    for (std::size_t k = 0; k < lanes_right; ++k) bounds[lanes_right - 1 - k] = &route.rights[i][k]->right;
    for (std::size_t k = 0; k < lanes_left; ++k) bounds[lanes_right + 2 + k] = &route.lefts[i][k]->left;
    for (std::size_t e = 0; e < edge_count; ++e) {
      for (const auto& p : *bounds[e]) {
        double s = 0.0, l = 0.0;
        xy_to_frenet(line, p[0], p[1], s, l);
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
  for (const Lanelet* l : route.lanelets) {
    for (const auto& p : l->centre) {
      if (!centre.empty() && std::hypot(p[0] - centre.back()[0], p[1] - centre.back()[1]) < 1e-6) continue;
      centre.push_back(p);
    }
  }
  Polyline reference = thin(centre);
  auto line_result = smooth_reference_points(reference);
  if (!line_result) fail(route.lanelets.front()->node, "the route's centre line: " + line_result.error().message);
  return {std::move(reference), std::move(line_result).value()};
}

nlohmann::json lane_edges(const Route& route, const ReferenceLine& line) {
  const std::vector<EdgeSamples> edge_sl = project_edges(route, line);
  nlohmann::json edges = nlohmann::json::array();
  const auto stations = static_cast<std::size_t>(std::ceil(line.length() / kEdgeSpacing));
  for (std::size_t k = 0; k <= stations; ++k) {
    const double s = std::min(line.length(), static_cast<double>(k) * kEdgeSpacing);
    nlohmann::json l = nlohmann::json::array();
    for (const auto& samples : edge_sl) l.push_back(edge_at(samples, s));
    edges.push_back({{"s", s}, {"l", l}});
  }
  return edges;
}

}  // namespace apfplan::importer_detail
