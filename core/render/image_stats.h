#pragma once

#include <cstddef>
#include <opencv2/core.hpp>

namespace apfplan::render {

/// Coarse content measures of a rendered image, for tests that a figure is not blank.
struct ImageStats {
  int width = 0, height = 0;
  std::size_t distinct_colors = 0;  ///< number of different pixel values
  double top_color_share = 0.0;     ///< share of pixels that have the most frequent value
};

/// Stats of an 8-bit image with 1, 3 or 4 channels (all zero for anything else).
ImageStats image_stats(const cv::Mat& image);

}  // namespace apfplan::render
