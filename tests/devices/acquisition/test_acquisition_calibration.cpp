// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 6's merge test: a session acquired with the calibration that matches the camera's true
// mounting merges its views more tightly than one acquired with a deliberately wrong
// calibration. melfa-sim in-process on loopback; the simulated ToF camera always sits at the
// simulator's true mounting, whatever the session's calibration says (as on the real station).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/view_merge.h"
#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/acquisition/simulated_station.h"
#include "devices/acquisition/view_planner.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "devices/tof/sim_tof_camera.h"
#include "tests/support/temp_dir.h"
#include "tests/support/view_to_view_distance.h"

namespace phenoarm::devices {
namespace {

using std::chrono::milliseconds;

using phenoarm::testing::viewToViewDistance;

// Acquires the three default views with `T_flange_tof_believed` as the calibration in force
// (it plans the flange targets and goes into session.json) and loads the session.
core::LoadedSession acquireWith(const core::Pose& T_flange_tof_believed,
                                const phenoarm::testing::TempDir& out) {
  static const SimulatedStationWorld world =
      buildSimulatedStationWorld(acquisitionSceneParams(), {}, 5);
  StationConfig config = simulatedStationConfig();
  const core::Pose T_flange_tof_true = config.calibration.T_flange_tof;
  config.calibration.T_flange_tof = T_flange_tof_believed;
  config.safety.T_flange_camera = T_flange_tof_believed;

  MelfaSimServerOptions so;
  so.port = 0;
  so.sim.time_scale = 20;
  so.sim.servo_on_time_s = 0;
  MelfaSimServer server(so);
  EXPECT_TRUE(server.start().ok());
  MelfaClientOptions co;
  co.port = server.port();
  co.safety = config.safety;
  MelfaClient arm(co);
  EXPECT_TRUE(arm.connect().ok());
  SimTofOptions to;
  to.T_flange_tof = T_flange_tof_true;
  SimTofCamera camera(
      world.world, [&server]() -> core::Result<core::Pose> { return server.pose(); }, to);
  AcquisitionRequest request;
  request.plant.id = "P1";
  request.station = config;
  request.plan = planViews(config, sim::ViewArc{}, server.joints());
  EXPECT_TRUE(request.plan.allReachable()) << request.plan.problems();
  request.created_utc = "2026-12-14T10:03:22Z";
  SequencerOptions options;
  options.settle = milliseconds(0);
  core::NullProgress none;
  const AcquisitionResult r = acquireSession(arm, camera, request, out.path(), options, none);
  EXPECT_TRUE(r.status.ok()) << (r.status.ok() ? "" : r.status.error().message);
  auto session = core::loadSession(r.folder);
  EXPECT_TRUE(session.ok());
  return session ? *session : core::LoadedSession{};
}

TEST(AcquisitionCalibration, TheTrueMountingMergesViewsTighterThanAWrongOne) {
  const core::Pose right = simulatedStationConfig().calibration.T_flange_tof;
  // 10 mm and 2 degrees off, a bracket re-mounted without re-calibrating: at the 0.7 m working
  // distance the rotation alone moves the plant by 24 mm, several times the ToF's noise.
  core::Pose wrong = right;
  wrong.translation() += Eigen::Vector3d(0.006, -0.008, 0.0);
  wrong.linear() =
      right.linear() * Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized())
                           .toRotationMatrix();
  const phenoarm::testing::TempDir a{"cal_right"}, b{"cal_wrong"};
  const double d_right = viewToViewDistance(acquireWith(right, a));
  const double d_wrong = viewToViewDistance(acquireWith(wrong, b));
  RecordProperty("right_mm", std::to_string(d_right * 1e3));
  RecordProperty("wrong_mm", std::to_string(d_wrong * 1e3));
  EXPECT_LT(d_right, d_wrong) << "right " << d_right * 1e3 << " mm, wrong " << d_wrong * 1e3
                              << " mm";
}

}  // namespace
}  // namespace phenoarm::devices
