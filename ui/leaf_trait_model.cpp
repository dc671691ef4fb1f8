// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/leaf_trait_model.h"

#include <utility>

#include <QColor>

#include "core/units.h"
#include "ui/point_colours.h"
#include "ui/trait_format.h"

namespace phenoarm::ui {
namespace {

// The trait of `column` in program units and its factor to the header's unit; nullopt for
// the columns that are not optional measurements.
std::pair<std::optional<double>, double> measurement(const core::LeafTraits& leaf, int column) {
  switch (column) {
    case LeafTraitModel::Length: return {leaf.length_m, core::kMmPerM};
    case LeafTraitModel::Width: return {leaf.width_m, core::kMmPerM};
    case LeafTraitModel::Area: return {leaf.area_m2, core::kMm2PerM2};
    case LeafTraitModel::Inclination: return {leaf.inclination_rad, core::kDegPerRad};
    case LeafTraitModel::Azimuth: return {leaf.azimuth_rad, core::kDegPerRad};
    default: return {std::nullopt, 1.0};
  }
}

bool isMeasurement(int column) {
  return column >= LeafTraitModel::Length && column <= LeafTraitModel::Azimuth;
}

}  // namespace

LeafTraitModel::LeafTraitModel(QObject* parent) : QAbstractTableModel(parent) {}

void LeafTraitModel::setTraits(const core::PlantTraits& traits) {
  beginResetModel();
  traits_ = traits;
  endResetModel();
}

void LeafTraitModel::clear() {
  setTraits(core::PlantTraits{});
}

int LeafTraitModel::leafIndexAt(int row) const {
  if (row < 0 || row >= rowCount()) return 0;
  return traits_.leaves[static_cast<std::size_t>(row)].index;
}

int LeafTraitModel::rowOfLeaf(int leaf_index) const {
  for (int row = 0; row < rowCount(); ++row) {
    if (traits_.leaves[static_cast<std::size_t>(row)].index == leaf_index) return row;
  }
  return -1;
}

int LeafTraitModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(traits_.leaves.size());
}

int LeafTraitModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant LeafTraitModel::display(const core::LeafTraits& leaf, int column) const {
  if (column == Leaf) {
    return leaf.whorl ? tr("%1 (whorl)").arg(leaf.index) : QString::number(leaf.index);
  }
  if (column == Points) return QString::number(static_cast<qulonglong>(leaf.points));
  const auto [trait, factor] = measurement(leaf, column);
  return formatTrait(trait, factor);
}

QVariant LeafTraitModel::value(const core::LeafTraits& leaf, int column) const {
  if (column == Leaf) return leaf.index;
  if (column == Points) return static_cast<qulonglong>(leaf.points);
  const auto [trait, factor] = measurement(leaf, column);
  return trait ? QVariant(*trait * factor) : QVariant();
}

QVariant LeafTraitModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || index.column() >= ColumnCount) return {};
  const core::LeafTraits& leaf = traits_.leaves[static_cast<std::size_t>(index.row())];
  const int column = index.column();
  switch (role) {
    case Qt::DisplayRole:
      return display(leaf, column);
    case kValueRole:
      return value(leaf, column);
    case Qt::DecorationRole:
      if (column != Leaf) return {};
      {
        const Rgb c = leafColour(leaf.index);
        return QColor(c[0], c[1], c[2]);
      }
    case Qt::ToolTipRole:
      if (column == Leaf && leaf.whorl) return tr("Leaf %1: the unfolding whorl leaf").arg(leaf.index);
      if (isMeasurement(column) && !measurement(leaf, column).first) return leafTraitReason(traits_, leaf.index);
      return {};
    case Qt::TextAlignmentRole:
      return QVariant::fromValue(column == Leaf ? Qt::AlignLeft | Qt::AlignVCenter
                                                : Qt::AlignRight | Qt::AlignVCenter);
    default:
      return {};
  }
}

QVariant LeafTraitModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) {
    return QAbstractTableModel::headerData(section, orientation, role);
  }
  switch (section) {
    case Leaf: return tr("Leaf");
    case Length: return tr("Length (mm)");
    case Width: return tr("Width (mm)");
    case Area: return tr("Area (mm\u00b2)");
    case Inclination: return tr("Inclination (\u00b0)");
    case Azimuth: return tr("Azimuth (\u00b0)");
    case Points: return tr("Points");
    default: return {};
  }
}

}  // namespace phenoarm::ui
