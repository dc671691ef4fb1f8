// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/leaf_trait_model.h"

#include <QColor>

#include <gtest/gtest.h>

#include "core/units.h"
#include "ui/point_colours.h"
#include "ui/trait_format.h"

namespace phenoarm::ui {
namespace {

// Two leaves: leaf 1 fully measured, leaf 2 without width, area and inclination.
core::PlantTraits twoLeaves() {
  core::PlantTraits traits;
  traits.leaf_count = 2;
  core::LeafTraits first;
  first.index = 1;
  first.length_m = 0.17646;
  first.width_m = 0.021;
  first.area_m2 = 0.00281;
  first.inclination_rad = core::kPi / 6;
  first.azimuth_rad = -core::kPi / 2;
  first.points = 812;
  core::LeafTraits second;
  second.index = 2;
  second.length_m = 0.2504;
  second.azimuth_rad = core::kPi;
  second.points = 37;
  second.whorl = true;
  traits.leaves = {first, second};
  traits.warnings = {"leaf 2: too few points across the blade; width and area are null"};
  return traits;
}

QString text(const LeafTraitModel& model, int row, int column) {
  return model.data(model.index(row, column)).toString();
}

TEST(LeafTraitModel, OneRowPerLeafWithUnitsInTheHeaders) {
  LeafTraitModel model;
  EXPECT_EQ(model.rowCount(), 0);
  model.setTraits(twoLeaves());
  EXPECT_EQ(model.rowCount(), 2);
  EXPECT_EQ(model.columnCount(), 7);  // leaf, length, width, area, inclination, azimuth, points
  EXPECT_EQ(model.headerData(LeafTraitModel::Length, Qt::Horizontal).toString(), QStringLiteral("Length (mm)"));
  EXPECT_EQ(model.headerData(LeafTraitModel::Width, Qt::Horizontal).toString(), QStringLiteral("Width (mm)"));
  EXPECT_EQ(model.headerData(LeafTraitModel::Area, Qt::Horizontal).toString(), QStringLiteral("Area (mm\u00b2)"));
  EXPECT_EQ(model.headerData(LeafTraitModel::Inclination, Qt::Horizontal).toString(),
            QStringLiteral("Inclination (\u00b0)"));
  EXPECT_EQ(model.headerData(LeafTraitModel::Azimuth, Qt::Horizontal).toString(), QStringLiteral("Azimuth (\u00b0)"));
}

TEST(LeafTraitModel, ValuesInMillimetresAndDegreesToOneDecimal) {
  LeafTraitModel model;
  model.setTraits(twoLeaves());
  EXPECT_EQ(text(model, 0, LeafTraitModel::Leaf), QStringLiteral("1"));
  EXPECT_EQ(text(model, 0, LeafTraitModel::Length), QStringLiteral("176.5"));  // 0.17646 m
  EXPECT_EQ(text(model, 0, LeafTraitModel::Width), QStringLiteral("21.0"));    // 0.021 m
  EXPECT_EQ(text(model, 0, LeafTraitModel::Area), QStringLiteral("2810.0"));   // 0.00281 m2
  EXPECT_EQ(text(model, 0, LeafTraitModel::Inclination), QStringLiteral("30.0"));  // pi/6
  EXPECT_EQ(text(model, 0, LeafTraitModel::Azimuth), QStringLiteral("-90.0"));     // -pi/2
  EXPECT_EQ(text(model, 0, LeafTraitModel::Points), QStringLiteral("812"));
  // The value role keeps the unrounded number in the header's unit.
  EXPECT_NEAR(model.data(model.index(0, LeafTraitModel::Length), LeafTraitModel::kValueRole).toDouble(), 176.46, 1e-9);
  EXPECT_EQ(text(model, 1, LeafTraitModel::Leaf), QStringLiteral("2 (whorl)"));
  EXPECT_EQ(text(model, 1, LeafTraitModel::Azimuth), QStringLiteral("180.0"));  // pi
}

TEST(LeafTraitModel, UnmeasuredShowsDashWithTheReason) {
  LeafTraitModel model;
  model.setTraits(twoLeaves());
  for (int column : {LeafTraitModel::Width, LeafTraitModel::Area, LeafTraitModel::Inclination}) {
    const QModelIndex cell = model.index(1, column);
    EXPECT_EQ(model.data(cell).toString(), kUnmeasuredText) << "column " << column;
    EXPECT_FALSE(model.data(cell, LeafTraitModel::kValueRole).isValid()) << "column " << column;
    EXPECT_TRUE(model.data(cell, Qt::ToolTipRole).toString().contains(QStringLiteral("too few points across")))
        << "column " << column;
  }
  // A measured cell has no reason to give.
  EXPECT_FALSE(model.data(model.index(1, LeafTraitModel::Length), Qt::ToolTipRole).isValid());
}

TEST(LeafTraitModel, SwatchIsTheLeafsViewColour) {
  LeafTraitModel model;
  model.setTraits(twoLeaves());
  for (int row = 0; row < 2; ++row) {
    const Rgb c = leafColour(row + 1);
    EXPECT_EQ(model.data(model.index(row, LeafTraitModel::Leaf), Qt::DecorationRole).value<QColor>(),
              QColor(c[0], c[1], c[2]))
        << "row " << row;
  }
  EXPECT_FALSE(model.data(model.index(0, LeafTraitModel::Length), Qt::DecorationRole).isValid());
}

TEST(LeafTraitModel, MapsRowsToLeafIndicesAndBack) {
  core::PlantTraits traits = twoLeaves();
  traits.leaves[0].index = 3;  // indices need not be the row numbers
  LeafTraitModel model;
  model.setTraits(traits);
  EXPECT_EQ(model.leafIndexAt(0), 3);
  EXPECT_EQ(model.leafIndexAt(1), 2);
  EXPECT_EQ(model.leafIndexAt(2), 0);
  EXPECT_EQ(model.rowOfLeaf(2), 1);
  EXPECT_EQ(model.rowOfLeaf(7), -1);
  model.clear();
  EXPECT_EQ(model.rowCount(), 0);
}

}  // namespace
}  // namespace phenoarm::ui
