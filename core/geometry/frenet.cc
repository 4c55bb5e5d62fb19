#include "core/geometry/frenet.h"

#include <cmath>
#include <numbers>

namespace apfplan {

double normalize_angle(double angle) {
  double a = std::fmod(angle + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a <= 0.0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

FrenetState cartesian_to_frenet(const RefPoint& ref, const CartesianState& state) {
  FrenetState f;
  const double dx = state.x - ref.x, dy = state.y - ref.y;
  const double cos_r = std::cos(ref.heading), sin_r = std::sin(ref.heading);
  const double cross = cos_r * dy - sin_r * dx;
  f.s = ref.s;
  f.l = std::copysign(std::sqrt(dx * dx + dy * dy), cross);
  const double delta = normalize_angle(state.heading - ref.heading);
  const double tan_d = std::tan(delta), cos_d = std::cos(delta);
  const double one_minus_kl = 1.0 - ref.kappa * f.l;
  f.dl = one_minus_kl * tan_d;
  const double kl_prime = ref.dkappa * f.l + ref.kappa * f.dl;
  f.ddl = -kl_prime * tan_d +
          one_minus_kl / (cos_d * cos_d) * (state.kappa * one_minus_kl / cos_d - ref.kappa);
  f.s_dot = state.v * cos_d / one_minus_kl;
  const double delta_prime = one_minus_kl / cos_d * state.kappa - ref.kappa;
  f.s_ddot = (state.a * cos_d - f.s_dot * f.s_dot * (f.dl * delta_prime - kl_prime)) / one_minus_kl;
  return f;
}

CartesianState frenet_to_cartesian(const RefPoint& ref, const FrenetState& f) {
  CartesianState c;
  const double cos_r = std::cos(ref.heading), sin_r = std::sin(ref.heading);
  c.x = ref.x - sin_r * f.l;
  c.y = ref.y + cos_r * f.l;
  const double one_minus_kl = 1.0 - ref.kappa * f.l;
  const double tan_d = f.dl / one_minus_kl;
  const double delta = std::atan2(f.dl, one_minus_kl);
  const double cos_d = std::cos(delta);
  c.heading = normalize_angle(delta + ref.heading);
  const double kl_prime = ref.dkappa * f.l + ref.kappa * f.dl;
  c.kappa = (((f.ddl + kl_prime * tan_d) * cos_d * cos_d) / one_minus_kl + ref.kappa) * cos_d /
            one_minus_kl;
  const double l_dot = f.dl * f.s_dot;
  c.v = std::sqrt(one_minus_kl * one_minus_kl * f.s_dot * f.s_dot + l_dot * l_dot);
  const double delta_prime = one_minus_kl / cos_d * c.kappa - ref.kappa;
  c.a = f.s_ddot * one_minus_kl / cos_d +
        f.s_dot * f.s_dot / cos_d * (f.dl * delta_prime - kl_prime);
  return c;
}

FrenetState to_frenet(const ReferenceLine& line, const CartesianState& state) {
  return cartesian_to_frenet(line.at(line.project(state.x, state.y)), state);
}

CartesianState to_cartesian(const ReferenceLine& line, const FrenetState& state) {
  return frenet_to_cartesian(line.at(state.s), state);
}

void frenet_to_xy(const ReferenceLine& line, double s, double l, double& x, double& y) {
  const RefPoint r = line.at(s);
  x = r.x - std::sin(r.heading) * l;
  y = r.y + std::cos(r.heading) * l;
}

void xy_to_frenet(const ReferenceLine& line, double x, double y, double& s, double& l) {
  s = line.project(x, y);
  const RefPoint r = line.at(s);
  l = -(x - r.x) * std::sin(r.heading) + (y - r.y) * std::cos(r.heading);
}

}  // namespace apfplan
