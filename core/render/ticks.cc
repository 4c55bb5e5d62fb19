#include "core/render/ticks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace apfplan::render {
namespace {

// Tolerance, in steps, for a tick that falls on a range end through rounding.
constexpr double kEdgeTol = 1e-6;

// m x 10^k computed as m / 10^-k for k < 0, so that 3 x 0.1 is 0.3 and not 0.30000000000000004.
double scaled(double m, int k) { return k < 0 ? m / std::pow(10.0, -k) : m * std::pow(10.0, k); }

std::string fixed(int decimals, double v) {
  std::array<char, 64> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*f", decimals, v);
  return buffer.data();
}

std::string drop_negative_zero(std::string s) {
  const bool all_zero = s.find_first_not_of("-0.") == std::string::npos;
  if (all_zero && !s.empty() && s[0] == '-') s.erase(0, 1);
  return s;
}

// Mantissa without trailing zeros, exponent without "+" or leading zeros: "2.5e-5", "1e6".
std::string scientific(double v, int decimals) {
  if (v == 0.0) return "0";
  int exponent = static_cast<int>(std::floor(std::log10(std::abs(v))));
  double mantissa = v / std::pow(10.0, exponent);
  std::string m = fixed(decimals, mantissa);
  if (m == "10" || m == "-10" || m.rfind("10.", 0) == 0 || m.rfind("-10.", 0) == 0) {
    ++exponent;  // rounding carried the mantissa to 10
    m = fixed(decimals, mantissa / 10.0);
  }
  if (m.find('.') != std::string::npos) {
    m.erase(m.find_last_not_of('0') + 1);
    if (m.back() == '.') m.pop_back();
  }
  return m + "e" + std::to_string(exponent);
}

// Decimals a grid of m x 10^k needs: 2.5 x 10^k needs one more than 10^k.
int grid_decimals(double m, int k) { return std::max(0, -k + (m == 2.5 ? 1 : 0)); }

std::string format_grid(double v, double m, int k, double magnitude) {
  if (std::abs(v) < 1e-9 * scaled(m, k)) v = 0.0;
  if (magnitude >= 1e5 || (magnitude < 1e-3 && magnitude > 0.0)) {
    const int exponent = v == 0.0 ? 0 : static_cast<int>(std::floor(std::log10(std::abs(v))));
    return scientific(v, std::max(0, exponent - k + (m == 2.5 ? 1 : 0)));
  }
  return drop_negative_zero(fixed(grid_decimals(m, k), v));
}

// The step m x 10^k written as (m, k), m in {1, 2, 2.5, 5}.
struct Step {
  double m;
  int k;
};

Step decompose(double step) {
  int k = static_cast<int>(std::floor(std::log10(step)));
  double m = step / std::pow(10.0, k);
  for (const double candidate : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (std::abs(m - candidate) < 1e-6 * candidate) m = candidate;
  }
  if (m == 10.0) return {1.0, k + 1};
  return {m, k};
}

}  // namespace

std::string format_tick(double v, double step) {
  if (!std::isfinite(v) || !(step > 0.0) || !std::isfinite(step)) return "";
  const Step s = decompose(step);
  return format_grid(v, s.m, s.k, std::abs(v));
}

Ticks linear_ticks(double lo, double hi) {
  Ticks ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (lo > hi) std::swap(lo, hi);
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= 1e-12 * magnitude || hi == lo) {
    // No step to go by: the fewest decimals that read back as the value.
    ticks.values = {lo};
    int decimals = 0;
    while (decimals < 12 && std::abs(std::stod(fixed(decimals, lo)) - lo) > 1e-12 * magnitude) {
      ++decimals;
    }
    ticks.labels = {magnitude >= 1e5 || (magnitude < 1e-3 && magnitude > 0.0)
                        ? scientific(lo, 12)
                        : drop_negative_zero(fixed(decimals, lo))};
    return ticks;
  }
  constexpr int kMaxTicks = 8;
  const int k0 = static_cast<int>(std::floor(std::log10(hi - lo))) - 2;
  for (int k = k0; k < k0 + 4; ++k) {
    for (const double m : {1.0, 2.0, 2.5, 5.0}) {
      const double step = scaled(m, k);
      const double first = std::ceil(lo / step - kEdgeTol);
      const double last = std::floor(hi / step + kEdgeTol);
      if (last - first + 1.0 > kMaxTicks) continue;
      for (double i = first; i <= last; i += 1.0) {
        // i x m x 10^k without the rounding of i x step.
        const double v = k < 0 ? i * m / std::pow(10.0, -k) : i * m * std::pow(10.0, k);
        ticks.values.push_back(v);
        ticks.labels.push_back(format_grid(v, m, k, magnitude));
      }
      return ticks;
    }
  }
  return ticks;
}

Ticks log_ticks(double lo, double hi) {
  Ticks ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo > 0.0) || !(hi > 0.0)) return ticks;
  if (lo > hi) std::swap(lo, hi);
  const double a = std::log10(lo), b = std::log10(hi);
  const int first = static_cast<int>(std::ceil(a - kEdgeTol));
  const int last = static_cast<int>(std::floor(b + kEdgeTol));
  const int decades = last - first + 1;
  const auto label = [](double m, int k) {
    const double v = scaled(m, k);
    return k >= -3 && k <= 4 ? format_grid(v, 1.0, k, 1.0) : scientific(v, 0);
  };
  const auto inside = [&](double v) {
    return v >= lo * (1 - kEdgeTol) && v <= hi * (1 + kEdgeTol);
  };
  if (decades < 3) {
    // Few decades: 1, 2 and 5 x 10^k, or plain linear ticks if even those are too few.
    for (int k = first - 1; k <= last; ++k) {
      for (const double m : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0}) {
        if (!inside(scaled(m, k))) continue;
        if (m == 1.0 || m == 2.0 || m == 5.0) {
          ticks.values.push_back(scaled(m, k));
          ticks.labels.push_back(label(m, k));
        } else {
          ticks.minor.push_back(scaled(m, k));
        }
      }
    }
    if (ticks.values.size() < 3) return linear_ticks(lo, hi);
    return ticks;
  }
  const int stride = (decades + 7) / 8;
  for (int k = static_cast<int>(std::floor(a)); k <= last; ++k) {
    if (k >= first && k % stride == 0) {
      ticks.values.push_back(scaled(1.0, k));
      ticks.labels.push_back(label(1.0, k));
    }
    for (const double m : {2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0}) {
      if (stride == 1 && inside(scaled(m, k))) ticks.minor.push_back(scaled(m, k));
    }
  }
  return ticks;
}

}  // namespace apfplan::render
