// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration wizard driven with its buttons under Xvfb against the in-process controller
// simulator: a known mounting offset is recovered and written (DSLR and ToF), Cancel mid-run
// writes nothing, a degenerate plan and an unreachable controller are refused with what to do.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include <QAbstractButton>
#include <QColor>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTest>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "calibration/calibration_store.h"
#include "devices/arm/melfa_sim_server.h"
#include "gui_test_support.h"
#include "ui/calibration_wizard.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;
/// The simulated arm moves this much faster than the real one (as the station window tests).
constexpr double kFastArm = 20;
/// Generous: a run renders, detects and solves a dozen views on a shared machine.
constexpr int kRunTimeoutMs = 600000;

/// R = Rz Ry Rx R_nominal, t = t_nominal + offset: the documented meaning of the simulated
/// offset, built here with Eigen's axis-angle rather than the program's perturbedMounting.
core::Pose trueMounting(const core::Pose& nominal, const Eigen::Vector3d& offset_mm,
                        const Eigen::Vector3d& rot_deg) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rot_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rot_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rot_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  core::Pose T = core::Pose::Identity();
  T.linear() = R * nominal.linear();
  T.translation() = nominal.translation() + offset_mm * 1e-3;
  return T;
}

double distanceMm(const core::Pose& a, const core::Pose& b) {
  return (a.translation() - b.translation()).norm() * 1e3;
}
double angleDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() / kDeg;
}

QString qpath(const fs::path& p) { return QString::fromStdString(p.string()); }

/// Waits for `spy`'s first signal (it may have come already).
bool waitFor(QSignalSpy& spy, int timeout_ms) { return spy.count() > 0 || spy.wait(timeout_ms); }

class CalibrationWizardTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
    devices::MelfaSimServerOptions options;
    options.port = 0;
    options.sim.time_scale = kFastArm;
    server_ = std::make_unique<devices::MelfaSimServer>(options);
    ASSERT_TRUE(server_->start());
    settings_.arm_host = QStringLiteral("127.0.0.1");
    settings_.arm_port = server_->port();
  }

  /// A shown wizard writing to `output`.
  std::unique_ptr<CalibrationWizard> openWizard(const fs::path& output) {
    auto w = std::make_unique<CalibrationWizard>(settings_);
    w->setOutputPath(qpath(output));
    w->show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
    return w;
  }

  /// Next from the setup page; true when the plan can run, with the message in `message`.
  static bool planWithNext(CalibrationWizard& w, QString& message) {
    QSignalSpy planned(&w, &CalibrationWizard::planFinished);
    w.button(QWizard::NextButton)->click();
    EXPECT_EQ(w.currentId(), CalibrationWizard::kPlanPage);
    EXPECT_TRUE(waitFor(planned, 60000)) << "planning did not end";
    message = w.planMessage()->text();
    return !planned.isEmpty() && planned.at(0).at(0).toBool();
  }

  /// Plans, runs and goes to the result page; empty on success, else the error.
  static QString runToResult(CalibrationWizard& w) {
    QString message;
    if (!planWithNext(w, message)) return QStringLiteral("plan refused: ") + message;
    QSignalSpy ran(&w, &CalibrationWizard::runFinished);
    w.button(QWizard::NextButton)->click();
    if (!waitFor(ran, kRunTimeoutMs)) return QStringLiteral("the run did not end");
    if (!ran.at(0).at(0).toBool()) return ran.at(0).at(1).toString();
    // The run page with the last image and the view list, for a person to look at.
    if (const char* shot = std::getenv("PHENOARM_WIZARD_RUN_SCREENSHOT"))
      w.grab().save(QString::fromLocal8Bit(shot));
    if (!w.button(QWizard::NextButton)->isEnabled()) return QStringLiteral("Next stays disabled");
    w.button(QWizard::NextButton)->click();
    if (w.currentId() != CalibrationWizard::kResultPage) return QStringLiteral("no result page");
    return {};
  }

  /// The residual table's chosen method; empty when none is marked.
  static QString chosenMethod(const CalibrationWizard& w) {
    for (int r = 0; r < w.residualTable()->rowCount(); ++r)
      if (auto* mark = w.residualTable()->item(r, 5); mark && mark->text() == "chosen")
        return w.residualTable()->item(r, 0)->text();
    return {};
  }

  void TearDown() override { server_.reset(); }

  test::TempDir tmp_{"calibration_wizard"};
  std::unique_ptr<devices::MelfaSimServer> server_;
  StationSettings settings_;
};

TEST_F(CalibrationWizardTest, DslrRunThroughTheButtonsRecoversTheTrueMountingAndWritesIt) {
  // The CLI test's case (tests/app/test_cli_calibrate.sh): off the drawing by 4.2 mm and
  // 1.16 deg, about what re-mounting the bracket does; the issue asks for 1 mm and 0.1 deg.
  const Eigen::Vector3d offset_mm(2.5, -3, 1.5), rot_deg(0.6, -0.5, 0.8);
  const fs::path out = tmp_.path() / "cal" / "dslr.json";
  auto w = openWizard(out);
  w->setSimulatedTruth(offset_mm * 1e-3, rot_deg * kDeg, 3);
  w->viewsBox()->setValue(12);
  const QString error = runToResult(*w);
  ASSERT_TRUE(error.isEmpty()) << error.toStdString();

  // Every planned view is reachable at this board place (sim_board_dslr.h) and was captured.
  EXPECT_EQ(w->planTable()->rowCount(), 12);
  EXPECT_EQ(w->viewList()->count(), 12);
  EXPECT_FALSE(w->viewImage()->pixmap().isNull()) << "the last image is shown";
  // OpenCV's five calibrateHandEye methods, one chosen.
  EXPECT_EQ(w->residualTable()->rowCount(), 5);
  const QString chosen = chosenMethod(*w);
  EXPECT_FALSE(chosen.isEmpty()) << "no method marked as chosen";
  EXPECT_TRUE(w->resultSummary()->text().contains("Recovered vs in force"));
  if (const char* shot = std::getenv("PHENOARM_WIZARD_SCREENSHOT"))
    w->grab().save(QString::fromLocal8Bit(shot));
  EXPECT_FALSE(fs::exists(out)) << "nothing is written before Accept";

  w->button(QWizard::FinishButton)->click();
  EXPECT_EQ(w->result(), QDialog::Accepted) << w->acceptMessage()->text().toStdString();
  EXPECT_EQ(w->writtenPath(), qpath(out));
  auto cal = calib::readCalibrationFile(out);
  ASSERT_TRUE(cal) << cal.error().message;

  // The drawing's DSLR mounting (thesis): diag(-1,-1,1), (5.213, 11.129, 106.025) mm.
  core::Pose drawing = core::Pose::Identity();
  drawing.linear() = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  drawing.translation() = Eigen::Vector3d(5.213, 11.129, 106.025) * 1e-3;
  const core::Pose truth = trueMounting(drawing, offset_mm, rot_deg);
  const core::Pose& X = cal->dslr.T_flange_sensor;
  std::cout << "DSLR recovered vs true: " << distanceMm(X, truth) << " mm, " << angleDeg(X, truth)
            << " deg (" << chosen.toStdString() << ")\n";
  EXPECT_LT(distanceMm(X, truth), 1.0);
  EXPECT_LT(angleDeg(X, truth), 0.1);
  // ... and the offset was measured, not the drawing kept.
  EXPECT_GT(distanceMm(X, drawing), 1.0);
  EXPECT_GT(angleDeg(X, drawing), 0.1);
  EXPECT_EQ(cal->dslr.method, "hand_eye_" + chosen.toStdString());
  EXPECT_EQ(cal->dslr_intrinsics.method, "calibrate_camera");
  // The ToF mounting is the one in force (the defaults), untouched.
  const calib::CalibrationSet defaults = calib::dimensionMethodDefaults();
  EXPECT_EQ(cal->tof.method, defaults.tof.method);
  EXPECT_TRUE(cal->tof.T_flange_sensor.isApprox(defaults.tof.T_flange_sensor, 1e-9));
}

TEST_F(CalibrationWizardTest, TofRunThroughTheButtonsRecoversTheTrueMounting) {
  // The CLI ToF test's case: 5.4 mm and 1.4 deg off; its tolerance 2 mm and 0.25 deg
  // (tests/calibration/test_tof_hand_eye.cpp).
  const Eigen::Vector3d offset_mm(3, -4, 2), rot_deg(0.8, -0.6, 1.0);
  const fs::path out = tmp_.path() / "tof.json";
  auto w = openWizard(out);
  w->setSimulatedTruth(offset_mm * 1e-3, rot_deg * kDeg, 5);
  w->tofButton()->setChecked(true);
  w->viewsBox()->setValue(12);
  const QString error = runToResult(*w);
  ASSERT_TRUE(error.isEmpty()) << error.toStdString();
  // OpenCV's five methods and the joint solve.
  EXPECT_EQ(w->residualTable()->rowCount(), 6);
  w->button(QWizard::FinishButton)->click();
  auto cal = calib::readCalibrationFile(out);
  ASSERT_TRUE(cal) << cal.error().message;
  const core::Pose dimension = calib::dimensionMethodDefaults().tof.T_flange_sensor;
  const core::Pose truth = trueMounting(dimension, offset_mm, rot_deg);
  const core::Pose& X = cal->tof.T_flange_sensor;
  std::cout << "ToF recovered vs true: " << distanceMm(X, truth) << " mm, " << angleDeg(X, truth)
            << " deg (" << cal->tof.method << ")\n";
  EXPECT_LT(distanceMm(X, truth), 2.0);
  EXPECT_LT(angleDeg(X, truth), 0.25);
  EXPECT_GT(distanceMm(X, dimension), 3.0);
  EXPECT_GT(angleDeg(X, dimension), 1.0);
}

TEST_F(CalibrationWizardTest, CancelMidRunStopsAndWritesNothing) {
  const fs::path out = tmp_.path() / "cancelled.json";
  auto w = openWizard(out);
  QString message;
  ASSERT_TRUE(planWithNext(*w, message)) << message.toStdString();
  QSignalSpy captured(w.get(), &CalibrationWizard::viewCaptured);
  QSignalSpy ran(w.get(), &CalibrationWizard::runFinished);
  w->button(QWizard::NextButton)->click();
  ASSERT_TRUE(waitFor(captured, kRunTimeoutMs)) << "no view was captured";
  ASSERT_TRUE(ran.isEmpty()) << "the run ended after one view";
  w->cancelRunButton()->click();
  ASSERT_TRUE(waitFor(ran, 60000)) << "the run did not stop";
  EXPECT_FALSE(ran.at(0).at(0).toBool());
  const QString error = ran.at(0).at(1).toString();
  EXPECT_TRUE(error.contains("cancelled")) << error.toStdString();
  EXPECT_TRUE(error.contains("nothing was written")) << error.toStdString();
  EXPECT_LT(captured.count(), 12) << "the run went on to the end";
  EXPECT_FALSE(w->button(QWizard::NextButton)->isEnabled());
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::is_empty(tmp_.path())) << "a cancelled run left a file";
}

TEST_F(CalibrationWizardTest, DegeneratePlanIsRefusedWithWhatToDo) {
  // Two views give one relative motion: one rotation axis cannot determine AX = XB.
  auto w = openWizard(tmp_.path() / "two.json");
  w->viewsBox()->setValue(2);
  QString message;
  EXPECT_FALSE(planWithNext(*w, message));
  EXPECT_TRUE(message.contains("cannot determine the mounting")) << message.toStdString();
  EXPECT_TRUE(message.contains("raise the number of views")) << message.toStdString();
  EXPECT_EQ(w->planTable()->rowCount(), 2);
  EXPECT_FALSE(w->button(QWizard::NextButton)->isEnabled());
}

TEST_F(CalibrationWizardTest, UnreachableControllerIsReportedWithWhatToDo) {
  server_->stop();  // nothing listens on its port now
  auto w = openWizard(tmp_.path() / "none.json");
  QString message;
  EXPECT_FALSE(planWithNext(*w, message));
  EXPECT_TRUE(message.contains("Not connected")) << message.toStdString();
  EXPECT_TRUE(message.contains("melfa-sim")) << message.toStdString();
  EXPECT_FALSE(w->button(QWizard::NextButton)->isEnabled());
}

TEST(CalibrationViewImage, DrawsTheDetectedCornersWhereTheyWereFound) {
  const cv::Mat grey(100, 200, CV_8UC1, cv::Scalar(128));
  const std::vector<cv::Point2f> corners{{20, 30}, {100, 50}, {150, 80}};
  const QImage image = annotatedCalibrationView(grey, corners, 400);  // twice the size
  ASSERT_EQ(image.width(), 400);
  ASSERT_EQ(image.height(), 200);
  // Corner 0 at ((20 + 0.5) * 2, (30 + 0.5) * 2) = (41, 61): its red ring of radius 7 passes
  // through pixel (48, 61).
  const QColor origin = image.pixelColor(48, 61);
  EXPECT_GT(origin.red(), 200);
  EXPECT_LT(origin.green(), 80);
  // Corner 1 at (201, 101): its green ring of radius 4 passes through pixel (205, 101).
  const QColor other = image.pixelColor(205, 101);
  EXPECT_GT(other.green(), 150);
  EXPECT_LT(other.red(), 100);
  // Far from every corner and the lines joining them: the image's own grey.
  EXPECT_EQ(image.pixelColor(380, 10), QColor(128, 128, 128));
}

}  // namespace
}  // namespace phenoarm::ui
