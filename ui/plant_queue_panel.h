// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QWidget>

class QLabel;
class QPushButton;
class QTableView;

namespace phenoarm::ui {

class PlantQueueModel;

/// The plant queue beside the scan buttons: a table of the plants (id, batch, treatment,
/// status, last session and scan), "Import CSV…", Previous / Next, and "Today: N scans".
/// The current plant's row is selected and marked in the row header; clicking a row makes
/// it current. The panel owns its model; the window records scans through model()->setStatus().
/// GUI thread only.
class PlantQueuePanel : public QWidget {
  Q_OBJECT

 public:
  explicit PlantQueuePanel(QWidget* parent = nullptr);

  /// Replaces the queue by the plants of the CSV file at `path` (see parsePlantQueueCsv).
  /// Returns an empty string on success, else the reason naming the file and the line to
  /// fix (the queue is then left as it was). Shows no dialog, so tests and the window's
  /// demo mode can call it.
  QString importCsvFile(const QString& path);
  /// Locks the queue while a scan runs: Import, Previous, Next and row clicks are disabled,
  /// so the current plant cannot change under the scan. Unlock with false.
  void setLocked(bool locked);
  bool isLocked() const { return locked_; }

  /// The current row, -1 when the queue is empty.
  int currentRow() const;

  /// The model and widgets, for the window and for tests.
  PlantQueueModel* model() const { return model_; }
  QTableView* view() const { return view_; }
  QPushButton* importButton() const { return import_; }
  QPushButton* previousButton() const { return previous_; }
  QPushButton* nextButton() const { return next_; }
  QLabel* todayLabel() const { return today_; }

 public slots:
  /// Asks for a CSV file (QFileDialog) and imports it; a failure is shown in a message box
  /// that says what to fix.
  void chooseCsvFile();

 signals:
  /// The current plant changed to `row` (-1: the queue is empty), by a button, a click,
  /// an import or the model.
  void currentPlantChanged(int row);
  /// A queue of `plants` plants was imported from `path`.
  void queueImported(const QString& path, int plants);

 private:
  void showCurrent(int row);
  void selectCurrent();
  void updateButtons();
  void updateLabels();

  PlantQueueModel* model_ = nullptr;
  QTableView* view_ = nullptr;
  QPushButton* import_ = nullptr;
  QPushButton* previous_ = nullptr;
  QPushButton* next_ = nullptr;
  QLabel* today_ = nullptr;
  QLabel* empty_hint_ = nullptr;  // says how to fill an empty queue
  QString last_folder_;
  bool locked_ = false;
};

}  // namespace phenoarm::ui
