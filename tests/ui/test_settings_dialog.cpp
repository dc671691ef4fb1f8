// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>

#include "tests/ui/gui_test_support.h"
#include "ui/settings_dialog.h"

namespace phenoarm::ui {
namespace {

class SettingsDialogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }
};

/// Non-default values everywhere the dialog has a widget, and in two pipeline fields it has none.
StationSettings someSettings() {
  StationSettings s;
  s.arm_host = QStringLiteral("192.168.0.20");
  s.arm_port = 10002;
  s.tof_backend = kBackendReplay;
  s.tof_replay_session = QStringLiteral("/data/sessions/P001");
  s.dslr_backend = kBackendReplay;
  s.dslr_gphoto2_model = QStringLiteral("Canon EOS 6D");
  s.dslr_gphoto2_port = QStringLiteral("usb:001,005");
  s.dslr_replay_folder = QStringLiteral("/data/images");
  s.sessions_folder = QStringLiteral("/data/sessions");
  s.trait_database = QStringLiteral("/data/traits.sqlite");
  s.calibration_file = QStringLiteral("/data/calibration.json");
  s.view_count = 4;
  s.distance_m = 0.85;
  s.elevation_deg = 27.5;
  s.settle_ms = 450;
  s.speed_override_percent = 25;
  s.pipeline.segmentation.method = core::SegmentationMethod::Thesis;
  s.pipeline.remove_flying_pixels = false;
  s.pipeline.flying_pixels.min_confidence = 0.25f;
  s.pipeline.statistical_outlier_removal = false;
  s.pipeline.statistical_outliers.k = 17;
  s.pipeline.statistical_outliers.std_multiplier = 1.75;
  s.pipeline.refine_views_icp = true;
  s.pipeline.segmentation.cluster_tolerance_m = 0.012;
  s.pipeline.crop.wall_margin_m = 0.021;        // no widget
  s.pipeline.segmentation.min_leaf_points = 9;  // no widget
  return s;
}

TEST_F(SettingsDialogTest, WidgetsShowTheSettings) {
  const StationSettings s = someSettings();
  SettingsDialog dialog(s, false, nullptr);
  EXPECT_EQ(dialog.tabs()->count(), 4);
  EXPECT_EQ(dialog.tabs()->tabText(0), QStringLiteral("Devices"));
  EXPECT_EQ(dialog.tabs()->tabText(1), QStringLiteral("Calibration"));
  EXPECT_EQ(dialog.tabs()->tabText(2), QStringLiteral("View plan"));
  EXPECT_EQ(dialog.tabs()->tabText(3), QStringLiteral("Pipeline"));
  EXPECT_EQ(dialog.armBackendCombo()->currentData().toString(), QStringLiteral("tcp"));
  EXPECT_EQ(dialog.armHostEdit()->text(), s.arm_host);
  EXPECT_EQ(dialog.armPortSpin()->value(), 10002);
  EXPECT_EQ(dialog.tofBackendCombo()->currentData().toString(), QStringLiteral("replay"));
  EXPECT_EQ(dialog.tofReplayEdit()->text(), s.tof_replay_session);
  EXPECT_EQ(dialog.dslrBackendCombo()->currentData().toString(), QStringLiteral("replay"));
  EXPECT_EQ(dialog.dslrModelEdit()->text(), s.dslr_gphoto2_model);
  EXPECT_EQ(dialog.dslrPortEdit()->text(), s.dslr_gphoto2_port);
  EXPECT_EQ(dialog.dslrReplayEdit()->text(), s.dslr_replay_folder);
  EXPECT_EQ(dialog.sessionsFolderEdit()->text(), s.sessions_folder);
  EXPECT_EQ(dialog.traitDatabaseEdit()->text(), s.trait_database);
  EXPECT_EQ(dialog.calibrationFileEdit()->text(), s.calibration_file);
  EXPECT_EQ(dialog.viewCountSpin()->value(), 4);
  EXPECT_DOUBLE_EQ(dialog.distanceSpin()->value(), 0.85);
  EXPECT_DOUBLE_EQ(dialog.elevationSpin()->value(), 27.5);
  EXPECT_EQ(dialog.settleSpin()->value(), 450);
  EXPECT_EQ(dialog.speedSpin()->value(), 25);
  EXPECT_EQ(dialog.segmentationCombo()->currentData().toString(), QStringLiteral("thesis"));
  EXPECT_FALSE(dialog.flyingPixelsCheck()->isChecked());
  EXPECT_DOUBLE_EQ(dialog.flyingConfidenceSpin()->value(), 0.25);
  EXPECT_FALSE(dialog.outlierCheck()->isChecked());
  EXPECT_EQ(dialog.outlierKSpin()->value(), 17);
  EXPECT_DOUBLE_EQ(dialog.outlierBetaSpin()->value(), 1.75);
  EXPECT_TRUE(dialog.icpCheck()->isChecked());
  EXPECT_DOUBLE_EQ(dialog.clusterToleranceSpin()->value(), 12.0);  // shown in millimetres
  // Five views over 70 degrees are 17.5 degrees apart.
  EXPECT_EQ(dialog.azimuthsLabel()->text(), QStringLiteral("-35.0, -11.7, 11.7, 35.0 °"));
  // A missing calibration file says so where the calibration in force would be.
  EXPECT_TRUE(dialog.calibrationSummaryLabel()->text().contains("calibration.json"));
}

TEST_F(SettingsDialogTest, UntouchedDialogGivesBackExactlyWhatItShowed) {
  StationSettings s = someSettings();
  s.distance_m = 0.7234;                                    // shown as 0.72
  s.pipeline.statistical_outliers.std_multiplier = 1.2345;  // shown as 1.23
  s.pipeline.segmentation.cluster_tolerance_m = 0.00777;    // shown as 7.8 mm
  SettingsDialog dialog(s, true, nullptr);
  const StationSettings back = dialog.settings();
  EXPECT_EQ(back.distance_m, 0.7234);
  EXPECT_EQ(back.pipeline.statistical_outliers.std_multiplier, 1.2345);
  EXPECT_EQ(back.pipeline.segmentation.cluster_tolerance_m, 0.00777);
  EXPECT_FALSE(pipelineChanged(back, s));
  EXPECT_EQ(back.arm_host, s.arm_host);
  EXPECT_EQ(back.dslr_replay_folder, s.dslr_replay_folder);
  EXPECT_FALSE(dialog.reprocessCheck()->isEnabled());
}

TEST_F(SettingsDialogTest, EditsComeBackThroughSettings) {
  const StationSettings s = someSettings();
  SettingsDialog dialog(s, false, nullptr);
  dialog.armHostEdit()->setText(QStringLiteral(" 10.0.0.7 "));
  dialog.armPortSpin()->setValue(10003);
  dialog.tofBackendCombo()->setCurrentIndex(
      dialog.tofBackendCombo()->findData(QStringLiteral("sim")));
  dialog.dslrBackendCombo()->setCurrentIndex(
      dialog.dslrBackendCombo()->findData(QStringLiteral("gphoto2")));
  dialog.dslrModelEdit()->setText(QStringLiteral("Canon EOS 5D Mark IV"));
  dialog.calibrationFileEdit()->clear();
  dialog.viewCountSpin()->setValue(7);
  dialog.distanceSpin()->setValue(0.95);
  dialog.elevationSpin()->setValue(-10.0);
  dialog.settleSpin()->setValue(1000);
  dialog.speedSpin()->setValue(30);
  dialog.segmentationCombo()->setCurrentIndex(
      dialog.segmentationCombo()->findData(QStringLiteral("robust")));
  dialog.flyingPixelsCheck()->setChecked(true);
  dialog.flyingConfidenceSpin()->setValue(0.1);
  dialog.outlierCheck()->setChecked(true);
  dialog.outlierKSpin()->setValue(30);
  dialog.outlierBetaSpin()->setValue(2.5);
  dialog.icpCheck()->setChecked(false);
  dialog.clusterToleranceSpin()->setValue(6.5);

  const StationSettings e = dialog.settings();
  EXPECT_EQ(e.arm_host, QStringLiteral("10.0.0.7"));  // trimmed
  EXPECT_EQ(e.arm_port, 10003);
  EXPECT_EQ(e.tof_backend, QStringLiteral("sim"));
  EXPECT_EQ(e.tof_replay_session, s.tof_replay_session);  // kept, only unused
  EXPECT_EQ(e.dslr_backend, QStringLiteral("gphoto2"));
  EXPECT_EQ(e.dslr_gphoto2_model, QStringLiteral("Canon EOS 5D Mark IV"));
  EXPECT_TRUE(e.calibration_file.isEmpty());
  EXPECT_EQ(e.view_count, 7);
  EXPECT_DOUBLE_EQ(e.distance_m, 0.95);
  EXPECT_DOUBLE_EQ(e.elevation_deg, -10.0);
  EXPECT_EQ(e.settle_ms, 1000);
  EXPECT_EQ(e.speed_override_percent, 30);
  EXPECT_EQ(e.pipeline.segmentation.method, core::SegmentationMethod::Robust);
  EXPECT_TRUE(e.pipeline.remove_flying_pixels);
  EXPECT_FLOAT_EQ(e.pipeline.flying_pixels.min_confidence, 0.1f);
  EXPECT_TRUE(e.pipeline.statistical_outlier_removal);
  EXPECT_EQ(e.pipeline.statistical_outliers.k, 30);
  EXPECT_DOUBLE_EQ(e.pipeline.statistical_outliers.std_multiplier, 2.5);
  EXPECT_FALSE(e.pipeline.refine_views_icp);
  EXPECT_DOUBLE_EQ(e.pipeline.segmentation.cluster_tolerance_m, 0.0065);  // 6.5 mm
  // Fields without a widget keep the values the dialog opened with.
  EXPECT_DOUBLE_EQ(e.pipeline.crop.wall_margin_m, 0.021);
  EXPECT_EQ(e.pipeline.segmentation.min_leaf_points, 9u);
}

TEST_F(SettingsDialogTest, BackendFieldsAreEnabledOnlyForTheirBackend) {
  SettingsDialog dialog(StationSettings{}, false, nullptr);
  EXPECT_FALSE(dialog.tofReplayEdit()->isEnabled());
  EXPECT_FALSE(dialog.dslrReplayEdit()->isEnabled());
  EXPECT_FALSE(dialog.dslrModelEdit()->isEnabled());
  dialog.tofBackendCombo()->setCurrentIndex(
      dialog.tofBackendCombo()->findData(QStringLiteral("replay")));
  EXPECT_TRUE(dialog.tofReplayEdit()->isEnabled());
  dialog.dslrBackendCombo()->setCurrentIndex(
      dialog.dslrBackendCombo()->findData(QStringLiteral("gphoto2")));
  EXPECT_TRUE(dialog.dslrModelEdit()->isEnabled());
  EXPECT_TRUE(dialog.dslrPortEdit()->isEnabled());
  EXPECT_FALSE(dialog.dslrReplayEdit()->isEnabled());
  dialog.outlierCheck()->setChecked(false);
  EXPECT_FALSE(dialog.outlierKSpin()->isEnabled());
}

TEST_F(SettingsDialogTest, OkIsRefusedWhileTheCalibrationFileIsBad) {
  test::TempDir dir{"settings_dialog_ok"};
  const QString missing =
      QString::fromStdString((dir.path() / "missing_calibration.json").string());
  SettingsDialog dialog(StationSettings{}, false, nullptr);
  dialog.show();
  dialog.calibrationFileEdit()->setText(missing);
  dialog.buttonBox()->button(QDialogButtonBox::Ok)->click();
  EXPECT_NE(dialog.result(), QDialog::Accepted);
  EXPECT_TRUE(dialog.isVisible());
  ASSERT_EQ(dialog.problems().size(), 1);
  EXPECT_TRUE(dialog.problemsLabel()->isVisible());
  EXPECT_TRUE(dialog.problemsLabel()->text().contains("missing_calibration.json"));
  const QString shots = qEnvironmentVariable("PHENOARM_SCREENSHOT_DIR");
  if (!shots.isEmpty()) dialog.grab().save(shots + QStringLiteral("/settings_refused.png"));

  dialog.calibrationFileEdit()->clear();  // back to the thesis mounting
  dialog.buttonBox()->button(QDialogButtonBox::Ok)->click();
  EXPECT_EQ(dialog.result(), QDialog::Accepted);
  EXPECT_TRUE(dialog.problems().isEmpty());
  EXPECT_FALSE(dialog.isVisible());
}

TEST_F(SettingsDialogTest, ReprocessIsOfferedOnlyForChangedPipelineParametersWithASessionOpen) {
  const StationSettings s = someSettings();
  SettingsDialog dialog(s, true, nullptr);
  EXPECT_FALSE(dialog.reprocessCheck()->isEnabled());
  dialog.armHostEdit()->setText(QStringLiteral("10.0.0.9"));  // not a pipeline field
  dialog.viewCountSpin()->setValue(4);
  EXPECT_FALSE(dialog.reprocessCheck()->isEnabled());
  dialog.outlierKSpin()->setValue(18);
  EXPECT_TRUE(dialog.reprocessCheck()->isEnabled());
  dialog.reprocessCheck()->setChecked(true);
  EXPECT_TRUE(dialog.reprocessRequested());
  dialog.outlierKSpin()->setValue(17);  // back to what it was
  EXPECT_FALSE(dialog.reprocessCheck()->isEnabled());
  EXPECT_FALSE(dialog.reprocessRequested());
  dialog.segmentationCombo()->setCurrentIndex(
      dialog.segmentationCombo()->findData(QStringLiteral("robust")));
  EXPECT_TRUE(dialog.reprocessCheck()->isEnabled());
  dialog.clusterToleranceSpin()->setValue(9.0);
  EXPECT_TRUE(dialog.reprocessCheck()->isEnabled());

  SettingsDialog no_session(s, false, nullptr);
  no_session.outlierKSpin()->setValue(18);
  EXPECT_FALSE(no_session.reprocessCheck()->isEnabled());
  no_session.reprocessCheck()->setChecked(true);
  EXPECT_FALSE(no_session.reprocessRequested());
}

TEST_F(SettingsDialogTest, RestoreDefaultsShowsEveryDefault) {
  SettingsDialog dialog(someSettings(), true, nullptr);
  dialog.buttonBox()->button(QDialogButtonBox::RestoreDefaults)->click();
  const StationSettings back = dialog.settings();
  const StationSettings d;
  EXPECT_EQ(back.arm_host, d.arm_host);
  EXPECT_EQ(back.arm_port, d.arm_port);
  EXPECT_EQ(back.tof_backend, d.tof_backend);
  EXPECT_EQ(back.tof_replay_session, d.tof_replay_session);
  EXPECT_EQ(back.dslr_backend, d.dslr_backend);
  EXPECT_EQ(back.calibration_file, d.calibration_file);
  EXPECT_EQ(back.sessions_folder, d.sessions_folder);
  EXPECT_EQ(back.view_count, d.view_count);
  EXPECT_EQ(back.distance_m, d.distance_m);
  EXPECT_EQ(back.settle_ms, d.settle_ms);
  EXPECT_EQ(back.speed_override_percent, d.speed_override_percent);
  EXPECT_FALSE(pipelineChanged(back, d));             // the fields without a widget too
  EXPECT_TRUE(dialog.reprocessCheck()->isEnabled());  // the opened-with pipeline differed
}

TEST_F(SettingsDialogTest, EveryTabFitsWithoutClipping) {
  // Each page gets at least the size its layout asks for, so no field is cut off. With
  // PHENOARM_SCREENSHOT_DIR set, each tab is also saved there as a PNG (for looking at).
  SettingsDialog dialog(someSettings(), true, nullptr);
  dialog.show();
  dialog.adjustSize();
  const QString shots = qEnvironmentVariable("PHENOARM_SCREENSHOT_DIR");
  for (int i = 0; i < dialog.tabs()->count(); ++i) {
    dialog.tabs()->setCurrentIndex(i);
    QApplication::processEvents();
    QWidget* page = dialog.tabs()->widget(i);
    EXPECT_GE(page->width(), page->minimumSizeHint().width()) << i;
    EXPECT_GE(page->height(), page->minimumSizeHint().height()) << i;
    if (!shots.isEmpty())
      dialog.grab().save(QStringLiteral("%1/settings_tab_%2.png").arg(shots).arg(i));
  }
}

}  // namespace
}  // namespace phenoarm::ui
