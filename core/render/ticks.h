#pragma once

#include <string>
#include <vector>

namespace apfplan::render {

/// Tick marks of one axis.
struct Ticks {
  std::vector<double> values;       ///< major ticks, ascending, inside the range
  std::vector<std::string> labels;  ///< one per value
  std::vector<double> minor;        ///< unlabelled ticks (2..9 x 10^k on log axes)
};

/// "Nice" linear ticks over [lo, hi] (either order): a step of 1, 2, 2.5 or 5 x 10^k, the
/// finest that gives at most 8 ticks, which yields 4 to 8 of them on any range. Labels carry
/// the decimals the step needs and no more (no float noise, no "-0"); magnitudes below 1e-3 or
/// from 1e5 up are written "2.5e-5". lo == hi gives the one tick lo; non-finite input none.
Ticks linear_ticks(double lo, double hi);

/// Ticks of a log10 axis over [lo, hi] (both > 0): the decades (every n-th one when there are
/// more than 8); 1, 2 and 5 x 10^k when fewer than 3 decades are in range, and linear ticks
/// when even those are fewer than 3. Minor ticks at the other m x 10^k, m in 2..9.
Ticks log_ticks(double lo, double hi);

/// The label of value v on a grid of the given step, written as linear_ticks writes it.
std::string format_tick(double v, double step);

}  // namespace apfplan::render
