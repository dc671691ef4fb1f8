// SPDX-License-Identifier: GPL-3.0-or-later
// The plant queue kept between runs: JSON round trip, refused documents, the autosave and a
// corrupt file moved aside rather than overwritten.
#include "ui/plant_queue_file.h"

#include <QFile>
#include <QSignalSpy>
#include <QTimeZone>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace phenoarm::ui {
namespace {

std::vector<QueuedPlant> threePlants() {
  auto plants = parsePlantQueueCsv("plant_id,batch,treatment\nP1,b1,healthy\nP2,b2,infected\nP3,b1,healthy\n");
  EXPECT_TRUE(plants);
  return plants ? *plants : std::vector<QueuedPlant>{};
}

QString pathIn(const testing::TempDir& dir, const char* name) {
  return QString::fromStdString((dir.path() / name).string());
}

bool writeText(const QString& path, const QByteArray& text) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(text) == text.size();
}

TEST(PlantQueueFile, RoundTripKeepsStatusesSessionsTimesAndTheCurrentRow) {
  SavedPlantQueue queue{threePlants(), 1};
  queue.plants[0].status = PlantStatus::Scanned;
  queue.plants[0].session_dir = QStringLiteral("/data/sessions/P1_20261217T101500Z");
  queue.plants[0].last_scan = QDateTime(QDate(2026, 12, 17), QTime(10, 15, 0, 250), QTimeZone::utc());
  queue.plants[2].status = PlantStatus::Failed;
  queue.plants[2].message = QStringLiteral("arm stopped");

  const auto back = plantQueueFromJson(plantQueueToJson(queue));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->plants.size(), 3u);
  EXPECT_EQ(back->current, 1);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back->plants[i].id, queue.plants[i].id);
    EXPECT_EQ(back->plants[i].batch, queue.plants[i].batch);
    EXPECT_EQ(back->plants[i].treatment, queue.plants[i].treatment);
    EXPECT_EQ(back->plants[i].status, queue.plants[i].status);
    EXPECT_EQ(back->plants[i].message, queue.plants[i].message);
    EXPECT_EQ(back->plants[i].session_dir, queue.plants[i].session_dir);
  }
  EXPECT_EQ(back->plants[0].last_scan, queue.plants[0].last_scan);  // to the millisecond
  EXPECT_FALSE(back->plants[1].last_scan.isValid());
}

TEST(PlantQueueFile, AScanThatWasRunningIsSavedAsInterrupted) {
  SavedPlantQueue queue{threePlants(), 0};
  queue.plants[0].status = PlantStatus::Scanning;
  const auto back = plantQueueFromJson(plantQueueToJson(queue));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->plants[0].status, PlantStatus::Failed);
  EXPECT_TRUE(back->plants[0].message.contains(QStringLiteral("interrupted")));
}

TEST(PlantQueueFile, RefusesWhatIsNotAQueueItCanRead) {
  const QByteArray good = plantQueueToJson(SavedPlantQueue{threePlants(), 0});
  auto errorOf = [](const QByteArray& json) {
    const auto q = plantQueueFromJson(json);
    return q ? std::string() : q.error().message;
  };
  EXPECT_EQ(errorOf(good), "");
  EXPECT_NE(errorOf("{\"format\": \"phenoarm-plant-queue\", \"ver"), "");
  EXPECT_NE(errorOf("{\"format\": \"something-else\", \"version\": 1, \"plants\": []}"), "");
  QByteArray newer = good;
  newer.replace("\"version\": 1", "\"version\": 7");
  EXPECT_NE(errorOf(newer).find("newer"), std::string::npos) << errorOf(newer);
  QByteArray duplicate = good;
  duplicate.replace("\"P3\"", "\"P1\"");
  EXPECT_NE(errorOf(duplicate).find("repeats"), std::string::npos) << errorOf(duplicate);
  QByteArray bad_id = good;
  bad_id.replace("\"P2\"", "\"../P2\"");
  EXPECT_NE(errorOf(bad_id).find("invalid plant_id"), std::string::npos) << errorOf(bad_id);
  QByteArray bad_status = good;
  bad_status.replace("\"waiting\"", "\"done\"");
  EXPECT_NE(errorOf(bad_status).find("unknown status"), std::string::npos) << errorOf(bad_status);
}

TEST(PlantQueueFile, AutosaveFollowsTheModelAndAFreshModelRestoresIt) {
  testing::TempDir dir("queue_file");
  const QString path = pathIn(dir, "queue.json");
  PlantQueueModel model;
  PlantQueueAutosave autosave(model, path);
  model.setPlants(threePlants());
  model.setCurrentRow(2);
  model.setStatus(2, PlantStatus::Scanned, {}, QStringLiteral("/s/P3"), QDateTime::currentDateTimeUtc());

  PlantQueueModel restored;
  ASSERT_TRUE(restorePlantQueue(restored, path).ok());
  ASSERT_EQ(restored.rowCount(), 3);
  EXPECT_EQ(restored.currentRow(), 2);
  EXPECT_EQ(restored.plantAt(2).status, PlantStatus::Scanned);
  EXPECT_EQ(restored.plantAt(2).session_dir, QStringLiteral("/s/P3"));
  EXPECT_EQ(restored.plantAt(0).status, PlantStatus::Waiting);
}

TEST(PlantQueueFile, NoSavedQueueIsAnEmptyQueue) {
  testing::TempDir dir("queue_file");
  PlantQueueModel model;
  EXPECT_TRUE(restorePlantQueue(model, pathIn(dir, "queue.json")).ok());
  EXPECT_EQ(model.rowCount(), 0);
}

TEST(PlantQueueFile, ACorruptFileIsMovedAsideNotOverwritten) {
  testing::TempDir dir("queue_file");
  const QString path = pathIn(dir, "queue.json");
  const QByteArray corrupt = "{\"format\": \"phenoarm-plant-queue\", \"version\": 1, \"plants\": [{\"plant_";
  ASSERT_TRUE(writeText(path, corrupt));
  PlantQueueModel model;
  model.setPlants(threePlants());
  const core::Status restored = restorePlantQueue(model, path);
  ASSERT_FALSE(restored.ok());
  EXPECT_NE(restored.error().message.find("queue.json.unreadable"), std::string::npos) << restored.error().message;
  EXPECT_EQ(model.rowCount(), 3) << "the queue in the window stays as it was";
  // The next save writes a fresh file; the unreadable one keeps its bytes.
  PlantQueueAutosave autosave(model, path);
  EXPECT_EQ(autosave.save(), QString());
  QFile aside(path + QStringLiteral(".unreadable"));
  ASSERT_TRUE(aside.open(QIODevice::ReadOnly));
  EXPECT_EQ(aside.readAll(), corrupt);
  PlantQueueModel again;
  EXPECT_TRUE(restorePlantQueue(again, path).ok());
  EXPECT_EQ(again.rowCount(), 3);
}

TEST(PlantQueueFile, AFailedSaveIsReportedOnce) {
  testing::TempDir dir("queue_file");
  // A folder where the file should be: every write fails.
  const QString path = pathIn(dir, "queue.json");
  ASSERT_TRUE(std::filesystem::create_directories(dir.path() / "queue.json" / "x"));
  PlantQueueModel model;
  PlantQueueAutosave autosave(model, path);
  QSignalSpy failed(&autosave, &PlantQueueAutosave::saveFailed);
  model.setPlants(threePlants());
  model.setCurrentRow(1);
  EXPECT_NE(autosave.save(), QString());
  EXPECT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed.at(0).at(0).toString().contains(path));
}

}  // namespace
}  // namespace phenoarm::ui
