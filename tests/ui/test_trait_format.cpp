// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/trait_format.h"

#include <gtest/gtest.h>

#include "core/units.h"

namespace phenoarm::ui {
namespace {

TEST(FormatTrait, OneDecimalInTheUnitOfTheFactor) {
  // 0.17646 m is 176.46 mm, which rounds to 176.5 at one decimal.
  EXPECT_EQ(formatTrait(0.17646, core::kMmPerM), QStringLiteral("176.5"));
  // 0.00281 m2 is 2810 mm2: the trailing zero decimal is kept, so columns line up.
  EXPECT_EQ(formatTrait(0.00281, core::kMm2PerM2), QStringLiteral("2810.0"));
  // pi/4 rad is 45 degrees.
  EXPECT_EQ(formatTrait(core::kPi / 4, core::kDegPerRad), QStringLiteral("45.0"));
}

TEST(FormatTrait, UnmeasuredIsADashNeverZero) {
  EXPECT_EQ(formatTrait(std::nullopt, core::kMmPerM), kUnmeasuredText);
  EXPECT_EQ(formatTrait(0.0, core::kMmPerM), QStringLiteral("0.0"));
}

TEST(LeafTraitReason, CollectsOnlyThatLeafsWarnings) {
  core::PlantTraits traits;
  traits.warnings = {"leaf 1: no flat patch at the centre; normal is null",
                     "leaf 12: too few points across the blade; width and area are null",
                     "leaf 1: too few points across the blade; width and area are null", "stem: not found"};
  // "leaf 12:" must not count as leaf 1; both leaf 1 warnings, in order, one per line.
  EXPECT_EQ(leafTraitReason(traits, 1),
            QStringLiteral("leaf 1: no flat patch at the centre; normal is null\n"
                           "leaf 1: too few points across the blade; width and area are null"));
  EXPECT_EQ(leafTraitReason(traits, 12),
            QStringLiteral("leaf 12: too few points across the blade; width and area are null"));
}

TEST(LeafTraitReason, FallsBackToAllWarningsThenToANote) {
  core::PlantTraits traits;
  traits.warnings = {"crop: the merged cloud is empty (no valid samples in any view)"};
  const QString reason = leafTraitReason(traits, 3);
  EXPECT_TRUE(reason.contains(QStringLiteral("crop: the merged cloud is empty"))) << reason.toStdString();
  traits.warnings.clear();
  EXPECT_TRUE(leafTraitReason(traits, 3).contains(QStringLiteral("no reason"))) << leafTraitReason(traits, 3).toStdString();
}

TEST(PlantTraitReason, PicksTheWarningsAboutTheTrait) {
  core::PlantTraits traits;
  traits.warnings = {"stem: not found; stem height and diameter are null",
                     "plant height: no plant point above the soil; null",
                     "stem diameter: too few stem samples for the chosen method; null",
                     "leaf 2: no flat patch at the centre; normal is null"};
  const QString stem_height = plantTraitReason(traits, PlantTrait::StemHeight);
  EXPECT_TRUE(stem_height.contains(QStringLiteral("stem: not found")));
  EXPECT_FALSE(stem_height.contains(QStringLiteral("plant height:")));
  EXPECT_FALSE(stem_height.contains(QStringLiteral("leaf 2")));
  const QString plant_height = plantTraitReason(traits, PlantTrait::PlantHeight);
  EXPECT_EQ(plant_height, QStringLiteral("plant height: no plant point above the soil; null"));
  const QString diameter = plantTraitReason(traits, PlantTrait::StemDiameter);
  EXPECT_TRUE(diameter.contains(QStringLiteral("stem: not found")));
  EXPECT_TRUE(diameter.contains(QStringLiteral("stem diameter: too few")));
  EXPECT_FALSE(diameter.contains(QStringLiteral("plant height")));
}

}  // namespace
}  // namespace phenoarm::ui
