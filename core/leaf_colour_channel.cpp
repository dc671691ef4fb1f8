// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_colour_channel.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace phenoarm::core {

namespace {

struct ChannelInfo {
  ColourChannel channel;
  const char* name;
  double span;
};

// Spans: see colourChannelSpan's comment.
constexpr ChannelInfo kChannels[] = {
    {ColourChannel::None, "none", 1.0},   {ColourChannel::Greenness, "greenness", 0.3},
    {ColourChannel::Hue, "hue", 45.0},    {ColourChannel::LabA, "lab_a", 60.0},
    {ColourChannel::LabB, "lab_b", 60.0}, {ColourChannel::Saturation, "saturation", 0.6},
};

const ChannelInfo& info(ColourChannel c) {
  for (const auto& i : kChannels) {
    if (i.channel == c) return i;
  }
  return kChannels[0];
}

}  // namespace

const char* colourChannelName(ColourChannel channel) {
  return info(channel).name;
}

std::optional<ColourChannel> colourChannelFromName(const std::string& name) {
  for (const auto& i : kChannels) {
    if (name == i.name) return i.channel;
  }
  return std::nullopt;
}

const std::vector<ColourChannel>& colourChannels() {
  static const std::vector<ColourChannel> all = {ColourChannel::Greenness, ColourChannel::Hue,
                                                 ColourChannel::LabA, ColourChannel::LabB,
                                                 ColourChannel::Saturation};
  return all;
}

double colourChannelSpan(ColourChannel channel) {
  return info(channel).span;
}

std::vector<float> computeColourChannel(const Image8& rgb, ColourChannel channel) {
  if (channel == ColourChannel::None || rgb.channels != 3 || rgb.empty()) return {};
  const std::size_t n = static_cast<std::size_t>(rgb.width) * rgb.height;
  std::vector<float> out(n);
  if (channel == ColourChannel::Greenness) {
    for (std::size_t i = 0; i < n; ++i) {
      const float r = rgb.pixels[3 * i], g = rgb.pixels[3 * i + 1], b = rgb.pixels[3 * i + 2];
      const float sum = r + g + b;
      out[i] = sum > 0 ? g / sum : 1.0f / 3.0f;  // black has no colour: the grey point
    }
    return out;
  }
  const cv::Mat in(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.pixels.data()));
  cv::Mat f, conv;
  // Float input: OpenCV's 8-bit conversions quantise hue to 2 deg and shift a*, b* by 128.
  in.convertTo(f, CV_32FC3, 1.0 / 255.0);
  const bool lab = channel == ColourChannel::LabA || channel == ColourChannel::LabB;
  cv::cvtColor(f, conv, lab ? cv::COLOR_RGB2Lab : cv::COLOR_RGB2HSV);
  const int k = channel == ColourChannel::Hue ? 0 : channel == ColourChannel::LabB ? 2 : 1;
  for (int y = 0; y < rgb.height; ++y) {
    const cv::Vec3f* row = conv.ptr<cv::Vec3f>(y);
    for (int x = 0; x < rgb.width; ++x)
      out[static_cast<std::size_t>(y) * rgb.width + x] = row[x][k];
  }
  return out;
}

Image8 colourWindowToGrey(const std::vector<float>& values, const Image8& mask, double span) {
  Image8 out = Image8::zeros(mask.width, mask.height, 1);
  std::vector<float> leaf;
  leaf.reserve(values.size());
  for (std::size_t i = 0; i < values.size() && i < mask.pixels.size(); ++i) {
    if (mask.pixels[i]) leaf.push_back(values[i]);
  }
  double centre = 0;
  if (!leaf.empty()) {
    auto mid = leaf.begin() + static_cast<std::ptrdiff_t>(leaf.size() / 2);
    std::nth_element(leaf.begin(), mid, leaf.end());
    centre = *mid;
  }
  const double scale = span > 0 ? 256.0 / span : 0.0;
  for (std::size_t i = 0; i < values.size() && i < out.pixels.size(); ++i) {
    const double v = std::round(128.0 + (values[i] - centre) * scale);
    out.pixels[i] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
  }
  return out;
}

}  // namespace phenoarm::core
