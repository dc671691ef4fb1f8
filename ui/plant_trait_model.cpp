// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_trait_model.h"

#include <iterator>

#include "core/units.h"

namespace phenoarm::ui {
namespace {

constexpr PlantTrait kColumns[] = {PlantTrait::LeafCount, PlantTrait::StemHeight, PlantTrait::PlantHeight,
                                   PlantTrait::StemDiameter};
constexpr int kColumnCount = static_cast<int>(std::size(kColumns));

}  // namespace

PlantTraitModel::PlantTraitModel(QObject* parent) : QAbstractTableModel(parent) {}

void PlantTraitModel::setTraits(const core::PlantTraits& traits) {
  beginResetModel();
  traits_ = traits;
  has_traits_ = true;
  endResetModel();
}

void PlantTraitModel::clear() {
  beginResetModel();
  traits_ = core::PlantTraits{};
  has_traits_ = false;
  endResetModel();
}

PlantTrait PlantTraitModel::traitOf(int column) {
  return kColumns[column];
}

const std::optional<double>* PlantTraitModel::lengthTrait(PlantTrait trait) const {
  switch (trait) {
    case PlantTrait::StemHeight: return &traits_.stem_height_m;
    case PlantTrait::PlantHeight: return &traits_.plant_height_m;
    case PlantTrait::StemDiameter: return &traits_.stem_diameter_m;
    case PlantTrait::LeafCount: break;
  }
  return nullptr;
}

int PlantTraitModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() || !has_traits_ ? 0 : 1;
}

int PlantTraitModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant PlantTraitModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || index.column() >= kColumnCount) return {};
  const PlantTrait trait = traitOf(index.column());
  const std::optional<double>* metres = lengthTrait(trait);
  switch (role) {
    case Qt::DisplayRole:
      return metres ? formatTrait(*metres, core::kMmPerM) : QString::number(traits_.leaf_count);
    case kValueRole:
      if (!metres) return traits_.leaf_count;
      return *metres ? QVariant(**metres * core::kMmPerM) : QVariant();
    case Qt::ToolTipRole:
      if (metres && !*metres) return plantTraitReason(traits_, trait);
      if (!metres && traits_.leaf_count == 0) return plantTraitReason(traits_, trait);
      return {};
    case Qt::TextAlignmentRole:
      return QVariant::fromValue(Qt::AlignRight | Qt::AlignVCenter);
    default:
      return {};
  }
}

QVariant PlantTraitModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole || section < 0 || section >= kColumnCount) {
    return QAbstractTableModel::headerData(section, orientation, role);
  }
  switch (traitOf(section)) {
    case PlantTrait::LeafCount: return tr("Leaves");
    case PlantTrait::StemHeight: return tr("Stem height (mm)");
    case PlantTrait::PlantHeight: return tr("Plant height (mm)");
    case PlantTrait::StemDiameter: return tr("Stem diameter (mm)");
  }
  return {};
}

}  // namespace phenoarm::ui
