// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/history_dialog.h"

#include <set>

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFileDialog>
#include <QFontDatabase>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "core/file_io.h"
#include "core/plant_history.h"
#include "core/trait_analysis.h"
#include "core/trait_store.h"
#include "ui/batch_report.h"
#include "ui/history_charts.h"

namespace phenoarm::ui {
namespace {

QChartView* newChartView() {
  auto* view = new QChartView(new QChart);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumSize(420, 260);
  return view;
}

void replaceChart(QChartView* view, QChart* chart) {
  QChart* old = view->chart();
  view->setChart(chart);
  delete old;  // setChart does not delete the previous chart
}

}  // namespace

HistoryDialog::HistoryDialog(const QString& database, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Growth history and batch statistics"));
  message_ = new QLabel;
  message_->setWordWrap(true);
  message_->hide();

  // Plant tab: the plant's heights and leaf lengths over the days.
  auto* plant_tab = new QWidget;
  plant_ = new QComboBox;
  plant_summary_ = new QLabel;
  height_view_ = newChartView();
  leaf_view_ = newChartView();
  auto* plant_row = new QHBoxLayout;
  plant_row->addWidget(new QLabel(tr("Plant:")));
  plant_row->addWidget(plant_, 1);
  plant_row->addWidget(plant_summary_, 3);
  auto* plant_charts = new QHBoxLayout;
  plant_charts->addWidget(height_view_);
  plant_charts->addWidget(leaf_view_);
  auto* plant_layout = new QVBoxLayout(plant_tab);
  plant_layout->addLayout(plant_row);
  plant_layout->addLayout(plant_charts, 1);

  // Statistics tab: one trait over the batch and treatment groups.
  auto* stats_tab = new QWidget;
  trait_ = new QComboBox;
  for (const std::string& name : reportTraits()) trait_->addItem(traitTitle(name), QString::fromStdString(name));
  labels_button_ = new QPushButton(tr("ELISA labels\u2026"));
  labels_button_->setToolTip(tr("A CSV with plant_id and infected columns: the infection status for the effect test."));
  auto* report_button = new QPushButton(tr("Save batch report (PDF)\u2026"));
  box_view_ = newChartView();
  histogram_view_ = newChartView();
  statistics_ = new QTableWidget(0, 9);
  statistics_->setHorizontalHeaderLabels({tr("Batch / treatment"), tr("n"), tr("Missing"), tr("Min"), tr("Max"),
                                          tr("Mean"), tr("Range"), tr("SD"), tr("Median")});
  statistics_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  statistics_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  effect_ = new QPlainTextEdit;
  effect_->setReadOnly(true);
  effect_->setLineWrapMode(QPlainTextEdit::NoWrap);  // a table: wrapping breaks its columns
  effect_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  auto* stats_row = new QHBoxLayout;
  stats_row->addWidget(new QLabel(tr("Trait:")));
  stats_row->addWidget(trait_, 1);
  stats_row->addStretch(2);
  stats_row->addWidget(labels_button_);
  stats_row->addWidget(report_button);
  auto* stats_charts = new QHBoxLayout;
  stats_charts->addWidget(box_view_);
  stats_charts->addWidget(histogram_view_);
  auto* stats_bottom = new QHBoxLayout;
  stats_bottom->addWidget(statistics_, 2);
  stats_bottom->addWidget(effect_, 3);
  auto* stats_layout = new QVBoxLayout(stats_tab);
  stats_layout->addLayout(stats_row);
  stats_layout->addLayout(stats_charts, 3);
  stats_layout->addLayout(stats_bottom, 2);

  auto* tabs = new QTabWidget;
  tabs->addTab(plant_tab, tr("Plant history"));
  tabs->addTab(stats_tab, tr("Batch statistics"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(message_);
  layout->addWidget(tabs);
  resize(1100, 760);

  connect(plant_, &QComboBox::currentIndexChanged, this, &HistoryDialog::showPlant);
  connect(trait_, &QComboBox::currentIndexChanged, this, &HistoryDialog::showTrait);
  connect(labels_button_, &QPushButton::clicked, this, &HistoryDialog::chooseLabels);
  connect(report_button, &QPushButton::clicked, this, &HistoryDialog::chooseReport);

  if (database.isEmpty()) return;
  auto store = core::TraitStore::open(database.toStdString());
  auto rows = store ? store->exportRows({}) : core::Result<std::vector<std::vector<std::string>>>(store.error());
  if (!rows) {
    message_->setText(tr("The trait database cannot be read: %1").arg(QString::fromStdString(rows.error().message)));
    message_->show();
    return;
  }
  setTable(std::move(*rows));
}

void HistoryDialog::setTable(std::vector<std::vector<std::string>> table) {
  table_ = std::move(table);
  std::set<std::string> plants;
  for (std::size_t r = 1; r < table_.size(); ++r)
    if (!table_[r].empty()) plants.insert(table_[r][1]);
  if (plants.empty()) {
    message_->setText(tr("No processed session is recorded yet: scan and process plants first."));
    message_->show();
  } else {
    message_->hide();
  }
  {
    const QSignalBlocker block(plant_);
    plant_->clear();
    for (const std::string& p : plants) plant_->addItem(QString::fromStdString(p));
  }
  showPlant();
  showTrait();
}

void HistoryDialog::setLabels(std::optional<core::InfectionLabels> labels) {
  labels_ = std::move(labels);
  labels_button_->setText(labels_ ? tr("ELISA labels: %1 plants").arg(labels_->size()) : tr("ELISA labels\u2026"));
  showTrait();
}

void HistoryDialog::showPlant() {
  const std::string plant = plant_->currentText().toStdString();
  if (plant.empty()) {
    replaceChart(height_view_, new QChart);
    replaceChart(leaf_view_, new QChart);
    plant_summary_->clear();
    return;
  }
  auto history = core::plantHistory(table_, plant);
  if (!history) {
    plant_summary_->setText(QString::fromStdString(history.error().message));
    return;
  }
  plant_summary_->setText(tr("Batch %1, treatment %2: %3 sessions, %4 leaves tracked")
                              .arg(QString::fromStdString(history->batch), QString::fromStdString(history->treatment))
                              .arg(history->days.size())
                              .arg(history->leaf_identities));
  replaceChart(height_view_, heightHistoryChart(*history));
  replaceChart(leaf_view_, leafLengthHistoryChart(*history));
}

void HistoryDialog::showTrait() {
  const std::string name = trait_->currentData().toString().toStdString();
  statistics_->setRowCount(0);
  if (table_.size() < 2) {
    effect_->setPlainText(QString());
    return;
  }
  auto analysis = core::analyseTrait(table_, name, core::DaySource::SessionDate, labels_);
  if (!analysis) {
    effect_->setPlainText(QString::fromStdString(analysis.error().message));
    return;
  }
  const QString title = traitTitle(name);
  replaceChart(box_view_, boxPlotChart(analysis->groups, title));
  replaceChart(histogram_view_, histogramChart(analysis->groups, title));
  for (const core::GroupStatistics& g : analysis->groups) {
    const int row = statistics_->rowCount();
    statistics_->insertRow(row);
    const auto& s = g.stats;
    const QStringList cells{groupLabel(g),
                            QString::number(s.count),
                            QString::number(s.missing),
                            QString::number(s.min, 'f', 1),
                            QString::number(s.max, 'f', 1),
                            QString::number(s.mean, 'f', 1),
                            QString::number(s.range, 'f', 1),
                            QString::number(s.sd, 'f', 1),
                            QString::number(s.median, 'f', 1)};
    for (int c = 0; c < cells.size(); ++c) statistics_->setItem(row, c, new QTableWidgetItem(cells[c]));
  }
  effect_->setPlainText(analysis->effect ? tr("Infection effect on %1\n").arg(title) + effectTestText(*analysis->effect)
                                         : tr("No effect test: %1.").arg(QString::fromStdString(analysis->effect_note)));
}

void HistoryDialog::chooseLabels() {
  const QString path = QFileDialog::getOpenFileName(this, tr("ELISA labels"), QString(), tr("CSV files (*.csv)"));
  if (path.isEmpty()) return;
  auto text = core::readWholeFile(path.toStdString());
  auto labels = text ? core::parseInfectionLabels(*text, path.toStdString())
                     : core::Result<core::InfectionLabels>(text.error());
  if (!labels) {
    QMessageBox::warning(this, tr("ELISA labels"), QString::fromStdString(labels.error().message));
    return;
  }
  setLabels(std::move(*labels));
}

QString HistoryDialog::saveReport(const QString& pdf_path) {
  return writeBatchReport(table_, labels_, pdf_path);
}

void HistoryDialog::chooseReport() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save batch report"), QStringLiteral("batch-report.pdf"),
                                                    tr("PDF files (*.pdf)"));
  if (path.isEmpty()) return;
  const QString problem = saveReport(path);
  if (!problem.isEmpty()) QMessageBox::warning(this, tr("Batch report"), problem);
}

}  // namespace phenoarm::ui
