#include "core/scenario/point_road.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/csv.h"
#include "core/params/registry.h"
#include "core/solver/piecewise_jerk.h"

namespace apfplan {

namespace {

// The start state of the QP (fixed exactly by the piecewise-jerk problem): value, slope and
// second derivative of a least-squares parabola through the knots of the first few metres, so
// that neither the first point's noise nor a curve at the start bends the line.
constexpr double kStartFitReach = 5.0;  // [m]
// Weights of the smoothing QP: the second derivative (curvature, for |r'| = 1) against the
// third (its rate) and a light pull to the polyline where the deviation bound is slack.
constexpr double kWeightCurvature = 1.0;
constexpr double kWeightCurvatureRate = 1.0;
constexpr double kWeightPull = 1e-3;

std::array<double, 3> fit_start(const std::vector<double>& u, const std::vector<double>& v) {
  std::size_t m = 0;
  while (m < u.size() && u[m] <= kStartFitReach + 1e-9) ++m;
  m = std::clamp<std::size_t>(m, std::min<std::size_t>(3, u.size()), u.size());
  Eigen::MatrixXd a(static_cast<Eigen::Index>(m), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(m));
  for (std::size_t i = 0; i < m; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = 1.0;
    a(r, 1) = u[i];
    a(r, 2) = u[i] * u[i];
    b(r) = v[i];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  return {c(0), c(1), 2.0 * c(2)};
}

Result<std::vector<double>> smooth_axis(const std::vector<double>& u, const std::vector<double>& v,
                                        double du, double tolerance, QpSolver& solver) {
  PiecewiseJerkSpec spec;
  spec.n = static_cast<int>(u.size());
  spec.delta = du;
  spec.init = fit_start(u, v);
  const double inf = std::numeric_limits<double>::infinity();
  spec.x_lower.resize(u.size());
  spec.x_upper.resize(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    spec.x_lower[i] = v[i] - tolerance;
    spec.x_upper[i] = v[i] + tolerance;
  }
  spec.dx_lower.assign(u.size(), -inf);
  spec.dx_upper.assign(u.size(), inf);
  spec.ddx_lower.assign(u.size(), -inf);
  spec.ddx_upper.assign(u.size(), inf);
  spec.dddx_max = inf;
  spec.x_ref = v;
  spec.w_x_ref.assign(u.size(), kWeightPull);
  spec.w_ddx = kWeightCurvature;
  spec.w_dddx = kWeightCurvatureRate;
  const QpSolution sol = solver.solve(build_piecewise_jerk_qp(spec), nullptr);
  if (sol.status != QpStatus::kOptimal) {
    return Error{"smoothing the reference points failed (QP " + std::string(to_string(sol.status)) +
                 "): the points bend too sharply to be followed within " +
                 format_number(tolerance) + " m"};
  }
  const PiecewiseJerkSolution out = unpack_piecewise_jerk(spec, sol.x);
  std::vector<double> result = out.ddx;
  result.insert(result.begin(), {spec.init[0], spec.init[1]});
  return result;
}

// Distance from p to the segment a-b.
double segment_distance(double px, double py, const std::array<double, 2>& a,
                        const std::array<double, 2>& b) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double len2 = ex * ex + ey * ey;
  const double f = len2 > 0.0 ? std::clamp(((px - a[0]) * ex + (py - a[1]) * ey) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - a[0] - f * ex, py - a[1] - f * ey);
}

}  // namespace

Result<ReferenceLine> smooth_reference_points(const std::vector<std::array<double, 2>>& points,
                                              double tolerance) {
  if (points.size() < 2) return Error{"needs at least 2 points"};
  // Chord length along the polyline, in a frame at the first point (the QP works near 0).
  const double ox = points.front()[0], oy = points.front()[1];
  std::vector<double> chord(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double d = std::hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1]);
    if (!(d > 0.0)) return Error{"point " + std::to_string(i) + " repeats the one before"};
    chord[i] = chord[i - 1] + d;
  }
  const double total = chord.back();
  const auto intervals =
      std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(total / kPointRoadKnotSpacing)));
  const double du = total / static_cast<double>(intervals);
  std::vector<double> u(intervals + 1), x(intervals + 1), y(intervals + 1);
  std::size_t seg = 0;
  for (std::size_t k = 0; k <= intervals; ++k) {
    u[k] = k == intervals ? total : du * static_cast<double>(k);
    while (seg + 2 < points.size() && chord[seg + 1] < u[k]) ++seg;
    const double f = std::clamp((u[k] - chord[seg]) / (chord[seg + 1] - chord[seg]), 0.0, 1.0);
    x[k] = points[seg][0] - ox + f * (points[seg + 1][0] - points[seg][0]);
    y[k] = points[seg][1] - oy + f * (points[seg + 1][1] - points[seg][1]);
  }
  const auto solver = make_qp_solver(QpBackend::kIpm, default_params().solver);
  auto sx = smooth_axis(u, x, du, tolerance, *solver);
  if (!sx) return sx.error();
  auto sy = smooth_axis(u, y, du, tolerance, *solver);
  if (!sy) return sy.error();
  CubicCurve curve;
  curve.du = du;
  curve.x0 = (*sx)[0] + ox;
  curve.dx0 = (*sx)[1];
  curve.y0 = (*sy)[0] + oy;
  curve.dy0 = (*sy)[1];
  curve.ddx.assign(sx->begin() + 2, sx->end());
  curve.ddy.assign(sy->begin() + 2, sy->end());
  return ReferenceLine::from_curve(curve);
}

double max_distance_to_polyline(const ReferenceLine& line,
                                const std::vector<std::array<double, 2>>& points, double step) {
  double worst = 0.0;
  std::size_t near = 0;  // the nearest segment moves forward along the line
  const auto n = static_cast<std::size_t>(std::ceil(line.length() / step));
  for (std::size_t k = 0; k <= n; ++k) {
    const RefPoint p = line.at(std::min(line.length(), static_cast<double>(k) * step));
    double best = std::numeric_limits<double>::infinity();
    const std::size_t lo = near > 20 ? near - 20 : 0;
    for (std::size_t i = lo; i + 1 < points.size(); ++i) {
      const double d = segment_distance(p.x, p.y, points[i], points[i + 1]);
      if (d < best) {
        best = d;
        near = i;
      }
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace apfplan
