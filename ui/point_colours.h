// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "ui/scene_cloud.h"

namespace phenoarm::ui {

/// How the 3D view colours the points of a session.
enum class ColourMode {
  View,        ///< one distinct colour per recorded view
  Height,      ///< z in the base frame through a colour map, low blue to high yellow
  TruthLabel,  ///< organ label from truth/view_NN_labels.pcd: background, stem, each leaf
};

/// An 8-bit RGB colour.
using Rgb = std::array<std::uint8_t, 3>;

/// One colour per point of `cloud` for `mode`: Height maps heightRange() onto the colour
/// map (clamped beyond it); TruthLabel without labels is all grey.
std::vector<Rgb> colourPoints(const SceneCloud& cloud, ColourMode mode);

/// The z range (base frame, metres) the height colours span: the 1st to 99th percentile of
/// z of the points inside the workspace crop box, or of all points when the box is empty or
/// holds none. Percentiles, so a few stray points do not flatten the map; the crop box, so
/// the plant rather than the wall behind it spans the map. {0, 1} without points.
std::pair<float, float> heightRange(const SceneCloud& cloud);

/// The distinct colour number `index` (views, leaves); cycles after ten.
Rgb paletteColour(std::size_t index);

/// The colour-map colour of `t` in [0, 1] (clamped): dark blue, teal, green, yellow.
Rgb heightColour(double t);

/// The colour of a truth label: grey background, near-white stem, a palette colour per leaf.
Rgb labelColour(std::uint32_t label);

}  // namespace phenoarm::ui
