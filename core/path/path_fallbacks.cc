#include "core/path/path_fallbacks.h"

#include <cmath>

namespace apfplan {

// A path that holds the start's lateral position: what the ego follows when no path is found.
LateralPath hold_lane(double s0, double l, double length) {
  LateralPath p;
  p.s = {s0, s0 + length};
  p.l = {l, l};
  p.dl = {0.0, 0.0};
  p.ddl = {0.0, 0.0};
  return p;
}

// The rest of `last` from the start (s0, l0, dl0, ddl0) on, when the start lies on it (within
// `tolerance` laterally) and it goes on beyond: what a stop follows when this cycle finds no
// path, so that braking keeps to the way the last cycles found around an obstacle instead of
// straightening into it. Empty otherwise.
LateralPath rest_of(const LateralPath& last, double s0, double l0, double dl0, double ddl0,
                    double tolerance) {
  LateralPath p;
  if (last.empty() || s0 < last.s.front() || s0 >= last.s.back() ||
      !(std::abs(last.eval(s0) - l0) <= tolerance)) {
    return p;
  }
  p.s = {s0};
  p.l = {l0};
  p.dl = {dl0};
  p.ddl = {ddl0};
  for (std::size_t i = 0; i < last.s.size(); ++i) {
    if (last.s[i] <= s0 + 1e-6) continue;
    p.s.push_back(last.s[i]);
    p.l.push_back(last.l[i]);
    p.dl.push_back(last.dl[i]);
    p.ddl.push_back(last.ddl[i]);
  }
  return p;
}

// The path continued straight beyond its last station up to `s_end`, so that the speed
// planner is not held back by the end of the path horizon when nothing blocks the road.
LateralPath extend_path(LateralPath path, double s_end, double ds) {
  if (path.empty()) return path;
  const double l = path.l.back();
  for (double s = path.s.back() + ds; s <= s_end + 1e-9; s += ds) {
    path.s.push_back(s);
    path.l.push_back(l);
    path.dl.push_back(0.0);
    path.ddl.push_back(0.0);
  }
  return path;
}

}  // namespace apfplan
