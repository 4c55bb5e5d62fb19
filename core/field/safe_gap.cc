#include "core/field/safe_gap.h"

#include <algorithm>

namespace apfplan {

double eq4_gap(double v_mps) {
  return kEq4GapAt40Kmh + (kKmhPerMps * v_mps - 40.0) / kEq4KmhPerM;
}

double eq4_speed(double gap_m) {
  return std::max(0.0, (40.0 + kEq4KmhPerM * (gap_m - kEq4GapAt40Kmh)) / kKmhPerMps);
}

}  // namespace apfplan
