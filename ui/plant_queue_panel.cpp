// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_queue_panel.h"

#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QStyledItemDelegate>
#include <QTableView>
#include <QTimer>
#include <QVBoxLayout>

#include "ui/plant_queue_model.h"

namespace phenoarm::ui {
namespace {

// A plant queue is a few hundred short lines; anything this big is the wrong file.
constexpr qint64 kMaxCsvBytes = 4 * 1024 * 1024;
// The "Today" count is refreshed this often, so it drops to 0 after midnight.
constexpr int kTodayRefreshMs = 60 * 1000;

// Colours the status cell, so a failed plant stands out in a long queue without hovering.
class StatusDelegate : public QStyledItemDelegate {
 public:
  using QStyledItemDelegate::QStyledItemDelegate;

 protected:
  void initStyleOption(QStyleOptionViewItem* option, const QModelIndex& index) const override {
    QStyledItemDelegate::initStyleOption(option, index);
    const auto status = static_cast<PlantStatus>(index.data(PlantQueueModel::kStatusRole).toInt());
    QColor colour;
    switch (status) {
      case PlantStatus::Waiting:
        return;
      case PlantStatus::Scanning:
        colour = QColor(0x15, 0x65, 0xc0);
        break;
      case PlantStatus::Scanned:
        colour = QColor(0x1b, 0x7a, 0x2e);
        break;
      case PlantStatus::Failed:
        colour = QColor(0xc6, 0x28, 0x28);
        option->font.setBold(true);
        break;
    }
    option->palette.setColor(QPalette::Text, colour);
  }
};

}  // namespace

PlantQueuePanel::PlantQueuePanel(QWidget* parent) : QWidget(parent) {
  model_ = new PlantQueueModel(this);
  view_ = new QTableView(this);
  view_->setObjectName(QStringLiteral("plant_queue"));
  view_->setModel(model_);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setSelectionMode(QAbstractItemView::SingleSelection);
  view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  view_->setAlternatingRowColors(true);
  view_->setWordWrap(false);
  view_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  view_->horizontalHeader()->setStretchLastSection(true);
  view_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  view_->setToolTip(tr("Click a plant to make it the next one scanned."));
  view_->setItemDelegateForColumn(PlantQueueModel::Status, new StatusDelegate(view_));
  empty_hint_ =
      new QLabel(tr("No plants yet: press Import CSV\u2026 and choose a CSV with the columns "
                    "plant_id, batch, treatment (one plant per line)."),
                 this);
  empty_hint_->setWordWrap(true);

  import_ = new QPushButton(tr("Import CSV\u2026"), this);
  import_->setToolTip(tr("Load the queue from a CSV with the columns plant_id, batch, treatment."));
  previous_ = new QPushButton(tr("\u25C0 Previous"), this);
  next_ = new QPushButton(tr("Next \u25B6"), this);
  today_ = new QLabel(this);
  today_->setObjectName(QStringLiteral("todays_scans"));

  auto* top = new QHBoxLayout;
  top->addWidget(import_);
  top->addStretch(1);
  top->addWidget(today_);
  auto* bottom = new QHBoxLayout;
  bottom->addWidget(previous_);
  bottom->addWidget(next_);
  bottom->addStretch(1);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addWidget(empty_hint_);
  layout->addWidget(view_, 1);
  layout->addLayout(bottom);

  connect(import_, &QPushButton::clicked, this, &PlantQueuePanel::chooseCsvFile);
  connect(previous_, &QPushButton::clicked, model_, &PlantQueueModel::previous);
  connect(next_, &QPushButton::clicked, model_, &PlantQueueModel::next);
  connect(model_, &PlantQueueModel::currentRowChanged, this, &PlantQueuePanel::showCurrent);
  connect(view_->selectionModel(), &QItemSelectionModel::selectionChanged, this, [this] {
    const QModelIndexList rows = view_->selectionModel()->selectedRows();
    // A click makes its row current; the current plant stays selected otherwise (a
    // Ctrl+click cannot leave the queue without one, nor a click move a locked queue).
    if (!rows.isEmpty() && !locked_) {
      model_->setCurrentRow(rows.first().row());
    } else if (rows.isEmpty() || rows.first().row() != model_->currentRow()) {
      selectCurrent();
    }
  });
  connect(model_, &QAbstractItemModel::dataChanged, this, &PlantQueuePanel::updateLabels);
  connect(model_, &QAbstractItemModel::modelReset, this, &PlantQueuePanel::updateLabels);
  auto* timer = new QTimer(this);
  connect(timer, &QTimer::timeout, this, &PlantQueuePanel::updateLabels);
  timer->start(kTodayRefreshMs);

  updateButtons();
  updateLabels();
}

QString PlantQueuePanel::importCsvFile(const QString& path) {
  if (locked_) return tr("A scan is running; import the queue after it has ended.");
  QFile file(path);
  if (!file.exists())
    return tr("The file %1 does not exist; choose the plant queue CSV.").arg(path);
  if (file.size() > kMaxCsvBytes) {
    return tr("%1 is %2 MB, too large for a plant queue (a CSV with the columns plant_id, batch, "
              "treatment); "
              "choose the queue's CSV file.")
        .arg(path)
        .arg(static_cast<double>(file.size()) / (1024.0 * 1024.0), 0, 'f', 1);
  }
  if (!file.open(QIODevice::ReadOnly)) {
    return tr("Cannot read %1: %2. Check that the file is readable.").arg(path, file.errorString());
  }
  const QByteArray bytes = file.readAll();
  const core::Status loaded = model_->loadCsv(bytes.toStdString());
  if (!loaded)
    return tr("Cannot import %1:\n%2").arg(path, QString::fromStdString(loaded.error().message));
  last_folder_ = QFileInfo(path).absolutePath();
  emit queueImported(path, model_->rowCount());
  return {};
}

void PlantQueuePanel::chooseCsvFile() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Import plant queue"), last_folder_,
                                                    tr("CSV files (*.csv);;All files (*)"));
  if (path.isEmpty()) return;
  const QString error = importCsvFile(path);
  if (!error.isEmpty()) QMessageBox::warning(this, tr("Cannot import the plant queue"), error);
}

void PlantQueuePanel::setLocked(bool locked) {
  locked_ = locked;
  view_->setSelectionMode(locked ? QAbstractItemView::NoSelection
                                 : QAbstractItemView::SingleSelection);
  updateButtons();
}

int PlantQueuePanel::currentRow() const {
  return model_->currentRow();
}

void PlantQueuePanel::showCurrent(int row) {
  selectCurrent();
  updateButtons();
  emit currentPlantChanged(row);
}

void PlantQueuePanel::selectCurrent() {
  const int row = model_->currentRow();
  QItemSelectionModel* selection = view_->selectionModel();
  if (row < 0) {
    selection->clearSelection();
    return;
  }
  const QModelIndex first = model_->index(row, 0);
  const QModelIndexList rows = selection->selectedRows();
  if (rows.size() != 1 || rows.first().row() != row) {
    // Through the selection model, not QTableView::selectRow, which does nothing while the
    // view is locked (NoSelection) and the window moves the queue on after a scan.
    selection->setCurrentIndex(first,
                               QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  }
  view_->scrollTo(first);
}

void PlantQueuePanel::updateButtons() {
  const int row = model_->currentRow();
  import_->setEnabled(!locked_);
  previous_->setEnabled(!locked_ && row > 0);
  next_->setEnabled(!locked_ && row >= 0 && row + 1 < model_->rowCount());
}

void PlantQueuePanel::updateLabels() {
  empty_hint_->setVisible(model_->rowCount() == 0);
  const int n = model_->todaysScans();
  today_->setText(n == 1 ? tr("Today: 1 scan") : tr("Today: %1 scans").arg(n));
}

}  // namespace phenoarm::ui
