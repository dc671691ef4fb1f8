// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include <optional>

#include <QObject>
#include <QString>

#include "core/session.h"
#include "devices/sim/session_simulator.h"
#include "ui/leaf_work.h"

namespace phenoarm::devices {
class MelfaClient;
}

namespace phenoarm::ui {

/// One plant to scan on the simulated station.
struct ScanRequest {
  QString plant_id;  ///< names the session; letters, digits, '.', '_', '-'
  QString batch;
  QString treatment;
  QString out_root;        ///< the folder the session goes into
  std::uint64_t seed = 1;  ///< the simulated plant (its growth stage follows from it)
  int settle_ms = 200;     ///< wait at each view before capturing
  devices::sim::ViewArc arc;  ///< the views (default: the station's three)
  /// The calibration the session records and plans with; empty: the station's (the thesis's
  /// mounting). The simulated camera stays where the simulator mounted it, so a wrong file
  /// shows up as badly merged views, as on the real station.
  std::optional<core::CalibrationInfo> calibration;
  /// Non-empty: the ToF frames are played back from this session instead of rendered.
  QString tof_replay_session;
};

/// The station's devices on their own thread (architecture rule 3: drivers are synchronous,
/// the application owns the threads): the arm through MelfaClient (the controller or
/// melfa-sim), the simulated SR4000 rendering the queue's plant from the pose the arm reports,
/// and the acquisition sequencer. Slots run on the worker's thread (StationController queues
/// them); requestStop() alone may be called from any thread. Signals are queued to the GUI.
class StationWorker : public QObject {
  Q_OBJECT

 public:
  StationWorker();
  ~StationWorker() override;

  /// Connects to the controller at host:port and turns the servo on; emits armConnected()
  /// or armFailed(). A connected arm is shut down first.
  void connectArm(const QString& host, quint16 port, int override_percent = 10);
  /// Servo off, release and close; emits armDisconnected().
  void disconnectArm();
  /// Moves the arm through the planned views around the plant of `request`, records
  /// a session and emits scanFinished(). A stop or cancel during the scan keeps the views
  /// recorded so far in `<id>.partial` (never a session.json), as the sequencer does.
  void scan(const ScanRequest& request);
  /// Stops motion and turns the servo off while no scan runs (during a scan use
  /// requestStop()).
  void stopArm();

  /// Runs a leaf action on a processed session and emits leafWorkFinished(). Locate only plans
  /// (from the arm's joints, or melfa-sim's power-up joints when no arm is connected); Image
  /// and Probe need the arm and put the action's safety volume in force on it for the action
  /// (the station's afterwards). Stop cancels them as it cancels a scan.
  void leafWork(LeafAction action, const LeafRequest& request);

  /// Any thread: makes a running scan stop the arm (servo off) and end Cancelled; a scan
  /// queued but not yet started ends Cancelled before moving.
  void requestStop();
  /// Any thread: forgets an earlier requestStop(), before queuing the next scan.
  void clearStop() { stop_ = false; }

 signals:
  /// The arm is connected, servo on; `robot` is the controller's robot type.
  void armConnected(const QString& robot);
  /// Connecting, or the arm during a scan, failed with `message` (says what to do).
  void armFailed(const QString& message);
  void armDisconnected();
  /// The arm stopped and its servo is off after stopArm() (`error` empty) or failed to.
  void armStopped(const QString& error);
  /// A line for the log panel (device replies, warnings).
  void logged(const QString& line);
  /// `fraction` (0..1) of the scan of `plant_id` is done, now in `stage`.
  void progressed(const QString& plant_id, double fraction, const QString& stage);
  /// The scan of `plant_id` ended: `session_dir` is the complete session, or empty when
  /// `error` says why not (and where the partial views were kept).
  void scanFinished(const QString& plant_id, const QString& session_dir, const QString& error);
  /// A leaf action ended (see LeafOutcome::error).
  void leafWorkFinished(const phenoarm::ui::LeafOutcome& outcome);

 private:
  /// Servo on and no alarm (a Stop turns the servo off): resets the arm when needed.
  core::Status servoReady();
  void locateLeaf(const LeafRequest& request, LeafOutcome& out);
  void imageLeaf(const LeafRequest& request, LeafOutcome& out);
  void probeLeaf(const LeafRequest& request, LeafOutcome& out);

  std::mutex arm_mutex_;  ///< guards arm_ against requestStop() from the GUI thread
  std::unique_ptr<devices::MelfaClient> arm_;
  std::atomic<bool> stop_{false};
};

}  // namespace phenoarm::ui
