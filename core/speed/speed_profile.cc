#include "core/speed/speed_profile.h"

#include <algorithm>
#include <iterator>

namespace apfplan {

double SpeedProfile::eval(double tt, int order) const {
  if (t.empty()) return 0.0;
  const std::vector<double>& values = order == 0 ? s : order == 1 ? v : a;
  if (values.size() != t.size()) return 0.0;
  if (tt <= t.front()) return values.front();
  if (tt >= t.back()) {
    if (order == 0 && v.size() == t.size()) return s.back() + v.back() * (tt - t.back());
    return values.back();
  }
  const auto it = std::upper_bound(t.begin(), t.end(), tt);
  const auto i = static_cast<std::size_t>(std::distance(t.begin(), it));
  const double span = t[i] - t[i - 1];
  const double f = span > 0.0 ? (tt - t[i - 1]) / span : 1.0;
  return values[i - 1] + f * (values[i] - values[i - 1]);
}

}  // namespace apfplan
