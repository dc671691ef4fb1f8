// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_queue_file.h"

#include <optional>
#include <set>

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include "core/file_io.h"
#include "core/trait_store.h"

namespace phenoarm::ui {
namespace {

constexpr const char* kFormat = "phenoarm-plant-queue";
constexpr int kVersion = 1;

QString statusName(PlantStatus status) {
  switch (status) {
    case PlantStatus::Waiting: return QStringLiteral("waiting");
    case PlantStatus::Scanning:  // saved as what it is once the program has ended
    case PlantStatus::Failed: return QStringLiteral("failed");
    case PlantStatus::Scanned: return QStringLiteral("scanned");
  }
  return QStringLiteral("failed");
}

std::optional<PlantStatus> statusFromName(const QString& name) {
  if (name == QLatin1String("waiting")) return PlantStatus::Waiting;
  if (name == QLatin1String("scanned")) return PlantStatus::Scanned;
  if (name == QLatin1String("failed")) return PlantStatus::Failed;
  return std::nullopt;
}

core::Error invalid(const QString& what) {
  return core::Error{core::ErrorCode::InvalidInput, what.toStdString()};
}

}  // namespace

QByteArray plantQueueToJson(const SavedPlantQueue& queue) {
  QJsonArray plants;
  for (const QueuedPlant& p : queue.plants) {
    const bool interrupted = p.status == PlantStatus::Scanning;
    plants.append(QJsonObject{
        {QStringLiteral("plant_id"), p.id},
        {QStringLiteral("batch"), p.batch},
        {QStringLiteral("treatment"), p.treatment},
        {QStringLiteral("status"), statusName(p.status)},
        {QStringLiteral("message"), interrupted ? QStringLiteral("interrupted: the program ended during the scan")
                                                : p.message},
        {QStringLiteral("session_dir"), p.session_dir},
        {QStringLiteral("last_scan"),
         p.last_scan.isValid() ? p.last_scan.toUTC().toString(Qt::ISODateWithMs) : QString()},
    });
  }
  const QJsonObject root{{QStringLiteral("format"), QString::fromLatin1(kFormat)},
                         {QStringLiteral("version"), kVersion},
                         {QStringLiteral("current"), queue.current},
                         {QStringLiteral("plants"), plants}};
  return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

core::Result<SavedPlantQueue> plantQueueFromJson(const QByteArray& json) {
  QJsonParseError parse{};
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parse);
  if (parse.error != QJsonParseError::NoError)
    return invalid(QStringLiteral("not JSON (%1 at byte %2)").arg(parse.errorString()).arg(parse.offset));
  const QJsonObject root = doc.object();
  if (root.value(QStringLiteral("format")).toString() != QLatin1String(kFormat))
    return invalid(QStringLiteral("not a phenoarm plant queue (no \"format\": \"%1\")").arg(QLatin1String(kFormat)));
  const int version = root.value(QStringLiteral("version")).toInt(-1);
  if (version < 1) return invalid(QStringLiteral("no valid \"version\""));
  if (version > kVersion)
    return invalid(QStringLiteral("version %1 was written by a newer phenoarm; update phenoarm").arg(version));
  if (!root.value(QStringLiteral("plants")).isArray()) return invalid(QStringLiteral("no \"plants\" list"));

  SavedPlantQueue queue;
  std::set<QString> seen;
  const QJsonArray plants = root.value(QStringLiteral("plants")).toArray();
  for (qsizetype i = 0; i < plants.size(); ++i) {
    const QJsonObject o = plants.at(i).toObject();
    QueuedPlant p;
    p.id = o.value(QStringLiteral("plant_id")).toString();
    if (!isValidPlantId(p.id)) return invalid(QStringLiteral("plant %1 has an invalid plant_id \"%2\"").arg(i + 1).arg(p.id));
    if (!seen.insert(p.id).second) return invalid(QStringLiteral("plant %1 repeats the plant_id %2").arg(i + 1).arg(p.id));
    const auto status = statusFromName(o.value(QStringLiteral("status")).toString());
    if (!status) return invalid(QStringLiteral("plant %1 (%2) has an unknown status").arg(i + 1).arg(p.id));
    p.status = *status;
    p.batch = o.value(QStringLiteral("batch")).toString();
    p.treatment = o.value(QStringLiteral("treatment")).toString();
    p.message = o.value(QStringLiteral("message")).toString();
    p.session_dir = o.value(QStringLiteral("session_dir")).toString();
    const QString when = o.value(QStringLiteral("last_scan")).toString();
    if (!when.isEmpty()) {
      p.last_scan = QDateTime::fromString(when, Qt::ISODateWithMs);
      if (!p.last_scan.isValid())
        return invalid(QStringLiteral("plant %1 (%2) has an unreadable last_scan \"%3\"").arg(i + 1).arg(p.id, when));
    }
    queue.plants.push_back(std::move(p));
  }
  const int current = root.value(QStringLiteral("current")).toInt(0);
  const int count = static_cast<int>(queue.plants.size());
  queue.current = count == 0 ? -1 : (current >= 0 && current < count ? current : 0);
  return queue;
}

core::Result<QString> defaultPlantQueuePath() {
  auto database = core::defaultTraitDatabasePath();
  if (!database) return database.error();
  return QString::fromStdString((database->parent_path() / "queue.json").string());
}

core::Status restorePlantQueue(PlantQueueModel& model, const QString& path) {
  QFile file(path);
  if (!file.exists()) return core::Ok{};
  QString problem;
  if (!file.open(QIODevice::ReadOnly)) {
    problem = file.errorString();
  } else {
    auto queue = plantQueueFromJson(file.readAll());
    file.close();
    if (queue) {
      model.setPlants(std::move(queue->plants));
      if (queue->current >= 0) model.setCurrentRow(queue->current);
      return core::Ok{};
    }
    problem = QString::fromStdString(queue.error().message);
  }
  // Keep the file for whoever wants to look at it, out of the next save's way.
  const QString aside = path + QStringLiteral(".unreadable");
  QFile::remove(aside);
  const bool moved = QFile::rename(path, aside);
  return core::Error{core::ErrorCode::InvalidInput,
                     QStringLiteral("The saved plant queue %1 could not be read (%2); the queue starts empty. %3")
                         .arg(path, problem,
                              moved ? QStringLiteral("The file was kept as %1; import the queue CSV again.").arg(aside)
                                    : QStringLiteral("Move the file away and import the queue CSV again."))
                         .toStdString()};
}

PlantQueueAutosave::PlantQueueAutosave(PlantQueueModel& model, QString path, QObject* parent)
    : QObject(parent), model_(model), path_(std::move(path)) {
  connect(&model_, &QAbstractItemModel::modelReset, this, &PlantQueueAutosave::save);
  connect(&model_, &QAbstractItemModel::dataChanged, this, &PlantQueueAutosave::save);
  connect(&model_, &PlantQueueModel::currentRowChanged, this, &PlantQueueAutosave::save);
}

QString PlantQueueAutosave::save() {
  SavedPlantQueue queue;
  for (int row = 0; row < model_.rowCount(); ++row) queue.plants.push_back(model_.plantAt(row));
  queue.current = model_.currentRow();
  const QByteArray json = plantQueueToJson(queue);
  const core::Status written =
      core::writeFileAtomically(path_.toStdString(), std::string_view(json.constData(), json.size()));
  if (written.ok()) {
    failing_ = false;
    return {};
  }
  const QString message = QStringLiteral("Could not save the plant queue to %1: %2. Check the disk and the "
                                         "folder's permissions.")
                              .arg(path_, QString::fromStdString(written.error().message));
  if (!failing_) emit saveFailed(message);
  failing_ = true;
  return message;
}

}  // namespace phenoarm::ui
