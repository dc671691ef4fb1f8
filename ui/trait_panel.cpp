// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/trait_panel.h"

#include <algorithm>

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QTableView>
#include <QVBoxLayout>

#include "ui/leaf_trait_model.h"
#include "ui/plant_trait_model.h"

namespace phenoarm::ui {
namespace {

QTableView* makeTable(QAbstractItemModel* model, QWidget* parent) {
  auto* view = new QTableView(parent);
  view->setModel(model);
  view->verticalHeader()->hide();
  view->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  view->horizontalHeader()->setStretchLastSection(true);
  view->setEditTriggers(QAbstractItemView::NoEditTriggers);
  view->setAlternatingRowColors(true);
  view->setWordWrap(false);
  return view;
}

QLabel* makeHeading(const QString& text, QWidget* parent) {
  auto* label = new QLabel(text, parent);
  QFont font = label->font();
  font.setBold(true);
  label->setFont(font);
  return label;
}

}  // namespace

TraitPanel::TraitPanel(QWidget* parent) : QWidget(parent) {
  leaf_model_ = new LeafTraitModel(this);
  plant_model_ = new PlantTraitModel(this);
  plant_view_ = makeTable(plant_model_, this);
  plant_view_->setObjectName(QStringLiteral("plant_traits"));
  plant_view_->setSelectionMode(QAbstractItemView::NoSelection);
  plant_view_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  plant_view_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  leaf_view_ = makeTable(leaf_model_, this);
  leaf_view_->setObjectName(QStringLiteral("leaf_traits"));
  leaf_view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  leaf_view_->setSelectionMode(QAbstractItemView::SingleSelection);
  leaf_view_->setToolTip(tr("Select a leaf to highlight it in the 3D view; Ctrl+click clears."));
  message_ = new QLabel(this);
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  message_->setAlignment(Qt::AlignTop | Qt::AlignLeft);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(makeHeading(tr("Plant"), this));
  layout->addWidget(plant_view_);
  layout->addWidget(makeHeading(tr("Leaves"), this));
  layout->addWidget(leaf_view_);
  layout->addWidget(message_);
  layout->addStretch(1);

  connect(leaf_view_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          [this] { emit leafSelected(selectedLeaf()); });
  fitPlantViewHeight();
  showMessage(tr("No session open."));
}

void TraitPanel::setTraits(const core::TraitsDocument& doc) {
  plant_model_->setTraits(doc.traits);
  leaf_model_->setTraits(doc.traits);
  QStringList lines;
  for (const std::string& w : doc.traits.warnings) lines << QStringLiteral("\u2022 ") + QString::fromStdString(w);
  message_->setText(lines.isEmpty() ? tr("No warnings.") : tr("Warnings:\n%1").arg(lines.join(QLatin1Char('\n'))));
  fitPlantViewHeight();
  fitLeafViewHeight();
}

void TraitPanel::showMessage(const QString& message) {
  plant_model_->clear();
  leaf_model_->clear();
  message_->setText(message);
  fitLeafViewHeight();
}

void TraitPanel::selectLeaf(int leaf_index) {
  const int row = leaf_model_->rowOfLeaf(leaf_index);
  if (row < 0) {
    leaf_view_->clearSelection();
  } else {
    leaf_view_->selectRow(row);
  }
}

int TraitPanel::selectedLeaf() const {
  const QModelIndexList rows = leaf_view_->selectionModel()->selectedRows();
  return rows.isEmpty() ? 0 : leaf_model_->leafIndexAt(rows.first().row());
}

QString TraitPanel::messageText() const {
  return message_->text();
}

void TraitPanel::fitPlantViewHeight() {
  // One row and the header, without the empty space a table view asks for by default.
  const int height = plant_view_->horizontalHeader()->sizeHint().height() +
                     plant_view_->verticalHeader()->defaultSectionSize() + 2 * plant_view_->frameWidth();
  plant_view_->setFixedHeight(height);
}

void TraitPanel::fitLeafViewHeight() {
  // As tall as its rows, so the warnings sit right under the table; a plant with more
  // leaves than fit scrolls, as the layout may shrink the view below this.
  constexpr int kMinimumRows = 3;
  const int rows = std::max(leaf_model_->rowCount(), kMinimumRows);
  const int height = leaf_view_->horizontalHeader()->sizeHint().height() +
                     rows * leaf_view_->verticalHeader()->defaultSectionSize() + 2 * leaf_view_->frameWidth();
  leaf_view_->setMaximumHeight(height);
}

}  // namespace phenoarm::ui

