#include "core/field/potential_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace apfplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance from (s, l) to the box and its gradient (unit vector away from the box); d = 0
// inside, with a zero gradient.
double box_distance_gradient(const BoxFrame& frame, double s, double l, double& gs, double& gl) {
  const OrientedBox& box = frame.box;
  const double c = frame.cos_h, sn = frame.sin_h;
  const double ds = s - box.cx, dl = l - box.cy;
  const double along = ds * c + dl * sn, across = -ds * sn + dl * c;
  const double eu = std::max(std::abs(along) - 0.5 * box.length, 0.0);
  const double ev = std::max(std::abs(across) - 0.5 * box.width, 0.0);
  const double d = std::sqrt(eu * eu + ev * ev);
  if (d <= 0.0) {
    gs = gl = 0.0;
    return 0.0;
  }
  const double gu = std::copysign(eu, along) / d, gv = std::copysign(ev, across) / d;
  gs = gu * c - gv * sn;
  gl = gu * sn + gv * c;
  return d;
}

}  // namespace

PotentialField::PotentialField(const ApfParams& params, double l_lb, double l_ub,
                               const FieldEgo& ego, std::vector<PredictedObstacle> obstacles,
                               std::vector<double> lane_edges)
    : params_(params),
      l_lb_(l_lb),
      l_ub_(l_ub),
      half_width_(0.5 * ego.width),
      lane_edges_(params.boundary == BoundaryField::kLanes ? std::move(lane_edges)
                                                           : std::vector<double>{}),
      ego_(ego),
      obstacles_(std::move(obstacles)) {
  sources_.reserve(obstacles_.size());
  for (const auto& ob : obstacles_) {
    Source src{};
    src.cos_h = std::cos(ob.heading);
    src.sin_h = std::sin(ob.heading);
    src.half_len = 0.5 * ob.length + half_width_;
    src.half_wid = 0.5 * ob.width + half_width_;
    src.rel_vs = ego.speed - ob.s_dot;
    src.rel_vl = -ob.l_dot;
    src.rel_speed = std::hypot(src.rel_vs, src.rel_vl);
    src.rel_as = ego.accel - ob.s_ddot;
    src.rel_al = -ob.l_ddot;
    src.rel_accel = std::hypot(src.rel_as, src.rel_al);
    // For a static obstacle the relative speed is the ego's (PAPER.md Eq. 6).
    src.mass_ratio = equivalent_mass(ob.mass, ob.dynamic ? src.rel_speed : ego.speed) / params.m_ref;
    src.reach_s = params.d0 + 0.5 * std::hypot(ob.length, ob.width) + half_width_;
    sources_.push_back(src);
  }
}

// Eq. 6, M_i = m_i (a v^b + c) with v in km/h: the paper's constants.
constexpr double kEq6Coefficient = 1.566e-14;  // a
constexpr double kEq6Exponent = 6.687;         // b
constexpr double kEq6Offset = 0.3345;          // c, the ratio at rest

double PotentialField::equivalent_mass(double mass_kg, double relative_speed_mps) {
  const double v_kmh = 3.6 * relative_speed_mps;
  return mass_kg * (kEq6Coefficient * std::pow(v_kmh, kEq6Exponent) + kEq6Offset);
}

double PotentialField::distance_factor(double alpha) const {
  if (alpha > 0.0 && alpha < 0.5 * std::numbers::pi) return std::sin(alpha) + params_.m_d;
  return 1.0 + params_.m_d;
}

double PotentialField::distance_term(double k, double d) const {
  if (d <= 0.0) return kInf;
  if (d > params_.d0) return 0.0;
  const double e = std::max(k / d - 1.0 / params_.d0, 0.0);
  return 0.5 * params_.k_rep * e * e;
}

double PotentialField::distance_term_slope(double k, double d) const {
  // dU/dd = -k_rep k (k/d - 1/d0) / d^2: Eq. 8's magnitude.
  if (d <= 0.0 || d > params_.d0) return 0.0;
  const double e = std::max(k / d - 1.0 / params_.d0, 0.0);
  return -params_.k_rep * k * e / (d * d);
}

double PotentialField::k_mi(const Source& src, double so, double lo, double s, double l) const {
  // alpha between the direction of travel (+s) and the line from the point to the centroid;
  // k_d = sin(alpha) + m_d on (0, pi/2), i.e. when the centroid is ahead and off the line,
  // without computing alpha itself (the hot path of every field evaluation).
  const double ahead = so - s, across = std::abs(lo - l);
  const double k_d = ahead > 0.0 && across > 0.0
                         ? across / std::sqrt(ahead * ahead + across * across) + params_.m_d
                         : 1.0 + params_.m_d;
  return src.mass_ratio * k_d;
}

double PotentialField::grown_distance(const Source& src, double so, double lo, double s, double l) {
  const double ds = s - so, dl = l - lo;
  const double u = std::abs(ds * src.cos_h + dl * src.sin_h) - src.half_len;
  const double v = std::abs(-ds * src.sin_h + dl * src.cos_h) - src.half_wid;
  const double eu = std::max(u, 0.0), ev = std::max(v, 0.0);
  return std::sqrt(eu * eu + ev * ev);
}

double PotentialField::u_rep(double s, double l) const {
  double u = 0.0;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (!obstacles_[i].dynamic) add_static(i, s, l, u);
  }
  return u;
}

void PotentialField::add_static(std::size_t i, double s, double l, double& u) const {
  const auto& ob = obstacles_[i];
  if (std::abs(s - ob.s) > sources_[i].reach_s) return;
  const double d = grown_distance(sources_[i], ob.s, ob.l, s, l);
  u += distance_term(k_mi(sources_[i], ob.s, ob.l, s, l), d);
}

void PotentialField::boundary_pair(double l, double& lo, double& hi) const {
  lo = l_lb_;
  hi = l_ub_;
  for (std::size_t k = 0; k + 1 < lane_edges_.size(); ++k) {
    if (l >= lane_edges_[k] && l <= lane_edges_[k + 1]) {
      lo = lane_edges_[k];
      hi = lane_edges_[k + 1];
      return;
    }
  }
}

double PotentialField::u_b(double l) const {
  if (!in_band(l)) return kInf;
  double lo = 0.0, hi = 0.0;
  boundary_pair(l, lo, hi);
  const double du = l - hi, dl = l - lo;
  if (du == 0.0 || dl == 0.0) return kInf;  // on a lane line
  return 0.5 * (params_.eta / (du * du) + params_.eta / (dl * dl));
}

double PotentialField::risk_terms(const Source& src, double so, double lo, double s,
                                  double l) const {
  const double rs = so - s, rl = lo - l, r = std::hypot(rs, rl);
  if (r <= 0.0) return 0.0;
  double u = 0.0;
  if (src.rel_speed > 0.0) {
    const double cos_beta = (src.rel_vs * rs + src.rel_vl * rl) / (src.rel_speed * r);
    if (cos_beta > 0.0) u += params_.k_v * src.rel_speed * src.rel_speed * cos_beta;
  }
  if (src.rel_accel > 0.0) {
    const double cos_gamma = (src.rel_as * rs + src.rel_al * rl) / (src.rel_accel * r);
    if (cos_gamma > 0.0) u += params_.k_a * src.rel_accel * src.rel_accel * cos_gamma;
  }
  return u;
}

double PotentialField::u_dyn(double s, double l, double t) const { return u_dyn_of(s, l, t, nullptr); }

double PotentialField::u_dyn(double s, double l, double t, const std::vector<char>& only) const {
  return only.size() == obstacles_.size() ? u_dyn_of(s, l, t, only.data()) : u_dyn_of(s, l, t, nullptr);
}

double PotentialField::u_dyn_of(double s, double l, double t, const char* only) const {
  double u = 0.0;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const auto& ob = obstacles_[i];
    if (!ob.dynamic || (only != nullptr && !only[i])) continue;
    add_dynamic(i, ob.s_at(t), ob.l_at(t), s, l, u);
  }
  return u;
}

void PotentialField::add_dynamic(std::size_t i, double so, double lo, double s, double l,
                                 double& u) const {
  const auto& src = sources_[i];
  if (std::abs(s - so) > src.reach_s) return;
  const double d = grown_distance(src, so, lo, s, l);
  if (d > params_.d0) return;
  u += distance_term(k_mi(src, so, lo, s, l), d);
  if (d > 0.0) u += risk_terms(src, so, lo, s, l);
}

void PotentialField::dynamic_slice(double t, const std::vector<char>& only,
                                   DynamicSlice& out) const {
  const bool all = only.size() != obstacles_.size();
  out.index.clear();
  out.so.clear();
  out.lo.clear();
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const auto& ob = obstacles_[i];
    if (!ob.dynamic || (!all && !only[i])) continue;
    out.index.push_back(i);
    out.so.push_back(ob.s_at(t));
    out.lo.push_back(ob.l_at(t));
  }
}

double PotentialField::u_dyn(double s, double l, const DynamicSlice& slice) const {
  double u = 0.0;
  for (std::size_t k = 0; k < slice.index.size(); ++k) {
    add_dynamic(slice.index[k], slice.so[k], slice.lo[k], s, l, u);
  }
  return u;
}

double PotentialField::u_obstacles(double s, double l, double t) const {
  return u_rep(s, l) + u_dyn(s, l, t);
}

double PotentialField::u_apf(double s, double l, double t) const {
  const double ub = u_b(l);
  if (!std::isfinite(ub)) return ub;
  return ub + u_obstacles(s, l, t);
}

Vec2 PotentialField::force(double s, double l, double t) const {
  Vec2 f{0.0, 0.0};
  if (in_band(l)) {
    double lo = 0.0, hi = 0.0;
    boundary_pair(l, lo, hi);
    const double du = l - hi, dl = l - lo;
    if (du != 0.0 && dl != 0.0) f.y += params_.eta / (du * du * du) + params_.eta / (dl * dl * dl);
  }
  constexpr double h = 1e-4;  // [m] central-difference step for the risk terms
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const auto& ob = obstacles_[i];
    const auto& src = sources_[i];
    const double tt = ob.dynamic ? t : 0.0;
    const double so = ob.s_at(tt), lo = ob.l_at(tt);
    if (std::abs(s - so) > src.reach_s) continue;
    double gs = 0.0, gl = 0.0;
    const BoxFrame box(ob.sl_box(tt, half_width_), src.cos_h, src.sin_h);  // ob.heading's
    const double d = box_distance_gradient(box, s, l, gs, gl);
    const double slope = distance_term_slope(k_mi(src, so, lo, s, l), d);
    f.x -= slope * gs;
    f.y -= slope * gl;
    if (!ob.dynamic || d <= 0.0 || d > params_.d0) continue;
    // The velocity and acceleration terms of U_dyn are steps in space: central differences.
    auto risk_at = [&](double ss, double ll) {
      const double dd = point_box_distance(box, ss, ll);
      return dd > 0.0 && dd <= params_.d0 ? risk_terms(src, so, lo, ss, ll) : 0.0;
    };
    f.x -= (risk_at(s + h, l) - risk_at(s - h, l)) / (2.0 * h);
    f.y -= (risk_at(s, l + h) - risk_at(s, l - h)) / (2.0 * h);
  }
  return f;
}

bool PotentialField::in_obstacle(double s, double l, double t, double extra) const {
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const auto& ob = obstacles_[i];
    if (ob.crossing) continue;
    const double tt = ob.dynamic ? t : 0.0;
    const double so = ob.s_at(tt);
    if (!may_hold(i, so, s, extra)) continue;
    if (grown_distance(sources_[i], so, ob.l_at(tt), s, l) <= extra) return true;
  }
  return false;
}

void PotentialField::station_slice(double s, double t, double extra_max, StationSlice& out) const {
  out.s = s;
  out.extra_max = extra_max;
  out.statics.clear();
  out.dynamics.clear();
  out.solid.clear();
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const auto& ob = obstacles_[i];
    if (!ob.dynamic && !(std::abs(s - ob.s) > sources_[i].reach_s)) {
      out.statics.push_back({i, ob.s, ob.l});
    }
    const double tt = ob.dynamic ? t : 0.0;
    const double so = ob.s_at(tt), lo = ob.l_at(tt);
    if (ob.dynamic && !(std::abs(s - so) > sources_[i].reach_s))
      out.dynamics.push_back({i, so, lo});
    if (!ob.crossing && may_hold(i, so, s, extra_max)) out.solid.push_back({i, so, lo});
  }
}

double PotentialField::u_obstacles(double l, const StationSlice& slice) const {
  // As u_rep and u_dyn_of add them, in field order, without the obstacles they skip at s.
  double rep = 0.0;
  for (const auto& n : slice.statics) add_static(n.index, slice.s, l, rep);
  double dyn = 0.0;
  for (const auto& n : slice.dynamics) add_dynamic(n.index, n.so, n.lo, slice.s, l, dyn);
  return rep + dyn;
}

double PotentialField::u_apf(double l, const StationSlice& slice) const {
  const double ub = u_b(l);
  if (!std::isfinite(ub)) return ub;
  return ub + u_obstacles(l, slice);
}

bool PotentialField::in_obstacle(double l, const StationSlice& slice, double extra) const {
  for (const auto& n : slice.solid) {
    if (!may_hold(n.index, n.so, slice.s, extra)) continue;
    if (grown_distance(sources_[n.index], n.so, n.lo, slice.s, l) <= extra) return true;
  }
  return false;
}

PotentialField::ReachBins::ReachBins(const PotentialField& field, std::vector<std::size_t> index,
                                     const std::vector<double>& reach, double t_max)
    : index_(std::move(index)),
      t_max_(t_max),
      bins_(std::max(1, static_cast<int>(std::ceil(std::max(t_max, 0.0) / kBin)))) {
  s_lo_.resize(static_cast<std::size_t>(bins_) * index_.size());
  s_hi_.resize(s_lo_.size());
  for (std::size_t k = 0; k < index_.size(); ++k) {
    const auto& ob = field.obstacles_[index_[k]];
    const double r = reach[k] + 1e-6;
    for (int b = 0; b < bins_; ++b) {
      double lo = 0.0, hi = 0.0;
      if (ob.dynamic) {
        // The bin and a nanosecond either side (t / kBin rounds), within [0, t_max].
        const double from = std::max(0.0, b * kBin - 1e-9);
        const double to = std::min(std::max(t_max, 0.0), (b + 1) * kBin + 1e-9);
        ob.s_range(from, to, lo, hi);
      } else {
        lo = hi = ob.s_at(0.0);  // where the field puts a static obstacle at every time
      }
      const std::size_t at = static_cast<std::size_t>(b) * index_.size() + k;
      s_lo_[at] = lo - r;
      s_hi_[at] = hi + r;
    }
  }
}

PotentialField::ReachBins PotentialField::obstacle_bins(double t_max, double extra_max) const {
  // in_obstacle's own filter along s (may_hold), at the widest extra.
  std::vector<std::size_t> index;
  std::vector<double> reach;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const auto& ob = obstacles_[i];
    if (ob.crossing) continue;
    index.push_back(i);
    reach.push_back(0.5 * (ob.length + ob.width) + half_width_ + extra_max);
  }
  return ReachBins(*this, std::move(index), reach, t_max);
}

PotentialField::ReachBins PotentialField::field_bins(double t_max) const {
  // add_dynamic's own filter along s.
  std::vector<std::size_t> index;
  std::vector<double> reach;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (!obstacles_[i].dynamic) continue;
    index.push_back(i);
    reach.push_back(sources_[i].reach_s);
  }
  return ReachBins(*this, std::move(index), reach, t_max);
}

PotentialField::ObstacleWindow::ObstacleWindow(const PotentialField& field, double t_max,
                                               double extra_max)
    : field_(field), extra_max_(extra_max), bins_(field.obstacle_bins(t_max, extra_max)) {}

bool PotentialField::ObstacleWindow::in_obstacle(double s, double l, double t, double extra) const {
  // As PotentialField::in_obstacle, without the obstacles that cannot reach s at about t.
  if (!(bins_.covers(t) && extra <= extra_max_)) return field_.in_obstacle(s, l, t, extra);
  const int b = bins_.bin(t);
  for (std::size_t k = 0; k < bins_.index().size(); ++k) {
    if (!bins_.near(b, k, s)) continue;
    const std::size_t i = bins_.index()[k];
    const auto& ob = field_.obstacles_[i];
    const double tt = ob.dynamic ? t : 0.0;
    const double so = ob.s_at(tt);
    if (!field_.may_hold(i, so, s, extra)) continue;
    if (grown_distance(field_.sources_[i], so, ob.l_at(tt), s, l) <= extra) return true;
  }
  return false;
}

PotentialField::FieldWindow::FieldWindow(const PotentialField& field, double t_max)
    : field_(field), bins_(field.field_bins(t_max)) {}

double PotentialField::FieldWindow::u_obstacles(double s, double l, double t) const {
  if (!bins_.covers(t)) return field_.u_obstacles(s, l, t);
  // As u_rep and u_dyn_of add them, in field order, without the moving obstacles whose field
  // cannot reach s at about t (add_dynamic would skip them).
  const double rep = field_.u_rep(s, l);
  const int b = bins_.bin(t);
  double dyn = 0.0;
  for (std::size_t k = 0; k < bins_.index().size(); ++k) {
    if (!bins_.near(b, k, s)) continue;
    const std::size_t i = bins_.index()[k];
    const auto& ob = field_.obstacles_[i];
    field_.add_dynamic(i, ob.s_at(t), ob.l_at(t), s, l, dyn);
  }
  return rep + dyn;
}

}  // namespace apfplan
