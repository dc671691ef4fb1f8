// SPDX-License-Identifier: GPL-3.0-or-later
// The growth history and batch statistics dialog under Xvfb, and the batch report: its PDF
// rendered to PNG by poppler's pdftoppm must not be blank, and its text must hold the tables.
#include "ui/history_dialog.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QLabel>
#include <QLineSeries>
#include <QPlainTextEdit>
#include <QTableWidget>

#include <gtest/gtest.h>

#include "core/file_io.h"
#include "core/trait_store.h"
#include "gui_test_support.h"
#include "tests/core/trait_table_builder.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

class HistoryDialogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }
  test::TempDir tmp_{"history_dialog"};
};

const QLineSeries* lineNamed(const QChart* chart, const QString& name) {
  for (QAbstractSeries* s : chart->series())
    if (s->name() == name) return qobject_cast<const QLineSeries*>(s);
  return nullptr;
}

// Runs `command`, returning its exit status (-1 when it could not run).
int run(const std::string& command) {
  return std::system(command.c_str());
}

TEST_F(HistoryDialogTest, PlotsThePlantsHeightsAndLeavesOverTheDays) {
  HistoryDialog dialog(QString{});
  dialog.setTable(testing::infectionExperiment().table);
  dialog.show();
  ASSERT_EQ(dialog.plantCombo()->count(), 8);
  dialog.plantCombo()->setCurrentText(QStringLiteral("P1"));
  const QLineSeries* stem = lineNamed(dialog.heightView()->chart(), QStringLiteral("Stem height"));
  ASSERT_NE(stem, nullptr);
  ASSERT_EQ(stem->count(), 4);
  // P1 is infected: day 2k, stem 50 * 1.05^(2k) * 0.8 * wobble (+-1 %).
  for (int d = 0; d < 4; ++d) {
    EXPECT_DOUBLE_EQ(stem->at(d).x(), 2.0 * d);
    EXPECT_NEAR(stem->at(d).y(), 40.0 * std::pow(1.05, 2 * d), 0.011 * 40.0 * std::pow(1.05, 2 * d));
  }
  const QLineSeries* leaf = lineNamed(dialog.leafView()->chart(), QStringLiteral("Leaf 1"));
  ASSERT_NE(leaf, nullptr);
  ASSERT_EQ(leaf->count(), 4);
  EXPECT_DOUBLE_EQ(leaf->at(3).y(), 130.0);  // 100 + 10 mm a sampling day
}

TEST_F(HistoryDialogTest, ShowsTheGroupsAndTheEffectTestOnceLabelsAreGiven) {
  const auto experiment = testing::infectionExperiment();
  HistoryDialog dialog(QString{});
  dialog.setTable(experiment.table);
  dialog.show();
  dialog.traitCombo()->setCurrentIndex(dialog.traitCombo()->findData(QStringLiteral("stem_height")));
  ASSERT_EQ(dialog.statisticsTable()->rowCount(), 2);
  EXPECT_EQ(dialog.statisticsTable()->item(0, 0)->text(), QStringLiteral("b1 / mock"));
  EXPECT_EQ(dialog.statisticsTable()->item(0, 1)->text(), QStringLiteral("16"));
  EXPECT_TRUE(dialog.effectText()->toPlainText().contains(QStringLiteral("ELISA")));
  dialog.setLabels(experiment.labels);
  const QString effect = dialog.effectText()->toPlainText();
  EXPECT_TRUE(effect.contains(QStringLiteral("infected"))) << effect.toStdString();
  EXPECT_TRUE(effect.contains(QStringLiteral("-0.22"))) << "log(0.8) = -0.223: " << effect.toStdString();
  EXPECT_EQ(dialog.boxView()->chart()->series().size(), 1);
}

TEST_F(HistoryDialogTest, ReadsTheTraitDatabaseAndSaysWhenItCannot) {
  const fs::path db = tmp_.path() / "traits.sqlite";
  std::string error;
  const fs::path session = test::simulatedSession(tmp_.path() / "sessions", 21, true, error);
  ASSERT_FALSE(session.empty()) << error;
  {
    auto store = core::TraitStore::open(db);
    ASSERT_TRUE(store) << store.error().message;
    ASSERT_TRUE(store->importSession(session));
  }
  HistoryDialog from_db(QString::fromStdString(db.string()));
  EXPECT_EQ(from_db.plantCombo()->count(), 1);
  EXPECT_TRUE(from_db.messageLabel()->isHidden());

  const fs::path not_a_db = tmp_.path() / "notes.txt";
  std::ofstream(not_a_db) << "shopping list\n";
  HistoryDialog broken(QString::fromStdString(not_a_db.string()));
  EXPECT_FALSE(broken.messageLabel()->isHidden());
  EXPECT_TRUE(broken.messageLabel()->text().contains(QStringLiteral("cannot be read")));
  EXPECT_EQ(broken.plantCombo()->count(), 0);
}

TEST_F(HistoryDialogTest, TheBatchReportIsAPdfWithTheTablesAndPlots) {
  const auto experiment = testing::infectionExperiment();
  HistoryDialog dialog(QString{});
  dialog.setTable(experiment.table);
  dialog.setLabels(experiment.labels);
  const fs::path pdf = tmp_.path() / "report.pdf";
  ASSERT_EQ(dialog.saveReport(QString::fromStdString(pdf.string())), QString());
  auto bytes = core::readWholeFile(pdf);
  ASSERT_TRUE(bytes) << bytes.error().message;
  EXPECT_EQ(bytes->rfind("%PDF", 0), 0u);

  // Its text: the trait tables and the effect test (poppler-utils, installed by scripts/setup.sh).
  const fs::path text = tmp_.path() / "report.txt";
  ASSERT_EQ(run("pdftotext -layout '" + pdf.string() + "' '" + text.string() + "'"), 0)
      << "pdftotext failed: install poppler-utils (scripts/setup.sh does)";
  const auto words = core::readWholeFile(text);
  ASSERT_TRUE(words);
  for (const char* expected : {"Stem height (mm)", "Leaf length (mm)", "b1 / virus", "log(trait) ~ days + infected",
                               "F test infected", "F test days"})
    EXPECT_NE(words->find(expected), std::string::npos) << "missing from the report: " << expected;

  // Its first page drawn: a page with tables and a box plot is far from blank.
  const fs::path png_base = tmp_.path() / "page";
  ASSERT_EQ(run("pdftoppm -r 50 -f 1 -l 1 -png '" + pdf.string() + "' '" + png_base.string() + "'"), 0);
  QImage page;
  for (const char* suffix : {"-1.png", "-01.png", "-001.png"})
    if (page.load(QString::fromStdString(png_base.string() + suffix))) break;
  ASSERT_FALSE(page.isNull()) << "pdftoppm wrote no page image";
  EXPECT_GT(test::foregroundFraction(page, Qt::white, 16), 0.02);
  EXPECT_GT(test::distinctColours(page).size(), 20u) << "the box plot's colours should show";
}

TEST_F(HistoryDialogTest, AReportOfNothingSaysWhatToDo) {
  HistoryDialog dialog(QString{});
  const fs::path pdf = tmp_.path() / "empty.pdf";
  EXPECT_TRUE(dialog.saveReport(QString::fromStdString(pdf.string())).contains(QStringLiteral("record processed")));
  EXPECT_FALSE(fs::exists(pdf));
}

}  // namespace
}  // namespace phenoarm::ui
