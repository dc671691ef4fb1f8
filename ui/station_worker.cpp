// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/station_worker.h"
#include "ui/station_progress.h"

#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/acquisition/simulated_station.h"
#include "devices/acquisition/station_config.h"
#include "devices/acquisition/view_planner.h"
#include "devices/arm/melfa_client.h"
#include "devices/tof/replay_tof_camera.h"
#include "devices/tof/sim_tof_camera.h"

namespace phenoarm::ui {
namespace {

namespace sim = devices::sim;

QString text(const core::Error& e) {
  return QString::fromStdString(e.message);
}

}  // namespace

StationWorker::StationWorker() = default;

StationWorker::~StationWorker() {
  std::lock_guard lock(arm_mutex_);
  if (arm_) arm_->shutdown();
}

void StationWorker::connectArm(const QString& host, quint16 port, int override_percent) {
  {
    std::lock_guard lock(arm_mutex_);
    if (arm_) arm_->shutdown();
    devices::MelfaClientOptions options;
    options.host = host.toStdString();
    options.port = port;
    options.override_percent = override_percent;
    // The driver checks every target against the station the planner plans for.
    options.safety = devices::simulatedStationConfig().safety;
    arm_ = std::make_unique<devices::MelfaClient>(options);
  }
  emit logged(QStringLiteral("arm: connecting to %1:%2").arg(host).arg(port));
  if (auto c = arm_->connect(); !c) {
    {
      std::lock_guard lock(arm_mutex_);
      arm_.reset();
    }
    emit armFailed(text(c.error()));
    return;
  }
  const QString robot = QString::fromStdString(arm_->robotType());
  emit logged(QStringLiteral("arm: %1 connected, servo on").arg(robot));
  emit armConnected(robot);
}

void StationWorker::disconnectArm() {
  std::unique_ptr<devices::MelfaClient> arm;
  {
    std::lock_guard lock(arm_mutex_);
    arm = std::move(arm_);
  }
  if (arm) {
    if (auto s = arm->shutdown(); !s) emit logged(QStringLiteral("arm: ") + text(s.error()));
    emit logged(QStringLiteral("arm: servo off, disconnected"));
  }
  emit armDisconnected();
}

void StationWorker::stopArm() {
  if (!arm_) {
    emit armStopped(QString());
    return;
  }
  auto s = arm_->stop();
  emit logged(s ? QStringLiteral("arm: stopped, servo off")
                : QStringLiteral("arm: stop failed: ") + text(s.error()));
  emit armStopped(s ? QString() : text(s.error()));
}

void StationWorker::requestStop() {
  stop_ = true;
  std::lock_guard lock(arm_mutex_);
  if (arm_) arm_->requestStop();
}

core::Status StationWorker::servoReady() {
  // A Stop (or an alarm) left the servo off: bring it back before planning from the joints.
  auto state = arm_->status();
  if (!state) return state.error();
  if (!state->servo_on || state->alarm_number != 0) {
    emit logged(QStringLiteral("arm: servo off or alarm %1, resetting").arg(state->alarm_number));
    if (auto s = arm_->resetAlarm(); !s) return s;
  }
  return core::Ok{};
}

void StationWorker::scan(const ScanRequest& r) {
  auto fail = [&](const QString& message) { emit scanFinished(r.plant_id, QString(), message); };
  if (!arm_) return fail(QStringLiteral("The arm is not connected: press Connect first."));
  if (stop_) return fail(QStringLiteral("Cancelled before the arm moved; nothing was recorded."));
  if (auto ready = servoReady(); !ready) return fail(text(ready.error()));
  auto joints = arm_->readJoints();
  if (!joints) return fail(text(joints.error()));

  const auto scene = devices::acquisitionSceneParams();
  devices::StationConfig station = devices::simulatedStationConfig(scene);
  const core::Pose simulated_flange_tof = station.calibration.T_flange_tof;
  if (r.calibration) {
    station.calibration = *r.calibration;
    station.safety.T_flange_camera = station.calibration.T_flange_tof;
  }
  devices::AcquisitionRequest request;
  request.plan = devices::planViewsNearestFirst(station, r.arc, *joints);
  if (!request.plan.allReachable())
    return fail(QStringLiteral("The view plan has unreachable views; nothing was moved. Change the "
                               "distance, elevation or number of views in Settings."));
  request.plant.id = r.plant_id.toStdString();
  request.plant.batch = r.batch.toStdString();
  request.plant.treatment = r.treatment.toStdString();
  request.station = station;
  request.arm_info = {{"model", arm_->robotType().empty() ? "RV-3SD" : arm_->robotType()},
                      {"controller", "CR1D"},
                      {"backend", "tcp"}};

  sim::MaizePlantParams plant;
  plant.stage = sim::growthStageForSeed(r.seed);
  const devices::SimulatedStationWorld world =
      devices::buildSimulatedStationWorld(scene, plant, r.seed);
  request.truth = world.plant.truth;
  devices::MelfaClient& arm = *arm_;
  std::unique_ptr<devices::TofCamera> camera;
  if (r.tof_replay_session.isEmpty()) {
    devices::SimTofOptions tof;
    tof.T_flange_tof = simulated_flange_tof;
    tof.seed = r.seed;
    camera = std::make_unique<devices::SimTofCamera>(world.world, [&arm] { return arm.readPose(); }, tof);
  } else {
    request.truth.reset();  // the replayed frames are not of the simulated plant
    camera = std::make_unique<devices::ReplayTofCamera>(r.tof_replay_session.toStdString());
  }

  devices::SequencerOptions options;
  options.settle = std::chrono::milliseconds(r.settle_ms);
  StationProgress progress(*this, r.plant_id, stop_);
  emit logged(QStringLiteral("scan %1: %2 views").arg(r.plant_id).arg(request.plan.views.size()));
  const devices::AcquisitionResult result =
      devices::acquireSession(arm, *camera, request, r.out_root.toStdString(), options, progress);
  if (!result.status) {
    emit logged(QStringLiteral("scan %1: %2").arg(r.plant_id, text(result.status.error())));
    return fail(text(result.status.error()));
  }
  const QString folder = QString::fromStdString(result.folder.string());
  emit logged(QStringLiteral("scan %1: session %2").arg(r.plant_id, folder));
  emit scanFinished(r.plant_id, folder, QString());
}

}  // namespace phenoarm::ui
