// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/point_colours.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace phenoarm::ui {
namespace {

// Tableau 10 without its grey, so no view or leaf looks like truth background.
constexpr std::array<Rgb, 9> kPalette{{{31, 119, 180},
                                       {255, 127, 14},
                                       {44, 160, 44},
                                       {214, 39, 40},
                                       {148, 103, 189},
                                       {140, 86, 75},
                                       {227, 119, 194},
                                       {188, 189, 34},
                                       {23, 190, 207}}};

// Viridis sampled at 0, 0.25, 0.5, 0.75, 1: perceptually ordered and colour-blind safe.
constexpr std::array<Rgb, 5> kHeightStops{
    {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};

constexpr Rgb kBackgroundGrey{150, 150, 150};
// Near-white: unlike any palette entry (one of which is brown) and bright against grey.
constexpr Rgb kStemWhite{245, 245, 235};
// Close to the 3D view's dark background, so dimmed organs recede without vanishing.
constexpr Rgb kDimTarget{40, 42, 48};
constexpr double kDimShare = 0.75;

float percentile(std::vector<float> values, double q) {
  const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

std::pair<float, float> heightRange(const SceneCloud& cloud) {
  const core::Workspace& ws = cloud.workspace;
  const bool has_crop = (ws.crop_max_base - ws.crop_min_base).minCoeff() > 0.0;
  const Eigen::AlignedBox3f crop(ws.crop_min_base.cast<float>(), ws.crop_max_base.cast<float>());
  std::vector<float> z;
  for (const auto& p : cloud.points_base) {
    if (has_crop && crop.contains(p)) z.push_back(p.z());
  }
  if (z.empty()) {
    for (const auto& p : cloud.points_base) z.push_back(p.z());
  }
  if (z.empty()) return {0.0f, 1.0f};
  return {percentile(z, 0.01), percentile(z, 0.99)};
}

Rgb paletteColour(std::size_t index) {
  return kPalette[index % kPalette.size()];
}

Rgb heightColour(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double scaled = t * static_cast<double>(kHeightStops.size() - 1);
  const auto lo = std::min(static_cast<std::size_t>(scaled), kHeightStops.size() - 2);
  const double f = scaled - static_cast<double>(lo);
  Rgb out{};
  for (int c = 0; c < 3; ++c) {
    const double v = (1.0 - f) * kHeightStops[lo][c] + f * kHeightStops[lo + 1][c];
    out[c] = static_cast<std::uint8_t>(std::lround(v));
  }
  return out;
}

Rgb labelColour(std::uint32_t label) {
  if (label == core::kLabelStem) return kStemWhite;
  if (core::isLeafLabel(label)) return paletteColour(label - core::kLabelLeafBase - 1);
  return kBackgroundGrey;
}

Rgb leafColour(int index) {
  return labelColour(core::leafLabel(index));
}

Rgb dimmedColour(const Rgb& colour) {
  Rgb out{};
  for (int c = 0; c < 3; ++c) {
    const double v = (1.0 - kDimShare) * colour[c] + kDimShare * kDimTarget[c];
    out[c] = static_cast<std::uint8_t>(std::lround(v));
  }
  return out;
}

std::vector<Rgb> segmentedColours(const core::LabelledCloud& cloud, int highlighted_leaf) {
  std::vector<Rgb> colours;
  colours.reserve(cloud.size());
  const bool dim = highlighted_leaf > 0;
  const std::uint32_t kept = dim ? core::leafLabel(highlighted_leaf) : 0;
  for (const core::LabelledPoint& p : cloud) {
    const Rgb c = labelColour(p.label);
    colours.push_back(dim && p.label != kept ? dimmedColour(c) : c);
  }
  return colours;
}

std::vector<Rgb> colourPoints(const SceneCloud& cloud, ColourMode mode) {
  const std::size_t n = cloud.points_base.size();
  std::vector<Rgb> colours(n, kBackgroundGrey);
  switch (mode) {
    case ColourMode::View:
      for (std::size_t i = 0; i < n; ++i) colours[i] = paletteColour(cloud.view_index[i]);
      break;
    case ColourMode::Height: {
      const auto [lo, hi] = heightRange(cloud);
      const float span = std::max(hi - lo, 1e-6f);
      for (std::size_t i = 0; i < n; ++i)
        colours[i] = heightColour((cloud.points_base[i].z() - lo) / span);
      break;
    }
    case ColourMode::TruthLabel:
      if (!cloud.hasTruthLabels()) break;
      for (std::size_t i = 0; i < n; ++i) colours[i] = labelColour(cloud.labels[i]);
      break;
    case ColourMode::Segmented:
      break;
  }
  return colours;
}

}  // namespace phenoarm::ui
