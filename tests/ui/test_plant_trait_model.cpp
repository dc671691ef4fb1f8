// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_trait_model.h"

#include <gtest/gtest.h>

namespace phenoarm::ui {
namespace {

QString text(const PlantTraitModel& model, int column) {
  return model.data(model.index(0, column)).toString();
}

int columnOf(PlantTrait trait) {
  for (int c = 0; c < 4; ++c) {
    if (PlantTraitModel::traitOf(c) == trait) return c;
  }
  return -1;
}

TEST(PlantTraitModel, NoRowUntilTraitsAreSet) {
  PlantTraitModel model;
  EXPECT_EQ(model.rowCount(), 0);
  model.setTraits(core::PlantTraits{});
  EXPECT_EQ(model.rowCount(), 1);
  model.clear();
  EXPECT_EQ(model.rowCount(), 0);
}

TEST(PlantTraitModel, ShowsCountAndLengthsInMillimetres) {
  core::PlantTraits traits;
  traits.leaf_count = 5;
  traits.stem_height_m = 0.11023;
  traits.plant_height_m = 0.4028;
  traits.stem_diameter_m = 0.00914;
  PlantTraitModel model;
  model.setTraits(traits);
  ASSERT_EQ(model.columnCount(), 4);
  EXPECT_EQ(text(model, columnOf(PlantTrait::LeafCount)), QStringLiteral("5"));
  EXPECT_EQ(text(model, columnOf(PlantTrait::StemHeight)), QStringLiteral("110.2"));   // 0.11023 m
  EXPECT_EQ(text(model, columnOf(PlantTrait::PlantHeight)), QStringLiteral("402.8"));  // 0.4028 m
  EXPECT_EQ(text(model, columnOf(PlantTrait::StemDiameter)), QStringLiteral("9.1"));   // 0.00914 m
  EXPECT_EQ(model.headerData(columnOf(PlantTrait::StemHeight), Qt::Horizontal).toString(),
            QStringLiteral("Stem height (mm)"));
  EXPECT_EQ(model.headerData(columnOf(PlantTrait::StemDiameter), Qt::Horizontal).toString(),
            QStringLiteral("Stem diameter (mm)"));
}

TEST(PlantTraitModel, UnmeasuredShowsDashWithTheReason) {
  core::PlantTraits traits;
  traits.leaf_count = 3;
  traits.plant_height_m = 0.3;
  traits.warnings = {"stem: not found; stem height and diameter are null"};
  PlantTraitModel model;
  model.setTraits(traits);
  for (PlantTrait trait : {PlantTrait::StemHeight, PlantTrait::StemDiameter}) {
    const QModelIndex cell = model.index(0, columnOf(trait));
    EXPECT_EQ(model.data(cell).toString(), kUnmeasuredText);
    EXPECT_FALSE(model.data(cell, PlantTraitModel::kValueRole).isValid());
    EXPECT_EQ(model.data(cell, Qt::ToolTipRole).toString(),
              QStringLiteral("stem: not found; stem height and diameter are null"));
  }
  EXPECT_EQ(text(model, columnOf(PlantTrait::PlantHeight)), QStringLiteral("300.0"));
  EXPECT_FALSE(model.data(model.index(0, columnOf(PlantTrait::PlantHeight)), Qt::ToolTipRole).isValid());
}

}  // namespace
}  // namespace phenoarm::ui
