// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include <QByteArray>
#include <QObject>
#include <QString>

#include "core/result.h"
#include "ui/plant_queue_model.h"

namespace phenoarm::ui {

/// A plant queue as saved between runs: its plants with their statuses, and the current row.
struct SavedPlantQueue {
  std::vector<QueuedPlant> plants;
  int current = -1;
};

/// The queue as JSON: {"format": "phenoarm-plant-queue", "version": 1, "current": row,
/// "plants": [{plant_id, batch, treatment, status, message, session_dir, last_scan}]}, with
/// last_scan in ISO 8601 UTC (empty before the first scan). A plant being scanned is saved as
/// Failed, "interrupted": a scan that was running when the program ended did not finish.
QByteArray plantQueueToJson(const SavedPlantQueue& queue);

/// Parses plantQueueToJson's output. Fails with InvalidInput, saying what is wrong, on text
/// that is not such a document, a newer version, an invalid or duplicate plant id or an
/// unknown status. A current row out of range becomes the first plant.
core::Result<SavedPlantQueue> plantQueueFromJson(const QByteArray& json);

/// Where the workstation keeps its queue: `queue.json` beside the default trait database
/// (`$XDG_DATA_HOME/phenoarm/`, else `~/.local/share/phenoarm/`).
core::Result<QString> defaultPlantQueuePath();

/// Restores the queue saved at `path` into `model`. A missing file is an empty queue (not an
/// error). An unreadable or malformed file is moved aside to `<path>.unreadable` (so the next
/// save cannot overwrite it) and the error says so and what to do; the model is unchanged.
core::Status restorePlantQueue(PlantQueueModel& model, const QString& path);

/// Saves `model` to a file (atomically) whenever its plants, statuses or current row change,
/// so a crash or a closed window loses nothing of the day's queue. GUI thread only.
class PlantQueueAutosave : public QObject {
  Q_OBJECT

 public:
  PlantQueueAutosave(PlantQueueModel& model, QString path, QObject* parent = nullptr);

  const QString& path() const { return path_; }
  /// Writes the queue now; the error of the last failed save, or empty.
  QString save();

 signals:
  /// A save failed; `message` names the file and the reason. Emitted once per failure streak.
  void saveFailed(const QString& message);

 private:
  PlantQueueModel& model_;
  QString path_;
  bool failing_ = false;
};

}  // namespace phenoarm::ui
