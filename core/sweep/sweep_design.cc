#include "core/sweep/sweep_design.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace apfplan::sweep {

std::vector<double> linspace(double from, double to, int steps, ValueScale scale) {
  std::vector<double> out;
  if (steps < 1) return out;
  if (steps == 1) return {from};
  out.reserve(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    const double u = static_cast<double>(k) / (steps - 1);
    out.push_back(map_unit(u, from, to, scale));
  }
  out.front() = from;
  out.back() = to;
  return out;
}

double map_unit(double u, double from, double to, ValueScale scale) {
  const double lo = std::min(from, to), hi = std::max(from, to);
  double v = 0.0;
  if (scale == ValueScale::kLog) {
    v = std::exp(std::log(from) + u * (std::log(to) - std::log(from)));
  } else {
    v = from + u * (to - from);
  }
  return std::clamp(v, lo, hi);
}

double round_significant(double v, int digits) {
  if (v == 0.0 || !std::isfinite(v)) return v;
  const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(std::abs(v))));
  return std::round(v * scale) / scale;
}

double DesignRng::unit() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

std::size_t DesignRng::below(std::size_t n) {
  const auto k = static_cast<std::size_t>(unit() * static_cast<double>(n));
  return std::min(k, n - 1);
}

std::string to_string(DrawMethod method) {
  return method == DrawMethod::kUniform ? "uniform" : "latin_hypercube";
}

std::vector<double> unit_design(DrawMethod method, std::size_t samples, std::size_t dims,
                                std::uint64_t seed) {
  std::vector<double> out(samples * dims, 0.0);
  DesignRng rng(seed);
  if (method == DrawMethod::kUniform) {
    for (std::size_t k = 0; k < samples; ++k) {
      for (std::size_t j = 0; j < dims; ++j) out[k * dims + j] = rng.unit();
    }
    return out;
  }
  std::vector<std::size_t> strata(samples);
  for (std::size_t j = 0; j < dims; ++j) {
    std::iota(strata.begin(), strata.end(), std::size_t{0});
    for (std::size_t i = samples; i > 1; --i) std::swap(strata[i - 1], strata[rng.below(i)]);
    for (std::size_t k = 0; k < samples; ++k) {
      out[k * dims + j] =
          (static_cast<double>(strata[k]) + rng.unit()) / static_cast<double>(samples);
    }
  }
  return out;
}

}  // namespace apfplan::sweep
