// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

namespace phenoarm::core {

/// An 8-bit image: row-major, channels interleaved, 1 channel (grey, labels or a 0/255 mask)
/// or 3 (R, G, B in that order, not OpenCV's BGR). A plain value type so that public headers
/// stay free of OpenCV, which the core uses only inside its .cpp files.
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * channels bytes

  /// A black image of the given size.
  static Image8 zeros(int width, int height, int channels) {
    Image8 image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.pixels.assign(static_cast<std::size_t>(width) * height * channels, 0);
    return image;
  }
  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  std::size_t index(int x, int y, int c = 0) const {
    return (static_cast<std::size_t>(y) * width + x) * channels + c;
  }
  std::uint8_t& at(int x, int y, int c = 0) { return pixels[index(x, y, c)]; }
  std::uint8_t at(int x, int y, int c = 0) const { return pixels[index(x, y, c)]; }
};

}  // namespace phenoarm::core
