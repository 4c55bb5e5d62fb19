#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>

namespace apfplan::render {

/// An sRGB colour, 8 bits per channel. Images are BGR (OpenCV order); bgr() converts.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  cv::Scalar bgr() const { return {double(b), double(g), double(r)}; }
  bool operator==(const Color&) const = default;
};

namespace colors {
inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kGrey{120, 120, 120};
inline constexpr Color kLightGrey{225, 225, 225};
// Okabe & Ito (2008), "Color Universal Design": distinguishable under the common forms of
// colour blindness.
inline constexpr Color kOrange{230, 159, 0};
inline constexpr Color kSkyBlue{86, 180, 233};
inline constexpr Color kBluishGreen{0, 158, 115};
inline constexpr Color kYellow{240, 228, 66};
inline constexpr Color kBlue{0, 114, 178};
inline constexpr Color kVermillion{213, 94, 0};
inline constexpr Color kReddishPurple{204, 121, 167};
}  // namespace colors

/// The eight Okabe-Ito colours, ordered so that the first four (the usual number of planner
/// guides in one plot) contrast most on white paper; yellow, weakest on white, is last.
const std::array<Color, 8>& palette();

/// Perceptually ordered colour maps (lightness monotone, so they survive greyscale printing).
enum class ColorMap { Viridis, Cividis, Plasma, Inferno };

/// The colour of `map` at u in [0, 1] (clamped); u = 0 is the dark end.
Color colormap(ColorMap map, double u);

/// Maps data values to colours: linear or log10 between vmin and vmax. Limits left unset are
/// taken from the data when the axes renders (finite values; positive ones for log).
struct ColorScale {
  ColorMap map = ColorMap::Viridis;
  bool log = false;
  std::optional<double> vmin{}, vmax{};
  /// Drawn for NaN/inf cells and points (and for values <= 0 on a log scale).
  Color no_value = {200, 200, 200};
};

/// u in [0, 1] for v on a scale from vmin to vmax (both resolved), NaN for a value that has no
/// colour (non-finite, or <= 0 on a log scale).
double normalize(const ColorScale& scale, double vmin, double vmax, double v);

}  // namespace apfplan::render
