// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/session_simulator.h"

#include <cmath>
#include <ctime>
#include <iomanip>
#include <sstream>
#include <system_error>

#include "core/pcd_io.h"
#include "core/pose.h"
#include "core/session.h"
#include "core/thesis_mountings.h"
#include "core/truth.h"
#include "core/units.h"

namespace phenoarm::devices::sim {
namespace fs = std::filesystem;
using core::ErrorCode;
using core::makeError;
using core::Pose;

namespace {

/// Simulated time between views: the arm moves and settles between captures.
constexpr int kSecondsPerView = 3;

/// splitmix64: decorrelates per-view seeds derived from one session seed.
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// "2026-12-14T10:03:22Z" plus `seconds`, formatted with milliseconds or as an id stamp.
core::Result<std::tm> parseUtc(const std::string& iso) {
  std::tm tm{};
  std::istringstream in(iso);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) {
    return makeError(ErrorCode::InvalidInput,
                     "creation time '" + iso + "' is not ISO 8601 UTC (YYYY-MM-DDThh:mm:ssZ)");
  }
  return tm;
}

std::string formatUtc(std::tm tm, int add_seconds, const char* format) {
  std::time_t t = timegm(&tm) + add_seconds;
  std::tm shifted{};
  gmtime_r(&t, &shifted);
  std::ostringstream out;
  out << std::put_time(&shifted, format);
  return out.str();
}

}  // namespace

core::Workspace workspaceAround(const SceneParams& scene) {
  core::Workspace ws;
  ws.table_height_m = scene.table_height_m;
  const double soil = soilSurfaceHeight(scene);
  ws.crop_min_base = Eigen::Vector3d(scene.pot_center_xy.x() - 0.40, scene.pot_center_xy.y() - 0.40,
                                     soil - 0.03);
  ws.crop_max_base = Eigen::Vector3d(scene.pot_center_xy.x() + 0.40, scene.pot_center_xy.y() + 0.40,
                                     soil + 0.90);
  return ws;
}

core::CalibrationInfo simulatedCalibration(const TofCameraParams& camera) {
  core::CalibrationInfo calib;
  calib.T_flange_tof = core::thesisFlangeTof();
  calib.T_flange_dslr = core::thesisFlangeDslr();
  calib.T_flange_gripper = Pose::Identity();
  calib.T_flange_gripper.translation() = Eigen::Vector3d(0, 0, 0.150);
  calib.tof_intrinsics.width = camera.width;
  calib.tof_intrinsics.height = camera.height;
  calib.source = "simulation: thesis dimension method (bracket drawing)";
  return calib;
}

std::vector<Pose> planViewArc(const Eigen::Vector3d& target_base, const ViewArc& arc) {
  std::vector<Pose> poses;
  const double el = arc.elevation_deg * core::kRadPerDeg;
  for (double az_deg : arc.azimuths_deg) {
    const double az = az_deg * core::kRadPerDeg;
    // Viewing direction from the camera towards the plant: towards +x (away from the arm), down.
    const Eigen::Vector3d z_cam(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
    const Eigen::Vector3d x_cam = Eigen::Vector3d(0, 0, -1).cross(z_cam).normalized();
    const Eigen::Vector3d y_cam = z_cam.cross(x_cam);
    Eigen::Matrix3d R;
    R.col(0) = x_cam;
    R.col(1) = y_cam;
    R.col(2) = z_cam;
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = target_base - arc.distance_m * z_cam;
    poses.push_back(T);
  }
  return poses;
}

core::Result<fs::path> simulateSession(const SimulatedSessionParams& params, std::uint64_t seed,
                                       const fs::path& out_root, const std::string& created_utc,
                                       core::Progress& progress) {
  auto created_tm = parseUtc(created_utc);
  if (!created_tm) return created_tm.error();

  // The plant stands in the pot on the soil surface.
  MaizePlantParams plant_params = params.plant;
  const double soil = soilSurfaceHeight(params.scene);
  plant_params.stem_base_base = Eigen::Vector3d(params.scene.pot_center_xy.x(),
                                                params.scene.pot_center_xy.y(), soil);
  progress.report(0.0, "generating plant");
  MaizePlant plant = generateMaizePlant(plant_params, seed);
  Mesh world = buildStationScene(params.scene);
  world.append(plant.mesh);
  const TofCameraSim camera(world, params.camera);

  core::SessionManifest manifest;
  manifest.plant.id = params.plant_id.empty() ? "SIM-" + std::to_string(seed) : params.plant_id;
  manifest.plant.batch = "sim";
  manifest.plant.treatment = "none";
  manifest.created = formatUtc(*created_tm, 0, "%Y-%m-%dT%H:%M:%SZ");
  manifest.id = formatUtc(*created_tm, 0, "%Y-%m-%dT%H-%M-%SZ") + "_" + manifest.plant.id;
  manifest.devices["arm"] = {{"model", "RV-3SD"}, {"controller", "CR1D"}, {"backend", "sim"}, {"address", ""}};
  manifest.devices["tof"] = {{"model", "SR4000"}, {"backend", "sim"}, {"serial", ""}};
  manifest.devices["dslr"] = {{"model", "EOS 6D"}, {"backend", "sim"}};
  manifest.calibration = simulatedCalibration(params.camera);
  manifest.workspace = workspaceAround(params.scene);

  const fs::path final_dir = out_root / manifest.id;
  const fs::path partial_dir = out_root / (manifest.id + ".partial");
  std::error_code ec;
  if (fs::exists(final_dir, ec)) {
    return makeError(ErrorCode::InvalidInput,
                     "session folder " + final_dir.string() + " already exists; choose another output folder");
  }
  fs::remove_all(partial_dir, ec);
  fs::create_directories(partial_dir / "views", ec);
  fs::create_directories(partial_dir / "truth", ec);
  if (ec) {
    return makeError(ErrorCode::Io, "cannot create " + partial_dir.string() + ": " + ec.message());
  }

  const Eigen::Vector3d target = plant_params.stem_base_base + Eigen::Vector3d(0, 0, params.views.look_at_height_m);
  const std::vector<Pose> camera_poses = planViewArc(target, params.views);
  const Pose T_tof_flange = manifest.calibration.T_flange_tof.inverse();
  for (std::size_t i = 0; i < camera_poses.size(); ++i) {
    if (progress.cancelled()) {
      fs::remove_all(partial_dir, ec);
      return makeError(ErrorCode::Cancelled, "simulation cancelled; no session was written");
    }
    progress.report(static_cast<double>(i) / camera_poses.size(), "rendering view " + std::to_string(i));
    // Record the pose as the controller would report it (rounded to 0.01 mm / deg), and render
    // from exactly that pose, so the manifest and the data agree.
    const core::ControllerPose reported = core::controllerFromPose(camera_poses[i] * T_tof_flange);
    const std::string reported_text = core::formatControllerPoseString(reported);
    auto parsed = core::parseControllerPoseString(reported_text);
    if (!parsed) return parsed.error();
    const Pose T_base_flange = core::poseFromController(*parsed);
    const TofFrame frame = camera.render(T_base_flange * manifest.calibration.T_flange_tof, mixSeed(seed, i));

    char name[32];
    std::snprintf(name, sizeof name, "view_%02zu", i);
    core::ViewRecord view;
    view.file = std::string("views/") + name + ".pcd";
    view.T_base_flange = T_base_flange;
    view.controller_pose = reported_text;
    view.time = formatUtc(*created_tm, static_cast<int>((i + 1) * kSecondsPerView), "%Y-%m-%dT%H:%M:%S.000Z");
    if (auto st = core::writeViewPcd(partial_dir / view.file, frame.cloud); !st) return st.error();
    if (auto st = core::writeLabelPcd(partial_dir / "truth" / (std::string(name) + "_labels.pcd"), frame.labels); !st) {
      return st.error();
    }
    manifest.views.push_back(view);
  }
  if (auto st = core::writeTruth(partial_dir, plant.truth); !st) return st.error();
  if (auto st = core::writeSessionManifest(partial_dir, manifest); !st) return st.error();
  fs::rename(partial_dir, final_dir, ec);
  if (ec) {
    return makeError(ErrorCode::Io, "cannot rename " + partial_dir.string() + " to " + final_dir.string() +
                                        ": " + ec.message());
  }
  progress.report(1.0, "done");
  return final_dir;
}

}  // namespace phenoarm::devices::sim
