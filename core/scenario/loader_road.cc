// The road of a scenario (loader_detail.h): a reference line by segments from an origin or by
// points, the lanes' widths or edges, and the check that its Frenet frame stays regular over
// the drivable band.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "core/scenario/loader_detail.h"
#include "core/scenario/point_road.h"

namespace apfplan::loader_detail {

namespace {

Pose2 read_origin(const JsonReader& r) {
  r.check_keys({"x", "y", "heading"});
  Pose2 origin;
  origin.x = r.required_number("x", Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m"));
  origin.y = r.required_number("y", Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m"));
  origin.heading = r.required_number("heading", Bound::closed(-2.0 * kPi, 2.0 * kPi, "rad"));
  return origin;
}

RoadSegmentSpec read_segment(const JsonReader& r) {
  r.check_keys({"length", "curvature", "curvature_end"});
  RoadSegmentSpec seg;
  seg.length = r.required_number("length", Bound::above(0.0, kMaxSegmentLength, "m"));
  const Bound curvature = Bound::closed(-kMaxCurvature, kMaxCurvature, "1/m");
  seg.curvature = r.required_number("curvature", curvature);
  seg.curvature_end = r.optional_number("curvature_end", curvature, seg.curvature);
  return seg;
}

// The Frenet frame of the reference line is regular (one foot of the perpendicular, l'
// defined) only where 1 - kappa l > 0; the whole drivable band must satisfy it.
void check_band_regular(const JsonReader& segments, const RoadSpec& road) {
  const double reach = std::max(std::abs(road.l_lb()), std::abs(road.l_ub()));
  for (std::size_t i = 0; i < road.segments.size(); ++i) {
    const JsonReader seg = segments.element(i);
    const RoadSegmentSpec& spec = road.segments[i];
    for (const auto& [key, kappa] :
         {std::pair<std::string_view, double>{"curvature", spec.curvature},
          {"curvature_end", spec.curvature_end}}) {
      if (std::abs(kappa) * reach >= 1.0) {
        seg.fail_at(key, "the drivable band reaches " + format_number(reach) +
                             " m from the reference line, so |curvature| must be < " +
                             format_number(1.0 / reach) + " 1/m for a regular Frenet frame (got " +
                             format_number(kappa) + ")");
      }
    }
  }
}

std::vector<std::array<double, 2>> read_reference_points(const JsonReader& r) {
  const std::size_t n = r.size();
  if (n < 2) r.fail("must have at least 2 [x, y] points (got " + std::to_string(n) + ")");
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " points");
  std::vector<std::array<double, 2>> points;
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader w = r.element(i);
    const std::array<double, 2> p = read_xy(w);
    if (i > 0) {
      const auto& q = points.back();
      const double d = std::hypot(p[0] - q[0], p[1] - q[1]);
      if (d < kMinPointSpacing) {
        w.fail("repeats point " + std::to_string(i - 1) + " (" + format_number(d) +
               " m apart; points must be >= " + format_number(kMinPointSpacing) + " m apart)");
      }
      if (i > 1) {
        const auto& o = points[points.size() - 2];
        const double dot = (q[0] - o[0]) * (p[0] - q[0]) + (q[1] - o[1]) * (p[1] - q[1]);
        if (dot <= 0.0) {
          const double turn = std::abs(std::remainder(
              std::atan2(p[1] - q[1], p[0] - q[0]) - std::atan2(q[1] - o[1], q[0] - o[0]), 2 * kPi));
          w.fail("turns back: the polyline's direction changes by " +
                 format_number(turn * 180.0 / kPi) + " deg at point " + std::to_string(i - 1) +
                 " (at most 90 deg between consecutive segments)");
        }
      }
      total += d;
    }
    points.push_back(p);
  }
  if (total > kMaxRoadLength) {
    r.fail("total length must be <= " + format_number(kMaxRoadLength) + " m (got " +
           format_number(total) + ")");
  }
  return points;
}

std::vector<SpeedLimitSample> read_speed_limits(const JsonReader& r) {
  const std::size_t n = r.size();
  if (n == 0) r.fail("must have at least one {s, v} sample (got an empty array)");
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " samples");
  std::vector<SpeedLimitSample> out;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader e = r.element(i);
    e.check_keys({"s", "v"});
    SpeedLimitSample sample;
    const JsonReader s_value = e.required("s");
    sample.s = s_value.number(Bound::closed(0.0, kMaxRoadLength, "m"));
    if (!out.empty() && !(sample.s > out.back().s)) {
      s_value.fail("stations must increase strictly: must be > " + format_number(out.back().s) +
                   " m, the previous sample's (got " + format_number(sample.s) + ")");
    }
    sample.v = e.required_number("v", Bound::above(0.0, kMaxSpeed, "m/s"));
    out.push_back(sample);
  }
  return out;
}

std::vector<LaneEdgeSample> read_lane_edges(const JsonReader& r, const RoadSpec& road) {
  const std::size_t n = r.size();
  if (n == 0) r.fail("must have at least one {s, l} sample (got an empty array)");
  if (n > kMaxPoints) r.fail("must have at most " + std::to_string(kMaxPoints) + " samples");
  const std::size_t count = static_cast<std::size_t>(road.lanes_left + road.lanes_right) + 2;
  std::vector<LaneEdgeSample> samples;
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader e = r.element(i);
    e.check_keys({"s", "l"});
    LaneEdgeSample sample;
    const JsonReader s_value = e.required("s");
    // Stations past the line's end are allowed (a point road's length is known only after
    // smoothing); the edges are linear between samples and held beyond the last.
    sample.s = s_value.number(Bound::closed(0.0, kMaxRoadLength, "m"));
    if (!samples.empty() && !(sample.s > samples.back().s)) {
      s_value.fail("stations must increase strictly: must be > " + format_number(samples.back().s) +
                   " m, the previous sample's (got " + format_number(sample.s) + ")");
    }
    const JsonReader l = e.required("l");
    if (!l.json().is_array() || l.json().size() != count) {
      l.fail("must be an array of " + std::to_string(count) +
             " edges (lanes_right + lanes_left + 2: road edges and lane lines, right to left) (got " +
             (l.json().is_array() ? std::to_string(l.json().size()) + " values"
                                  : scenario_json::describe(l.json())) +
             ")");
    }
    for (std::size_t k = 0; k < count; ++k) {
      const JsonReader v = l.element(k);
      sample.l.push_back(v.number(Bound::closed(-kMaxObstacleOffset, kMaxObstacleOffset, "m")));
      // Two edges may coincide: a lane that begins or ends along the road has no width there.
      if (k > 0 && !(sample.l[k] >= sample.l[k - 1])) {
        v.fail("edges must not decrease from right to left: must be >= " + format_number(sample.l[k - 1]) +
               " m (got " + format_number(sample.l[k]) + ")");
      }
    }
    const auto ego_lane = static_cast<std::size_t>(road.lanes_right);
    if (!(sample.l[ego_lane] < 0.0 && sample.l[ego_lane + 1] > 0.0)) {
      l.fail("the reference line must lie inside the ego lane: edges " + std::to_string(ego_lane) +
             " and " + std::to_string(ego_lane + 1) + " must be < 0 and > 0 m (got " +
             format_number(sample.l[ego_lane]) + " and " + format_number(sample.l[ego_lane + 1]) + ")");
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

// A road with lane_edges or given by points: the Frenet frame sampled every 0.25 m must stay
// regular over the band there (kMinFrenetScale); the error points at the reference point (or
// lane-edge sample) nearest to where it is not.
void check_band_regular_sampled(const JsonReader& road_reader, const RoadSpec& road,
                                const ReferenceLine& line) {
  const double step = 0.25;
  const auto n = static_cast<std::size_t>(std::ceil(line.length() / step));
  for (std::size_t k = 0; k <= n; ++k) {
    const double s = std::min(line.length(), static_cast<double>(k) * step);
    const RefPoint p = line.at(s);
    const std::vector<double> edges = road.edges_at(s);
    // The frame folds on the inside of the turn only: the edge on the curvature's side.
    const double reach = p.kappa > 0.0 ? std::max(edges.back(), 0.0) : std::max(-edges.front(), 0.0);
    if (1.0 - std::abs(p.kappa) * reach >= kMinFrenetScale) continue;
    std::string where;
    std::size_t nearest = 0;
    JsonReader at = road_reader;
    if (!road.reference_points.empty()) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < road.reference_points.size(); ++i) {
        const double d = std::hypot(road.reference_points[i][0] - p.x, road.reference_points[i][1] - p.y);
        if (d < best) {
          best = d;
          nearest = i;
        }
      }
      at = road_reader.required("reference_points").element(nearest);
      where = "the line through these points";
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < road.lane_edges.size(); ++i) {
        if (std::abs(road.lane_edges[i].s - s) < best) {
          best = std::abs(road.lane_edges[i].s - s);
          nearest = i;
        }
      }
      at = road_reader.required("lane_edges").element(nearest);
      where = "the reference line";
    }
    at.fail("curvature too high for the band: " + where + " curves by " + format_number(p.kappa) +
            " 1/m at s = " + format_number(s) + " m, where the band reaches " + format_number(reach) +
            " m from it; 1 - |curvature| reach must be >= " + format_number(kMinFrenetScale) +
            " for a regular Frenet frame (got " + format_number(1.0 - std::abs(p.kappa) * reach) + ")");
  }
}

}  // namespace

std::array<double, 2> read_xy(const JsonReader& w) {
  if (!w.json().is_array() || w.json().size() != 2) {
    w.fail("must be an array [x, y] of two numbers (got " +
           (w.json().is_array() ? "an array of " + std::to_string(w.json().size())
                                : scenario_json::describe(w.json())) +
           ")");
  }
  const Bound coordinate = Bound::closed(-kMaxCoordinate, kMaxCoordinate, "m");
  return {w.element(0).number(coordinate), w.element(1).number(coordinate)};
}

RoadSpec read_road(const JsonReader& r, ReferenceLine& line) {
  r.check_keys({"origin", "segments", "reference_points", "reference_tolerance", "lane_width",
                "lane_edges", "lanes_left", "lanes_right", "oncoming_left", "oncoming_right",
                "speed_limits", "ends"});
  RoadSpec road;
  const bool by_points = r.has("reference_points");
  if (by_points && r.has("segments")) {
    r.fail_at("segments", "give either segments (with origin) or reference_points, not both");
  }
  if (by_points && r.has("origin")) {
    r.fail_at("origin", "only with segments: reference_points are absolute positions");
  }
  if (!by_points && r.has("reference_tolerance")) {
    r.fail_at("reference_tolerance", "only with reference_points");
  }
  if (!by_points && !r.has("segments")) {
    r.fail("missing required key 'segments' (or 'reference_points', a polyline of [x, y])");
  }
  road.lanes_left = r.required_integer("lanes_left", 0, kMaxLanesPerSide);
  road.lanes_right = r.required_integer("lanes_right", 0, kMaxLanesPerSide);
  road.oncoming_left = r.optional_integer("oncoming_left", 0, road.lanes_left, 0);
  road.oncoming_right = r.optional_integer("oncoming_right", 0, road.lanes_right, 0);
  if (r.has("speed_limits")) road.speed_limits = read_speed_limits(r.required("speed_limits"));
  if (const auto ends = r.optional("ends")) {
    if (!ends->json().is_boolean()) {
      ends->fail("must be true or false (got " + scenario_json::describe(ends->json()) + ")");
    }
    road.ends = ends->json().get<bool>();
  }
  if (by_points) {
    const JsonReader points = r.required("reference_points");
    road.reference_points = read_reference_points(points);
    road.reference_tolerance = r.optional_number(
        "reference_tolerance", Bound::closed(kMinReferenceTolerance, kMaxReferenceTolerance, "m"),
        kPointRoadMaxDeviation);
    auto built = smooth_reference_points(road.reference_points, road.reference_tolerance);
    if (!built) points.fail(built.error().message);
    line = std::move(built).value();
  } else {
    road.origin = read_origin(r.required("origin"));
    const JsonReader segments = r.required("segments");
    if (segments.size() == 0) segments.fail("must have at least one segment (got an empty array)");
    double total = 0.0;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      road.segments.push_back(read_segment(segments.element(i)));
      total += road.segments.back().length;
    }
    if (total > kMaxRoadLength) {
      segments.fail("total length must be <= " + format_number(kMaxRoadLength) + " m (got " +
                    format_number(total) + ")");
    }
    auto built = ReferenceLine::build(road.origin, road.segments);
    if (!built) segments.fail(built.error().message);
    line = std::move(built).value();
  }
  if (r.has("lane_edges")) {
    if (r.has("lane_width")) {
      r.fail_at("lane_width", "give either lane_width or lane_edges, not both");
    }
    road.lane_edges = read_lane_edges(r.required("lane_edges"), road);
    road.lane_width = std::numeric_limits<double>::infinity();
    for (const LaneEdgeSample& e : road.lane_edges) {
      for (std::size_t k = 0; k + 1 < e.l.size(); ++k) {
        road.lane_width = std::min(road.lane_width, e.l[k + 1] - e.l[k]);
      }
    }
  } else {
    road.lane_width = r.required_number("lane_width", Bound::above(0.0, kMaxLaneWidth, "m"));
  }
  if (!by_points && !road.varying_width()) {
    check_band_regular(r.required("segments"), road);
  } else {
    check_band_regular_sampled(r, road, line);
  }
  return road;
}

}  // namespace apfplan::loader_detail
