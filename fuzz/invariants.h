#pragma once

// What the fuzz targets check beyond "no crash, no sanitizer report", and how they report a
// broken promise: abort(), so that libFuzzer stops and keeps the input as a crash artifact.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/common/result.h"
#include "core/params/registry.h"

namespace apfplan::fuzz {

/// The message cap of the loaders' make_error (the source is kept whole, the rest capped).
inline constexpr std::size_t kMaxMessageChars = 300;

[[noreturn]] inline void violated(std::string_view what, std::string_view detail) {
  std::fprintf(stderr, "fuzz invariant violated: %.*s\n  %.*s\n", static_cast<int>(what.size()),
               what.data(), static_cast<int>(detail.size()), detail.data());
  std::abort();
}

inline void require(bool ok, std::string_view what, std::string_view detail = {}) {
  if (!ok) violated(what, detail);
}

inline bool within(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

/// The loaders' error contract (STYLE.md "Errors"): one line of printable ASCII,
/// "SOURCE: /POINTER: message", the part after the source at most kMaxMessageChars.
inline void check_error(const Error& error, std::string_view source) {
  const std::string& m = error.message;
  require(m.find_first_of("\n\r") == std::string::npos, "error is more than one line", m);
  require(std::all_of(m.begin(), m.end(), [](char c) { return c >= 0x20 && c <= 0x7E; }),
          "error has a character that is not printable ASCII", m);
  const std::string head = std::string(source) + ": /";
  require(m.starts_with(head), "error does not start with 'SOURCE: /' (source and pointer)", m);
  require(m.size() <= source.size() + 2 + kMaxMessageChars, "error longer than the cap", m);
}

/// Every registered parameter holds a value of its type inside its range, and the checks
/// across parameters hold: what a loaded scenario promises of its Params.
inline void check_params_valid(const Params& params, std::string_view where) {
  for (const ParamSpec& spec : param_registry()) {
    const double v = spec.get(params);
    require(within(v, spec.min_value, spec.max_value), "parameter outside its range",
            std::string(where) + ": " + std::string(spec.name) + " = " + std::to_string(v));
    if (spec.type != ParamType::kReal) {
      require(v == std::floor(v), "integer or choice parameter not integral",
              std::string(where) + ": " + std::string(spec.name));
    }
    if (spec.type == ParamType::kChoice) {
      require(v < static_cast<double>(spec.choices.size()), "choice index out of range",
              std::string(where) + ": " + std::string(spec.name));
    }
  }
  const Status cross = check_params(params);
  require(cross.ok(), "check_params fails on accepted parameters",
          std::string(where) + ": " + (cross.ok() ? "" : cross.error().message));
}

inline bool is_hex(std::string_view text, std::size_t length) {
  return text.size() == length && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

}  // namespace apfplan::fuzz
