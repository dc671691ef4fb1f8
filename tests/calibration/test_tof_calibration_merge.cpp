// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 6's merge test for the ToF: the camera's true mounting differs from the drawing's; the
// mounting calibrateTofHandEye recovers from simulated board frames is put in force for a plant
// session (melfa-sim in-process on loopback, the simulated ToF at the true mounting whatever
// the calibration says, as on the real station), and its views merge more tightly than those
// of a session acquired with a deliberately wrong calibration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "core/view_merge.h"
#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/acquisition/simulated_station.h"
#include "devices/acquisition/view_planner.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "devices/tof/sim_tof_camera.h"
#include "tests/calibration/tof_board_fixture.h"
#include "tests/support/temp_dir.h"
#include "tests/support/view_to_view_distance.h"

namespace phenoarm::calib {
namespace {

using std::chrono::milliseconds;

using phenoarm::testing::viewToViewDistance;

// Acquires the three default plant views with the camera at `T_flange_tof_true` and
// `T_flange_tof_believed` as the calibration in force, and loads the session.
core::LoadedSession acquireWith(const core::Pose& T_flange_tof_true,
                                const core::Pose& T_flange_tof_believed,
                                const phenoarm::testing::TempDir& out) {
  static const devices::SimulatedStationWorld world =
      devices::buildSimulatedStationWorld(devices::acquisitionSceneParams(), {}, 5);
  devices::StationConfig config = devices::simulatedStationConfig();
  config.calibration.T_flange_tof = T_flange_tof_believed;
  config.safety.T_flange_camera = T_flange_tof_believed;

  devices::MelfaSimServerOptions so;
  so.port = 0;
  so.sim.time_scale = 20;
  so.sim.servo_on_time_s = 0;
  devices::MelfaSimServer server(so);
  EXPECT_TRUE(server.start().ok());
  devices::MelfaClientOptions co;
  co.port = server.port();
  co.safety = config.safety;
  devices::MelfaClient arm(co);
  EXPECT_TRUE(arm.connect().ok());
  devices::SimTofOptions to;
  to.T_flange_tof = T_flange_tof_true;
  devices::SimTofCamera camera(
      world.world, [&server]() -> core::Result<core::Pose> { return server.pose(); }, to);
  devices::AcquisitionRequest request;
  request.plant.id = "P1";
  request.station = config;
  request.plan = devices::planViews(config, devices::sim::ViewArc{}, server.joints());
  EXPECT_TRUE(request.plan.allReachable()) << request.plan.problems();
  request.created_utc = "2026-12-14T10:03:22Z";
  devices::SequencerOptions options;
  options.settle = milliseconds(0);
  core::NullProgress none;
  const devices::AcquisitionResult r =
      devices::acquireSession(arm, camera, request, out.path(), options, none);
  EXPECT_TRUE(r.status.ok()) << (r.status.ok() ? "" : r.status.error().message);
  auto session = core::loadSession(r.folder);
  EXPECT_TRUE(session.ok());
  return session ? *session : core::LoadedSession{};
}

TEST(TofCalibrationMerge, TheRecoveredCalibrationMergesViewsTighterThanAWrongOne) {
  const testing::TofBoardScene scene;
  TofHandEyeParams params;
  params.board = scene.board;
  const auto cal = calibrateTofHandEye(scene.frames(scene.armPoses(12), 21), params);
  ASSERT_TRUE(cal.ok()) << cal.error().message;
  const core::Pose recovered = cal->methods.at(cal->best).T_flange_tof;
  // A deliberately wrong calibration: the drawing's mounting a further 10 mm and 2 degrees off,
  // a bracket re-mounted without re-calibrating; at the 0.7 m working distance the rotation
  // alone moves the plant by 24 mm, several times the ToF's noise.
  core::Pose wrong = scene.nominal;
  wrong.translation() += Eigen::Vector3d(0.006, -0.008, 0.0);
  wrong.linear() = scene.nominal.linear() *
                   Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized())
                       .toRotationMatrix();
  const phenoarm::testing::TempDir a{"tofcal_recovered"}, b{"tofcal_wrong"}, c{"tofcal_nominal"},
      d{"tofcal_true"};
  const double d_recovered = viewToViewDistance(acquireWith(scene.truth, recovered, a));
  const double d_wrong = viewToViewDistance(acquireWith(scene.truth, wrong, b));
  const double d_nominal = viewToViewDistance(acquireWith(scene.truth, scene.nominal, c));
  const double d_true = viewToViewDistance(acquireWith(scene.truth, scene.truth, d));
  std::printf(
      "view-to-view median: recovered %.3f mm, wrong %.3f mm, dimension method %.3f mm, "
      "true mounting %.3f mm\n",
      d_recovered * 1e3, d_wrong * 1e3, d_nominal * 1e3, d_true * 1e3);
  RecordProperty("recovered_mm", std::to_string(d_recovered * 1e3));
  RecordProperty("wrong_mm", std::to_string(d_wrong * 1e3));
  RecordProperty("dimension_mm", std::to_string(d_nominal * 1e3));
  EXPECT_LT(d_recovered, d_wrong) << "recovered " << d_recovered * 1e3 << " mm, wrong "
                                  << d_wrong * 1e3 << " mm";
  // The dimension method is itself 5.4 mm and 1.4 degrees off the true mounting (17 mm at the
  // plant from the rotation): the recovered mounting must merge better than it too.
  EXPECT_LT(d_recovered, d_nominal)
      << "recovered " << d_recovered * 1e3 << " mm, dimension " << d_nominal * 1e3 << " mm";
}

}  // namespace
}  // namespace phenoarm::calib
