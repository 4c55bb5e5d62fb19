#include "core/path/band_guide.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfplan {

namespace {

// U'(l) and U''(l) of the walls of one obstacle at l (inside its band).
void wall_derivatives(const BandPotential& p, const BandWall& w, double l, double& d1,
                      double& d2) {
  const double gap = band_gap(w, l, p.ego_half_width);
  const double delta = gap - p.band.lo, rest = p.band.hi - gap;
  // Lower wall (Eq. 7's form in delta): dU/ddelta = -k (k_Mi/delta - 1/d0) k_Mi / delta^2.
  double low1 = 0.0, low2 = 0.0;
  const double e = w.k_mi / delta - 1.0 / p.d0;
  if (e > 0.0) {
    low1 = -p.k_band * e * w.k_mi / (delta * delta);
    low2 = p.k_band * (w.k_mi * w.k_mi / (delta * delta * delta * delta) +
                       2.0 * e * w.k_mi / (delta * delta * delta));
  }
  // Upper wall (Eq. 9's form): U = eta / (2 rest^2), rest = g_max - gap.
  const double up1 = p.eta_band / (rest * rest * rest);  // dU/dgap
  const double up2 = 3.0 * p.eta_band / (rest * rest * rest * rest);
  // dgap/dl = side, so U' picks up the side and U'' does not.
  d1 += w.side * (low1 + up1);
  d2 += low2 + up2;
}

// The open interval of l inside the wall's band.
void band_interval(const BandPotential& p, const BandWall& w, double& lo, double& hi) {
  const double a = w.edge + w.side * (p.ego_half_width + p.band.lo);
  const double b = w.edge + w.side * (p.ego_half_width + p.band.hi);
  lo = std::min(a, b);
  hi = std::max(a, b);
}

}  // namespace

BandPoint band_guide_point(const BandPotential& p, const BandWall* right, const BandWall* left,
                           double l_att, double l_min, double l_max) {
  BandPoint out;
  auto clamp_corridor = [&](double l) {
    return l_max >= l_min ? std::clamp(l, l_min, l_max) : 0.5 * (l_min + l_max);
  };
  if (right == nullptr && left == nullptr) {
    out.l = clamp_corridor(l_att);
    return out;
  }
  double a = -std::numeric_limits<double>::infinity(), b = std::numeric_limits<double>::infinity();
  for (const BandWall* w : {right, left}) {
    if (w == nullptr) continue;
    double lo = 0.0, hi = 0.0;
    band_interval(p, *w, lo, hi);
    a = std::max(a, lo);
    b = std::min(b, hi);
  }
  const double x_lo = std::max(a, l_min), x_hi = std::min(b, l_max);
  if (!(x_lo < x_hi)) {
    // The band does not fit: one obstacle, the corridor point nearest its band's middle; two,
    // halfway between them (equal gaps), in the corridor.
    double target = 0.0;
    if (right != nullptr && left != nullptr) {
      target = 0.5 * (right->edge + left->edge);
    } else {
      const BandWall& w = right != nullptr ? *right : *left;
      target = w.edge + w.side * (p.ego_half_width + p.band.mid());
    }
    out.l = clamp_corridor(target);
    return out;
  }
  out.in_band = true;
  auto derivatives = [&](double l, double& d1, double& d2) {
    d1 = p.k_att * (l - l_att);
    d2 = p.k_att;
    for (const BandWall* w : {right, left}) {
      if (w != nullptr) wall_derivatives(p, *w, l, d1, d2);
    }
  };
  // A corridor bound inside the band is a closed end: the minimum sits on it when U rises
  // from there into the interval.
  double d1 = 0.0, d2 = 0.0;
  if (l_min > a) {
    derivatives(x_lo, d1, d2);
    if (d1 >= 0.0) {
      out.l = x_lo;
      return out;
    }
  }
  if (l_max < b) {
    derivatives(x_hi, d1, d2);
    if (d1 <= 0.0) {
      out.l = x_hi;
      return out;
    }
  }
  // U' < 0 at x_lo (or -inf at an open wall end) and > 0 at x_hi: a safeguarded Newton
  // iteration inside the bracket, bisecting whenever a step would leave it.
  double lo = x_lo, hi = x_hi, x = 0.5 * (x_lo + x_hi);
  for (int it = 0; it < 100 && hi - lo > 1e-12; ++it) {
    derivatives(x, d1, d2);
    if (d1 < 0.0) {
      lo = x;
    } else if (d1 > 0.0) {
      hi = x;
    } else {
      break;
    }
    const double dx = d1 / d2;
    if (std::abs(dx) < 1e-12) break;
    const double step = x - dx;
    x = step > lo && step < hi ? step : 0.5 * (lo + hi);
  }
  out.l = x;
  return out;
}

}  // namespace apfplan
