#pragma once

#include <array>

namespace apfplan {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

/// A rectangle of the given length (along heading) and width centred at (cx, cy): a vehicle
/// or obstacle footprint.
struct OrientedBox {
  double cx = 0.0;
  double cy = 0.0;
  double heading = 0.0;
  double length = 0.0;
  double width = 0.0;

  /// Front-left, rear-left, rear-right, front-right.
  std::array<Vec2, 4> corners() const;
};

/// True when the two rectangles share any point (separating axis test).
bool boxes_intersect(const OrientedBox& a, const OrientedBox& b);

/// Least Euclidean distance between the two rectangles; 0 when they intersect.
double box_distance(const OrientedBox& a, const OrientedBox& b);

}  // namespace apfplan
