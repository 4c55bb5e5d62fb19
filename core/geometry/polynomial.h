#pragma once

#include <array>

namespace apfplan {

/// x(t) = a0 + a1 t + ... + a5 t^5 on [0, T], fixed by x, x', x'' at both ends: the DP path
/// edge between two sample points (Section 3.2).
class QuinticPolynomial {
 public:
  QuinticPolynomial() = default;
  QuinticPolynomial(double x0, double dx0, double ddx0, double x1, double dx1, double ddx1,
                    double T);

  /// Derivative of the given order (0..3) at t.
  double eval(double t, int order = 0) const;
  double length() const { return T_; }
  const std::array<double, 6>& coefficients() const { return a_; }

 private:
  std::array<double, 6> a_{};
  double T_ = 0.0;
};

}  // namespace apfplan
