#include "core/render/image_stats.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace apfplan::render {

ImageStats image_stats(const cv::Mat& image) {
  ImageStats stats;
  const int channels = image.channels();
  if (image.empty() || image.depth() != CV_8U ||
      (channels != 1 && channels != 3 && channels != 4)) {
    return stats;
  }
  stats.width = image.cols;
  stats.height = image.rows;
  std::unordered_map<std::uint32_t, std::size_t> counts;
  for (int r = 0; r < image.rows; ++r) {
    const std::uint8_t* p = image.ptr<std::uint8_t>(r);
    for (int c = 0; c < image.cols; ++c, p += channels) {
      std::uint32_t key = 0;
      for (int k = 0; k < channels; ++k) key = (key << 8) | p[k];
      ++counts[key];
    }
  }
  std::size_t top = 0;
  for (const auto& [key, n] : counts) top = std::max(top, n);
  stats.distinct_colors = counts.size();
  stats.top_color_share = double(top) / (double(image.rows) * double(image.cols));
  return stats;
}

}  // namespace apfplan::render
