// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/calibration_worker.h"

#include <algorithm>
#include <cmath>

#include <QPainter>
#include <QPointer>

#include "calibration/sim_board_dslr.h"
#include "core/utc_time.h"
#include "devices/acquisition/station_config.h"

namespace phenoarm::ui {
namespace {

// The station's safety volumes with the ToF body mounted as the calibration in force says
// (as `phenoarm-cli calibrate` checks them).
devices::SafetyConfig stationSafety(const calib::CalibrationSet& calibration) {
  devices::SafetyConfig safety = devices::simulatedStationConfig().safety;
  safety.T_flange_camera = calibration.tof.T_flange_sensor;
  return safety;
}

// Reports progress to the GUI and reads the cancel flag.
class WorkerObserver final : public calib::CalibrationObserver {
 public:
  WorkerObserver(const std::atomic<bool>& cancel,
                 std::function<void(const calib::CalibrationViewReport&)> captured,
                 std::function<void(int, int, const std::string&)> moving)
      : cancel_(cancel), captured_(std::move(captured)), moving_(std::move(moving)) {}
  void moving(int number, int total, const std::string& name) override {
    moving_(number, total, name);
  }
  void captured(const calib::CalibrationViewReport& view) override { captured_(view); }
  bool cancelled() const override { return cancel_; }

 private:
  const std::atomic<bool>& cancel_;
  std::function<void(const calib::CalibrationViewReport&)> captured_;
  std::function<void(int, int, const std::string&)> moving_;
};

constexpr double kDeg = M_PI / 180.0;

}  // namespace

QImage annotatedCalibrationView(const cv::Mat& grey, const std::vector<cv::Point2f>& corners,
                                int width) {
  if (grey.empty() || grey.type() != CV_8UC1 || width <= 0) return {};
  QImage source(grey.data, grey.cols, grey.rows, static_cast<int>(grey.step),
                QImage::Format_Grayscale8);
  const double scale = static_cast<double>(width) / grey.cols;
  QImage out = source.scaled(width, static_cast<int>(std::lround(grey.rows * scale)),
                             Qt::IgnoreAspectRatio, Qt::SmoothTransformation)
                   .convertToFormat(QImage::Format_RGB32);
  QPainter painter(&out);
  painter.setRenderHint(QPainter::Antialiasing);
  // Pixel centres are at integer OpenCV coordinates: +0.5 maps them to the scaled pixel grid.
  const auto at = [scale](const cv::Point2f& p) {
    return QPointF((p.x + 0.5) * scale, (p.y + 0.5) * scale);
  };
  painter.setPen(QPen(QColor(255, 200, 0), 1.0));
  for (std::size_t i = 1; i < corners.size(); ++i) painter.drawLine(at(corners[i - 1]), at(corners[i]));
  painter.setPen(QPen(QColor(0, 220, 0), 2.0));
  for (std::size_t i = 1; i < corners.size(); ++i) painter.drawEllipse(at(corners[i]), 4.0, 4.0);
  if (!corners.empty()) {
    painter.setPen(QPen(QColor(255, 0, 0), 2.5));
    painter.drawEllipse(at(corners[0]), 7.0, 7.0);
  }
  return out;
}

CalibrationWorker::CalibrationWorker(QObject* receiver) : receiver_(receiver), context_(new QObject) {
  thread_.setObjectName(QStringLiteral("calibration_worker"));
  context_->moveToThread(&thread_);
  thread_.start();
}

CalibrationWorker::~CalibrationWorker() {
  cancel();
  thread_.quit();  // after the call in progress, which the cancel ends
  thread_.wait();
  dropArm();        // the thread has stopped: safe from here
  delete context_;
}

void CalibrationWorker::post(std::function<void()> f) {
  QPointer<QObject> receiver(receiver_);
  QMetaObject::invokeMethod(receiver_, [receiver, f = std::move(f)] {
    if (receiver) f();
  }, Qt::QueuedConnection);
}

void CalibrationWorker::cancel() {
  cancel_ = true;
  std::lock_guard<std::mutex> lock(arm_mutex_);
  if (arm_) arm_->requestStop();  // an atomic flag: ends the move in progress
}

void CalibrationWorker::dropArm() {
  std::lock_guard<std::mutex> lock(arm_mutex_);
  if (arm_) arm_->shutdown();
  arm_.reset();
}

void CalibrationWorker::plan(const calib::CalibrationSessionParams& params,
                             const CalibrationArmAddress& arm,
                             std::function<void(CalibrationPlanReport)> done) {
  QMetaObject::invokeMethod(context_, [this, params, arm, done = std::move(done)] {
    planOnThread(params, arm, done);
  }, Qt::QueuedConnection);
}

void CalibrationWorker::run(std::function<void(CalibrationViewUpdate)> on_view,
                            std::function<void(QString)> on_moving,
                            std::function<void(CalibrationRunReport)> done) {
  cancel_ = false;
  QMetaObject::invokeMethod(context_, [this, on_view = std::move(on_view),
                                       on_moving = std::move(on_moving), done = std::move(done)] {
    runOnThread(on_view, on_moving, done);
  }, Qt::QueuedConnection);
}

void CalibrationWorker::planOnThread(const calib::CalibrationSessionParams& params,
                                     const CalibrationArmAddress& address,
                                     const std::function<void(CalibrationPlanReport)>& done) {
  dropArm();
  plan_.reset();
  route_.reset();
  CalibrationPlanReport report;
  const calib::CalibrationPlan plan = calib::planCalibration(params);
  const Eigen::Vector3d look = -calib::simCalibrationBoardNormal();
  for (std::size_t i = 0; i < plan.T_base_camera.size(); ++i) {
    CalibrationPlanRow row;
    row.index = static_cast<int>(i);
    row.camera_base_mm = plan.T_base_camera[i].translation() * 1e3;
    const double c = plan.T_base_camera[i].linear().col(2).dot(look);
    row.tilt_deg = std::acos(std::max(-1.0, std::min(1.0, c))) / kDeg;
    report.rows.push_back(row);
  }
  if (!plan.pose_check) {
    report.message = QStringLiteral("The planned views cannot determine the mounting: %1 Go Back "
                                    "and raise the number of views (at least 10 recommended).")
                         .arg(QString::fromStdString(plan.pose_check.error().message));
    post([done, report] { done(report); });
    return;
  }
  const devices::SafetyConfig safety = stationSafety(params.calibration);
  devices::MelfaClientOptions options;
  options.host = address.host.toStdString();
  options.port = static_cast<std::uint16_t>(address.port);
  options.override_percent = address.override_percent;
  options.safety = safety;
  auto arm = std::make_unique<devices::MelfaClient>(options);
  const QString where = QStringLiteral("%1:%2").arg(address.host).arg(address.port);
  core::Status connected = devices::checkSafeOverride(safety, address.override_percent);
  if (connected) connected = arm->connect();
  if (!connected) {
    report.message = QStringLiteral("Not connected to the arm controller at %1: %2 Check that the "
                                    "controller (or melfa-sim) is running and the address on the "
                                    "first page, then go Back and Next to try again.")
                         .arg(where, QString::fromStdString(connected.error().message));
    post([done, report] { done(report); });
    return;
  }
  auto joints = arm->readJoints();
  if (!joints) {
    arm->shutdown();
    report.message = QStringLiteral("Reading the arm's joints at %1 failed: %2 Go Back and Next "
                                    "to try again.")
                         .arg(where, QString::fromStdString(joints.error().message));
    post([done, report] { done(report); });
    return;
  }
  calib::CalibrationRoute route = calib::routeCalibration(plan, safety, *joints);
  for (std::size_t k = 0; k < route.moves.order.size(); ++k)
    report.rows.at(static_cast<std::size_t>(route.moves.order[k].index)).order =
        static_cast<int>(k + 1);
  for (const calib::CalibrationMove& m : route.moves.skipped)
    report.rows.at(static_cast<std::size_t>(m.index)).reason = QString::fromStdString(m.reason);
  const int taken = static_cast<int>(route.moves.order.size());
  if (!route.pose_check) {
    arm->shutdown();
    report.message =
        QStringLiteral("The %1 views the arm can reach cannot determine the mounting: %2 Nothing "
                       "was moved. Go Back and raise the number of views, or move the board.")
            .arg(taken)
            .arg(QString::fromStdString(route.pose_check.error().message));
    post([done, report] { done(report); });
    return;
  }
  report.ok = true;
  report.message = QStringLiteral("%1 of %2 views reachable; the poses can determine the "
                                  "mounting (rotations about several axes).")
                       .arg(taken)
                       .arg(report.rows.size());
  {
    std::lock_guard<std::mutex> lock(arm_mutex_);
    arm_ = std::move(arm);
  }
  plan_ = plan;
  route_ = std::move(route);
  post([done, report] { done(report); });
}

void CalibrationWorker::runOnThread(const std::function<void(CalibrationViewUpdate)>& on_view,
                                    const std::function<void(QString)>& on_moving,
                                    const std::function<void(CalibrationRunReport)>& done) {
  CalibrationRunReport report;
  if (!plan_ || !route_ || !arm_) {
    report.error = QStringLiteral("Nothing planned: go Back to the plan page first.");
    post([done, report] { done(report); });
    return;
  }
  report.plan = *plan_;
  arm_->clearStop();
  if (cancel_) arm_->requestStop();  // a cancel that came before the run started
  WorkerObserver observer(
      cancel_,
      [this, on_view](const calib::CalibrationViewReport& view) {
        CalibrationViewUpdate u;
        u.number = view.number;
        u.total = view.total;
        u.name = QString::fromStdString(view.name);
        u.board_found = !view.corners.empty();
        u.corners = static_cast<int>(view.corners.size());
        u.problem = QString::fromStdString(view.problem);
        // Drawn here, off the GUI thread; ToF frames (176 px) are enlarged three times.
        u.image = annotatedCalibrationView(view.image, view.corners,
                                           view.image.cols < 400 ? 3 * view.image.cols : 600);
        post([on_view, u] { on_view(u); });
      },
      [this, on_moving](int number, int total, const std::string& name) {
        const QString text = QStringLiteral("Moving to %1 (%2 of %3)…")
                                 .arg(QString::fromStdString(name))
                                 .arg(number)
                                 .arg(total);
        post([on_moving, text] { on_moving(text); });
      });
  auto captures = calib::captureCalibrationViews(*arm_, *plan_, route_->moves, observer);
  // The arm was shut down either way; a new run needs a new plan (and connection).
  dropArm();
  plan_.reset();
  route_.reset();
  if (!captures) {
    report.cancelled = captures.error().code == core::ErrorCode::Cancelled;
    report.error = QString::fromStdString(captures.error().message) +
                   (report.cancelled ? QStringLiteral("; nothing was written.")
                                     : QStringLiteral("; nothing was written. Clear the arm's "
                                                      "alarm if it has one, then go Back to plan "
                                                      "again."));
    post([done, report] { done(report); });
    return;
  }
  auto outcome = calib::solveCalibration(report.plan, *captures, core::utcNow());
  if (!outcome) {
    report.error = QString::fromStdString(outcome.error().message) +
                   QStringLiteral(" Nothing was written.");
    post([done, report] { done(report); });
    return;
  }
  report.ok = true;
  report.outcome = std::move(*outcome);
  post([done, report] { done(report); });
}

}  // namespace phenoarm::ui
