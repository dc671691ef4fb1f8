// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>
#include <optional>

#include <QString>
#include <QWizard>

#include "calibration/calibration_session.h"
#include "ui/calibration_worker.h"
#include "ui/station_settings.h"

class QLabel;
class QLineEdit;
class QListWidget;
class QListWidgetItem;
class QProgressBar;
class QPushButton;
class QRadioButton;
class QSpinBox;
class QTableWidget;

namespace phenoarm::ui {

/// The hand-eye calibration wizard: choose the sensor (DSLR or ToF), the controller and the
/// number of views; see the plan (poses, refused ones with the reason, the pose-set check);
/// run it (per-view progress, Cancel, the last image with the detected corners, the views
/// used or skipped); see the result (each method's residuals, the chosen one, the mounting
/// against the one in force); Accept writes the calibration file (atomically, through
/// calib::writeCalibrationFile). The arm is driven by a CalibrationWorker on its own thread.
/// It opens its own connection to the controller: disconnect the station first.
class CalibrationWizard final : public QWizard {
  Q_OBJECT

 public:
  enum PageId { kSetupPage, kPlanPage, kRunPage, kResultPage };

  /// Defaults from `settings`: controller host and port, speed override, the calibration in
  /// force (calibrationInForce; the defaults when its file cannot be read), and the output
  /// file (settings.calibration_file, else calibration.json in the application data folder).
  explicit CalibrationWizard(const StationSettings& settings, QWidget* parent = nullptr);
  ~CalibrationWizard() override;

  /// Runs the wizard modally; the written calibration file when accepted. The caller puts it
  /// in force (StationSettings::calibration_file + MainWindow::applySettings).
  static std::optional<QString> calibrate(QWidget* parent, const StationSettings& settings);

  /// The simulated sensor's true mounting offset from the drawing's (flange frame, metres;
  /// rotation about the flange axes X, Y, Z, radians) and its noise seed. Default: none, 1.
  void setSimulatedTruth(const Eigen::Vector3d& offset_m, const Eigen::Vector3d& rotation_rad,
                         std::uint64_t seed);
  void setOutputPath(const QString& path);
  /// The file written by Accept; empty before.
  QString writtenPath() const { return written_; }
  /// The last run's solved calibration, if any.
  const std::optional<calib::CalibrationOutcome>& outcome() const { return outcome_; }

  // The controls, for tests and for the lead's wiring.
  QRadioButton* dslrButton() const { return dslr_; }
  QRadioButton* tofButton() const { return tof_; }
  QLineEdit* hostEdit() const { return host_; }
  QSpinBox* portBox() const { return port_; }
  QSpinBox* viewsBox() const { return views_; }
  QTableWidget* planTable() const { return plan_table_; }
  QLabel* planMessage() const { return plan_message_; }
  QPushButton* cancelRunButton() const { return cancel_run_; }
  QProgressBar* runProgress() const { return progress_; }
  QLabel* runMessage() const { return run_message_; }
  QLabel* viewImage() const { return image_; }
  QListWidget* viewList() const { return view_list_; }
  QTableWidget* residualTable() const { return residuals_; }
  QLabel* resultSummary() const { return summary_; }
  QLineEdit* outputEdit() const { return output_; }
  QLabel* acceptMessage() const { return accept_message_; }

  void reject() override;

 signals:
  /// Planning ended; `ok` when the run can start.
  void planFinished(bool ok);
  /// A view was captured (number of total).
  void viewCaptured(int number, int total);
  /// The run ended; `error` is empty on success.
  void runFinished(bool ok, const QString& error);

 private:
  friend class CalibrationPlanPage;
  friend class CalibrationRunPage;
  friend class CalibrationResultPage;

  void buildSetupPage();
  void buildPlanPage();
  void buildRunPage();
  void buildResultPage();
  void startPlan();
  void showPlan(const CalibrationPlanReport& report);
  void startRun();
  void showView(const CalibrationViewUpdate& view);
  void showRunEnd(const CalibrationRunReport& report);
  void showResult();
  bool writeCalibration(QString& error);  ///< Accept: false with `error` shown
  calib::CalibrationSensor sensor() const;

  StationSettings settings_;
  calib::CalibrationSet in_force_;
  Eigen::Vector3d true_offset_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d true_rotation_rad_ = Eigen::Vector3d::Zero();
  std::uint64_t seed_ = 1;
  bool planned_ok_ = false;
  bool running_ = false;
  bool run_ok_ = false;
  int plan_generation_ = 0;  ///< drops the answer of a plan superseded by Back / Next
  int run_generation_ = 0;
  std::optional<calib::CalibrationOutcome> outcome_;
  calib::CalibrationPlan run_plan_;
  QString written_;

  QRadioButton* dslr_ = nullptr;
  QRadioButton* tof_ = nullptr;
  QLineEdit* host_ = nullptr;
  QSpinBox* port_ = nullptr;
  QSpinBox* views_ = nullptr;
  QTableWidget* plan_table_ = nullptr;
  QLabel* plan_message_ = nullptr;
  QPushButton* cancel_run_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* run_message_ = nullptr;
  QLabel* image_ = nullptr;
  QListWidget* view_list_ = nullptr;
  QTableWidget* residuals_ = nullptr;
  QLabel* summary_ = nullptr;
  QLineEdit* output_ = nullptr;
  QLabel* accept_message_ = nullptr;

  std::unique_ptr<CalibrationWorker> worker_;  ///< last member: destroyed (thread joined) first
};

}  // namespace phenoarm::ui
