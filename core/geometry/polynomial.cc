#include "core/geometry/polynomial.h"

namespace apfplan {

QuinticPolynomial::QuinticPolynomial(double x0, double dx0, double ddx0, double x1, double dx1,
                                     double ddx1, double T)
    : T_(T) {
  // Closed-form solution of the 3x3 system for a3..a5 given the end conditions.
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  a_[0] = x0;
  a_[1] = dx0;
  a_[2] = 0.5 * ddx0;
  const double c0 = x1 - (x0 + dx0 * T + 0.5 * ddx0 * T2);  // remaining position
  const double c1 = dx1 - (dx0 + ddx0 * T);                   // remaining velocity
  const double c2 = ddx1 - ddx0;                              // remaining acceleration
  a_[3] = (10.0 * c0 - 4.0 * c1 * T + 0.5 * c2 * T2) / T3;
  a_[4] = (-15.0 * c0 + 7.0 * c1 * T - c2 * T2) / T4;
  a_[5] = (6.0 * c0 - 3.0 * c1 * T + 0.5 * c2 * T2) / T5;
}

double QuinticPolynomial::eval(double t, int order) const {
  const auto& a = a_;
  switch (order) {
    case 0:
      return a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * (a[4] + t * a[5]))));
    case 1:
      return a[1] + t * (2.0 * a[2] + t * (3.0 * a[3] + t * (4.0 * a[4] + t * 5.0 * a[5])));
    case 2:
      return 2.0 * a[2] + t * (6.0 * a[3] + t * (12.0 * a[4] + t * 20.0 * a[5]));
    case 3:
      return 6.0 * a[3] + t * (24.0 * a[4] + t * 60.0 * a[5]);
    default:
      return 0.0;
  }
}

}  // namespace apfplan
