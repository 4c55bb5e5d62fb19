#pragma once

// The experimental designs a sweep can ask for: evenly spaced ranges and seeded random draws
// (independent uniform, or a Latin hypercube). Everything here is a pure function of its
// arguments and bit-for-bit the same on every platform: the generator is std::mt19937_64,
// whose output sequence the C++ standard fixes, and the conversion to [0, 1) and to bounded
// integers is our own (the standard's distributions are implementation-defined).

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace apfplan::sweep {

/// How a range [from, to] is filled: evenly in the value, or evenly in log10 of the value
/// (weights spanning decades; from, to > 0).
enum class ValueScale { kLinear, kLog };

/// `steps` >= 2 values from `from` to `to`, both ends exact (k = 0 .. steps - 1:
/// from + k (to - from) / (steps - 1), or the same in log space).
std::vector<double> linspace(double from, double to, int steps, ValueScale scale);

/// u in [0, 1] mapped onto [from, to] (linearly, or geometrically for kLog), clamped to the
/// interval so that rounding in exp/log cannot leave it.
double map_unit(double u, double from, double to, ValueScale scale);

/// v rounded to `digits` significant decimal digits (0 stays 0). Drawn and tuned values are
/// kept to 10: they read cleanly in tables and override blocks, and 1e-10 relative is far
/// below any effect a sweep can see.
double round_significant(double v, int digits);

/// A reproducible stream of uniform numbers.
class DesignRng {
 public:
  explicit DesignRng(std::uint64_t seed) : engine_(seed) {}
  /// [0, 1), 53 random bits.
  double unit();
  /// An integer in [0, n), n >= 1 (floor(unit() n): deterministic; the bias is below 2^-30
  /// for the n a sweep uses).
  std::size_t below(std::size_t n);

 private:
  std::mt19937_64 engine_;
};

enum class DrawMethod { kUniform, kLatinHypercube };
std::string to_string(DrawMethod method);

/// `samples` points in the unit cube [0, 1]^dims, point k at [k * dims + j].
/// kUniform: every coordinate an independent uniform draw (point by point).
/// kLatinHypercube (McKay, Beckman & Conover 1979): in every dimension each of the `samples`
/// strata [i / samples, (i + 1) / samples) holds exactly one point (a coordinate may round
/// up to the stratum's upper end); dimension j is a random
/// permutation of the strata (Fisher-Yates) with a uniform offset inside each stratum.
std::vector<double> unit_design(DrawMethod method, std::size_t samples, std::size_t dims,
                                std::uint64_t seed);

}  // namespace apfplan::sweep
