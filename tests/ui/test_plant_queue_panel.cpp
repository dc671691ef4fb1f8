// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_queue_panel.h"

#include <fstream>
#include <string>

#include <QDateTime>
#include <QImage>
#include <QItemSelectionModel>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableView>
#include <QTest>

#include <gtest/gtest.h>

#include "gui_test_support.h"
#include "ui/plant_queue_model.h"

namespace phenoarm::ui {
namespace {

constexpr const char* kThreePlants =
    "plant_id,batch,treatment\n"
    "DEMO-01,demo,healthy\n"
    "DEMO-02,demo,infected\n"
    "DEMO-03,demo,healthy\n";

class PlantQueuePanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }

  // Writes `text` to a file in the test's temporary folder and returns its path.
  QString writeCsv(const std::string& name, const std::string& text) {
    const auto path = dir_.path() / name;
    std::ofstream(path) << text;
    return QString::fromStdString(path.string());
  }

  // The rows the view shows as selected.
  static std::vector<int> selectedRows(const PlantQueuePanel& panel) {
    std::vector<int> rows;
    for (const QModelIndex& i : panel.view()->selectionModel()->selectedRows())
      rows.push_back(i.row());
    return rows;
  }

  // Shows the panel, so that clicks land on laid-out widgets.
  static void show(PlantQueuePanel& panel) {
    panel.resize(640, 320);
    panel.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  }

  test::TempDir dir_{"plant_queue_panel"};
};

TEST_F(PlantQueuePanelTest, ImportFillsTheTableAndSelectsTheFirstPlant) {
  PlantQueuePanel panel;
  QSignalSpy imported(&panel, &PlantQueuePanel::queueImported);
  QSignalSpy current(&panel, &PlantQueuePanel::currentPlantChanged);
  EXPECT_EQ(panel.currentRow(), -1);
  EXPECT_FALSE(panel.nextButton()->isEnabled());

  const QString path = writeCsv("queue.csv", kThreePlants);
  EXPECT_EQ(panel.importCsvFile(path), QString());
  const QAbstractItemModel* shown = panel.view()->model();
  ASSERT_EQ(shown->rowCount(), 3);
  EXPECT_EQ(shown->data(shown->index(1, PlantQueueModel::PlantId)).toString(),
            QStringLiteral("DEMO-02"));
  EXPECT_EQ(shown->data(shown->index(1, PlantQueueModel::Treatment)).toString(),
            QStringLiteral("infected"));
  EXPECT_EQ(panel.currentRow(), 0);
  EXPECT_EQ(selectedRows(panel), std::vector<int>{0});
  ASSERT_EQ(imported.count(), 1);
  EXPECT_EQ(imported.at(0).at(0).toString(), path);
  EXPECT_EQ(imported.at(0).at(1).toInt(), 3);
  ASSERT_GE(current.count(), 1);
  EXPECT_EQ(current.last().at(0).toInt(), 0);
  EXPECT_FALSE(panel.previousButton()->isEnabled());
  EXPECT_TRUE(panel.nextButton()->isEnabled());
}

TEST_F(PlantQueuePanelTest, ImportErrorsNameTheFileAndTheLineAndKeepTheQueue) {
  PlantQueuePanel panel;
  ASSERT_EQ(panel.importCsvFile(writeCsv("good.csv", kThreePlants)), QString());

  const QString bad = writeCsv("bad.csv", "plant_id\nA\nA\n");
  const QString error = panel.importCsvFile(bad);
  EXPECT_TRUE(error.contains(bad)) << error.toStdString();
  EXPECT_TRUE(error.contains(QStringLiteral("Line 3"))) << error.toStdString();
  EXPECT_EQ(panel.model()->rowCount(), 3);

  const QString missing = QString::fromStdString((dir_.path() / "missing.csv").string());
  const QString not_found = panel.importCsvFile(missing);
  EXPECT_TRUE(not_found.contains(missing)) << not_found.toStdString();
  EXPECT_TRUE(not_found.contains(QStringLiteral("does not exist"))) << not_found.toStdString();
  EXPECT_EQ(panel.model()->rowCount(), 3);
}

TEST_F(PlantQueuePanelTest, NextAndPreviousButtonsMoveTheCurrentPlant) {
  PlantQueuePanel panel;
  ASSERT_EQ(panel.importCsvFile(writeCsv("queue.csv", kThreePlants)), QString());
  show(panel);
  QSignalSpy current(&panel, &PlantQueuePanel::currentPlantChanged);

  QTest::mouseClick(panel.nextButton(), Qt::LeftButton);
  EXPECT_EQ(panel.currentRow(), 1);
  EXPECT_EQ(selectedRows(panel), std::vector<int>{1});
  QTest::mouseClick(panel.nextButton(), Qt::LeftButton);
  EXPECT_EQ(panel.currentRow(), 2);
  // Row 2 is the last of three: Next is off, and a click on it does nothing.
  EXPECT_FALSE(panel.nextButton()->isEnabled());
  QTest::mouseClick(panel.nextButton(), Qt::LeftButton);
  EXPECT_EQ(panel.currentRow(), 2);

  QTest::mouseClick(panel.previousButton(), Qt::LeftButton);
  QTest::mouseClick(panel.previousButton(), Qt::LeftButton);
  EXPECT_EQ(panel.currentRow(), 0);
  EXPECT_EQ(selectedRows(panel), std::vector<int>{0});
  EXPECT_FALSE(panel.previousButton()->isEnabled());

  // One signal per move: 1, 2, 1, 0.
  ASSERT_EQ(current.count(), 4);
  EXPECT_EQ(current.at(0).at(0).toInt(), 1);
  EXPECT_EQ(current.at(1).at(0).toInt(), 2);
  EXPECT_EQ(current.at(3).at(0).toInt(), 0);
}

TEST_F(PlantQueuePanelTest, ClickingARowMakesItCurrentUnlessLocked) {
  PlantQueuePanel panel;
  ASSERT_EQ(panel.importCsvFile(writeCsv("queue.csv", kThreePlants)), QString());
  show(panel);
  QTableView* view = panel.view();
  auto clickRow = [&](int row) {
    const QRect cell = view->visualRect(view->model()->index(row, PlantQueueModel::PlantId));
    QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, cell.center());
  };

  clickRow(2);
  EXPECT_EQ(panel.currentRow(), 2);
  EXPECT_FALSE(panel.nextButton()->isEnabled());

  panel.setLocked(true);
  EXPECT_FALSE(panel.importButton()->isEnabled());
  EXPECT_FALSE(panel.previousButton()->isEnabled());
  clickRow(0);
  EXPECT_EQ(panel.currentRow(), 2);
  EXPECT_EQ(selectedRows(panel), std::vector<int>{2});
  EXPECT_FALSE(panel.importCsvFile(writeCsv("other.csv", "plant_id\nX\n")).isEmpty());
  // The window may still move the locked queue on after a scan; the selection follows.
  ASSERT_TRUE(panel.model()->previous());
  EXPECT_EQ(selectedRows(panel), std::vector<int>{1});

  panel.setLocked(false);
  clickRow(0);
  EXPECT_EQ(panel.currentRow(), 0);
}

TEST_F(PlantQueuePanelTest, TodayLabelCountsScansOfToday) {
  PlantQueuePanel panel;
  ASSERT_EQ(panel.importCsvFile(writeCsv("queue.csv", kThreePlants)), QString());
  EXPECT_EQ(panel.todayLabel()->text(), QStringLiteral("Today: 0 scans"));
  const QDateTime now = QDateTime::currentDateTime();
  panel.model()->setStatus(0, PlantStatus::Scanned, {}, QStringLiteral("/s/one"), now);
  EXPECT_EQ(panel.todayLabel()->text(), QStringLiteral("Today: 1 scan"));
  panel.model()->setStatus(1, PlantStatus::Scanned, {}, QStringLiteral("/s/two"), now);
  EXPECT_EQ(panel.todayLabel()->text(), QStringLiteral("Today: 2 scans"));
  panel.model()->setStatus(2, PlantStatus::Failed, QStringLiteral("arm alarm 1510"));
  EXPECT_EQ(panel.todayLabel()->text(), QStringLiteral("Today: 2 scans"));
}

// Pixels of `image` that are clearly red (the failed status), whatever the antialiasing.
int redPixels(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  int n = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    for (int x = 0; x < rgb.width(); ++x) {
      const QColor c = rgb.pixelColor(x, y);
      n += c.red() > 150 && c.green() < 90 && c.blue() < 90 ? 1 : 0;
    }
  }
  return n;
}

TEST_F(PlantQueuePanelTest, FailedStatusIsShownInRed) {
  PlantQueuePanel panel;
  ASSERT_EQ(panel.importCsvFile(writeCsv("queue.csv", kThreePlants)), QString());
  show(panel);
  // The default style draws nothing red in a table, so any red comes from the status.
  EXPECT_EQ(redPixels(panel.view()->grab().toImage()), 0);
  // Row 1 is not the current (selected) row, whose text is drawn in the highlight colour.
  panel.model()->setStatus(1, PlantStatus::Failed, QStringLiteral("arm alarm 1510"));
  EXPECT_GT(redPixels(panel.view()->grab().toImage()), 0);
}

}  // namespace
}  // namespace phenoarm::ui
