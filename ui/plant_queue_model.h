// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include <QAbstractTableModel>
#include <QDate>
#include <QDateTime>
#include <QString>

#include "core/result.h"
#include "core/session.h"

namespace phenoarm::ui {

/// Where a plant of the queue stands in the day's work.
enum class PlantStatus { Waiting, Scanning, Scanned, Failed };

/// The status as the queue shows it ("Waiting", "Scanning…", "Scanned", "Failed").
QString plantStatusText(PlantStatus status);

/// One plant of the queue: what the CSV said about it and how its last scan went.
struct QueuedPlant {
  QString id;         ///< names the session folder: 1 to 64 letters, digits, '.', '_', '-'
  QString batch;      ///< empty when the CSV has no batch column or an empty cell
  QString treatment;  ///< empty when the CSV has no treatment column or an empty cell
  PlantStatus status = PlantStatus::Waiting;
  QString message;      ///< why the scan failed (any status may carry a note; Failed should)
  QString session_dir;  ///< session folder of the last scan; empty before the first
  QDateTime last_scan;  ///< when the last scan ended; invalid before the first
};

/// True when `id` can name a session folder: 1 to 64 ASCII letters, digits, '.', '_' or '-',
/// and not "." or "..": core::isValidPlantId, which the acquisition sequencer applies before
/// it moves the arm, so a queue that loads can be scanned.
bool isValidPlantId(const QString& id);

/// Parses a plant queue from CSV text (core::parseCsv): a header naming the columns, then
/// one plant per line. plant_id is required; batch and treatment are optional; other
/// columns are ignored; header names are matched ignoring case and surrounding spaces, and
/// cells are trimmed. Blank lines are skipped. Fails, naming the line, on a missing plant_id
/// column, an empty or invalid id, a duplicate id, a line with more cells than the header,
/// or a file without plants. Every plant starts Waiting.
core::Result<std::vector<QueuedPlant>> parsePlantQueueCsv(const std::string& text);

/// The queue of plants to scan: one row per plant with its id, batch, treatment, status,
/// last session folder and last scan time, plus the current row (the plant the next scan
/// is for). Read-only for views; Qt Core only, no widgets. GUI thread only.
class PlantQueueModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  /// The columns, in order.
  enum Column { PlantId, Batch, Treatment, Status, Session, LastScan, ColumnCount };
  /// Role of the row's PlantStatus as an int (any column), so views can colour it.
  static constexpr int kStatusRole = Qt::UserRole + 1;

  explicit PlantQueueModel(QObject* parent = nullptr);

  /// Replaces the queue by the plants of `text` (see parsePlantQueueCsv) and makes the
  /// first plant current. On failure the queue is left as it was and the error names the
  /// line to fix.
  core::Status loadCsv(const std::string& text);
  /// Replaces the queue by `plants` (ids assumed valid and unique); the first is current,
  /// or none (-1) when `plants` is empty.
  void setPlants(std::vector<QueuedPlant> plants);
  /// Empties the queue; no plant is current.
  void clear();

  /// The plant of `row`; `row` must be in [0, rowCount()).
  const QueuedPlant& plantAt(int row) const;
  /// The plant of `row` as the acquisition request and session manifest want it.
  core::PlantInfo plantInfo(int row) const;
  /// The row of the plant with `id`, or -1.
  int rowOfPlant(const QString& id) const;

  /// The current row, -1 when the queue is empty.
  int currentRow() const { return current_; }
  /// Makes `row` current; false (nothing changes) when `row` is out of range.
  bool setCurrentRow(int row);
  /// Moves to the next plant; false at the last plant (or with an empty queue).
  bool next();
  /// Moves to the previous plant; false at the first plant (or with an empty queue).
  bool previous();

  /// Records a scan's outcome on `row`: its status and message (replacing the previous
  /// message). `session_dir` and `time`, when given (non-empty, valid), become the last
  /// scan's folder and time; otherwise the previous ones stay (e.g. Scanning before the
  /// folder exists, or a failure that left no session). False when `row` is out of range.
  bool setStatus(int row, PlantStatus status, const QString& message = {},
                 const QString& session_dir = {}, const QDateTime& time = {});

  /// Number of plants that are Scanned with their last scan on `today` (local time): each
  /// plant counts once however often it was rescanned.
  int todaysScans(const QDate& today = QDate::currentDate()) const;

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  /// Horizontal: the column names. Vertical: the 1-based row number, with a marker on the
  /// current row.
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 signals:
  /// The current row changed to `row` (-1: the queue was emptied).
  void currentRowChanged(int row);

 private:
  QVariant display(const QueuedPlant& plant, int column) const;
  QVariant toolTip(const QueuedPlant& plant, int column) const;
  void changeCurrent(int row);

  std::vector<QueuedPlant> plants_;
  int current_ = -1;
};

}  // namespace phenoarm::ui
