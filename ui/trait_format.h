// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

#include <QString>

#include "core/plant_traits.h"

namespace phenoarm::ui {

/// What a table cell shows for a trait that could not be measured.
inline const QString kUnmeasuredText = QStringLiteral("\u2014");

/// `value` (program units: metres, square metres, radians) times `factor` (e.g.
/// core::kMmPerM), to one decimal in the C locale ("123.4"), or kUnmeasuredText when empty.
/// One decimal of mm is below the instrument's resolution, so nothing is lost.
QString formatTrait(const std::optional<double>& value, double factor);

/// Why a trait of leaf `leaf_index` is unmeasured: every plant warning about that leaf
/// ("leaf k: ..."), one per line; without one, all the plant's warnings (a plant-wide
/// failure is then the likely reason); without any, a note that traits.json gives none.
QString leafTraitReason(const core::PlantTraits& traits, int leaf_index);

/// The plant-level traits the trait table shows.
enum class PlantTrait { LeafCount, StemHeight, PlantHeight, StemDiameter };

/// Why a plant trait is unmeasured: the warnings that name it (stem height and diameter: those
/// about the stem; plant height: those about plant height; leaf count: the segmentation's),
/// one per line, falling back as leafTraitReason() does.
QString plantTraitReason(const core::PlantTraits& traits, PlantTrait trait);

}  // namespace phenoarm::ui
