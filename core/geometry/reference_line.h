#pragma once

#include <vector>

#include "core/common/result.h"

namespace apfplan {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  ///< [rad]
};

/// One piece of the reference line: an arc (curvature_end == curvature, 0 for a straight) or
/// a clothoid whose curvature changes linearly from `curvature` to `curvature_end`.
struct RoadSegmentSpec {
  double length = 0.0;         ///< [m]
  double curvature = 0.0;      ///< at the start [1/m], positive turns left
  double curvature_end = 0.0;  ///< at the end [1/m]
};

/// A plane curve given as two piecewise-cubic functions x(u), y(u) on knots u_k = k du,
/// k = 0..n-1: the start values and first derivatives, and the second derivative at every
/// knot; between knots the third derivative is constant (the shape of a piecewise-jerk QP's
/// solution). The rest of the curve follows by exact integration, so it is C2 by construction.
/// u need not be arc length; ReferenceLine::from_curve re-parameterises by arc length.
struct CubicCurve {
  double du = 0.0;  ///< knot spacing [m], > 0
  double x0 = 0.0, dx0 = 0.0, y0 = 0.0, dy0 = 0.0;
  std::vector<double> ddx, ddy;  ///< second derivatives at the knots, n >= 2 each
};

/// The reference line at arc length s.
struct RefPoint {
  double s = 0.0;
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  ///< tangent direction [rad]
  double kappa = 0.0;    ///< curvature [1/m]
  double dkappa = 0.0;   ///< d kappa / ds [1/m^2]
};

/// The ego-lane centre line laid from an origin as a chain of arc and clothoid segments,
/// evaluated exactly (closed form for arcs, Gauss-Legendre quadrature over at most 1 m for
/// clothoids), so that Frenet round trips hold to 1e-9. Beyond its ends the line continues as
/// straight lines along the end tangents, so that points slightly outside still project.
class ReferenceLine {
 public:
  /// Fails when there is no segment or a length is not positive and finite.
  static Result<ReferenceLine> build(const Pose2& origin,
                                     const std::vector<RoadSegmentSpec>& segments);

  /// The line along a cubic curve (a road given by points, smoothed: core/scenario/point_road.h),
  /// parameterised by arc length (Gauss-Legendre per knot interval, Newton for u(s)), with
  /// heading, curvature and dkappa/ds from the curve's derivatives; heading and curvature are
  /// continuous, dkappa/ds is piecewise continuous. Fails on a degenerate curve (a zero
  /// tangent, non-finite values, sizes).
  static Result<ReferenceLine> from_curve(const CubicCurve& curve);

  double length() const { return length_; }
  RefPoint at(double s) const;

  /// Arc length of the foot of the perpendicular from (x, y): the nearest such foot. The
  /// result may lie outside [0, length()] on the straight extensions.
  double project(double x, double y) const;

  /// Largest |curvature| over the line [1/m].
  double max_abs_curvature() const { return max_abs_kappa_; }

 private:
  struct Segment {
    double s0 = 0.0, length = 0.0;
    double x0 = 0.0, y0 = 0.0, heading0 = 0.0;
    double kappa0 = 0.0, dkappa = 0.0;
    // Clothoids only: positions at knots every kKnotSpacing from the segment start.
    std::vector<double> knot_x, knot_y;
  };
  static constexpr double kKnotSpacing = 1.0;     // [m]
  static constexpr double kCoarseSpacing = 0.25;  // [m] for the projection's first guess

  // A cubic curve's knots: position, derivatives and the constant third derivative up to the
  // next knot, the arc length and (unwrapped) heading at the knot.
  struct CurveKnot {
    double x = 0.0, dx = 0.0, ddx = 0.0, jx = 0.0;
    double y = 0.0, dy = 0.0, ddy = 0.0, jy = 0.0;
    double s = 0.0, heading = 0.0;
  };

  static void position_on(const Segment& seg, double u, double& x, double& y);
  RefPoint curve_at(double s) const;
  void sample_coarse();
  const Segment& segment_at(double s) const;
  double foot_residual(double s, double x, double y) const;

  std::vector<Segment> segments_;  // empty for a curve line
  std::vector<CurveKnot> knots_;   // empty for a segment line
  double du_ = 0.0;
  std::vector<double> coarse_x_, coarse_y_;  // samples every kCoarseSpacing over [0, length]
  // The coarse samples in runs of kChunk, each run's bounding box: the nearest sample is found
  // without measuring to the runs that cannot hold it.
  static constexpr std::size_t kChunk = 32;
  struct ChunkBox {
    double x_lo, x_hi, y_lo, y_hi;
  };
  std::vector<ChunkBox> chunks_;
  std::size_t nearest_coarse(double x, double y) const;
  double length_ = 0.0;
  double max_abs_kappa_ = 0.0;
};

}  // namespace apfplan
