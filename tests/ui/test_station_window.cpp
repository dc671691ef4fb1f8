// SPDX-License-Identifier: GPL-3.0-or-later
// The station workflow through the real window under Xvfb: the simulation mode's queue scanned
// with the buttons, the table against traits.json, the database export parsed back, Cancel
// mid-scan and Stop during motion.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <QAction>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>

#include <sstream>

#include <gtest/gtest.h>

#include "core/file_io.h"
#include "core/session.h"
#include "core/trait_store.h"
#include "core/trait_table.h"
#include "core/traits_io.h"
#include "devices/acquisition/acquisition_sequencer.h"
#include "devices/arm/melfa_sim_server.h"
#include "gui_test_support.h"
#include "trait_table_expectations.h"
#include "ui/connection_panel.h"
#include "ui/main_window.h"
#include "ui/plant_queue_model.h"
#include "ui/plant_queue_panel.h"
#include "ui/scan_workflow.h"
#include "ui/simulation_mode.h"
#include "ui/station_settings.h"

namespace phenoarm::ui {
namespace {

/// CPU time this thread has used, in ms.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

namespace fs = std::filesystem;

/// The simulated arm moves this much faster than the real one, so a scan takes about a second.
constexpr double kFastArm = 20;

class StationWindowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
  }

  /// Starts the simulation mode in a fresh window writing under tmp_, and waits until the
  /// connection panel says the devices are ready.
  void startStation(double time_scale) {
    window_ = std::make_unique<MainWindow>();
    window_->setSessionsRoot(test::qpath(sessions()));
    window_->setDatabasePath(test::qpath(database()));
    window_->setSettleMs(0);
    window_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get()));
    QSignalSpy ready(window_->connectionPanel(), &ConnectionPanel::readinessChanged);
    auto started = SimulationMode::start(*window_, time_scale);
    ASSERT_TRUE(started) << started.error().message;
    simulation_ = std::move(*started);
    ASSERT_TRUE(ready.wait(10000)) << "the simulated devices did not become ready";
    ASSERT_TRUE(window_->connectionPanel()->allReady());
    ASSERT_EQ(window_->queuePanel()->model()->rowCount(), 3) << "the demo queue has three plants";
  }

  /// Triggers `action` and waits for the workflow to end; returns its error.
  std::string runToEnd(QAction* action, int timeout_ms = 60000) {
    QSignalSpy finished(window_->workflow(), &ScanWorkflow::finished);
    EXPECT_TRUE(action->isEnabled()) << action->text().toStdString() << " is disabled";
    action->trigger();
    EXPECT_TRUE(window_->workflow()->busy());
    if (!finished.wait(timeout_ms)) return "the workflow did not finish in time";
    return finished.at(0).at(0).toString().toStdString();
  }

  /// Session folders (with session.json) under the sessions root.
  std::vector<fs::path> completeSessions() const {
    std::vector<fs::path> out;
    if (!fs::exists(sessions())) return out;
    for (const auto& e : fs::directory_iterator(sessions()))
      if (fs::exists(e.path() / "session.json")) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  }

  fs::path sessions() const { return tmp_.path() / "sessions"; }
  fs::path database() const { return tmp_.path() / "traits.sqlite"; }

  void TearDown() override {
    window_.reset();  // before the simulator: the arm turns the servo off as it closes
    simulation_.reset();
  }

  test::TempDir tmp_{"station_window"};
  std::unique_ptr<SimulationMode> simulation_;
  std::unique_ptr<MainWindow> window_;
};

TEST_F(StationWindowTest, ScansTheQueueWithTheButtonsAndExportsWhatTheTableShows) {
  ASSERT_NO_FATAL_FAILURE(startStation(kFastArm));
  PlantQueueModel& queue = *window_->queuePanel()->model();
  for (int row = 0; row < 3; ++row) {
    ASSERT_EQ(queue.currentRow(), row);
    EXPECT_EQ(runToEnd(window_->scanAction()), "") << "plant " << row + 1;
    EXPECT_EQ(queue.plantAt(row).status, PlantStatus::Scanned) << queue.plantAt(row).message.toStdString();
    // The plant just scanned is shown, with the table of its traits.json.
    const fs::path dir = queue.plantAt(row).session_dir.toStdString();
    EXPECT_EQ(window_->sessionDir().toStdString(), dir.string());
    test::expectTableMatchesTraitsJson(*window_->traitPanel(), dir);
    if (row < 2) QTest::mouseClick(window_->queuePanel()->nextButton(), Qt::LeftButton);
  }
  EXPECT_EQ(queue.todaysScans(), 3);
  const auto scanned = completeSessions();
  ASSERT_EQ(scanned.size(), 3u);

  // The database export, written as CSV and parsed back, has the rows of the three sessions.
  auto store = core::TraitStore::open(database());
  ASSERT_TRUE(store) << store.error().message;
  auto rows = store->exportRows({});
  ASSERT_TRUE(rows) << rows.error().message;
  std::ostringstream csv;
  core::writeCsv(csv, core::traitTableColumns(), *rows);
  auto parsed = core::parseCsv(csv.str());
  ASSERT_TRUE(parsed) << parsed.error().message;
  std::vector<std::vector<std::string>> expected{core::traitTableColumns()};
  for (const fs::path& dir : scanned) {
    auto manifest = core::readSessionManifest(dir);
    auto traits = core::readTraits(dir);
    ASSERT_TRUE(manifest && traits) << dir;
    EXPECT_EQ(manifest->plant.batch, "demo");
    for (auto& row : core::traitTableRows(*manifest, *traits)) expected.push_back(row);
  }
  EXPECT_GT(expected.size(), 3u + 3u) << "three plant rows and their leaves";
  EXPECT_EQ(*parsed, expected);

  // Reprocessing the session shown replaces its rows, never adds any.
  const auto before = store->sessionCount();
  EXPECT_EQ(runToEnd(window_->processAction()), "");
  EXPECT_EQ(*store->sessionCount(), *before);
}

TEST_F(StationWindowTest, AppliedSettingsShapeTheNextScanAndItsProcessing) {
  ASSERT_NO_FATAL_FAILURE(startStation(kFastArm));
  StationSettings settings = window_->settings();
  settings.view_count = 4;  // the default is 3 (two views 70 deg apart: the joint path crosses the keep-out)
  settings.pipeline.segmentation.method = core::SegmentationMethod::Thesis;
  settings.sessions_folder = test::qpath(sessions());
  settings.trait_database = test::qpath(database());
  settings.settle_ms = 0;
  ASSERT_TRUE(window_->applySettings(settings));
  EXPECT_EQ(runToEnd(window_->scanAction()), "");
  const auto scanned = completeSessions();
  ASSERT_EQ(scanned.size(), 1u);
  auto manifest = core::readSessionManifest(scanned.front());
  ASSERT_TRUE(manifest) << manifest.error().message;
  EXPECT_EQ(manifest->views.size(), 4u);
  auto traits = core::readTraits(scanned.front());
  ASSERT_TRUE(traits) << traits.error().message;
  EXPECT_EQ(traits->parameters.at("segmentation").at("method"), "thesis");

  // A calibration file that cannot be read is refused and said so.
  settings.calibration_file = test::qpath(tmp_.path() / "missing.calibration.json");
  EXPECT_FALSE(window_->applySettings(settings));
  EXPECT_TRUE(window_->lastError().contains(QStringLiteral("calibration"))) << window_->lastError().toStdString();
}

TEST_F(StationWindowTest, CancelMidScanKeepsNoPartialSessionAndTheNextScanWorks) {
  ASSERT_NO_FATAL_FAILURE(startStation(kFastArm));
  QSignalSpy finished(window_->workflow(), &ScanWorkflow::finished);
  // Cancel once the first view was recorded, while the arm heads for the second.
  bool cancelled = false;
  QObject::connect(window_->workflow(), &ScanWorkflow::progressed, window_.get(),
                   [&](double fraction, const QString&) {
                     if (!cancelled && fraction > 0.34) {
                       cancelled = true;
                       window_->cancelAction()->trigger();
                     }
                   });
  window_->scanAction()->trigger();
  ASSERT_TRUE(finished.wait(60000));
  ASSERT_TRUE(cancelled);
  EXPECT_NE(finished.at(0).at(0).toString(), QString()) << "a cancelled scan reports why";
  EXPECT_TRUE(completeSessions().empty()) << "no session may be made of a cancelled scan";
  const PlantQueueModel& queue = *window_->queuePanel()->model();
  EXPECT_EQ(queue.plantAt(0).status, PlantStatus::Failed);
  EXPECT_TRUE(queue.plantAt(0).session_dir.isEmpty());
  // What was recorded is kept, marked incomplete, for the operator to look at.
  int partial = 0;
  for (const auto& e : fs::directory_iterator(sessions()))
    partial += fs::exists(e.path() / devices::kIncompleteMarker) ? 1 : 0;
  EXPECT_EQ(partial, 1);
  EXPECT_FALSE(fs::exists(database()) && *core::TraitStore::open(database())->sessionCount() > 0);

  // Consistent state: the buttons are back and the same plant scans cleanly.
  EXPECT_FALSE(window_->workflow()->busy());
  EXPECT_EQ(runToEnd(window_->scanAction()), "");
  EXPECT_EQ(completeSessions().size(), 1u);
  EXPECT_EQ(queue.plantAt(0).status, PlantStatus::Scanned);
}

TEST_F(StationWindowTest, StopDuringMotionTurnsTheServoOffInTheSimulator) {
  ASSERT_NO_FATAL_FAILURE(startStation(1.0));  // real speed: the moves last seconds
  QSignalSpy finished(window_->workflow(), &ScanWorkflow::finished);
  window_->scanAction()->trigger();
  QElapsedTimer waited;
  waited.start();
  while (!simulation_->server().snapshot().moving && waited.elapsed() < 20000) QTest::qWait(10);
  ASSERT_TRUE(simulation_->server().snapshot().moving) << "the arm never moved";
  EXPECT_TRUE(window_->stopAction()->isEnabled());
  window_->stopAction()->trigger();
  ASSERT_TRUE(finished.wait(20000));
  const auto state = simulation_->server().snapshot();
  EXPECT_FALSE(state.servo_on) << "Stop must turn the servo off";
  EXPECT_FALSE(state.moving);
  EXPECT_TRUE(completeSessions().empty());
}

TEST_F(StationWindowTest, EventLoopStaysResponsiveDuringARealSpeedScan) {
  ASSERT_NO_FATAL_FAILURE(startStation(1.0));
  // A 10 ms timer on the GUI thread: the longest gap between its ticks is the worst wait a
  // click would see. A GUI thread waiting on a move would show a gap of seconds.
  QElapsedTimer clock;
  qint64 last = -1;
  qint64 worst = 0;
  qint64 worst_at = 0;
  // The GUI thread's own CPU time across the worst gap: near the gap, the GUI thread was
  // working; far below it, it was waiting for the CPU or the X server.
  double last_cpu_ms = 0;
  double worst_cpu_ms = 0;
  double busiest_ms = 0;  // the GUI thread's longest own work between two ticks
  QTimer tick;
  tick.setInterval(10);
  QObject::connect(&tick, &QTimer::timeout, [&] {
    const qint64 now = clock.elapsed();
    const double cpu_ms = threadCpuMs();
    if (last >= 0 && now - last > worst) {
      worst = now - last;
      worst_at = now;
      worst_cpu_ms = cpu_ms - last_cpu_ms;
    }
    if (last >= 0) busiest_ms = std::max(busiest_ms, cpu_ms - last_cpu_ms);
    last = now;
    last_cpu_ms = cpu_ms;
  });
  // When the steps ended, to tell which one the worst gap follows.
  qint64 acquired_at = -1, computed_at = -1;
  QObject::connect(window_->workflow(), &ScanWorkflow::sessionAcquired, [&] { acquired_at = clock.elapsed(); });
  QObject::connect(window_->workflow(), &ScanWorkflow::parametersComputed, [&] { computed_at = clock.elapsed(); });
  clock.start();
  tick.start();
  EXPECT_EQ(runToEnd(window_->scanAction(), 120000), "");
  tick.stop();
  std::printf("event loop during a real-speed scan (%lld ms): worst gap %lld ms ending at %lld ms, "
              "GUI thread busy %.1f ms of it; the GUI thread's longest own work between two ticks %.1f ms "
              "(session acquired at %lld ms, parameters computed at %lld ms)\n",
              static_cast<long long>(clock.elapsed()), static_cast<long long>(worst),
              static_cast<long long>(worst_at), worst_cpu_ms, busiest_ms, static_cast<long long>(acquired_at),
              static_cast<long long>(computed_at));
  // Moves last seconds at real speed: a gap of a second means the GUI waited on a device.
  // (The 100 ms target is measured and printed, not asserted: Xvfb's software renderer on a
  // loaded CI machine draws slowly.)
  EXPECT_LT(worst, 1000);
}

}  // namespace
}  // namespace phenoarm::ui
