#include "core/render/color.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace apfplan::render {

const std::array<Color, 8>& palette() {
  static const std::array<Color, 8> kPalette = {
      colors::kBlue,          colors::kVermillion, colors::kBluishGreen, colors::kOrange,
      colors::kReddishPurple, colors::kSkyBlue,    colors::kBlack,       colors::kYellow};
  return kPalette;
}

namespace {

// OpenCV carries the matplotlib maps as 256-entry tables; reading them through applyColorMap
// once keeps the tables out of our source.
struct Tables {
  std::array<cv::Mat, 4> lut;
  Tables() {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    const int ids[] = {cv::COLORMAP_VIRIDIS, cv::COLORMAP_CIVIDIS, cv::COLORMAP_PLASMA,
                       cv::COLORMAP_INFERNO};
    for (std::size_t k = 0; k < lut.size(); ++k) cv::applyColorMap(ramp, lut[k], ids[k]);
  }
};

}  // namespace

Color colormap(ColorMap map, double u) {
  static const Tables kTables;
  const double clamped = std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.0;
  const int i = static_cast<int>(std::lround(clamped * 255.0));
  const auto bgr = kTables.lut[static_cast<std::size_t>(map)].at<cv::Vec3b>(0, i);
  return {bgr[2], bgr[1], bgr[0]};
}

double normalize(const ColorScale& scale, double vmin, double vmax, double v) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(v) || (scale.log && v <= 0.0)) return kNan;
  const auto f = [&](double x) { return scale.log ? std::log10(x) : x; };
  const double span = f(vmax) - f(vmin);
  if (!(std::abs(span) > 0.0)) return 0.5;
  return std::clamp((f(v) - f(vmin)) / span, 0.0, 1.0);
}

}  // namespace apfplan::render
