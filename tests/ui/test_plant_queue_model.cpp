// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_queue_model.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <QSignalSpy>

#include <gtest/gtest.h>

namespace phenoarm::ui {
namespace {

std::string errorOf(const std::string& csv) {
  const auto plants = parsePlantQueueCsv(csv);
  return plants ? std::string() : plants.error().message;
}

QString cell(const PlantQueueModel& model, int row, int column, int role = Qt::DisplayRole) {
  return model.data(model.index(row, column), role).toString();
}

// Three plants, the first and last of batch b1.
constexpr const char* kThreePlants =
    "plant_id,batch,treatment\n"
    "P1,b1,healthy\n"
    "P2,b2,infected\n"
    "P3,b1,healthy\n";

TEST(PlantQueueModel, ParsesPlantsInFileOrder) {
  const auto plants = parsePlantQueueCsv(kThreePlants);
  ASSERT_TRUE(plants) << plants.error().message;
  ASSERT_EQ(plants->size(), 3u);
  EXPECT_EQ((*plants)[0].id, QStringLiteral("P1"));
  EXPECT_EQ((*plants)[1].id, QStringLiteral("P2"));
  EXPECT_EQ((*plants)[1].batch, QStringLiteral("b2"));
  EXPECT_EQ((*plants)[1].treatment, QStringLiteral("infected"));
  for (const QueuedPlant& p : *plants) {
    EXPECT_EQ(p.status, PlantStatus::Waiting);
    EXPECT_FALSE(p.last_scan.isValid());
  }
}

TEST(PlantQueueModel, BatchAndTreatmentAreOptionalAndColumnsMayComeInAnyOrder) {
  const auto only_ids = parsePlantQueueCsv("plant_id\nA\nB\n");
  ASSERT_TRUE(only_ids) << only_ids.error().message;
  ASSERT_EQ(only_ids->size(), 2u);
  EXPECT_TRUE((*only_ids)[0].batch.isEmpty());
  EXPECT_TRUE((*only_ids)[0].treatment.isEmpty());

  // Header names ignore case and spaces; cells are trimmed; unknown columns are ignored.
  const auto reordered =
      parsePlantQueueCsv(" Treatment ,notes, Plant_ID\n infected ,left bench, A1 \n");
  ASSERT_TRUE(reordered) << reordered.error().message;
  ASSERT_EQ(reordered->size(), 1u);
  EXPECT_EQ((*reordered)[0].id, QStringLiteral("A1"));
  EXPECT_EQ((*reordered)[0].treatment, QStringLiteral("infected"));
  EXPECT_TRUE((*reordered)[0].batch.isEmpty());
}

TEST(PlantQueueModel, AcceptsSpreadsheetExports) {
  // A byte order mark, CRLF line ends, blank lines, quoted cells and short rows.
  const auto plants = parsePlantQueueCsv(
      "\xEF\xBB\xBF"
      "plant_id,batch,treatment\r\n\r\n\"P1\",\"b, 1\",healthy\r\nP2\r\n");
  ASSERT_TRUE(plants) << plants.error().message;
  ASSERT_EQ(plants->size(), 2u);
  EXPECT_EQ((*plants)[0].id, QStringLiteral("P1"));
  EXPECT_EQ((*plants)[0].batch, QStringLiteral("b, 1"));
  EXPECT_EQ((*plants)[1].id, QStringLiteral("P2"));
  EXPECT_TRUE((*plants)[1].treatment.isEmpty());
}

TEST(PlantQueueModel, RefusesAHeaderWithoutPlantId) {
  const std::string error = errorOf("id,batch\nP1,b1\n");
  EXPECT_NE(error.find("Line 1"), std::string::npos) << error;
  EXPECT_NE(error.find("no plant_id column"), std::string::npos) << error;
}

TEST(PlantQueueModel, RefusesAnEmptyIdNamingItsLine) {
  // Line 1 header, line 2 P1, line 3 the empty id.
  const std::string error = errorOf("plant_id,batch\nP1,b1\n ,b1\n");
  EXPECT_NE(error.find("Line 3"), std::string::npos) << error;
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
}

TEST(PlantQueueModel, RefusesADuplicateIdNamingBothLines) {
  const std::string error = errorOf("plant_id\nP1\nP2\nP1\n");
  EXPECT_NE(error.find("Line 4"), std::string::npos) << error;
  EXPECT_NE(error.find("already on line 2"), std::string::npos) << error;
}

TEST(PlantQueueModel, PlantIdsFollowTheSessionFolderRule) {
  for (const char* good : {"P1", "a.b_c-D9", "2026-12-14"})
    EXPECT_TRUE(isValidPlantId(QString::fromLatin1(good))) << good;
  EXPECT_TRUE(isValidPlantId(QString(64, QLatin1Char('x'))));  // the longest the sequencer takes
  EXPECT_FALSE(isValidPlantId(QString(65, QLatin1Char('x'))));
  for (const char* bad : {"", "P 1", "P/1", "..", ".", "P;1", "P\\1"}) {
    EXPECT_FALSE(isValidPlantId(QString::fromLatin1(bad))) << bad;
  }
  EXPECT_FALSE(isValidPlantId(QStringLiteral("Pfl\u00e4nze")));  // letters, but not ASCII

  const std::string error = errorOf("plant_id\nP1\nplant 2\n");
  EXPECT_NE(error.find("Line 3"), std::string::npos) << error;
  EXPECT_NE(error.find("\"plant 2\""), std::string::npos) << error;
  EXPECT_NE(error.find("letters, digits"), std::string::npos) << error;
}

TEST(PlantQueueModel, LineNumbersCountLinesInsideQuotedCells) {
  // The treatment of P1 spans lines 2 and 3, so the bad id is on line 4 (the third row).
  const std::string error = errorOf("plant_id,treatment\nP1,\"two\nlines\"\nbad id,x\n");
  EXPECT_NE(error.find("Line 4"), std::string::npos) << error;
}

TEST(PlantQueueModel, RefusesExtraCellsEmptyFilesAndUnclosedQuotes) {
  const std::string extra = errorOf("plant_id,batch\nP1,b1,oops\n");
  EXPECT_NE(extra.find("Line 2 has 3 cells"), std::string::npos) << extra;
  EXPECT_NE(extra.find("names 2 columns"), std::string::npos) << extra;

  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("\n\n").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("plant_id,batch\n").find("no plants"), std::string::npos);
  EXPECT_NE(errorOf("plant_id,plant_id\nP1,P2\n").find("appears twice"), std::string::npos);
  EXPECT_NE(errorOf("plant_id\n\"P1\n").find("never closed"), std::string::npos);
}

TEST(PlantQueueModel, AFailedLoadKeepsTheQueue) {
  PlantQueueModel model;
  ASSERT_TRUE(model.loadCsv(kThreePlants));
  ASSERT_TRUE(model.next());
  const core::Status bad = model.loadCsv("plant_id\nP1\nP1\n");
  ASSERT_FALSE(bad);
  EXPECT_EQ(model.rowCount(), 3);
  EXPECT_EQ(model.currentRow(), 1);
}

TEST(PlantQueueModel, ShowsTheColumns) {
  PlantQueueModel model;
  ASSERT_TRUE(model.loadCsv(kThreePlants));
  ASSERT_EQ(model.rowCount(), 3);
  EXPECT_EQ(model.columnCount(), PlantQueueModel::ColumnCount);
  EXPECT_EQ(cell(model, 2, PlantQueueModel::PlantId), QStringLiteral("P3"));
  EXPECT_EQ(cell(model, 2, PlantQueueModel::Batch), QStringLiteral("b1"));
  EXPECT_EQ(cell(model, 2, PlantQueueModel::Treatment), QStringLiteral("healthy"));
  EXPECT_EQ(cell(model, 2, PlantQueueModel::Status), QStringLiteral("Waiting"));
  EXPECT_TRUE(cell(model, 2, PlantQueueModel::Session).isEmpty());
  EXPECT_TRUE(cell(model, 2, PlantQueueModel::LastScan).isEmpty());
  EXPECT_EQ(model.headerData(PlantQueueModel::PlantId, Qt::Horizontal).toString(),
            QStringLiteral("Plant"));
  EXPECT_EQ(model.rowOfPlant(QStringLiteral("P2")), 1);
  EXPECT_EQ(model.rowOfPlant(QStringLiteral("P9")), -1);
  const core::PlantInfo info = model.plantInfo(1);
  EXPECT_EQ(info.id, "P2");
  EXPECT_EQ(info.batch, "b2");
  EXPECT_EQ(info.treatment, "infected");
}

TEST(PlantQueueModel, NextAndPreviousStopAtTheEnds) {
  PlantQueueModel model;
  EXPECT_EQ(model.currentRow(), -1);
  EXPECT_FALSE(model.next());
  EXPECT_FALSE(model.previous());

  ASSERT_TRUE(model.loadCsv(kThreePlants));
  QSignalSpy moved(&model, &PlantQueueModel::currentRowChanged);
  EXPECT_EQ(model.currentRow(), 0);
  EXPECT_FALSE(model.previous());
  EXPECT_TRUE(model.next());
  EXPECT_TRUE(model.next());
  EXPECT_EQ(model.currentRow(), 2);
  EXPECT_FALSE(model.next());  // three plants: row 2 is the last
  EXPECT_EQ(model.currentRow(), 2);
  EXPECT_TRUE(model.previous());
  EXPECT_EQ(model.currentRow(), 1);
  ASSERT_EQ(moved.count(), 3);  // the two nexts and the previous; refusals say nothing
  EXPECT_EQ(moved.at(0).at(0).toInt(), 1);
  EXPECT_EQ(moved.at(2).at(0).toInt(), 1);

  EXPECT_FALSE(model.setCurrentRow(3));
  EXPECT_FALSE(model.setCurrentRow(-1));
  EXPECT_TRUE(model.setCurrentRow(0));
  EXPECT_EQ(model.currentRow(), 0);
  // The row header marks the current plant only.
  EXPECT_TRUE(model.headerData(0, Qt::Vertical).toString().startsWith(QStringLiteral("\u25B6")));
  EXPECT_EQ(model.headerData(1, Qt::Vertical).toString(), QStringLiteral("2"));

  model.clear();
  EXPECT_EQ(model.currentRow(), -1);
  EXPECT_FALSE(model.next());
}

TEST(PlantQueueModel, StatusShowsTextWithTheFailureAsTooltip) {
  PlantQueueModel model;
  ASSERT_TRUE(model.loadCsv(kThreePlants));
  const QDateTime when(QDate(2026, 12, 17), QTime(9, 30));
  const QString dir = QStringLiteral("/data/sessions/2026-12-17T09-30-00Z_P1/");
  ASSERT_TRUE(model.setStatus(0, PlantStatus::Scanned, {}, dir, when));
  EXPECT_EQ(cell(model, 0, PlantQueueModel::Status), QStringLiteral("Scanned"));
  EXPECT_EQ(cell(model, 0, PlantQueueModel::Session), QStringLiteral("2026-12-17T09-30-00Z_P1"));
  EXPECT_EQ(cell(model, 0, PlantQueueModel::Session, Qt::ToolTipRole), dir);
  EXPECT_EQ(cell(model, 0, PlantQueueModel::LastScan), QStringLiteral("2026-12-17 09:30"));

  // A failed rescan without a session keeps the last scan's folder and time.
  const QString why = QStringLiteral("ToF camera: no frame within 2 s; check the camera's cable.");
  ASSERT_TRUE(model.setStatus(0, PlantStatus::Failed, why));
  EXPECT_EQ(cell(model, 0, PlantQueueModel::Status), QStringLiteral("Failed"));
  EXPECT_EQ(cell(model, 0, PlantQueueModel::Status, Qt::ToolTipRole), why);
  EXPECT_EQ(
      model.data(model.index(0, PlantQueueModel::Status), PlantQueueModel::kStatusRole).toInt(),
      static_cast<int>(PlantStatus::Failed));
  EXPECT_EQ(model.plantAt(0).session_dir, dir);
  EXPECT_EQ(model.plantAt(0).last_scan, when);

  ASSERT_TRUE(model.setStatus(1, PlantStatus::Scanning));
  EXPECT_EQ(cell(model, 1, PlantQueueModel::Status), plantStatusText(PlantStatus::Scanning));
  EXPECT_TRUE(cell(model, 1, PlantQueueModel::Status, Qt::ToolTipRole).isEmpty());

  EXPECT_FALSE(model.setStatus(3, PlantStatus::Scanned));
  EXPECT_FALSE(model.setStatus(-1, PlantStatus::Scanned));
}

TEST(PlantQueueModel, TodaysScansCountsPlantsScannedToday) {
  PlantQueueModel model;
  ASSERT_TRUE(model.loadCsv("plant_id\nA\nB\nC\nD\nE\n"));
  const QDate today(2026, 12, 17);
  const QDateTime morning(today, QTime(8, 0));
  const QDateTime yesterday(today.addDays(-1), QTime(17, 0));
  EXPECT_EQ(model.todaysScans(today), 0);
  model.setStatus(0, PlantStatus::Scanned, {}, QStringLiteral("/s/a1"), morning);
  model.setStatus(0, PlantStatus::Scanned, {}, QStringLiteral("/s/a2"),
                  morning.addSecs(600));  // rescan: still one plant
  model.setStatus(1, PlantStatus::Scanned, {}, QStringLiteral("/s/b"), morning.addSecs(60));
  model.setStatus(2, PlantStatus::Scanned, {}, QStringLiteral("/s/c"), yesterday);    // not today
  model.setStatus(3, PlantStatus::Failed, QStringLiteral("arm alarm"), {}, morning);  // not scanned
  model.setStatus(4, PlantStatus::Scanning);                                          // not yet
  // A and B.
  EXPECT_EQ(model.todaysScans(today), 2);
  // Yesterday's view of the same queue: only C.
  EXPECT_EQ(model.todaysScans(today.addDays(-1)), 1);
}

TEST(PlantQueueModel, DemoQueueLoads) {
  // tests/ui/this_file.cpp -> the repository root.
  const auto demo = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() /
                    "resources" / "demo_queue.csv";
  std::ifstream in(demo);
  ASSERT_TRUE(in) << "cannot read " << demo;
  std::stringstream text;
  text << in.rdbuf();
  const auto plants = parsePlantQueueCsv(text.str());
  ASSERT_TRUE(plants) << plants.error().message;
  ASSERT_EQ(plants->size(), 3u);
  EXPECT_EQ((*plants)[0].id, QStringLiteral("DEMO-01"));
  EXPECT_EQ((*plants)[2].id, QStringLiteral("DEMO-03"));
  for (const QueuedPlant& p : *plants) EXPECT_EQ(p.batch, QStringLiteral("demo"));
}

}  // namespace
}  // namespace phenoarm::ui
