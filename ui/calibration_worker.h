// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <QImage>
#include <QObject>
#include <QString>
#include <QThread>

#include "calibration/calibration_session.h"
#include "devices/arm/melfa_client.h"

/// The calibration wizard's worker: plans, drives the arm and solves on its own QThread (the
/// GUI thread never waits on the arm). Results come back as callbacks run on the GUI thread,
/// so no Qt metatypes are needed for the calibration types.
namespace phenoarm::ui {

/// Where the arm is and how fast it may move.
struct CalibrationArmAddress {
  QString host = QStringLiteral("127.0.0.1");
  int port = 10001;
  int override_percent = 10;
};

/// One row of the plan page: a planned view and whether the arm takes it.
struct CalibrationPlanRow {
  int index = 0;                                 ///< in the view plan
  Eigen::Vector3d camera_base_mm = Eigen::Vector3d::Zero();
  double tilt_deg = 0;  ///< optical axis off the board normal
  int order = 0;        ///< 1-based move number; 0 when refused
  QString reason;       ///< why it is refused; empty when taken
};

/// What planning found.
struct CalibrationPlanReport {
  bool ok = false;  ///< a run can start
  QString message;  ///< the pose-set check or the error, saying what to do
  std::vector<CalibrationPlanRow> rows;
};

/// One captured view for the run page.
struct CalibrationViewUpdate {
  int number = 0, total = 0;
  QString name;
  bool board_found = false;
  int corners = 0;
  QString problem;
  QImage image;  ///< the view with the detected corners drawn (see annotatedCalibrationView)
};

/// How a run ended.
struct CalibrationRunReport {
  bool ok = false;
  bool cancelled = false;
  QString error;  ///< saying what to do; empty on success
  std::optional<calib::CalibrationOutcome> outcome;
  calib::CalibrationPlan plan;
};

class CalibrationWorker final {
 public:
  /// `receiver` is the GUI-thread object the callbacks run in (they are dropped with it).
  explicit CalibrationWorker(QObject* receiver);
  /// Cancels a run in progress and waits for the thread (the arm stops within a poll).
  ~CalibrationWorker();
  CalibrationWorker(const CalibrationWorker&) = delete;
  CalibrationWorker& operator=(const CalibrationWorker&) = delete;

  /// Plans the views of `params`; unless the set is degenerate, connects to the arm, reads
  /// its joints and orders the moves. `done` gets the rows and the check's message.
  void plan(const calib::CalibrationSessionParams& params, const CalibrationArmAddress& arm,
            std::function<void(CalibrationPlanReport)> done);
  /// Runs the last successful plan: moves, captures (each view to `on_view`), solves.
  void run(std::function<void(CalibrationViewUpdate)> on_view,
           std::function<void(QString)> on_moving,
           std::function<void(CalibrationRunReport)> done);
  /// Stops a run: no further move, and the move in progress is ended. Any thread.
  void cancel();

 private:
  void planOnThread(const calib::CalibrationSessionParams& params,
                    const CalibrationArmAddress& address,
                    const std::function<void(CalibrationPlanReport)>& done);
  void runOnThread(const std::function<void(CalibrationViewUpdate)>& on_view,
                   const std::function<void(QString)>& on_moving,
                   const std::function<void(CalibrationRunReport)>& done);
  void post(std::function<void()> f);
  void dropArm();

  QObject* receiver_;
  QThread thread_;
  QObject* context_;  ///< lives in thread_: queued calls run there
  std::atomic<bool> cancel_{false};
  std::mutex arm_mutex_;  ///< guards arm_ against cancel() from another thread
  std::unique_ptr<devices::MelfaClient> arm_;
  std::optional<calib::CalibrationPlan> plan_;
  std::optional<calib::CalibrationRoute> route_;
};

/// The grey view as an RGB image `width` pixels wide (aspect kept) with the detected corners
/// drawn: a green ring per corner, corner 0 (the board's origin) red and larger, joined in
/// the detection order by a thin line, as OpenCV's drawChessboardCorners shows the order.
QImage annotatedCalibrationView(const cv::Mat& grey, const std::vector<cv::Point2f>& corners,
                                int width);

}  // namespace phenoarm::ui
