#include "core/geometry/reference_line.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace apfplan {

namespace {

// 8-point Gauss-Legendre on [-1, 1]: exact for polynomials of degree 15, and the clothoid
// integrands cos/sin of a quadratic phase over at most 1 m are far smoother than needed.
constexpr std::array<double, 4> kGlNode = {0.1834346424956498, 0.5255324099163290,
                                           0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> kGlWeight = {0.3626837833783620, 0.3137066458778873,
                                             0.2223810344533745, 0.1012285362903763};

// sin(x)/x, accurate near 0.
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

}  // namespace

Result<ReferenceLine> ReferenceLine::build(const Pose2& origin,
                                           const std::vector<RoadSegmentSpec>& segments) {
  if (segments.empty()) return Error{"the reference line needs at least one segment"};
  ReferenceLine line;
  double s = 0.0, x = origin.x, y = origin.y, heading = origin.heading;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const RoadSegmentSpec& spec = segments[i];
    if (!(spec.length > 0.0) || !std::isfinite(spec.length)) {
      return Error{"segment " + std::to_string(i) + ": length must be > 0 m"};
    }
    Segment seg;
    seg.s0 = s;
    seg.length = spec.length;
    seg.x0 = x;
    seg.y0 = y;
    seg.heading0 = heading;
    seg.kappa0 = spec.curvature;
    seg.dkappa = (spec.curvature_end - spec.curvature) / spec.length;
    if (seg.dkappa != 0.0) {
      // Knot positions by chained quadrature, each step at most kKnotSpacing long.
      const auto knots = static_cast<std::size_t>(std::ceil(spec.length / kKnotSpacing)) + 1;
      seg.knot_x.resize(knots);
      seg.knot_y.resize(knots);
      seg.knot_x[0] = x;
      seg.knot_y[0] = y;
      for (std::size_t k = 1; k < knots; ++k) {
        const double a = static_cast<double>(k - 1) * kKnotSpacing;
        const double b = std::min(static_cast<double>(k) * kKnotSpacing, spec.length);
        const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
        double dx = 0.0, dy = 0.0;
        for (std::size_t q = 0; q < kGlNode.size(); ++q) {
          for (const double sign : {-1.0, 1.0}) {
            const double u = mid + sign * half * kGlNode[q];
            const double th = heading + seg.kappa0 * u + 0.5 * seg.dkappa * u * u;
            dx += kGlWeight[q] * std::cos(th);
            dy += kGlWeight[q] * std::sin(th);
          }
        }
        seg.knot_x[k] = seg.knot_x[k - 1] + half * dx;
        seg.knot_y[k] = seg.knot_y[k - 1] + half * dy;
      }
    }
    position_on(seg, spec.length, x, y);
    heading += seg.kappa0 * spec.length + 0.5 * seg.dkappa * spec.length * spec.length;
    s += spec.length;
    line.max_abs_kappa_ =
        std::max({line.max_abs_kappa_, std::abs(spec.curvature), std::abs(spec.curvature_end)});
    line.segments_.push_back(std::move(seg));
  }
  line.length_ = s;
  line.sample_coarse();
  return line;
}

void ReferenceLine::sample_coarse() {
  const auto samples = static_cast<std::size_t>(std::ceil(length_ / kCoarseSpacing)) + 1;
  coarse_x_.resize(samples);
  coarse_y_.resize(samples);
  for (std::size_t k = 0; k < samples; ++k) {
    const RefPoint p = at(std::min(static_cast<double>(k) * kCoarseSpacing, length_));
    coarse_x_[k] = p.x;
    coarse_y_[k] = p.y;
  }
  chunks_.clear();
  for (std::size_t first = 0; first < samples; first += kChunk) {
    const std::size_t last = std::min(samples, first + kChunk);
    const auto [x_lo, x_hi] = std::minmax_element(coarse_x_.begin() + static_cast<long>(first),
                                                  coarse_x_.begin() + static_cast<long>(last));
    const auto [y_lo, y_hi] = std::minmax_element(coarse_y_.begin() + static_cast<long>(first),
                                                  coarse_y_.begin() + static_cast<long>(last));
    chunks_.push_back({*x_lo, *x_hi, *y_lo, *y_hi});
  }
}

std::size_t ReferenceLine::nearest_coarse(double x, double y) const {
  // The first of the samples nearest to (x, y), as a scan of all of them finds it. A run whose
  // bounding box is farther than the best so far is skipped: its box's distance, rounded, is
  // no more than any of its samples' (rounding is monotone), so it holds no nearer sample and
  // no tie. The run nearest by its box is measured first, for a good best early.
  const auto box_d2 = [&](const ChunkBox& b) {
    const double dx = x < b.x_lo ? b.x_lo - x : x > b.x_hi ? x - b.x_hi : 0.0;
    const double dy = y < b.y_lo ? b.y_lo - y : y > b.y_hi ? y - b.y_hi : 0.0;
    return dx * dx + dy * dy;
  };
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto scan = [&](std::size_t c) {
    const std::size_t last = std::min(coarse_x_.size(), (c + 1) * kChunk);
    for (std::size_t k = c * kChunk; k < last; ++k) {
      const double dx = x - coarse_x_[k], dy = y - coarse_y_[k];
      const double d2 = dx * dx + dy * dy;
      if (d2 < best_d2 || (d2 == best_d2 && k < best)) {
        best_d2 = d2;
        best = k;
      }
    }
  };
  std::size_t first = 0;
  double first_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < chunks_.size(); ++c) {
    const double d2 = box_d2(chunks_[c]);
    if (d2 < first_d2) {
      first_d2 = d2;
      first = c;
    }
  }
  if (chunks_.empty()) return 0;
  scan(first);
  for (std::size_t c = 0; c < chunks_.size(); ++c) {
    if (c != first && !(box_d2(chunks_[c]) > best_d2)) scan(c);
  }
  return best;
}

namespace {

// Speed |r'(t)| of a knot interval's cubic at t from its knot.
template <class Knot>
double curve_speed(const Knot& k, double t) {
  const double dx = k.dx + k.ddx * t + 0.5 * k.jx * t * t;
  const double dy = k.dy + k.ddy * t + 0.5 * k.jy * t * t;
  return std::sqrt(dx * dx + dy * dy);  // |r'| is near 1: no overflow for hypot to guard
}

// Arc length of a knot interval's cubic over [0, t] (8-point Gauss-Legendre; the speed is
// a smooth function varying by well under 1 % over an interval of a smoothed road).
template <class Knot>
double curve_arc(const Knot& k, double t) {
  const double mid = 0.5 * t, half = 0.5 * t;
  double sum = 0.0;
  for (std::size_t q = 0; q < kGlNode.size(); ++q) {
    sum += kGlWeight[q] * (curve_speed(k, mid - half * kGlNode[q]) +
                           curve_speed(k, mid + half * kGlNode[q]));
  }
  return half * sum;
}

}  // namespace

Result<ReferenceLine> ReferenceLine::from_curve(const CubicCurve& curve) {
  const std::size_t n = curve.ddx.size();
  if (n < 2 || curve.ddy.size() != n) {
    return Error{"the curve needs at least two knots, with as many ddx as ddy values"};
  }
  if (!(curve.du > 0.0) || !std::isfinite(curve.du)) return Error{"the knot spacing must be > 0"};
  for (const double v : {curve.x0, curve.dx0, curve.y0, curve.dy0}) {
    if (!std::isfinite(v)) return Error{"the curve's start is not finite"};
  }
  ReferenceLine line;
  line.du_ = curve.du;
  line.knots_.resize(n);
  const double h = curve.du;
  double x = curve.x0, dx = curve.dx0, y = curve.y0, dy = curve.dy0, s = 0.0, heading = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    CurveKnot& knot = line.knots_[k];
    if (!std::isfinite(curve.ddx[k]) || !std::isfinite(curve.ddy[k])) {
      return Error{"knot " + std::to_string(k) + ": second derivative not finite"};
    }
    if (!(std::hypot(dx, dy) > 1e-6) || !std::isfinite(x) || !std::isfinite(y)) {
      return Error{"knot " + std::to_string(k) + ": the curve's tangent vanishes"};
    }
    knot.x = x;
    knot.dx = dx;
    knot.ddx = curve.ddx[k];
    knot.y = y;
    knot.dy = dy;
    knot.ddy = curve.ddy[k];
    const double direction = std::atan2(dy, dx);
    heading = k == 0 ? direction
                     : heading + std::remainder(direction - heading, 2.0 * std::numbers::pi);
    knot.heading = heading;
    knot.s = s;
    if (k + 1 == n) break;
    // Constant third derivative up to the next knot; position and slope by exact integration.
    knot.jx = (curve.ddx[k + 1] - curve.ddx[k]) / h;
    knot.jy = (curve.ddy[k + 1] - curve.ddy[k]) / h;
    s += curve_arc(knot, h);
    x += h * dx + h * h * (curve.ddx[k] / 3.0 + curve.ddx[k + 1] / 6.0);
    y += h * dy + h * h * (curve.ddy[k] / 3.0 + curve.ddy[k + 1] / 6.0);
    dx += 0.5 * h * (curve.ddx[k] + curve.ddx[k + 1]);
    dy += 0.5 * h * (curve.ddy[k] + curve.ddy[k + 1]);
  }
  line.length_ = s;
  // Curvature is smooth within an interval: its largest |value| from 8 points per interval.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    for (int q = 0; q < 8; ++q) {
      const double sq = line.knots_[k].s + (line.knots_[k + 1].s - line.knots_[k].s) * q / 8.0;
      line.max_abs_kappa_ = std::max(line.max_abs_kappa_, std::abs(line.curve_at(sq).kappa));
    }
  }
  line.max_abs_kappa_ = std::max(line.max_abs_kappa_, std::abs(line.curve_at(s).kappa));
  if (!std::isfinite(line.max_abs_kappa_)) return Error{"the curve's curvature is not finite"};
  line.sample_coarse();
  return line;
}

RefPoint ReferenceLine::curve_at(double s) const {
  // Knot interval holding s, then u(s) by Newton on the interval's arc length.
  auto it = std::upper_bound(knots_.begin(), knots_.end() - 1, s,
                             [](double value, const CurveKnot& k) { return value < k.s; });
  const CurveKnot& k = it == knots_.begin() ? knots_.front() : *std::prev(it);
  const bool last = &k == &knots_.back();
  const double target = s - k.s;
  double t = last ? 0.0 : std::clamp(target / curve_speed(k, 0.0), 0.0, du_);
  if (!last) {
    for (int iter = 0; iter < 20; ++iter) {
      const double g = curve_arc(k, t) - target;
      const double next = std::clamp(t - g / curve_speed(k, t), 0.0, du_);
      const bool done = std::abs(next - t) < 1e-13;
      t = next;
      if (done) break;
    }
  }
  const double dx = k.dx + k.ddx * t + 0.5 * k.jx * t * t;
  const double dy = k.dy + k.ddy * t + 0.5 * k.jy * t * t;
  const double ddx = k.ddx + k.jx * t, ddy = k.ddy + k.jy * t;
  const double speed2 = dx * dx + dy * dy, speed = std::sqrt(speed2);
  const double cross = dx * ddy - dy * ddx;
  RefPoint p;
  p.s = s;
  p.x = k.x + t * (k.dx + t * (0.5 * k.ddx + t * k.jx / 6.0));
  p.y = k.y + t * (k.dy + t * (0.5 * k.ddy + t * k.jy / 6.0));
  p.heading = k.heading + std::remainder(std::atan2(dy, dx) - k.heading, 2.0 * std::numbers::pi);
  p.kappa = cross / (speed2 * speed);
  // d kappa / du by the quotient rule, then / (ds/du).
  const double dcross = dx * k.jy - dy * k.jx;
  const double dspeed2 = 2.0 * (dx * ddx + dy * ddy);
  const double dkappa_du = dcross / (speed2 * speed) - 1.5 * cross * dspeed2 / (speed2 * speed2 * speed);
  p.dkappa = dkappa_du / speed;
  return p;
}

void ReferenceLine::position_on(const Segment& seg, double u, double& x, double& y) {
  if (seg.dkappa == 0.0) {
    // Arc: chord of length u sinc(k u / 2) at the mid heading; exact and free of cancellation.
    const double half_turn = 0.5 * seg.kappa0 * u;
    const double chord = u * sinc(half_turn);
    x = seg.x0 + chord * std::cos(seg.heading0 + half_turn);
    y = seg.y0 + chord * std::sin(seg.heading0 + half_turn);
    return;
  }
  const auto k = std::min(static_cast<std::size_t>(std::max(u, 0.0) / kKnotSpacing),
                          seg.knot_x.size() - 1);
  const double a = static_cast<double>(k) * kKnotSpacing;
  const double mid = 0.5 * (a + u), half = 0.5 * (u - a);
  double dx = 0.0, dy = 0.0;
  for (std::size_t q = 0; q < kGlNode.size(); ++q) {
    for (const double sign : {-1.0, 1.0}) {
      const double v = mid + sign * half * kGlNode[q];
      const double th = seg.heading0 + seg.kappa0 * v + 0.5 * seg.dkappa * v * v;
      dx += kGlWeight[q] * std::cos(th);
      dy += kGlWeight[q] * std::sin(th);
    }
  }
  x = seg.knot_x[k] + half * dx;
  y = seg.knot_y[k] + half * dy;
}

const ReferenceLine::Segment& ReferenceLine::segment_at(double s) const {
  // Last segment whose start is <= s.
  auto it = std::upper_bound(segments_.begin(), segments_.end(), s,
                             [](double value, const Segment& seg) { return value < seg.s0; });
  return it == segments_.begin() ? segments_.front() : *std::prev(it);
}

RefPoint ReferenceLine::at(double s) const {
  RefPoint p;
  p.s = s;
  if (s < 0.0 || s > length_) {
    // Straight extension along the end tangent.
    const bool before = s < 0.0;
    const RefPoint end = at(before ? 0.0 : length_);
    const double ds = before ? s : s - length_;
    p.x = end.x + ds * std::cos(end.heading);
    p.y = end.y + ds * std::sin(end.heading);
    p.heading = end.heading;
    return p;
  }
  if (!knots_.empty()) return curve_at(s);
  const Segment& seg = segment_at(s);
  const double u = std::clamp(s - seg.s0, 0.0, seg.length);
  position_on(seg, u, p.x, p.y);
  p.heading = seg.heading0 + seg.kappa0 * u + 0.5 * seg.dkappa * u * u;
  p.kappa = seg.kappa0 + seg.dkappa * u;
  p.dkappa = seg.dkappa;
  return p;
}

double ReferenceLine::foot_residual(double s, double x, double y) const {
  const RefPoint r = at(s);
  return (x - r.x) * std::cos(r.heading) + (y - r.y) * std::sin(r.heading);
}

double ReferenceLine::project(double x, double y) const {
  // First guess: the nearest coarse sample.
  const std::size_t best = nearest_coarse(x, y);
  const double s_guess = std::min(static_cast<double>(best) * kCoarseSpacing, length_);
  // The residual f(s) = (p - r(s)) . t(s) is decreasing through the foot (f' = -(1 - kappa l)).
  // Bracket it, growing the bracket when the guess is off (and onto the straight extensions).
  double lo = s_guess - kCoarseSpacing, hi = s_guess + kCoarseSpacing;
  double f_lo = foot_residual(lo, x, y), f_hi = foot_residual(hi, x, y);
  for (int grow = 0; grow < 60 && f_lo < 0.0; ++grow) {
    hi = lo;
    f_hi = f_lo;
    lo -= kCoarseSpacing * (1 << std::min(grow, 10));
    f_lo = foot_residual(lo, x, y);
  }
  for (int grow = 0; grow < 60 && f_hi > 0.0; ++grow) {
    lo = hi;
    f_lo = f_hi;
    hi += kCoarseSpacing * (1 << std::min(grow, 10));
    f_hi = foot_residual(hi, x, y);
  }
  // Safeguarded Newton: a Newton step where it stays inside the bracket, else bisection.
  double s = std::clamp(s_guess, lo, hi);
  for (int iter = 0; iter < 100; ++iter) {
    const RefPoint r = at(s);
    const double c = std::cos(r.heading), sn = std::sin(r.heading);
    const double dx = x - r.x, dy = y - r.y;
    const double f = dx * c + dy * sn;
    const double l = -dx * sn + dy * c;
    if (f > 0.0) {
      lo = s;
    } else {
      hi = s;
    }
    const double slope = -(1.0 - r.kappa * l);
    double next = slope < 0.0 ? s - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) < 1e-13 || hi - lo < 1e-13) return next;
    s = next;
  }
  return s;
}

}  // namespace apfplan
