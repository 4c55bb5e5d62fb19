#include "core/geometry/box.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

std::array<Vec2, 4> OrientedBox::corners() const {
  const double c = std::cos(heading), s = std::sin(heading);
  const double hl = 0.5 * length, hw = 0.5 * width;
  auto corner = [&](double lon, double lat) {
    return Vec2{cx + lon * c - lat * s, cy + lon * s + lat * c};
  };
  return {corner(hl, hw), corner(-hl, hw), corner(-hl, -hw), corner(hl, -hw)};
}

namespace {

// Projections of the corners of `box` onto the axis (ax, ay): [min, max].
void project_onto(const std::array<Vec2, 4>& corners, double ax, double ay, double& lo,
                  double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const Vec2& p : corners) {
    const double d = p.x * ax + p.y * ay;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0.0 ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = p.x - (a.x + t * ex), dy = p.y - (a.y + t * ey);
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

bool boxes_intersect(const OrientedBox& a, const OrientedBox& b) {
  const auto ca = a.corners(), cb = b.corners();
  for (const double heading : {a.heading, b.heading}) {
    for (const double offset : {0.0, 0.5 * 3.14159265358979323846}) {
      const double ax = std::cos(heading + offset), ay = std::sin(heading + offset);
      double lo_a, hi_a, lo_b, hi_b;
      project_onto(ca, ax, ay, lo_a, hi_a);
      project_onto(cb, ax, ay, lo_b, hi_b);
      if (hi_a < lo_b || hi_b < lo_a) return false;
    }
  }
  return true;
}

double box_distance(const OrientedBox& a, const OrientedBox& b) {
  if (boxes_intersect(a, b)) return 0.0;
  // Disjoint convex polygons: the least distance is between a corner of one and an edge of
  // the other.
  const auto ca = a.corners(), cb = b.corners();
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    const Vec2& a0 = ca[static_cast<std::size_t>(i)];
    const Vec2& a1 = ca[static_cast<std::size_t>((i + 1) % 4)];
    const Vec2& b0 = cb[static_cast<std::size_t>(i)];
    const Vec2& b1 = cb[static_cast<std::size_t>((i + 1) % 4)];
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, point_segment_distance(cb[static_cast<std::size_t>(j)], a0, a1));
      best = std::min(best, point_segment_distance(ca[static_cast<std::size_t>(j)], b0, b1));
    }
  }
  return best;
}

}  // namespace apfplan
