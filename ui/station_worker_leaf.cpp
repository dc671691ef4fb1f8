// SPDX-License-Identifier: GPL-3.0-or-later
// The leaf half of StationWorker: Acquire (locate the leaf target), Take color image and
// Gripping, on the worker's thread with the arm it holds.
#include <filesystem>
#include <memory>

#include "core/session.h"
#include "core/traits_io.h"
#include "core/truth.h"
#include "devices/acquisition/gripper_probe_execution.h"
#include "devices/acquisition/leaf_imaging.h"
#include "devices/acquisition/leaf_probe_setup.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_controller_sim.h"
#include "devices/dslr/gphoto2_dslr.h"
#include "devices/dslr/replay_dslr.h"
#include "devices/dslr/sim_plant_dslr.h"
#include "devices/dslr/sim_plant_surface.h"
#include "ui/station_progress.h"
#include "ui/station_worker.h"

namespace phenoarm::ui {
namespace {

namespace fs = std::filesystem;

QString text(const core::Error& e) { return QString::fromStdString(e.message); }

QString mm(const Eigen::Vector3d& p) {
  return QStringLiteral("(%1, %2, %3) mm")
      .arg(p.x() * 1e3, 0, 'f', 1)
      .arg(p.y() * 1e3, 0, 'f', 1)
      .arg(p.z() * 1e3, 0, 'f', 1);
}

/// Puts a safety config in force on the arm for one action and the station's back after it.
class SafetyScope {
 public:
  SafetyScope(devices::MelfaClient& arm, devices::SafetyConfig during)
      : arm_(arm), before_(arm.safety()) {
    arm_.setSafety(std::move(during));
  }
  ~SafetyScope() { arm_.setSafety(before_); }
  SafetyScope(const SafetyScope&) = delete;
  SafetyScope& operator=(const SafetyScope&) = delete;

 private:
  devices::MelfaClient& arm_;
  devices::SafetyConfig before_;
};

/// The DSLR of the request. The simulated one shows the session's simulated plant (truth/),
/// mounted where the simulator mounts it, whatever the calibration says.
core::Result<std::unique_ptr<devices::Dslr>> openDslr(const LeafRequest& r, devices::MelfaClient& arm) {
  const fs::path session = r.session_dir.toStdString();
  if (r.dslr_backend == QLatin1String("replay")) {
    auto replay = devices::ReplayDslr::open(r.replay_folder.toStdString());
    if (!replay) return replay.error();
    return std::unique_ptr<devices::Dslr>(std::make_unique<devices::ReplayDslr>(std::move(*replay)));
  }
  if (r.dslr_backend == QLatin1String("gphoto2")) {
    devices::Gphoto2Params params;
    params.download_dir = fs::temp_directory_path() / "phenoarm-dslr";
    auto camera = devices::Gphoto2Dslr::open(params);
    if (!camera) return camera.error();
    return std::unique_ptr<devices::Dslr>(std::move(*camera));
  }
  auto truth = core::readTruth(session);
  if (!truth)
    return core::makeError(truth.error().code,
                           truth.error().message +
                               "; the simulated DSLR shows the plant of a simulated session: for "
                               "other sessions choose the replay or gphoto2 DSLR in Settings.");
  auto manifest = core::readSessionManifest(session);
  if (!manifest) return manifest.error();
  auto plant = devices::simulatedPlantOfSession(*truth, manifest->plant.id);
  if (!plant) return plant.error();
  devices::SimPlantDslrOptions options;
  options.T_flange_dslr = core::thesisFlangeDslr();
  return std::unique_ptr<devices::Dslr>(std::make_unique<devices::SimPlantDslr>(
      *plant, [&arm] { return arm.readPose(); }, options));
}

devices::LeafImagingOptions imagingOptions(const LeafRequest& r) {
  devices::LeafImagingOptions o;
  o.only_leaf = r.leaf_index;
  o.retake = r.retake;
  o.settle = std::chrono::milliseconds(r.settle_ms);
  o.T_flange_dslr = r.T_flange_dslr;
  o.dslr_info = {{"backend", r.dslr_backend.toStdString()}};
  return o;
}

/// What imaging a leaf of the session reads first: its traits and the DSLR mounting.
struct ImagingInputs {
  core::TraitsDocument traits;
  core::Pose T_flange_dslr;
};

core::Result<ImagingInputs> readImagingInputs(const fs::path& session,
                                              const devices::LeafImagingOptions& options) {
  auto manifest = core::readSessionManifest(session);
  if (!manifest) return manifest.error();
  auto traits = core::readTraits(session);
  if (!traits)
    return core::makeError(traits.error().code, traits.error().message + "; process the session first.");
  auto mounting = devices::leafImagingMounting(*manifest, options);
  if (!mounting)
    return core::makeError(mounting.error().code, mounting.error().message + " (Settings > Calibration)");
  return ImagingInputs{std::move(*traits), *mounting};
}

}  // namespace

void StationWorker::leafWork(LeafAction action, const LeafRequest& r) {
  LeafOutcome out;
  out.action = action;
  out.session_dir = r.session_dir;
  out.leaf_index = r.leaf_index;
  switch (action) {
    case LeafAction::Locate: locateLeaf(r, out); break;
    case LeafAction::Image: imageLeaf(r, out); break;
    case LeafAction::Probe: probeLeaf(r, out); break;
  }
  if (out.error.isEmpty()) emit logged(out.summary);  // the window shows and logs an error
  emit leafWorkFinished(out);
}

void StationWorker::locateLeaf(const LeafRequest& r, LeafOutcome& out) {
  const devices::LeafImagingOptions options = imagingOptions(r);
  auto in = readImagingInputs(r.session_dir.toStdString(), options);
  if (!in) return void(out.error = text(in.error()));
  auto choice = devices::chooseLeaf(in->traits.traits, r.leaf_index, options.viewpoint_base);
  if (!choice) return void(out.error = text(choice.error()));
  if (!choice->frame) return void(out.error = QString::fromStdString(choice->reason));
  out.T_base_leaf = choice->frame->T_base_leaf;

  // The IK branch nearest the arm's joints; without an arm, melfa-sim's power-up joints.
  devices::JointVector joints = devices::MelfaSimOptions{}.start_joints;
  if (arm_) {
    auto read = arm_->readJoints();
    if (!read) return void(out.error = tr("Reading the arm's joints failed: %1").arg(text(read.error())));
    joints = *read;
  }
  const devices::StationConfig station = devices::simulatedStationConfig();
  const auto planner = devices::leafImagingPlanner(station, in->traits.traits, in->T_flange_dslr, options);
  const devices::DslrLeafPose plan = planner.plan(*choice->frame, joints);
  const QString centre = mm(choice->frame->center());
  if (!plan.reachable()) {
    out.summary = tr("Leaf %1 centre %2: no DSLR pose passes the checks: %3")
                      .arg(r.leaf_index).arg(centre, QString::fromStdString(plan.reason));
    return;
  }
  out.reachable = true;
  out.T_base_tool = plan.T_base_dslr;
  out.summary = tr("Leaf %1 centre %2: DSLR %3 mm off along the normal, tilted %4 deg, "
                   "rolled %5 deg (%6 poses tried)%7")
                    .arg(r.leaf_index)
                    .arg(centre)
                    .arg(plan.standoff_m * 1e3, 0, 'f', 0)
                    .arg(plan.tilt_deg, 0, 'f', 0)
                    .arg(plan.roll_deg, 0, 'f', 0)
                    .arg(plan.poses_tried)
                    .arg(arm_ ? QString() : tr("; planned from the power-up joints (arm not connected)"));
}

void StationWorker::imageLeaf(const LeafRequest& r, LeafOutcome& out) {
  if (!arm_) return void(out.error = tr("The arm is not connected: press Connect first."));
  if (stop_) return void(out.error = tr("Cancelled before the arm moved; nothing was recorded."));
  if (auto ready = servoReady(); !ready) return void(out.error = text(ready.error()));
  const fs::path session = r.session_dir.toStdString();
  const devices::LeafImagingOptions options = imagingOptions(r);
  auto in = readImagingInputs(session, options);
  if (!in) return void(out.error = text(in.error()));
  auto dslr = openDslr(r, *arm_);
  if (!dslr) return void(out.error = text(dslr.error()));

  const devices::StationConfig station = devices::simulatedStationConfig();
  // The driver checks every target against the volume the planner used.
  SafetyScope scope(*arm_, devices::leafImagingSafety(station, in->traits.traits, in->T_flange_dslr, options));
  StationProgress progress(*this, tr("leaf %1").arg(r.leaf_index), stop_);
  const devices::LeafImagingResult result =
      devices::imageLeaves(*arm_, **dslr, station, session, options, progress);
  for (const auto& w : result.warnings) emit logged(tr("leaf %1: %2").arg(r.leaf_index).arg(QString::fromStdString(w)));
  if (!result.status) return void(out.error = text(result.status.error()));
  if (result.leaves.empty()) return void(out.error = tr("Leaf %1 was not imaged.").arg(r.leaf_index));
  const devices::LeafImageOutcome& o = result.leaves.front();
  if (o.state == devices::LeafImageState::Skipped) return void(out.error = QString::fromStdString(o.message));
  out.image_file = QString::fromStdString((session / o.file).string());
  out.T_base_tool = o.T_base_flange * in->T_flange_dslr;
  out.reachable = true;
  out.summary = o.state == devices::LeafImageState::Imaged
                    ? tr("Leaf %1 imaged from %2 mm, tilted %3 deg: %4")
                          .arg(r.leaf_index)
                          .arg(o.standoff_m * 1e3, 0, 'f', 0)
                          .arg(o.tilt_deg, 0, 'f', 0)
                          .arg(QString::fromStdString(o.file))
                    : QString::fromStdString(o.message);
}

void StationWorker::probeLeaf(const LeafRequest& r, LeafOutcome& out) {
  if (!arm_) return void(out.error = tr("The arm is not connected: press Connect first."));
  if (stop_) return void(out.error = tr("Cancelled before the arm moved."));
  if (auto ready = servoReady(); !ready) return void(out.error = text(ready.error()));
  const devices::StationConfig station = devices::simulatedStationConfig();
  auto setup = devices::setUpLeafProbe(r.session_dir.toStdString(), r.leaf_index, station, {},
                                       r.T_flange_gripper);
  if (!setup) return void(out.error = text(setup.error()));
  for (const auto& w : setup->warnings) emit logged(QString::fromStdString(w));
  out.T_base_leaf = setup->frame.T_base_leaf;
  auto joints = arm_->readJoints();
  if (!joints) return void(out.error = tr("Reading the arm's joints failed: %1").arg(text(joints.error())));
  const devices::GripperProbePlan plan =
      devices::planGripperProbe(station, setup->frame, r.leaf_index, *joints, setup->options);
  if (!plan.reachable()) return void(out.error = QString::fromStdString(plan.reason));
  SafetyScope scope(*arm_, devices::probeSafetyConfig(station, setup->options));
  arm_->clearStop();
  StationProgress progress(*this, tr("leaf %1").arg(r.leaf_index), stop_);
  devices::ProbeRunOptions run_options;
  run_options.T_flange_gripper = setup->options.T_flange_gripper;
  run_options.hold = std::chrono::milliseconds(500);
  auto run = devices::executeGripperProbe(*arm_, plan, progress, run_options);
  if (!run) return void(out.error = text(run.error()));
  out.reachable = true;
  out.T_base_tool = run->T_base_gripper_reached;
  const Eigen::Vector3d reached = run->T_base_gripper_reached.translation();
  out.summary = tr("Leaf %1 probed: gripper TCP reached %2, %3 mm from the target (approach "
                   "tilted %4 deg from the normal)")
                    .arg(r.leaf_index)
                    .arg(mm(reached))
                    .arg((reached - plan.T_base_gripper.translation()).norm() * 1e3, 0, 'f', 2)
                    .arg(plan.tilt_deg, 0, 'f', 0);
}

}  // namespace phenoarm::ui
