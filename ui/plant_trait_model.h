// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QAbstractTableModel>

#include "core/plant_traits.h"
#include "ui/trait_format.h"

namespace phenoarm::ui {

/// The plant row of the trait table: leaf count, stem height, plant height and stem diameter
/// (mm to one decimal, traits.json's numbers rounded), one column each, units in the headers;
/// unmeasured values show kUnmeasuredText with the reason as tooltip. No row until traits are
/// set. Read-only. GUI thread only.
class PlantTraitModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  /// Role of the cell's number in the header's unit (leaf count as int, the rest double); an
  /// invalid QVariant for an unmeasured trait.
  static constexpr int kValueRole = Qt::UserRole + 1;

  explicit PlantTraitModel(QObject* parent = nullptr);

  /// Shows the plant values of `traits`.
  void setTraits(const core::PlantTraits& traits);
  /// Shows no row.
  void clear();
  /// The trait of `column`.
  static PlantTrait traitOf(int column);

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

 private:
  const std::optional<double>* lengthTrait(PlantTrait trait) const;

  core::PlantTraits traits_;
  bool has_traits_ = false;
};

}  // namespace phenoarm::ui
