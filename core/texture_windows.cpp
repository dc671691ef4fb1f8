// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/texture_windows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace phenoarm::core {
namespace {

// Samples a side x side square centred at (cx, cy) whose x axis has direction `angle`.
// `channel` (CV_32FC1) is cut too when not empty.
TextureWindow cutWindow(const cv::Mat& grey, const cv::Mat& mask, const cv::Mat& channel, double cx,
                        double cy, double angle, int side) {
  TextureWindow w;
  w.centre_x = cx;
  w.centre_y = cy;
  w.angle_rad = angle;
  const double c = std::cos(angle), s = std::sin(angle), h = (side - 1) / 2.0;
  // Window pixel (u, v) -> image (cx + c(u-h) - s(v-h), cy + s(u-h) + c(v-h)).
  const cv::Matx23d M(c, -s, cx - c * h + s * h, s, c, cy - s * h - c * h);
  w.grey = Image8::zeros(side, side, 1);
  w.mask = Image8::zeros(side, side, 1);
  cv::Mat g(side, side, CV_8UC1, w.grey.pixels.data());
  cv::Mat m(side, side, CV_8UC1, w.mask.pixels.data());
  cv::warpAffine(grey, g, cv::Mat(M), g.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, 0);
  cv::warpAffine(mask, m, cv::Mat(M), m.size(), cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, 0);
  if (!channel.empty()) {
    w.channel.assign(static_cast<std::size_t>(side) * side, 0.0f);
    cv::Mat ch(side, side, CV_32FC1, w.channel.data());
    cv::warpAffine(channel, ch, cv::Mat(M), ch.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_CONSTANT, 0);
  }
  w.leaf_fraction = cv::countNonZero(m) / static_cast<double>(side * side);
  return w;
}

}  // namespace

Result<std::vector<TextureWindow>> extractTextureWindows(const Image8& image,
                                                         const LeafImageSegmentation& leaf,
                                                         const TextureWindowParams& params,
                                                         const std::vector<float>* channel) {
  if (image.channels != 3 || image.empty()) {
    return makeError(ErrorCode::InvalidInput, "Texture windows need a non-empty RGB image.");
  }
  if (leaf.mask.width != image.width || leaf.mask.height != image.height ||
      leaf.mask.channels != 1) {
    return makeError(ErrorCode::InvalidInput, "The leaf mask does not match the image size.");
  }
  if (channel && channel->size() != static_cast<std::size_t>(image.width) * image.height) {
    return makeError(ErrorCode::InvalidInput,
                     "The colour channel does not have one value per image pixel.");
  }
  if (params.side_px < 8 || params.count < 1) {
    return makeError(ErrorCode::InvalidInput, "Texture windows need side_px >= 8 and count >= 1.");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  const cv::Mat mask(image.height, image.width, CV_8UC1,
                     const_cast<std::uint8_t*>(leaf.mask.pixels.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  const cv::Mat chan =
      channel ? cv::Mat(image.height, image.width, CV_32FC1, const_cast<float*>(channel->data()))
              : cv::Mat();

  const double angle = leaf.axis_angle_rad;
  const double ax = std::cos(angle), ay = std::sin(angle);
  std::vector<TextureWindow> out;
  const auto keep = [&](TextureWindow w) {
    if (w.leaf_fraction >= params.min_leaf_fraction) out.push_back(std::move(w));
  };

  if (params.layout == WindowLayout::Centre) {
    const double cx = (image.width - 1) / 2.0, cy = (image.height - 1) / 2.0;
    TextureWindow w = cutWindow(grey, mask, chan, cx, cy, angle, params.side_px);
    w.along_px = (cx - leaf.centroid_x) * ax + (cy - leaf.centroid_y) * ay;
    keep(std::move(w));
  } else {
    // Visible leaf length along the axis, and the leaf's middle across the axis in slabs of
    // a window's length, so each window sits on the leaf even when the leaf is off-centre.
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (int y = 0; y < image.height; ++y) {
      const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < image.width; ++x) {
        if (!row[x]) continue;
        const double t = (x - leaf.centroid_x) * ax + (y - leaf.centroid_y) * ay;
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
    }
    const double half = params.side_px / 2.0;
    const double first = lo + half, last = hi - half;
    if (first <= last) {
      for (int k = 0; k < params.count; ++k) {
        const double t = params.count == 1 ? (first + last) / 2
                                           : first + (last - first) * k / (params.count - 1);
        double sum = 0;
        long n = 0;
        for (int y = 0; y < image.height; ++y) {
          const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
          for (int x = 0; x < image.width; ++x) {
            if (!row[x]) continue;
            const double dx = x - leaf.centroid_x, dy = y - leaf.centroid_y;
            if (std::abs(dx * ax + dy * ay - t) > half) continue;
            sum += -dx * ay + dy * ax;
            ++n;
          }
        }
        if (n == 0) continue;
        const double across = sum / n;
        const double cx = leaf.centroid_x + t * ax - across * ay;
        const double cy = leaf.centroid_y + t * ay + across * ax;
        TextureWindow w = cutWindow(grey, mask, chan, cx, cy, angle, params.side_px);
        w.along_px = t;
        keep(std::move(w));
      }
    }
  }
  if (out.empty()) {
    return makeError(ErrorCode::NotFound,
                     "No texture window of " + std::to_string(params.side_px) + " px is " +
                         std::to_string(static_cast<int>(params.min_leaf_fraction * 100)) +
                         " % leaf: use smaller windows or move the camera closer to the leaf.");
  }
  return out;
}

}  // namespace phenoarm::core
