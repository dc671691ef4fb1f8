// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/station_settings.h"

#include <cmath>
#include <functional>
#include <limits>

#include <QDir>
#include <QFileInfo>
#include <QSettings>

#include "core/diagnosis_model_json.h"
#include "core/session.h"
#include "core/trait_store.h"
#include "devices/acquisition/view_planner.h"
#include "devices/dslr/gphoto2_dslr.h"
#include "devices/dslr/replay_dslr.h"

namespace phenoarm::ui {
namespace {

using Limits = StationSettingsLimits;

// QSettings keys of the fields outside the pipeline group.
const QString kArmBackendKey = QStringLiteral("devices/arm_backend");
const QString kArmHostKey = QStringLiteral("devices/arm_host");
const QString kArmPortKey = QStringLiteral("devices/arm_port");
const QString kTofBackendKey = QStringLiteral("devices/tof_backend");
const QString kTofReplayKey = QStringLiteral("devices/tof_replay_session");
const QString kDslrBackendKey = QStringLiteral("devices/dslr_backend");
const QString kDslrModelKey = QStringLiteral("devices/dslr_gphoto2_model");
const QString kDslrPortKey = QStringLiteral("devices/dslr_gphoto2_port");
const QString kDslrReplayKey = QStringLiteral("devices/dslr_replay_folder");
const QString kDiagnosisModelKey = QStringLiteral("diagnosis/model");
const QString kSessionsKey = QStringLiteral("storage/sessions_folder");
const QString kDatabaseKey = QStringLiteral("storage/trait_database");
const QString kCalibrationKey = QStringLiteral("calibration/file");
const QString kViewsKey = QStringLiteral("view_plan/views");
const QString kDistanceKey = QStringLiteral("view_plan/distance_m");
const QString kElevationKey = QStringLiteral("view_plan/elevation_deg");
const QString kSettleKey = QStringLiteral("view_plan/settle_ms");
const QString kSpeedKey = QStringLiteral("view_plan/speed_override_percent");
const QString kPipelineGroup = QStringLiteral("pipeline");

const QStringList kTofBackends{kBackendSim, kBackendReplay};
const QStringList kDslrBackends{kBackendSim, kDslrBackendGphoto2, kBackendReplay};

/// Collects warnings when the caller asked for them.
struct Warn {
  QStringList* out;
  void operator()(const QString& line) const {
    if (out) out->push_back(line);
  }
};

/// A stored value as text. An INI value with an unquoted comma (typed by hand) reads as a
/// list; joined again it is what was typed.
QString text(const QVariant& value) {
  if (value.typeId() == QMetaType::QStringList)
    return value.toStringList().join(QStringLiteral(", "));
  return value.toString();
}

QString shown(const QVariant& value) {
  return QStringLiteral("\"%1\"").arg(text(value));
}

QString readString(QSettings& store, const QString& key, const QString& fallback) {
  return store.contains(key) ? text(store.value(key)).trimmed() : fallback;
}

QString readChoice(QSettings& store, const QString& key, const QString& fallback,
                   const QStringList& choices, const Warn& warn) {
  if (!store.contains(key)) return fallback;
  const QString value = text(store.value(key)).trimmed().toLower();
  if (choices.contains(value)) return value;
  warn(QStringLiteral("%1: %2 is not one of %3; using %4")
           .arg(key, shown(store.value(key)), choices.join(QStringLiteral(", ")), fallback));
  return fallback;
}

int readInt(QSettings& store, const QString& key, int fallback, int lo, int hi, const Warn& warn) {
  if (!store.contains(key)) return fallback;
  bool ok = false;
  const qlonglong value = text(store.value(key)).trimmed().toLongLong(&ok);
  if (ok && value >= lo && value <= hi) return static_cast<int>(value);
  warn(QStringLiteral("%1: %2 is not a whole number in %3..%4; using %5")
           .arg(key, shown(store.value(key)))
           .arg(lo)
           .arg(hi)
           .arg(fallback));
  return fallback;
}

double readDouble(QSettings& store, const QString& key, double fallback, double lo, double hi,
                  const Warn& warn) {
  if (!store.contains(key)) return fallback;
  bool ok = false;
  const double value = text(store.value(key)).trimmed().toDouble(&ok);
  if (ok && std::isfinite(value) && value >= lo && value <= hi) return value;
  warn(QStringLiteral("%1: %2 is not a number in %3..%4; using %5")
           .arg(key, shown(store.value(key)))
           .arg(lo)
           .arg(hi)
           .arg(fallback));
  return fallback;
}

/// Visits every leaf (number, bool, string) of a pipelineParamsToJson object with its
/// slash-joined path ("statistical_outliers/k"). The generated JSON has no arrays.
void forEachLeaf(nlohmann::json& node, const QString& path,
                 const std::function<void(const QString&, nlohmann::json&)>& visit) {
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const QString name = QString::fromStdString(it.key());
      forEachLeaf(it.value(), path.isEmpty() ? name : path + QLatin1Char('/') + name, visit);
    }
  } else {
    visit(path, node);
  }
}

/// `text` as a value of the JSON type of `like`; false when it is not one.
bool parseLeaf(const QString& raw, const nlohmann::json& like, nlohmann::json& out) {
  const QString text = raw.trimmed();
  bool ok = false;
  if (like.is_boolean()) {
    const QString t = text.toLower();
    if (t == QLatin1String("true") || t == QLatin1String("1"))
      out = true;
    else if (t == QLatin1String("false") || t == QLatin1String("0"))
      out = false;
    else
      return false;
    return true;
  }
  if (like.is_number_unsigned()) {
    const qulonglong v = text.toULongLong(&ok);
    if (ok) out = static_cast<std::uint64_t>(v);
    return ok;
  }
  if (like.is_number_integer()) {  // the Params structs' `int` fields
    const qlonglong v = text.toLongLong(&ok);
    ok = ok && v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
    if (ok) out = static_cast<std::int64_t>(v);
    return ok;
  }
  if (like.is_number_float()) {
    const double v = text.toDouble(&ok);
    ok = ok && std::isfinite(v);
    if (ok) out = v;
    return ok;
  }
  if (like.is_string()) {
    out = text.toStdString();
    return true;
  }
  return false;
}

/// An enum name is valid when it survives a round trip: nlohmann maps unknown names to the
/// first enumerator silently, so compare what comes back.
bool enumNameValid(const nlohmann::json& defaults, const QString& path,
                   const nlohmann::json& value) {
  nlohmann::json probe = defaults;
  const auto pointer = nlohmann::json::json_pointer("/" + path.toStdString());
  probe[pointer] = value;
  return core::pipelineParamsToJson(core::pipelineParamsFromJson(probe))[pointer] == value;
}

core::PipelineParams readPipeline(QSettings& store, const Warn& warn) {
  const core::PipelineParams defaults;
  const nlohmann::json default_json = core::pipelineParamsToJson(defaults);
  nlohmann::json j = default_json;
  QStringList known;
  forEachLeaf(j, QString(), [&](const QString& path, nlohmann::json& leaf) {
    const QString key = kPipelineGroup + QLatin1Char('/') + path;
    known.push_back(key);
    if (!store.contains(key)) return;
    nlohmann::json value;
    const bool ok = parseLeaf(text(store.value(key)), leaf, value) &&
                    (!leaf.is_string() || enumNameValid(default_json, path, value));
    if (ok) {
      leaf = value;
    } else {
      warn(QStringLiteral("%1: %2 is not a valid %3; using the default %4")
               .arg(key, shown(store.value(key)),
                    leaf.is_string() ? QStringLiteral("name") : QStringLiteral("value"),
                    QString::fromStdString(leaf.dump())));
    }
  });
  store.beginGroup(kPipelineGroup);
  const QStringList stored = store.allKeys();
  store.endGroup();
  for (const QString& k : stored) {
    const QString key = kPipelineGroup + QLatin1Char('/') + k;
    if (!known.contains(key))
      warn(QStringLiteral("%1: not a pipeline parameter of this phenoarm; ignored").arg(key));
  }
  core::PipelineParams params = core::pipelineParamsFromJson(j);  // types checked above: no throw

  // The knobs the dialog edits have ranges; a value outside goes back to its default.
  auto range = [&](auto& field, auto fallback, double lo, double hi, const char* key) {
    if (field >= lo && field <= hi) return;
    warn(QStringLiteral("pipeline/%1: %2 is outside %3..%4; using %5")
             .arg(QLatin1String(key))
             .arg(static_cast<double>(field))
             .arg(lo)
             .arg(hi)
             .arg(static_cast<double>(fallback)));
    field = fallback;
  };
  range(params.statistical_outliers.k, defaults.statistical_outliers.k, Limits::kMinOutlierK,
        Limits::kMaxOutlierK, "statistical_outliers/k");
  range(params.statistical_outliers.std_multiplier, defaults.statistical_outliers.std_multiplier,
        Limits::kMinOutlierBeta, Limits::kMaxOutlierBeta, "statistical_outliers/std_multiplier");
  range(params.flying_pixels.min_confidence, defaults.flying_pixels.min_confidence,
        Limits::kMinConfidence, Limits::kMaxConfidence, "flying_pixels/min_confidence");
  range(params.segmentation.cluster_tolerance_m, defaults.segmentation.cluster_tolerance_m,
        Limits::kMinClusterToleranceM, Limits::kMaxClusterToleranceM,
        "segmentation/cluster_tolerance_m");
  return params;
}

void writePipeline(QSettings& store, const core::PipelineParams& params) {
  store.remove(kPipelineGroup);
  nlohmann::json j = core::pipelineParamsToJson(params);
  forEachLeaf(j, QString(), [&](const QString& path, nlohmann::json& leaf) {
    const QString key = kPipelineGroup + QLatin1Char('/') + path;
    if (leaf.is_boolean())
      store.setValue(key, leaf.get<bool>());
    else if (leaf.is_number_unsigned())
      store.setValue(key, static_cast<qulonglong>(leaf.get<std::uint64_t>()));
    else if (leaf.is_number_integer())
      store.setValue(key, static_cast<qlonglong>(leaf.get<std::int64_t>()));
    else if (leaf.is_number_float())
      store.setValue(key, leaf.get<double>());
    else if (leaf.is_string())
      store.setValue(key, QString::fromStdString(leaf.get<std::string>()));
  });
}

template <typename T>
bool inRange(T value, double lo, double hi) {
  return std::isfinite(static_cast<double>(value)) && value >= lo && value <= hi;
}

}  // namespace

StationSettings loadStationSettings(QSettings& store, QStringList* warnings) {
  const Warn warn{warnings};
  const StationSettings d;
  StationSettings s;
  s.arm_backend = readChoice(store, kArmBackendKey, d.arm_backend, {kArmBackendTcp}, warn);
  s.arm_host = readString(store, kArmHostKey, d.arm_host);
  if (s.arm_host.isEmpty()) {
    warn(QStringLiteral("%1: empty; using %2").arg(kArmHostKey, d.arm_host));
    s.arm_host = d.arm_host;
  }
  s.arm_port = readInt(store, kArmPortKey, d.arm_port, Limits::kMinPort, Limits::kMaxPort, warn);
  s.tof_backend = readChoice(store, kTofBackendKey, d.tof_backend, kTofBackends, warn);
  s.tof_replay_session = readString(store, kTofReplayKey, d.tof_replay_session);
  s.dslr_backend = readChoice(store, kDslrBackendKey, d.dslr_backend, kDslrBackends, warn);
  s.dslr_gphoto2_model = readString(store, kDslrModelKey, d.dslr_gphoto2_model);
  s.dslr_gphoto2_port = readString(store, kDslrPortKey, d.dslr_gphoto2_port);
  s.dslr_replay_folder = readString(store, kDslrReplayKey, d.dslr_replay_folder);
  s.diagnosis_model = readString(store, kDiagnosisModelKey, d.diagnosis_model);
  s.sessions_folder = readString(store, kSessionsKey, d.sessions_folder);
  s.trait_database = readString(store, kDatabaseKey, d.trait_database);
  s.calibration_file = readString(store, kCalibrationKey, d.calibration_file);
  s.view_count =
      readInt(store, kViewsKey, d.view_count, Limits::kMinViews, Limits::kMaxViews, warn);
  s.distance_m = readDouble(store, kDistanceKey, d.distance_m, Limits::kMinDistanceM,
                            Limits::kMaxDistanceM, warn);
  s.elevation_deg = readDouble(store, kElevationKey, d.elevation_deg, Limits::kMinElevationDeg,
                               Limits::kMaxElevationDeg, warn);
  s.settle_ms =
      readInt(store, kSettleKey, d.settle_ms, Limits::kMinSettleMs, Limits::kMaxSettleMs, warn);
  s.speed_override_percent = readInt(store, kSpeedKey, d.speed_override_percent,
                                     Limits::kMinSpeedPercent, Limits::kMaxSpeedPercent, warn);
  s.pipeline = readPipeline(store, warn);
  return s;
}

void saveStationSettings(QSettings& store, const StationSettings& s) {
  store.setValue(kArmBackendKey, s.arm_backend);
  store.setValue(kArmHostKey, s.arm_host);
  store.setValue(kArmPortKey, s.arm_port);
  store.setValue(kTofBackendKey, s.tof_backend);
  store.setValue(kTofReplayKey, s.tof_replay_session);
  store.setValue(kDslrBackendKey, s.dslr_backend);
  store.setValue(kDslrModelKey, s.dslr_gphoto2_model);
  store.setValue(kDslrPortKey, s.dslr_gphoto2_port);
  store.setValue(kDslrReplayKey, s.dslr_replay_folder);
  store.setValue(kDiagnosisModelKey, s.diagnosis_model);
  store.setValue(kSessionsKey, s.sessions_folder);
  store.setValue(kDatabaseKey, s.trait_database);
  store.setValue(kCalibrationKey, s.calibration_file);
  store.setValue(kViewsKey, s.view_count);
  store.setValue(kDistanceKey, s.distance_m);
  store.setValue(kElevationKey, s.elevation_deg);
  store.setValue(kSettleKey, s.settle_ms);
  store.setValue(kSpeedKey, s.speed_override_percent);
  writePipeline(store, s.pipeline);
  store.sync();
}

QStringList validate(const StationSettings& s) {
  QStringList problems;
  if (s.arm_backend != kArmBackendTcp)
    problems << QStringLiteral(
                    "Arm backend \"%1\" is unknown: use tcp (the controller or melfa-sim).")
                    .arg(s.arm_backend);
  if (s.arm_host.trimmed().isEmpty())
    problems << QStringLiteral(
        "Enter the controller's host name or address (127.0.0.1 for melfa-sim "
        "on this computer).");
  if (!inRange(s.arm_port, Limits::kMinPort, Limits::kMaxPort))
    problems << QStringLiteral(
                    "Controller port %1 is not 1..65535 (the R protocol's first port is 10001).")
                    .arg(s.arm_port);

  if (!kTofBackends.contains(s.tof_backend)) {
    problems << QStringLiteral("ToF backend \"%1\" is unknown: choose sim or replay.")
                    .arg(s.tof_backend);
  } else if (s.tof_backend == kBackendReplay) {
    if (s.tof_replay_session.trimmed().isEmpty()) {
      problems << QStringLiteral(
          "ToF replay needs a recorded session: choose its folder (the one "
          "holding session.json) or switch the ToF camera to sim.");
    } else if (!QDir(s.tof_replay_session).exists()) {
      problems << QStringLiteral(
                      "The ToF replay session folder %1 does not exist: choose a recorded "
                      "session folder.")
                      .arg(s.tof_replay_session);
    } else if (auto manifest = core::readSessionManifest(s.tof_replay_session.toStdString());
               !manifest) {
      problems << QStringLiteral(
                      "The ToF replay folder is not a readable session (%1): choose the "
                      "folder that holds session.json.")
                      .arg(QString::fromStdString(manifest.error().message));
    }
  }

  if (!kDslrBackends.contains(s.dslr_backend)) {
    problems << QStringLiteral("DSLR backend \"%1\" is unknown: choose sim, gphoto2 or replay.")
                    .arg(s.dslr_backend);
  } else if (s.dslr_backend == kDslrBackendGphoto2 && !devices::Gphoto2Dslr::available()) {
    problems << QStringLiteral(
        "This build has no gphoto2 backend: install libgphoto2-dev and rebuild, "
        "or choose the sim or replay DSLR.");
  } else if (s.dslr_backend == kBackendReplay) {
    if (s.dslr_replay_folder.trimmed().isEmpty()) {
      problems << QStringLiteral(
          "DSLR replay needs a folder of images: choose it or switch the DSLR to sim.");
    } else if (auto replay = devices::ReplayDslr::open(s.dslr_replay_folder.toStdString());
               !replay) {
      problems << QStringLiteral(
                      "DSLR replay folder: %1; choose a folder of PNG, JPEG or TIFF images.")
                      .arg(QString::fromStdString(replay.error().message));
    }
  }

  if (!s.diagnosis_model.trimmed().isEmpty()) {
    if (auto model = core::loadDiagnosisModel(s.diagnosis_model.toStdString()); !model)
      problems << QStringLiteral(
                      "Diagnosis model: %1. Choose a model written by 'phenoarm-cli train', or "
                      "clear the field for the built-in simulation model.")
                      .arg(QString::fromStdString(model.error().message));
  }

  if (!s.sessions_folder.trimmed().isEmpty() && QFileInfo::exists(s.sessions_folder) &&
      !QFileInfo(s.sessions_folder).isDir())
    problems << QStringLiteral(
                    "The sessions folder %1 is a file: choose a folder, or clear the field "
                    "for the default.")
                    .arg(s.sessions_folder);
  if (!s.trait_database.trimmed().isEmpty() && QFileInfo(s.trait_database).isDir())
    problems << QStringLiteral(
                    "The trait database %1 is a folder: name a file (e.g. traits.sqlite) or "
                    "clear the field for the default.")
                    .arg(s.trait_database);

  if (!s.calibration_file.trimmed().isEmpty()) {
    if (auto calibration = calib::readCalibrationFile(s.calibration_file.toStdString());
        !calibration)
      problems << QStringLiteral(
                      "Calibration file: %1. Choose another file, or clear the field to use "
                      "the thesis's dimension-method mounting.")
                      .arg(QString::fromStdString(calibration.error().message));
  }

  if (!inRange(s.view_count, Limits::kMinViews, Limits::kMaxViews))
    problems << QStringLiteral("Views: %1 is not 1..12.").arg(s.view_count);
  if (!inRange(s.distance_m, Limits::kMinDistanceM, Limits::kMaxDistanceM))
    problems << QStringLiteral("Distance: %1 m is not 0.1..2.0 m.").arg(s.distance_m);
  if (!inRange(s.elevation_deg, Limits::kMinElevationDeg, Limits::kMaxElevationDeg))
    problems
        << QStringLiteral("Elevation: %1 degrees is not -30..90 degrees.").arg(s.elevation_deg);
  if (!inRange(s.settle_ms, Limits::kMinSettleMs, Limits::kMaxSettleMs))
    problems << QStringLiteral("Settle time: %1 ms is not 0..60000 ms.").arg(s.settle_ms);
  if (!inRange(s.speed_override_percent, Limits::kMinSpeedPercent, Limits::kMaxSpeedPercent))
    problems << QStringLiteral("Speed override: %1 % is not 1..30 % (the station's safety limit).")
                    .arg(s.speed_override_percent);

  const core::PipelineParams& p = s.pipeline;
  if (!inRange(p.statistical_outliers.k, Limits::kMinOutlierK, Limits::kMaxOutlierK))
    problems
        << QStringLiteral("Outlier neighbours k: %1 is not 1..100.").arg(p.statistical_outliers.k);
  if (!inRange(p.statistical_outliers.std_multiplier, Limits::kMinOutlierBeta,
               Limits::kMaxOutlierBeta))
    problems << QStringLiteral("Outlier beta: %1 is not 0.1..5.")
                    .arg(p.statistical_outliers.std_multiplier);
  if (!inRange(p.flying_pixels.min_confidence, Limits::kMinConfidence, Limits::kMaxConfidence))
    problems << QStringLiteral("Flying-pixel minimum confidence: %1 is not 0..1.")
                    .arg(p.flying_pixels.min_confidence);
  if (!inRange(p.segmentation.cluster_tolerance_m, Limits::kMinClusterToleranceM,
               Limits::kMaxClusterToleranceM))
    problems << QStringLiteral("Cluster tolerance: %1 mm is not 1..50 mm.")
                    .arg(p.segmentation.cluster_tolerance_m * 1e3);
  return problems;
}

bool pipelineChanged(const StationSettings& a, const StationSettings& b) {
  return core::pipelineParamsToJson(a.pipeline) != core::pipelineParamsToJson(b.pipeline);
}

core::Result<calib::CalibrationSet> calibrationInForce(const StationSettings& s) {
  if (s.calibration_file.trimmed().isEmpty()) return calib::dimensionMethodDefaults();
  return calib::readCalibrationFile(s.calibration_file.toStdString());
}

devices::sim::ViewArc viewArc(const StationSettings& s) {
  devices::sim::ViewArc arc;
  arc.distance_m = s.distance_m;
  arc.elevation_deg = s.elevation_deg;
  arc.azimuths_deg = devices::spreadAzimuths(s.view_count);
  return arc;
}

QString effectiveSessionsFolder(const StationSettings& s) {
  if (!s.sessions_folder.trimmed().isEmpty()) return s.sessions_folder;
  if (auto database = core::defaultTraitDatabasePath())
    return QString::fromStdString((database->parent_path() / "sessions").string());
  return QDir::home().filePath(QStringLiteral("phenoarm-sessions"));
}

QString effectiveTraitDatabase(const StationSettings& s) {
  if (!s.trait_database.trimmed().isEmpty()) return s.trait_database;
  if (auto database = core::defaultTraitDatabasePath())
    return QString::fromStdString(database->string());
  return {};
}

}  // namespace phenoarm::ui
