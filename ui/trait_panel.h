// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QWidget>

#include "core/traits_io.h"

class QLabel;
class QTableView;

namespace phenoarm::ui {

class LeafTraitModel;
class PlantTraitModel;

/// The trait table beside the 3D view: the plant's values in a one-row table above one row
/// per leaf, and the pipeline's warnings (or why there are no traits) below. Selecting a
/// leaf row reports the leaf, so the 3D view can highlight it. GUI thread only.
class TraitPanel : public QWidget {
  Q_OBJECT

 public:
  explicit TraitPanel(QWidget* parent = nullptr);

  /// Shows the traits of `doc` and lists its warnings.
  void setTraits(const core::TraitsDocument& doc);
  /// Empties both tables and shows `message` instead (e.g. why there are no traits).
  void showMessage(const QString& message);
  /// Selects the row of leaf `leaf_index` (0 clears the selection); emits leafSelected().
  void selectLeaf(int leaf_index);
  /// The leaf whose row is selected, 0 for none.
  int selectedLeaf() const;

  /// The models and views, for tests and for the window's layout.
  const LeafTraitModel* leafModel() const { return leaf_model_; }
  const PlantTraitModel* plantModel() const { return plant_model_; }
  QTableView* leafView() const { return leaf_view_; }
  QTableView* plantView() const { return plant_view_; }
  /// The text under the tables: the warnings, or the message of showMessage().
  QString messageText() const;

 signals:
  /// The user selected the row of leaf `leaf_index`, or cleared the selection (0).
  void leafSelected(int leaf_index);

 private:
  void fitPlantViewHeight();
  void fitLeafViewHeight();

  LeafTraitModel* leaf_model_ = nullptr;
  PlantTraitModel* plant_model_ = nullptr;
  QTableView* leaf_view_ = nullptr;
  QTableView* plant_view_ = nullptr;
  QLabel* message_ = nullptr;
};

}  // namespace phenoarm::ui
