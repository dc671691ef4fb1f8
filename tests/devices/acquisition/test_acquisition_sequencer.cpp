// SPDX-License-Identifier: GPL-3.0-or-later
// The sequencer against melfa-sim on loopback (in-process, ephemeral port) and the simulated
// ToF camera rendering from the pose the simulated arm really has.
#include "devices/acquisition/acquisition_sequencer.h"

#include <gtest/gtest.h>

#include <mutex>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/pcd_io.h"
#include "core/units.h"
#include "core/utc_time.h"
#include "devices/acquisition/simulated_station.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "devices/tof/sim_tof_camera.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::devices {
namespace {

namespace fs = std::filesystem;
using core::ErrorCode;
using phenoarm::testing::TempDir;
using std::chrono::milliseconds;

constexpr const char* kCreated = "2026-12-14T10:03:22Z";
constexpr const char* kSessionId = "2026-12-14T10-03-22Z_P1";
// The connect sequence is 6 commands (test_melfa_client.cpp); a move with planned structure
// flags then assigns the target (7) and sends MOV (8).
constexpr int kAssignOfFirstMove = 7;

const SimulatedStationWorld& world() {
  static const SimulatedStationWorld w =
      buildSimulatedStationWorld(acquisitionSceneParams(), {}, 5);
  return w;
}

/// The thesis's three views (-35, 0, 35 deg): the tests below count and name them.
sim::ViewArc thesisArc() {
  sim::ViewArc arc;
  arc.azimuths_deg = {-35, 0, 35};
  return arc;
}

/// A simulated station: melfa-sim, a client with the station's safety, a camera that
/// renders from the simulator's own pose and remembers each pose it rendered from.
struct Station {
  explicit Station(MelfaSimFaults faults = {}, double time_scale = 20, int retries = 1) {
    MelfaSimServerOptions so;
    so.port = 0;
    so.sim.time_scale = time_scale;
    so.sim.servo_on_time_s = 0;
    so.sim.faults = faults;
    server = std::make_unique<MelfaSimServer>(so);
    EXPECT_TRUE(server->start().ok());
    MelfaClientOptions co;
    co.port = server->port();
    co.connect_timeout = milliseconds(1000);
    co.command_timeout = milliseconds(800);
    co.move_timeout = milliseconds(30000);
    co.safety = config.safety;
    arm = std::make_unique<MelfaClient>(co);
    SimTofOptions to;
    to.T_flange_tof = config.calibration.T_flange_tof;
    camera = std::make_unique<SimTofCamera>(
        world().world,
        [this]() -> core::Result<core::Pose> {
          const core::Pose p = server->pose();
          rendered_from.push_back(p);
          return p;
        },
        to);
    request.plant.id = "P1";
    request.station = config;
    request.plan = planViews(config, thesisArc(), server->joints());
    request.arm_info["address"] = "127.0.0.1:" + std::to_string(server->port());
    request.truth = world().plant.truth;
    request.created_utc = kCreated;
    options.settle = milliseconds(0);
    options.retries = retries;
  }

  AcquisitionResult run(core::Progress& progress) {
    auto c = arm->connect();
    EXPECT_TRUE(c.ok()) << c.error().message;
    return acquireSession(*arm, *camera, request, out.path(), options, progress);
  }
  AcquisitionResult run() {
    core::NullProgress none;
    return run(none);
  }

  StationConfig config = simulatedStationConfig();
  std::unique_ptr<MelfaSimServer> server;
  std::unique_ptr<MelfaClient> arm;
  std::unique_ptr<SimTofCamera> camera;
  std::vector<core::Pose> rendered_from;
  AcquisitionRequest request;
  SequencerOptions options;
  TempDir out{"acq"};
};

nlohmann::json readIncomplete(const fs::path& dir) {
  auto text = core::readWholeFile(dir / kIncompleteMarker);
  EXPECT_TRUE(text.ok());
  return text ? nlohmann::json::parse(*text) : nlohmann::json{};
}

/// What must hold for every failed acquisition: no complete-looking session anywhere.
void expectNoCompleteSession(const Station& s) {
  EXPECT_FALSE(fs::exists(s.out.path() / kSessionId));
  EXPECT_FALSE(fs::exists(s.out.path() / (std::string(kSessionId) + ".partial") / "session.json"));
}

TEST(AcquisitionSequencer, ThreeViewsGiveALoadableSessionWithTheReachedPoses) {
  Station s;
  ASSERT_TRUE(s.request.plan.allReachable()) << s.request.plan.problems();
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.folder, s.out.path() / kSessionId);
  EXPECT_EQ(r.views_recorded, 3);
  EXPECT_EQ(r.retries_used, 0);
  EXPECT_FALSE(fs::exists(s.out.path() / (std::string(kSessionId) + ".partial")));
  EXPECT_FALSE(fs::exists(r.folder / kIncompleteMarker));

  auto loaded = core::loadSession(r.folder);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const core::SessionManifest& m = loaded->manifest;
  EXPECT_EQ(m.id, kSessionId);
  EXPECT_EQ(m.plant.id, "P1");
  EXPECT_EQ(m.devices.at("tof").at("backend"), "sim");
  EXPECT_TRUE(m.calibration.T_flange_tof.isApprox(s.config.calibration.T_flange_tof, 1e-9));
  ASSERT_EQ(m.views.size(), 3u);
  ASSERT_EQ(s.rendered_from.size(), 3u);  // one render per view, none retried
  for (std::size_t i = 0; i < 3; ++i) {
    // The recorded pose is the one the simulated arm really had when the frame was rendered,
    // up to PPOSF's two decimals (0.005 mm per axis, 0.005 deg per angle).
    EXPECT_LT(
        (m.views[i].T_base_flange.translation() - s.rendered_from[i].translation()).norm() * 1e3,
        0.01);
    EXPECT_LT(Eigen::AngleAxisd(m.views[i].T_base_flange.linear().transpose() *
                                s.rendered_from[i].linear())
                      .angle() *
                  core::kDegPerRad,
              0.01);
    // ... and within the driver's arrival tolerance (0.1 mm) of the planned target.
    EXPECT_LT((m.views[i].T_base_flange.translation() -
               s.request.plan.views[i].T_base_flange.translation())
                      .norm() *
                  1e3,
              0.1);
    EXPECT_EQ(loaded->views[i].width, 176u);
    EXPECT_EQ(loaded->views[i].height, 144u);
  }
  // The simulated plant's truth and labels travel with the session; every view sees the plant
  // (it is framed in the image centre from each of the three azimuths).
  EXPECT_TRUE(core::readTruth(r.folder).ok());
  for (int i = 0; i < 3; ++i) {
    auto labels =
        core::readLabelPcd(r.folder / "truth" / ("view_0" + std::to_string(i) + "_labels.pcd"));
    ASSERT_TRUE(labels.ok());
    std::size_t plant = 0;
    for (std::uint32_t l : labels->labels) plant += l != core::kLabelBackground;
    EXPECT_GT(plant, labels->labels.size() / 50) << "view " << i;
  }
}

/// Records reported fractions.
class RecordingProgress final : public core::Progress {
 public:
  void report(double fraction, std::string_view stage) override {
    fractions.push_back(fraction);
    stages.emplace_back(stage);
  }
  bool cancelled() const override { return false; }
  std::vector<double> fractions;
  std::vector<std::string> stages;
};

TEST(AcquisitionSequencer, ProgressRisesToOneAndNamesTheViews) {
  Station s;
  RecordingProgress progress;
  ASSERT_TRUE(s.run(progress).status.ok());
  ASSERT_FALSE(progress.fractions.empty());
  for (std::size_t i = 1; i < progress.fractions.size(); ++i)
    EXPECT_GE(progress.fractions[i], progress.fractions[i - 1]);
  EXPECT_EQ(progress.fractions.back(), 1.0);
  EXPECT_EQ(progress.stages.front(), "View 1 of 3 (azimuth -35 deg): moving");
}

TEST(AcquisitionSequencer, AlarmOnTheSecondMoveStopsAndKeepsTheFirstView) {
  MelfaSimFaults f;
  f.alarm_on_move = 2;
  Station s(f);
  const AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Device);  // an alarm is not retried
  const std::string& msg = r.status.error().message;
  EXPECT_NE(msg.find("View 2 of 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("alarm 0061"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".partial"), std::string::npos) << msg;
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.views_recorded, 1);
  EXPECT_EQ(r.folder, s.out.path() / (std::string(kSessionId) + ".partial"));
  expectNoCompleteSession(s);
  EXPECT_TRUE(fs::exists(r.folder / "views/view_00.pcd"));
  EXPECT_FALSE(fs::exists(r.folder / "views/view_01.pcd"));
  EXPECT_EQ(core::loadSession(r.folder).error().code, ErrorCode::NotFound);  // not a session
  const nlohmann::json marker = readIncomplete(r.folder);
  EXPECT_EQ(marker["state"], "failed");
  EXPECT_EQ(marker["views_planned"], 3);
  EXPECT_EQ(marker["views_recorded"], 1);
  ASSERT_EQ(marker["manifest"]["views"].size(), 1u);  // the kept view's pose is not lost
  EXPECT_EQ(marker["manifest"]["views"][0]["file"], "views/view_00.pcd");
}

TEST(AcquisitionSequencer, DroppedConnectionIsRetriedOnceAndTheSessionCompletes) {
  MelfaSimFaults f;
  f.drop_after_commands = kAssignOfFirstMove;  // the first MOV finds the connection gone
  Station s(f);
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_EQ(r.retries_used, 1);
  EXPECT_EQ(s.arm->connectionCount(), 2);  // reconnected once
  EXPECT_TRUE(core::loadSession(r.folder).ok());
}

TEST(AcquisitionSequencer, DroppedConnectionWithoutRetryIsAClearErrorAndNoSession) {
  MelfaSimFaults f;
  f.drop_after_commands = kAssignOfFirstMove;
  Station s(f, 20, /*retries=*/0);
  const AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Io);
  EXPECT_NE(r.status.error().message.find("View 1 of 3"), std::string::npos);
  EXPECT_NE(r.status.error().message.find("lost"), std::string::npos) << r.status.error().message;
  EXPECT_EQ(r.views_recorded, 0);
  EXPECT_TRUE(r.folder.empty());  // nothing recorded, nothing kept
  EXPECT_TRUE(fs::is_empty(s.out.path()));
}

TEST(AcquisitionSequencer, StalledControllerTimesOutIsRetriedAndTheSessionCompletes) {
  MelfaSimFaults f;
  f.stall_at = kAssignOfFirstMove;  // never answered: the 800 ms command timeout fires
  Station s(f);
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_EQ(r.retries_used, 1);
  EXPECT_TRUE(core::loadSession(r.folder).ok());
}

TEST(AcquisitionSequencer, GarbageReplyToAMoveIsRetriedOnceAndTheSessionCompletes) {
  // A garbage reply closes the connection like a timeout does, so it is retried like one.
  MelfaSimFaults f;
  f.garbage_reply_at = kAssignOfFirstMove;
  Station s(f);
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_EQ(r.retries_used, 1);
  EXPECT_EQ(s.arm->connectionCount(), 2);  // the garbage closed it, the retry reconnected
  EXPECT_TRUE(core::loadSession(r.folder).ok());
}

TEST(AcquisitionSequencer, GarbageReplyWithoutRetryIsAProtocolErrorAndNoSession) {
  MelfaSimFaults f;
  f.garbage_reply_at = kAssignOfFirstMove;
  Station s(f, 20, /*retries=*/0);
  const AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  const std::string& msg = r.status.error().message;
  EXPECT_EQ(r.status.error().code, ErrorCode::Protocol) << msg;
  EXPECT_NE(msg.find("View 1 of 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unusable"), std::string::npos) << msg;
  EXPECT_NE(msg.find("R-protocol port"), std::string::npos) << msg;
  EXPECT_TRUE(r.folder.empty());
  EXPECT_TRUE(fs::is_empty(s.out.path()));
}

TEST(AcquisitionSequencer, ControllerGoneMidSequenceKeepsTheRecordedViews) {
  Station s;
  // The controller disappears while the second frame is being taken: its connection drops and
  // nothing listens any more, so the pose read after the capture fails even after reconnecting.
  SimTofOptions to;
  to.T_flange_tof = s.config.calibration.T_flange_tof;
  int captures = 0;
  s.camera = std::make_unique<SimTofCamera>(
      world().world,
      [&]() -> core::Result<core::Pose> {
        const core::Pose p = s.server->pose();
        if (++captures == 2) s.server->stop();
        return p;
      },
      to);
  const AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_TRUE(r.status.error().code == ErrorCode::Io || r.status.error().code == ErrorCode::Timeout)
      << r.status.error().message;
  EXPECT_NE(r.status.error().message.find("View 2 of 3"), std::string::npos)
      << r.status.error().message;
  EXPECT_EQ(r.views_recorded, 1);
  expectNoCompleteSession(s);
  EXPECT_EQ(readIncomplete(r.folder)["views_recorded"], 1);
}

TEST(AcquisitionSequencer, CaptureFailureStopsWithTheViewNamed) {
  Station s;
  SimTofOptions to;
  to.T_flange_tof = s.config.calibration.T_flange_tof;
  to.fail_at_capture = 3;
  s.camera = std::make_unique<SimTofCamera>(
      world().world, [&] { return core::Result<core::Pose>(s.server->pose()); }, to);
  const AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Device);  // a camera error is not retried
  EXPECT_NE(r.status.error().message.find("View 3 of 3"), std::string::npos);
  EXPECT_NE(r.status.error().message.find("ToF capture failed"), std::string::npos);
  EXPECT_EQ(r.views_recorded, 2);
  expectNoCompleteSession(s);
}

/// Cancels once the sequence reaches the given stage text.
class CancelAt final : public core::Progress {
 public:
  explicit CancelAt(std::string stage) : stage_(std::move(stage)) {}
  void report(double, std::string_view stage) override {
    if (stage == stage_) flag_ = true;
  }
  bool cancelled() const override { return flag_; }

 private:
  std::string stage_;
  std::atomic<bool> flag_{false};
};

TEST(AcquisitionSequencer, CancelDuringAMoveStopsTheArmAndKeepsTheViewsSoFar) {
  // Real time (scale 1): the second move takes seconds at override 10 %, so the stop request
  // reaches the driver (polling every 100 ms) long before the arm arrives.
  Station s({}, 1.0);
  CancelAt progress("View 2 of 3 (azimuth 0 deg): moving");
  const AcquisitionResult r = s.run(progress);
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Cancelled) << r.status.error().message;
  EXPECT_NE(r.status.error().message.find("while moving to View 2 of 3"), std::string::npos)
      << r.status.error().message;
  EXPECT_EQ(r.views_recorded, 1);
  EXPECT_FALSE(s.server->snapshot().servo_on);  // the driver stopped the arm, servo off
  EXPECT_FALSE(s.server->snapshot().moving);
  expectNoCompleteSession(s);
  EXPECT_EQ(readIncomplete(r.folder)["state"], "cancelled");
}

/// Calls Arm::requestStop() (not the progress's cancel flag) when the sequence reaches the
/// given stage, as the GUI's Stop button reaches the driver.
class StopArmAt final : public core::Progress {
 public:
  StopArmAt(Arm& arm, std::string stage) : arm_(arm), stage_(std::move(stage)) {}
  void report(double, std::string_view stage) override {
    if (stage == stage_) arm_.requestStop();
  }
  bool cancelled() const override { return false; }

 private:
  Arm& arm_;
  std::string stage_;
};

TEST(AcquisitionSequencer, StopDuringACaptureCancelsAtTheNextMove) {
  // The stop arrives while no move runs; the driver keeps it, so the move to view 2 is
  // refused instead of the acquisition going on as if nothing was pressed.
  Station s;
  StopArmAt progress(*s.arm, "View 1 of 3 (azimuth -35 deg): capturing");
  const AcquisitionResult r = s.run(progress);
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Cancelled) << r.status.error().message;
  EXPECT_NE(r.status.error().message.find("while moving to View 2 of 3"), std::string::npos)
      << r.status.error().message;
  EXPECT_EQ(r.views_recorded, 1);               // the view being captured when Stop came is kept
  EXPECT_FALSE(s.server->snapshot().servo_on);  // stopped as a stop during a move would be
  EXPECT_LT((s.server->pose().translation() - s.request.plan.views[0].T_base_flange.translation())
                    .norm() *
                1e3,
            0.1)
      << "the arm stayed at view 1 (within the 0.1 mm arrival tolerance)";
  expectNoCompleteSession(s);
  EXPECT_EQ(readIncomplete(r.folder)["state"], "cancelled");
}

TEST(AcquisitionSequencer, NewAcquisitionAfterAStoppedOneRuns) {
  Station s;
  StopArmAt stop(*s.arm, "View 1 of 3 (azimuth -35 deg): capturing");
  ASSERT_EQ(s.run(stop).status.error().code, ErrorCode::Cancelled);
  // The operator brings the servo back and starts again (another id: the first is kept).
  ASSERT_TRUE(s.arm->resetAlarm().ok());
  s.request.created_utc = "2026-12-14T10:05:00Z";
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.views_recorded, 3);
}

TEST(AcquisitionSequencer, ARescanWithinTheSameSecondTakesTheNextFreeId) {
  // A cancelled scan's folder holds this second's id; the operator scans the plant again at
  // once, with the clock naming the session.
  Station s;
  s.request.created_utc.clear();
  std::string now = core::utcNow(false);
  for (char& c : now)
    if (c == ':') c = '-';
  const fs::path cancelled = s.out.path() / (now + "_P1.partial");
  fs::create_directories(cancelled);
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_TRUE(r.complete);
  EXPECT_TRUE(fs::exists(r.folder / "session.json")) << r.folder;
  EXPECT_NE(r.folder.filename().string().rfind(now, 0), 0u) << r.folder;
  EXPECT_TRUE(fs::is_empty(cancelled)) << "the cancelled scan's folder is left as it was";
}

TEST(AcquisitionSequencer, StopRequestedBeforeTheAcquisitionDoesNotCancelIt) {
  Station s;
  ASSERT_TRUE(s.arm->connect().ok());
  s.arm->requestStop();  // e.g. Stop pressed while idle, long before this acquisition
  const AcquisitionResult r = s.run();
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  EXPECT_EQ(r.views_recorded, 3);
}

TEST(AcquisitionSequencer, CancelBeforeTheFirstViewMovesNothing) {
  Station s;
  core::CancelFlag progress;
  progress.cancel();
  const AcquisitionResult r = s.run(progress);
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Cancelled);
  EXPECT_TRUE(fs::is_empty(s.out.path()));
  EXPECT_EQ(s.server->snapshot().commands, 6);  // the connect sequence only
}

TEST(AcquisitionSequencer, UnreachablePlanIsRefusedBeforeAnythingMoves) {
  Station s;
  sim::ViewArc too_close;  // 0.25 m: the camera inside the plant's keep-out
  too_close.distance_m = 0.25;
  s.request.plan = planViews(s.config, too_close, s.server->joints());
  ASSERT_FALSE(s.request.plan.allReachable());
  const AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(r.status.error().message.find("View 0 (azimuth -35 deg): keep-out"), std::string::npos)
      << r.status.error().message;
  EXPECT_EQ(s.server->snapshot().commands, 6);
  EXPECT_TRUE(fs::is_empty(s.out.path()));
}

TEST(AcquisitionSequencer, BadPlantIdAndExistingSessionAreRefused) {
  Station s;
  s.request.plant.id = "../escape";
  AcquisitionResult r = s.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(r.status.error().message.find("../escape"), std::string::npos);

  s.request.plant.id = "P1";
  ASSERT_TRUE(s.run().status.ok());
  const auto first = core::readWholeFile(s.out.path() / kSessionId / "session.json");
  r = s.run();  // same id: refused, the first session untouched
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.error().message.find("already exists"), std::string::npos);
  EXPECT_EQ(*core::readWholeFile(s.out.path() / kSessionId / "session.json"), *first);
}

}  // namespace
}  // namespace phenoarm::devices
