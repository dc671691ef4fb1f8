// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/main_window.h"

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include <QAction>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTableView>
#include <QTest>

#include <gtest/gtest.h>
#include <vtkRenderer.h>

#include "core/progress.h"
#include "devices/sim/session_simulator.h"
#include "gui_test_support.h"
#include "trait_table_expectations.h"
#include "ui/leaf_trait_model.h"
#include "ui/plant_trait_model.h"
#include "ui/scan_workflow.h"
#include "ui/session_scene.h"
#include "ui/trait_panel.h"

namespace phenoarm::ui {
namespace {

using test::expectTableMatchesTraitsJson;
using test::qpath;

class MainWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }

  // Shows the window and returns a frame rendered after the latest change.
  static QImage renderedFrame(MainWindow& window) {
    if (!window.isVisible()) {
      window.show();
      EXPECT_TRUE(QTest::qWaitForWindowExposed(&window));
    }
    QSignalSpy spy(window.view(), &VtkView::frameRendered);
    window.view()->update();
    EXPECT_TRUE(spy.wait(20000)) << "no frame rendered within 20 s";
    EXPECT_TRUE(window.view()->glError().isEmpty()) << window.view()->glError().toStdString();
    return window.view()->grabFrame();
  }

  static QColor background(MainWindow& window) {
    const double* bg = window.view()->renderer()->GetBackground();
    return QColor::fromRgbF(bg[0], bg[1], bg[2]);
  }

  test::TempDir tmp_;
};

TEST_F(MainWindowTest, ShowsSimulatedPlantInEveryColourMode) {
  devices::sim::SimulatedSessionParams params;
  core::NullProgress progress;
  const auto dir =
      devices::sim::simulateSession(params, 42, tmp_.path(), "2026-12-14T10:00:00Z", progress);
  ASSERT_TRUE(dir) << dir.error().message;

  MainWindow window;
  EXPECT_EQ(window.windowTitle(), QStringLiteral("phenoarm"));
  ASSERT_TRUE(window.openSession(qpath(*dir))) << window.lastError().toStdString();
  ASSERT_NE(window.scene(), nullptr);
  const std::size_t views = window.scene()->cloud().T_base_tof.size();
  EXPECT_EQ(views, params.views.azimuths_deg.size());
  // The plant id of an unnamed simulated plant is "SIM-<seed>".
  EXPECT_TRUE(window.summary().contains(QStringLiteral("SIM-42")))
      << window.summary().toStdString();
  EXPECT_TRUE(window.summary().contains(QStringLiteral("%1 views").arg(views)))
      << window.summary().toStdString();
  EXPECT_GT(window.scene()->pointCount(), 1000u);
  ASSERT_TRUE(window.colourModeAvailable(ColourMode::TruthLabel)) << window.scene()->cloud().note;

  {
    ASSERT_TRUE(window.setColourMode(ColourMode::View));
    const QImage frame = renderedFrame(window);
    // The views overlap on the plant and table, but each covers its own part of the wall.
    EXPECT_GT(test::foregroundFraction(frame, background(window)), 0.01);
    for (std::size_t i = 0; i < views; ++i) {
      const Rgb c = paletteColour(i);
      EXPECT_GT(test::countColour(frame, c[0], c[1], c[2]), 200) << "view " << i << " not visible";
    }
  }
  {
    ASSERT_TRUE(window.setColourMode(ColourMode::Height));
    const QImage frame = renderedFrame(window);
    EXPECT_GT(test::foregroundFraction(frame, background(window)), 0.01);
    // A colour map over a scene tens of centimetres tall gives many distinct shades.
    EXPECT_GE(test::distinctColours(frame).size(), 30u);
  }
  {
    ASSERT_TRUE(window.setColourMode(ColourMode::TruthLabel));
    const QImage frame = renderedFrame(window);
    EXPECT_GT(test::foregroundFraction(frame, background(window)), 0.01);
    const Rgb grey = labelColour(core::kLabelBackground);
    const Rgb stem = labelColour(core::kLabelStem);
    const Rgb leaf1 = labelColour(core::leafLabel(1));
    EXPECT_GT(test::countColour(frame, grey[0], grey[1], grey[2]), 200);
    EXPECT_GT(test::countColour(frame, stem[0], stem[1], stem[2]), 20);
    EXPECT_GT(test::countColour(frame, leaf1[0], leaf1[1], leaf1[2]), 20);
    // Background, stem, and at least two leaves, plus the window background.
    EXPECT_GE(test::distinctColours(frame).size(), 5u);
  }
}

TEST_F(MainWindowTest, LoadsNoQt5Library) {
  MainWindow window;
  const auto dir = test::writeSphereSession(tmp_.path(), 1);
  ASSERT_FALSE(dir.empty());
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  renderedFrame(window);  // everything a render loads is mapped by now

  std::ifstream maps("/proc/self/maps");
  ASSERT_TRUE(maps) << "cannot read /proc/self/maps";
  bool qt6 = false;
  std::string line;
  while (std::getline(maps, line)) {
    EXPECT_EQ(line.find("libQt5"), std::string::npos) << line;
    qt6 = qt6 || line.find("libQt6Core") != std::string::npos;
  }
  EXPECT_TRUE(qt6) << "the check found no Qt6 either, so it would not see Qt5";
}

TEST_F(MainWindowTest, SphereSessionShowsEachViewAndNoTruthMode) {
  const auto dir = test::writeSphereSession(tmp_.path(), 3);
  ASSERT_FALSE(dir.empty());
  MainWindow window;
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  // Each 80 x 60 view holds the pixels within 0.1 m of the axis at 3 mm pitch: about
  // pi * (0.1 / 0.003)^2 = 3491 points, give or take the rim (2 pi 33 = 209 pixels); 3 views.
  EXPECT_NEAR(static_cast<double>(window.scene()->pointCount()), 3 * 3491.0, 3 * 209.0);
  EXPECT_TRUE(window.summary().contains(QStringLiteral("SPHERE")));
  EXPECT_TRUE(window.summary().contains(QStringLiteral("3 views")));

  EXPECT_EQ(window.colourMode(), ColourMode::Height);  // the documented default
  EXPECT_FALSE(window.colourModeAvailable(ColourMode::TruthLabel));
  EXPECT_FALSE(window.setColourMode(ColourMode::TruthLabel));
  EXPECT_EQ(window.colourMode(), ColourMode::Height);
  ASSERT_TRUE(window.setColourMode(ColourMode::View));

  const QImage frame = renderedFrame(window);
  EXPECT_GT(test::foregroundFraction(frame, background(window)), 0.01);
  for (std::size_t i = 0; i < 3; ++i) {
    const Rgb c = paletteColour(i);
    EXPECT_GT(test::countColour(frame, c[0], c[1], c[2]), 200)
        << "sphere of view " << i << " not visible";
  }
}

TEST_F(MainWindowTest, ScreenshotSavesTheRenderedViewAsPng) {
  const auto dir = test::writeSphereSession(tmp_.path(), 2);
  ASSERT_FALSE(dir.empty());
  MainWindow window;
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  const QImage frame = renderedFrame(window);
  const QString path = qpath(tmp_.path() / "view.png");
  ASSERT_TRUE(window.saveScreenshot(path)) << window.lastError().toStdString();
  QImage saved(path);
  ASSERT_FALSE(saved.isNull());
  EXPECT_EQ(saved.size(), frame.size());
  EXPECT_GT(test::foregroundFraction(saved, background(window)), 0.01) << "the spheres are in the file";
  EXPECT_FALSE(window.saveScreenshot(qpath(tmp_.path() / "no_such_folder" / "view.png")));
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("screenshot")));
}

TEST_F(MainWindowTest, NonexistentSessionFailsWithMessage) {
  MainWindow window;
  window.show();
  const auto missing = tmp_.path() / "no_such_session";
  EXPECT_FALSE(window.openSession(qpath(missing)));
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("no_such_session")))
      << window.lastError().toStdString();
  EXPECT_EQ(window.statusBar()->currentMessage(), window.lastError());
  EXPECT_EQ(window.scene(), nullptr);
}

TEST_F(MainWindowTest, MalformedSessionFailsAndKeepsTheSessionShown) {
  const auto good = test::writeSphereSession(tmp_.path(), 1);
  ASSERT_FALSE(good.empty());
  const auto bad = tmp_.path() / "bad_session";
  std::filesystem::create_directories(bad);
  std::ofstream(bad / "session.json") << "{\"schema\": \"phenoarm.session/1\", \"views\": [";

  MainWindow window;
  ASSERT_TRUE(window.openSession(qpath(good))) << window.lastError().toStdString();
  const QString summary = window.summary();
  EXPECT_FALSE(window.openSession(qpath(bad)));
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("session.json")))
      << window.lastError().toStdString();
  EXPECT_EQ(window.statusBar()->currentMessage(), window.lastError());
  EXPECT_EQ(window.summary(), summary);
  EXPECT_GT(test::foregroundFraction(renderedFrame(window), background(window)), 0.01);
}

TEST_F(MainWindowTest, MissingViewFileFailsNamingIt) {
  const auto dir = test::writeSphereSession(tmp_.path(), 2);
  ASSERT_FALSE(dir.empty());
  std::filesystem::remove(dir / "views" / "view_01.pcd");
  MainWindow window;
  EXPECT_FALSE(window.openSession(qpath(dir)));
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("view_01.pcd")))
      << window.lastError().toStdString();
  EXPECT_EQ(window.scene(), nullptr);
}

TEST_F(MainWindowTest, ProcessedSessionOpensSegmentedWithItsTraitTable) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 42, true, error);
  ASSERT_FALSE(dir.empty()) << error;
  MainWindow window;
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  EXPECT_TRUE(window.lastError().isEmpty()) << window.lastError().toStdString();
  EXPECT_EQ(window.colourMode(), ColourMode::Segmented);  // the default for a processed session
  ASSERT_NE(window.scene()->results(), nullptr);
  expectTableMatchesTraitsJson(*window.traitPanel(), dir);
  // A V4 plant has at least a few leaves; the check above would pass on an empty table too.
  EXPECT_GE(window.traitPanel()->leafModel()->rowCount(), 3);
  EXPECT_EQ(window.scene()->results()->skeletonCount(),
            static_cast<std::size_t>(window.traitPanel()->leafModel()->rowCount()));

  const QImage frame = renderedFrame(window);
  EXPECT_GT(test::foregroundFraction(frame, background(window)), 0.01);
  const Rgb stem = labelColour(core::kLabelStem);
  const Rgb leaf1 = leafColour(1);
  EXPECT_GT(test::countColour(frame, stem[0], stem[1], stem[2]), 20) << "stem not visible";
  EXPECT_GT(test::countColour(frame, leaf1[0], leaf1[1], leaf1[2]), 20) << "leaf 1 not visible";
  // The skeleton outlines are unlit pure white; no point colour is.
  const long long outline = test::countColour(frame, 255, 255, 255);
  EXPECT_GT(outline, 50) << "no skeleton outline drawn";

  // The raw modes stay as they were, without the overlays.
  ASSERT_TRUE(window.setColourMode(ColourMode::Height));
  const QImage raw = renderedFrame(window);
  EXPECT_LT(test::countColour(raw, 255, 255, 255), outline / 10);
  EXPECT_GE(test::distinctColours(raw).size(), 30u);
}

TEST_F(MainWindowTest, SelectingALeafRowHighlightsThatLeaf) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 43, true, error);
  ASSERT_FALSE(dir.empty()) << error;
  MainWindow window;
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  ASSERT_GE(window.traitPanel()->leafModel()->rowCount(), 2);
  const Rgb leaf1 = leafColour(1);
  const Rgb leaf2 = leafColour(2);
  const QImage before = renderedFrame(window);
  const long long leaf1_before = test::countColour(before, leaf1[0], leaf1[1], leaf1[2]);
  ASSERT_GT(leaf1_before, 20);

  window.traitPanel()->leafView()->selectRow(window.traitPanel()->leafModel()->rowOfLeaf(2));
  EXPECT_EQ(window.traitPanel()->selectedLeaf(), 2);
  EXPECT_EQ(window.scene()->results()->highlightedLeaf(), 2);
  const QImage after = renderedFrame(window);
  // Leaf 2 keeps its colour; leaf 1 is drawn dimmed instead of in its own colour.
  EXPECT_GT(test::countColour(after, leaf2[0], leaf2[1], leaf2[2]), 20);
  EXPECT_LT(test::countColour(after, leaf1[0], leaf1[1], leaf1[2]), leaf1_before / 10);
  const Rgb dim1 = dimmedColour(leaf1);
  EXPECT_GT(test::countColour(after, dim1[0], dim1[1], dim1[2]), 20);

  window.traitPanel()->selectLeaf(0);
  EXPECT_EQ(window.scene()->results()->highlightedLeaf(), 0);
}

TEST_F(MainWindowTest, ProcessActionProcessesOnAWorkerAndFillsTheTable) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 44, false, error);
  ASSERT_FALSE(dir.empty()) << error;
  MainWindow window;
  window.show();
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  EXPECT_EQ(window.colourMode(), ColourMode::Height);
  EXPECT_FALSE(window.colourModeAvailable(ColourMode::Segmented));
  EXPECT_EQ(window.traitPanel()->leafModel()->rowCount(), 0);
  EXPECT_TRUE(window.traitPanel()->messageText().contains(QStringLiteral("Process 3D data")));
  ASSERT_TRUE(window.processAction()->isEnabled());

  QSignalSpy finished(&window, &MainWindow::processingFinished);
  QSignalSpy recorded(window.workflow(), &ScanWorkflow::finished);
  window.processAction()->trigger();
  // trigger() returned with the run still going: the GUI thread is free meanwhile.
  EXPECT_TRUE(window.processing());
  EXPECT_FALSE(window.processAction()->isEnabled());
  ASSERT_TRUE(finished.wait(60000)) << "processing did not finish within 60 s";
  EXPECT_TRUE(finished.first().at(1).toString().isEmpty()) << finished.first().at(1).toString().toStdString();
  // Then the parameters go into the trait database, off the GUI thread too.
  ASSERT_TRUE(recorded.count() > 0 || recorded.wait(10000));
  EXPECT_EQ(recorded.first().at(0).toString(), QString());
  EXPECT_TRUE(std::filesystem::exists(dir / "results" / "traits.json"));
  EXPECT_FALSE(window.processing());
  EXPECT_TRUE(window.processAction()->isEnabled());
  EXPECT_EQ(window.colourMode(), ColourMode::Segmented);
  EXPECT_GE(window.traitPanel()->leafModel()->rowCount(), 1);
  expectTableMatchesTraitsJson(*window.traitPanel(), dir);
  EXPECT_TRUE(window.statusBar()->currentMessage().startsWith(QStringLiteral("Processed")))
      << window.statusBar()->currentMessage().toStdString();
  const Rgb stem = labelColour(core::kLabelStem);
  EXPECT_GT(test::countColour(renderedFrame(window), stem[0], stem[1], stem[2]), 20);
}

TEST_F(MainWindowTest, FailedProcessingReportsTheErrorAndKeepsTheView) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 45, false, error);
  ASSERT_FALSE(dir.empty()) << error;
  MainWindow window;
  ASSERT_TRUE(window.openSession(qpath(dir))) << window.lastError().toStdString();
  // The session breaks after it was opened: the pipeline cannot load it.
  std::filesystem::remove(dir / "views" / "view_01.pcd");
  QSignalSpy finished(&window, &MainWindow::processingFinished);
  window.processSession();
  ASSERT_TRUE(finished.wait(60000));
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("view_01.pcd"))) << window.lastError().toStdString();
  EXPECT_EQ(window.statusBar()->currentMessage(), window.lastError());
  EXPECT_EQ(window.colourMode(), ColourMode::Height);
  EXPECT_GT(test::foregroundFraction(renderedFrame(window), background(window)), 0.01);
}

TEST_F(MainWindowTest, CorruptTraitsShowsAnErrorAndTheRawViews) {
  std::string error;
  const auto dir = test::simulatedSession(tmp_.path(), 46, true, error);
  ASSERT_FALSE(dir.empty()) << error;
  std::ofstream(dir / "results" / "traits.json", std::ios::trunc) << "{\"schema\": \"phenoarm.traits/1\", \"plant\": ";
  MainWindow window;
  EXPECT_TRUE(window.openSession(qpath(dir)));  // the raw session itself is fine
  EXPECT_TRUE(window.lastError().contains(QStringLiteral("traits.json"))) << window.lastError().toStdString();
  EXPECT_EQ(window.statusBar()->currentMessage(), window.lastError());
  ASSERT_NE(window.scene(), nullptr);
  EXPECT_EQ(window.scene()->results(), nullptr);
  EXPECT_FALSE(window.colourModeAvailable(ColourMode::Segmented));
  EXPECT_FALSE(window.setColourMode(ColourMode::Segmented));
  EXPECT_EQ(window.colourMode(), ColourMode::Height);
  EXPECT_EQ(window.traitPanel()->leafModel()->rowCount(), 0);
  EXPECT_TRUE(window.traitPanel()->messageText().contains(QStringLiteral("traits.json")));
  const QImage frame = renderedFrame(window);
  EXPECT_GT(test::foregroundFraction(frame, background(window)), 0.01);
  EXPECT_GE(test::distinctColours(frame).size(), 30u);  // the height colour map, as before
}

}  // namespace
}  // namespace phenoarm::ui
