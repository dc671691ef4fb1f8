// SPDX-License-Identifier: GPL-3.0-or-later
// The Leaf dock through the real window under Xvfb, against the in-process melfa-sim: Acquire
// (locate the target) on a processed simulated session, Take color image, Diagnose, Gripping.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <QComboBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

#include "core/session.h"
#include "core/traits_io.h"
#include "core/truth.h"
#include "devices/arm/melfa_sim_server.h"
#include "gui_test_support.h"
#include "trait_table_expectations.h"
#include "ui/connection_panel.h"
#include "ui/leaf_image_view.h"
#include "ui/leaf_panel.h"
#include "ui/main_window.h"
#include "ui/session_scene.h"
#include "ui/simulation_mode.h"
#include "ui/station_controller.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

constexpr double kFastArm = 20;

class LeafWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
    std::string error;
    session_ = test::simulatedSession(
        tmp_.path(), 1, true,
        error);  // seed 3's reachable leaf is seen too narrow for a texture window
    ASSERT_FALSE(session_.empty()) << error;
    window_ = std::make_unique<MainWindow>();
    window_->setSessionsRoot(test::qpath(tmp_.path() / "sessions"));
    window_->setDatabasePath(test::qpath(tmp_.path() / "traits.sqlite"));
    window_->setSettleMs(0);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    QSignalSpy ready(window_->connectionPanel(), &ConnectionPanel::readinessChanged);
    auto started = SimulationMode::start(*window_, kFastArm);
    ASSERT_TRUE(started) << started.error().message;
    simulation_ = std::move(*started);
    ASSERT_TRUE(ready.wait(10000)) << "the simulated devices did not become ready";
    ASSERT_TRUE(window_->openSession(test::qpath(session_)));
  }

  void TearDown() override {
    window_.reset();
    simulation_.reset();
  }

  /// Presses `button` and waits for the leaf action it starts; returns its outcome.
  LeafOutcome run(QPushButton* button) {
    QSignalSpy done(window_->leafPanel(), &LeafPanel::outcomeShown);
    EXPECT_TRUE(button->isEnabled()) << button->text().toStdString() << " is disabled";
    QTest::mouseClick(button, Qt::LeftButton);
    EXPECT_TRUE(done.wait(60000)) << button->text().toStdString() << " did not finish";
    return done.isEmpty() ? LeafOutcome{} : done.at(0).at(0).value<LeafOutcome>();
  }

  test::TempDir tmp_{"leaf_window"};
  fs::path session_;
  std::unique_ptr<SimulationMode> simulation_;
  std::unique_ptr<MainWindow> window_;
};

TEST_F(LeafWindowTest, AcquireImageDiagnoseAndGripTheChosenLeaf) {
  LeafPanel& panel = *window_->leafPanel();
  auto traits = core::readTraits(session_);
  ASSERT_TRUE(traits) << traits.error().message;
  const auto& leaves = traits->traits.leaves;
  ASSERT_FALSE(leaves.empty());
  // The selector lists every leaf as imaging takes them: the top collared one first, the
  // whorl last.
  ASSERT_EQ(panel.leafSelector()->count(), static_cast<int>(leaves.size()));
  int top = 0, whorl_index = 0;
  for (const auto& l : leaves) {
    int& highest = l.whorl ? whorl_index : top;
    highest = std::max(highest, l.index);
  }
  ASSERT_GT(whorl_index, top) << "this plant's whorl was found, above its collared leaves";
  EXPECT_EQ(panel.selectedLeaf(), top);
  EXPECT_EQ(panel.leafSelector()->itemData(panel.leafSelector()->count() - 1).toInt(), whorl_index);
  EXPECT_FALSE(panel.diagnoseButton()->isEnabled()) << "no leaf image yet";

  // Acquire, from the top down, until an open (not whorl) leaf has a DSLR pose: its optical
  // axis must pass through the leaf centre at the stand-off, and the 3D view draws the target.
  LeafOutcome located;
  for (int row = 0; row < panel.leafSelector()->count() && !located.reachable; ++row) {
    const int index = panel.leafSelector()->itemData(row).toInt();
    const bool whorl = std::any_of(leaves.begin(), leaves.end(),
                                   [&](const auto& l) { return l.index == index && l.whorl; });
    EXPECT_EQ(panel.leafSelector()->itemText(row).contains(QStringLiteral("whorl")), whorl);
    if (whorl) continue;
    panel.leafSelector()->setCurrentIndex(row);
    located = run(panel.acquireButton());
    EXPECT_TRUE(located.error.isEmpty() || !located.reachable) << located.error.toStdString();
    EXPECT_FALSE(panel.actionText().isEmpty());
  }
  ASSERT_TRUE(located.reachable) << "no leaf of the plant can be imaged: "
                                 << panel.actionText().toStdString();
  ASSERT_TRUE(located.T_base_leaf && located.T_base_tool);
  const int leaf = located.leaf_index;
  EXPECT_EQ(window_->traitPanel()->selectedLeaf(), leaf) << "the table follows the selector";
  const Eigen::Vector3d centre_in_camera =
      located.T_base_tool->inverse() * located.T_base_leaf->translation();
  EXPECT_NEAR(centre_in_camera.x(), 0.0, 1e-6);
  EXPECT_NEAR(centre_in_camera.y(), 0.0, 1e-6);
  EXPECT_GT(centre_in_camera.z(), 0.1) << "the leaf lies in front of the camera, at the stand-off";
  ASSERT_NE(window_->scene(), nullptr);
  EXPECT_TRUE(window_->scene()->hasLeafTarget());

  // Take color image: recorded in the session and shown with the crosshair.
  const LeafOutcome imaged = run(panel.imageButton());
  ASSERT_TRUE(imaged.error.isEmpty()) << imaged.error.toStdString();
  ASSERT_TRUE(fs::exists(imaged.image_file.toStdString()));
  auto manifest = core::readSessionManifest(session_);
  ASSERT_TRUE(manifest);
  const auto recorded = std::count_if(
      manifest->images.begin(), manifest->images.end(),
      [&](const core::ImageRecord& r) { return r.purpose == "diagnosis" && r.leaf_index == leaf; });
  EXPECT_EQ(recorded, 1);
  const QImage shown = panel.imageView()->image();
  ASSERT_FALSE(shown.isNull());
  EXPECT_EQ(shown.size(), QImage(imaged.image_file).size());
  const QImage grab = panel.imageView()->grab().toImage();
  const QPointF c = panel.imageView()->imageRect().center() * grab.devicePixelRatio();
  const QColor at_centre = grab.pixelColor(c.toPoint());
  EXPECT_GT(at_centre.red(), 200) << "the crosshair marks the image centre";
  EXPECT_LT(at_centre.green(), 120);

  // A second image of the same leaf is a new file; the first stays.
  const LeafOutcome again = run(panel.imageButton());
  ASSERT_TRUE(again.error.isEmpty()) << again.error.toStdString();
  EXPECT_NE(again.image_file, imaged.image_file);
  EXPECT_TRUE(fs::exists(imaged.image_file.toStdString()));

  if (const char* dir = std::getenv("PHENOARM_TEST_SCREENSHOTS"))
    fs::copy_file(imaged.image_file.toStdString(), fs::path(dir) / "leaf_image.png",
                  fs::copy_options::overwrite_existing);

  // Diagnose: the call goes to traits.json and the panel shows it per plant and per leaf.
  ASSERT_TRUE(panel.diagnoseButton()->isEnabled());
  QTest::mouseClick(panel.diagnoseButton(), Qt::LeftButton);
  EXPECT_TRUE(window_->leafBusy());
  for (int waited = 0; window_->leafBusy() && waited < 30000; waited += 20) QTest::qWait(20);
  ASSERT_FALSE(window_->leafBusy());
  auto diagnosed = core::readTraits(session_);
  ASSERT_TRUE(diagnosed);
  const core::TraitsDiagnosis& d = diagnosed->diagnosis;
  ASSERT_NE(d.call, "not_run") << window_->lastError().toStdString();
  std::string why;
  for (const auto& l : d.per_leaf) why += l.file + ": " + l.error + "; ";
  ASSERT_TRUE(d.infected_probability) << why;
  EXPECT_EQ(d.per_leaf.size(), 2u) << "both images of the leaf";
  EXPECT_TRUE(panel.diagnosisText().contains(QStringLiteral("Plant:")))
      << panel.diagnosisText().toStdString();
  EXPECT_TRUE(panel.diagnosisText().contains(QString::number(*d.infected_probability, 'f', 2)));
  EXPECT_TRUE(panel.diagnosisText().contains(QStringLiteral("Leaf %1").arg(leaf)));
  EXPECT_FALSE(traits->traits.leaves.empty());  // the 3D results were kept
  EXPECT_EQ(diagnosed->traits.leaves.size(), traits->traits.leaves.size());

  // Gripping: the reached TCP is at the leaf centre, or the panel says why it cannot be.
  const LeafOutcome gripped = run(panel.gripButton());
  if (gripped.error.isEmpty()) {
    ASSERT_TRUE(gripped.T_base_tool);
    EXPECT_LT((gripped.T_base_tool->translation() - gripped.T_base_leaf->translation()).norm(),
              1e-3)
        << "melfa-sim is exact to its 0.01 mm format";
    EXPECT_FALSE(simulation_->server().snapshot().moving);
  } else {
    EXPECT_TRUE(gripped.error.contains(QStringLiteral("Leaf %1").arg(leaf)))
        << gripped.error.toStdString();
  }
  EXPECT_EQ(window_->connectionPanel()->deviceState(Device::Arm), DeviceState::Ready);
  EXPECT_TRUE(panel.acquireButton()->isEnabled());
  // For a person to look at: PHENOARM_TEST_SCREENSHOTS=DIR keeps the window as it ends.
  if (const char* dir = std::getenv("PHENOARM_TEST_SCREENSHOTS"))
    window_->grab().save(QString::fromLocal8Bit(dir) + QStringLiteral("/leaf_window.png"));
}

TEST_F(LeafWindowTest, ImagingAnUnsimulatedSessionSaysWhatToDo) {
  // A session without truth/: the simulated DSLR has no plant to show.
  fs::remove_all(session_ / "truth");
  ASSERT_TRUE(window_->openSession(test::qpath(session_)));
  const LeafOutcome o = run(window_->leafPanel()->imageButton());
  EXPECT_FALSE(o.error.isEmpty());
  EXPECT_TRUE(o.error.contains(QStringLiteral("replay or gphoto2"))) << o.error.toStdString();
  auto manifest = core::readSessionManifest(session_);
  ASSERT_TRUE(manifest);
  EXPECT_TRUE(std::none_of(manifest->images.begin(), manifest->images.end(),
                           [](const core::ImageRecord& r) { return r.purpose == "diagnosis"; }));
}

// A leaf called from its colour alone (too narrow for a texture window) says so; the others
// do not.
TEST(LeafPanelDiagnosis, ALeafCalledFromItsColourAloneSaysSo) {
  if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
  test::guiApp();
  LeafPanel panel;
  core::TraitsDiagnosis d;
  d.call = "positive";
  d.infected_probability = 0.9;
  core::TraitsLeafDiagnosis narrow;
  narrow.leaf_index = 4;
  narrow.probability = 0.9;
  narrow.call = "positive";
  narrow.leaf_colour_only = true;
  core::TraitsLeafDiagnosis wide = narrow;
  wide.leaf_index = 3;
  wide.leaf_colour_only = false;
  d.per_leaf = {wide, narrow};
  panel.showDiagnosis(d);
  const QStringList lines = panel.diagnosisText().split(QStringLiteral("<br>"));
  ASSERT_EQ(lines.size(), 3) << panel.diagnosisText().toStdString();
  EXPECT_FALSE(lines[1].contains(QStringLiteral("colour alone"))) << lines[1].toStdString();
  EXPECT_TRUE(lines[2].contains(QStringLiteral("Leaf 4"))) << lines[2].toStdString();
  EXPECT_TRUE(lines[2].contains(QStringLiteral("colour alone"))) << lines[2].toStdString();
}

}  // namespace
}  // namespace phenoarm::ui
