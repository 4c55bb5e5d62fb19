#include "core/render/figure.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "core/common/file_io.h"
#include "core/render/canvas.h"

namespace apfplan::render {
namespace {

constexpr double kFigureTitleFont = 28.0, kFigurePad = 12.0;

int px(double v) { return static_cast<int>(std::lround(v)); }

cv::Rect place(const cv::Rect& container, const FracRect& f) {
  return {container.x + px(f.x * container.width), container.y + px(f.y * container.height),
          std::max(1, px(f.w * container.width)), std::max(1, px(f.h * container.height))};
}

}  // namespace

Figure::Figure(FigureOptions options) : options_(std::move(options)) {}

Axes& Figure::add_subplot(int rows, int cols, int row, int col, int row_span, int col_span) {
  rows = std::max(rows, 1);
  cols = std::max(cols, 1);
  const FracRect rect{double(col) / cols, double(row) / rows, double(std::max(col_span, 1)) / cols,
                      double(std::max(row_span, 1)) / rows};
  axes_.push_back({std::make_unique<Axes>(), rect, -2});  // -2: relative to the content area
  return *axes_.back().axes;
}

Axes& Figure::add_axes(FracRect rect) {
  axes_.push_back({std::make_unique<Axes>(), rect, -1});
  return *axes_.back().axes;
}

Axes& Figure::add_inset(const Axes& parent, FracRect rect) {
  int index = -1;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (axes_[i].axes.get() == &parent) index = static_cast<int>(i);
  }
  if (index < 0 && error_.empty())
    error_ = "figure: add_inset parent is not an axes of this figure";
  axes_.push_back({std::make_unique<Axes>(), rect, index});
  return *axes_.back().axes;
}

cv::Rect Figure::content() const {
  const double s = options_.scale;
  const int top = options_.title.empty() ? 0 : px((kFigureTitleFont + 2 * kFigurePad) * s);
  return {0, top, options_.width_px, std::max(1, options_.height_px - top)};
}

std::vector<AxesLayout> Figure::layout() const {
  std::vector<AxesLayout> layouts;
  const cv::Rect whole(0, 0, options_.width_px, options_.height_px);
  for (const Placed& p : axes_) {
    const cv::Rect container = p.parent == -2   ? content()
                               : p.parent == -1 ? whole
                                                : layouts[std::size_t(p.parent)].plot;
    layouts.push_back(p.axes->layout(place(container, p.rect), options_.scale));
  }
  return layouts;
}

cv::Mat Figure::render() const {
  cv::Mat image(std::max(options_.height_px, 1), std::max(options_.width_px, 1), CV_8UC3,
                colors::kWhite.bgr());
  const std::vector<AxesLayout> layouts = layout();
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    axes_[i].axes->render(image, layouts[i], options_.scale);
  }
  draw_text(image, options_.title, {0.5 * options_.width_px, kFigurePad * options_.scale},
            kFigureTitleFont * options_.scale, colors::kBlack, HAlign::Center, VAlign::Top);
  return image;
}

Status Figure::status() const {
  if (options_.width_px < 16 || options_.height_px < 16 || options_.width_px > 20000 ||
      options_.height_px > 20000) {
    return Error{"figure: size " + std::to_string(options_.width_px) + " x " +
                 std::to_string(options_.height_px) + " px, expected 16..20000 each"};
  }
  if (!(options_.scale > 0.05 && options_.scale < 20.0)) {
    return Error{"figure: scale " + std::to_string(options_.scale) + ", expected 0.05..20"};
  }
  if (!error_.empty()) return Error{error_};
  for (const Placed& p : axes_) {
    if (const Status s = p.axes->status(); !s.ok()) return s;
  }
  return Status::Ok();
}

Status Figure::save_png(const std::filesystem::path& path) const {
  if (const Status s = status(); !s.ok()) return Error{path.string() + ": " + s.error().message};
  std::vector<std::uint8_t> png;
  // zlib level 6 packs the flat colours and anti-aliased edges of a figure to about half the
  // size of OpenCV's default level 1; level 9 saves another 2 % at twice the time.
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 6};
  if (!cv::imencode(".png", render(), png, params)) {
    return Error{path.string() + ": PNG encoding failed"};
  }
  return write_file_atomic(path,
                           std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace apfplan::render
