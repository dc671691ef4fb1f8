// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QAbstractTableModel>

#include "core/plant_traits.h"

namespace phenoarm::ui {

/// The per-leaf rows of the trait table: one row per leaf, bottom to top, values in mm, mm²
/// and degrees to one decimal, exactly traits.json's numbers rounded. An unmeasured value
/// shows kUnmeasuredText with the reason (from the warnings) as its tooltip. The Leaf column
/// carries the leaf's 3D-view colour as its decoration. Read-only. GUI thread only.
class LeafTraitModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  /// The columns, in order.
  enum Column { Leaf, Length, Width, Area, Inclination, Azimuth, Points, ColumnCount };
  /// Role of the cell's number in the header's unit (a double; the leaf index and point count
  /// as int); an invalid QVariant for an unmeasured trait.
  static constexpr int kValueRole = Qt::UserRole + 1;

  explicit LeafTraitModel(QObject* parent = nullptr);

  /// Shows the leaves of `traits` (replacing what was shown).
  void setTraits(const core::PlantTraits& traits);
  /// Shows no rows.
  void clear();
  /// The leaf index (1-based) of `row`, or 0 when there is no such row.
  int leafIndexAt(int row) const;
  /// The row of leaf `leaf_index`, or -1.
  int rowOfLeaf(int leaf_index) const;

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

 private:
  QVariant display(const core::LeafTraits& leaf, int column) const;
  QVariant value(const core::LeafTraits& leaf, int column) const;

  core::PlantTraits traits_;
};

}  // namespace phenoarm::ui
