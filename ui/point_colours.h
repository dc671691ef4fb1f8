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
  Segmented,   ///< the pipeline's labels from results/segmented.pcd, with the leaf overlays
};

/// An 8-bit RGB colour.
using Rgb = std::array<std::uint8_t, 3>;

/// One colour per point of `cloud` for `mode`: Height maps heightRange() onto the colour
/// map (clamped beyond it); TruthLabel without labels is all grey; Segmented is all grey
/// (the raw views carry no pipeline labels; segmentedColours() colours the result cloud).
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

/// The colour of an organ label (truth or pipeline): grey background, near-white stem, a
/// palette colour per leaf, the same one for leaf k in the 3D view and the trait table.
Rgb labelColour(std::uint32_t label);

/// The colour of leaf `index` (1-based, bottom to top): labelColour(core::leafLabel(index)).
Rgb leafColour(int index);

/// `colour` faded three quarters of the way to a dark grey: what the points of the organs
/// that are not highlighted look like while one leaf is.
Rgb dimmedColour(const Rgb& colour);

/// One colour per point of the segmented cloud: labelColour() of each label; with
/// `highlighted_leaf` > 0, every point not of that leaf is dimmedColour()ed.
std::vector<Rgb> segmentedColours(const core::LabelledCloud& cloud, int highlighted_leaf = 0);

}  // namespace phenoarm::ui
