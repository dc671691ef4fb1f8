// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <QDialog>

#include "core/trait_observations.h"

class QChartView;
class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QTableWidget;

namespace phenoarm::ui {

/// Growth history and batch statistics from the trait database: per plant, stem and plant
/// height and each leaf's length over the sampling days (leaves matched across days), with the
/// diagnosis per day; per trait, the batch and treatment groups' statistics table, box plot,
/// histogram and the infection effect test; and the batch report (PDF). GUI thread only.
class HistoryDialog : public QDialog {
  Q_OBJECT

 public:
  /// Reads every stored session of the trait database at `database` (a failure is shown in
  /// the dialog, saying what to do).
  explicit HistoryDialog(const QString& database, QWidget* parent = nullptr);

  /// Shows `table` (header first, as the tidy export) instead; for tests and imported tables.
  void setTable(std::vector<std::vector<std::string>> table);
  /// Plant ids -> infected, from an ELISA plate (overrides the diagnosis column).
  void setLabels(std::optional<core::InfectionLabels> labels);

  /// Writes the batch report of the table to `pdf_path`; an empty string, else the reason.
  QString saveReport(const QString& pdf_path);

  QComboBox* plantCombo() const { return plant_; }
  QComboBox* traitCombo() const { return trait_; }
  QChartView* heightView() const { return height_view_; }
  QChartView* leafView() const { return leaf_view_; }
  QChartView* boxView() const { return box_view_; }
  QChartView* histogramView() const { return histogram_view_; }
  QTableWidget* statisticsTable() const { return statistics_; }
  QPlainTextEdit* effectText() const { return effect_; }
  QLabel* messageLabel() const { return message_; }

 private:
  void showPlant();
  void showTrait();
  void chooseLabels();
  void chooseReport();

  std::vector<std::vector<std::string>> table_;
  std::optional<core::InfectionLabels> labels_;
  QLabel* message_ = nullptr;
  QComboBox* plant_ = nullptr;
  QLabel* plant_summary_ = nullptr;
  QChartView* height_view_ = nullptr;
  QChartView* leaf_view_ = nullptr;
  QComboBox* trait_ = nullptr;
  QChartView* box_view_ = nullptr;
  QChartView* histogram_view_ = nullptr;
  QTableWidget* statistics_ = nullptr;
  QPlainTextEdit* effect_ = nullptr;
  QPushButton* labels_button_ = nullptr;
};

}  // namespace phenoarm::ui
