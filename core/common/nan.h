#pragma once

#include <limits>

namespace apfplan {

/// The quiet NaN that marks an undefined metric (written as null in JSON, "nan" in CSV).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace apfplan
