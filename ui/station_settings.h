// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>

#include "calibration/calibration_store.h"
#include "core/pipeline.h"
#include "core/result.h"
#include "devices/sim/session_simulator.h"

class QSettings;

namespace phenoarm::ui {

/// Backend names, as `phenoarm-cli acquire` and the session manifests spell them.
inline const QString kArmBackendTcp = QStringLiteral("tcp");  ///< the controller or melfa-sim
inline const QString kBackendSim = QStringLiteral("sim");
inline const QString kBackendReplay = QStringLiteral("replay");
inline const QString kDslrBackendGphoto2 = QStringLiteral("gphoto2");

/// Limits of the view plan and of the pipeline knobs the settings dialog edits. Loading and
/// validate() apply them; the dialog's spin boxes use them as their ranges.
struct StationSettingsLimits {
  static constexpr int kMinViews = 1, kMaxViews = 12;  ///< as `phenoarm-cli acquire --views`
  static constexpr double kMinDistanceM = 0.1, kMaxDistanceM = 2.0;
  static constexpr double kMinElevationDeg = -30.0, kMaxElevationDeg = 90.0;
  static constexpr int kMinSettleMs = 0, kMaxSettleMs = 60000;
  /// 30 % is the safety config's highest OVRD (devices::SafetyConfig::max_override_percent).
  static constexpr int kMinSpeedPercent = 1, kMaxSpeedPercent = 30;
  static constexpr int kMinPort = 1, kMaxPort = 65535;
  static constexpr int kMinOutlierK = 1, kMaxOutlierK = 100;
  static constexpr double kMinOutlierBeta = 0.1, kMaxOutlierBeta = 5.0;
  static constexpr double kMinConfidence = 0.0, kMaxConfidence = 1.0;
  /// Euclidean clustering linkage: below 1 mm every SR4000 pixel (3 mm at 0.7 m) is its own
  /// cluster, above 50 mm neighbouring leaves merge.
  static constexpr double kMinClusterToleranceM = 0.001, kMaxClusterToleranceM = 0.05;
};

/// Everything the station's settings dialog edits, with the defaults a fresh install uses
/// (the simulator on this machine, the thesis's mounting and view plan, the benchmark's
/// pipeline). A plain value: compare, copy and store it freely.
struct StationSettings {
  // Devices.
  QString arm_backend = kArmBackendTcp;  ///< "tcp" only: melfa-sim speaks the same protocol
  QString arm_host = QStringLiteral("127.0.0.1");
  int arm_port = 10001;                ///< the first R-protocol port, 1..65535
  QString tof_backend = kBackendSim;   ///< "sim" or "replay"
  QString tof_replay_session;          ///< replay: a recorded session folder (session.json)
  QString dslr_backend = kBackendSim;  ///< "sim", "gphoto2" or "replay"
  QString dslr_gphoto2_model;          ///< gphoto2: e.g. "Canon EOS 6D"; empty = autodetect
  QString dslr_gphoto2_port;           ///< gphoto2: e.g. "usb:001,005"; empty = autodetect
  QString dslr_replay_folder;          ///< replay: a folder of PNG/JPEG/TIFF images
  /// The leaf diagnosis model (phenoarm-cli train's MODEL.json); empty = the built-in model,
  /// trained on the simulated DSLR's leaves (right for the simulation, not for real plants).
  QString diagnosis_model;

  // Storage; empty = the built-in defaults beside core::defaultTraitDatabasePath().
  QString sessions_folder;  ///< where scans are written (created when missing)
  QString trait_database;   ///< the SQLite trait database file, or a postgresql:// server URI

  // Calibration.
  /// A phenoarm.calibration/1 file (calib::readCalibrationFile); empty = the thesis's
  /// dimension-method mounting (calib::dimensionMethodDefaults()).
  QString calibration_file;

  // View plan (the arc around the plant; azimuths from devices::spreadAzimuths).
  /// The simulator's default arc (5 over 70 degrees; the thesis took 3).
  int view_count = static_cast<int>(devices::sim::ViewArc{}.azimuths_deg.size());
  double distance_m = 0.7;          ///< camera to the look-at point
  double elevation_deg = 40.0;      ///< above the horizontal
  int settle_ms = 200;              ///< wait at each view before capturing
  int speed_override_percent = 10;  ///< the controller's OVRD while scanning

  /// The whole pipeline; the dialog edits a few knobs (segmentation method, flying-pixel
  /// and statistical outlier removal, ICP refinement, clustering tolerance) and every other
  /// field keeps what it holds.
  core::PipelineParams pipeline;
};

/// Reads the settings from `store` (the groups devices/, storage/, calibration/, view_plan/,
/// pipeline/). A missing key gives its default; a malformed or out-of-range value gives its
/// default and one line in `warnings` (when given) naming the key, the value and what was
/// used instead. Pipeline keys mirror core::pipelineParamsToJson
/// ("pipeline/statistical_outliers/k"); unknown pipeline keys are ignored with a warning. Never
/// fails. GUI thread (QSettings).
StationSettings loadStationSettings(QSettings& store, QStringList* warnings = nullptr);

/// Writes every field of `settings` to `store` (replacing the pipeline group, so no stale
/// pipeline key survives) and syncs it. Problems writing show in store.status().
void saveStationSettings(QSettings& store, const StationSettings& settings);

/// What is wrong with `settings`, one sentence per problem that says what to fix (empty:
/// nothing): unknown backends, an empty host, values out of range, a replay folder that is
/// missing or holds no session/images, gphoto2 in a build without it, a calibration file
/// that is missing or does not parse, a sessions folder or database path of the wrong kind.
/// Reads the files it names (cheap: manifests and the calibration JSON).
QStringList validate(const StationSettings& settings);

/// True when `a` and `b` run the pipeline differently (any field of `pipeline`, compared as
/// core::pipelineParamsToJson writes it), i.e. a processed session would come out different.
bool pipelineChanged(const StationSettings& a, const StationSettings& b);

/// The calibration in force: the file's, or calib::dimensionMethodDefaults() when
/// calibration_file is empty. Fails as calib::readCalibrationFile does.
core::Result<calib::CalibrationSet> calibrationInForce(const StationSettings& settings);

/// The view arc of the plan: distance, elevation and view_count azimuths spread over the
/// thesis's 70 degrees (devices::spreadAzimuths); the look-at height keeps its default.
devices::sim::ViewArc viewArc(const StationSettings& settings);

/// sessions_folder, or `<folder of core::defaultTraitDatabasePath()>/sessions`, or
/// ~/phenoarm-sessions when that has no place (as the main window defaults).
QString effectiveSessionsFolder(const StationSettings& settings);

/// trait_database, or core::defaultTraitDatabasePath(); empty when that has no place.
QString effectiveTraitDatabase(const StationSettings& settings);

}  // namespace phenoarm::ui
