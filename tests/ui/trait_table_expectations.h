// SPDX-License-Identifier: GPL-3.0-or-later
// Checks that the trait table shows what results/traits.json says (shared by the window tests).
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <QAbstractItemModel>
#include <QString>

#include <gtest/gtest.h>

#include "ui/leaf_trait_model.h"
#include "ui/plant_trait_model.h"
#include "ui/trait_panel.h"

namespace phenoarm::ui::test {

inline QString qpath(const std::filesystem::path& p) {
  return QString::fromStdString(p.string());
}

// The table's text as a number; NaN for the unmeasured dash.
inline double cellNumber(const QAbstractItemModel& model, int row, int column) {
  const QString text = model.data(model.index(row, column)).toString();
  bool ok = false;
  const double value = text.toDouble(&ok);
  return ok ? value : std::nan("");
}

// Expects the cell to show `json` (a number or null) to one decimal.
inline void expectCellShows(const QAbstractItemModel& model, int row, int column, const nlohmann::json& json,
                     const std::string& what) {
  const QString text = model.data(model.index(row, column)).toString();
  if (json.is_null()) {
    EXPECT_EQ(text, QStringLiteral("\u2014")) << what;
  } else {
    // One decimal is within 0.05 of the value written.
    EXPECT_NEAR(cellNumber(model, row, column), json.get<double>(), 0.05 + 1e-9) << what << ": " << text.toStdString();
  }
}

inline nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// Checks the whole trait table against results/traits.json as written on disk.
inline void expectTableMatchesTraitsJson(const TraitPanel& panel, const std::filesystem::path& session) {
  const nlohmann::json doc = readJson(session / "results" / "traits.json");
  ASSERT_FALSE(doc.is_discarded()) << "traits.json does not parse";
  const auto& plant = doc.at("plant");
  const PlantTraitModel& plant_model = *panel.plantModel();
  ASSERT_EQ(plant_model.rowCount(), 1);
  const char* plant_keys[] = {"leaf_count", "stem_height_mm", "plant_height_mm", "stem_diameter_mm"};
  for (int c = 0; c < plant_model.columnCount(); ++c) {
    const auto trait = PlantTraitModel::traitOf(c);
    const char* key = plant_keys[static_cast<int>(trait)];
    expectCellShows(plant_model, 0, c, plant.at(key), key);
  }
  const auto& leaves = doc.at("leaves");
  const LeafTraitModel& leaf_model = *panel.leafModel();
  ASSERT_EQ(static_cast<std::size_t>(leaf_model.rowCount()), leaves.size());
  EXPECT_EQ(leaf_model.rowCount(), plant.at("leaf_count").get<int>());
  const std::pair<int, const char*> columns[] = {{LeafTraitModel::Length, "length_mm"},
                                                  {LeafTraitModel::Width, "width_mm"},
                                                  {LeafTraitModel::Area, "area_mm2"},
                                                  {LeafTraitModel::Inclination, "inclination_deg"},
                                                  {LeafTraitModel::Azimuth, "azimuth_deg"},
                                                  {LeafTraitModel::Points, "points"}};
  for (int row = 0; row < leaf_model.rowCount(); ++row) {
    const auto& leaf = leaves[static_cast<std::size_t>(row)];
    EXPECT_EQ(leaf_model.leafIndexAt(row), leaf.at("index").get<int>());
    for (const auto& [column, key] : columns) {
      expectCellShows(leaf_model, row, column, leaf.at(key), "leaf " + std::to_string(row + 1) + " " + key);
    }
  }
}

}  // namespace phenoarm::ui::test
