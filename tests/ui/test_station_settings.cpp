// SPDX-License-Identifier: GPL-3.0-or-later
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include <QImage>
#include <QFile>
#include <QSettings>

#include "calibration/calibration_store.h"
#include "core/trait_store.h"
#include "devices/dslr/gphoto2_dslr.h"
#include "tests/ui/gui_test_support.h"
#include "ui/station_settings.h"

namespace phenoarm::ui {
namespace {

using phenoarm::testing::TempDir;

QString qpath(const std::filesystem::path& p) {
  return QString::fromStdString(p.string());
}

/// An INI settings file in a fresh temporary folder.
struct IniFile {
  TempDir dir{"station_settings"};
  QString path = qpath(dir.path() / "phenoarm.ini");
  std::unique_ptr<QSettings> open() const {
    return std::make_unique<QSettings>(path, QSettings::IniFormat);
  }
};

/// Every field different from its default (the pipeline: a few knobs the dialog edits and a
/// few it does not).
StationSettings everyFieldChanged() {
  StationSettings s;
  s.arm_backend = kArmBackendTcp;  // the only backend: cannot differ
  s.arm_host = QStringLiteral("192.168.0.20");
  s.arm_port = 10002;
  s.tof_backend = kBackendReplay;
  s.tof_replay_session = QStringLiteral("/data/sessions/2026-12-14T10-00-00Z_P001");
  s.dslr_backend = kDslrBackendGphoto2;
  s.dslr_gphoto2_model = QStringLiteral("Canon EOS 6D");
  s.dslr_gphoto2_port = QStringLiteral("usb:001,005");
  s.dslr_replay_folder = QStringLiteral("/data/images, with a comma");
  s.diagnosis_model = QStringLiteral("/data/models/lab 2026.json");
  s.sessions_folder = QStringLiteral("/data/sessions");
  s.trait_database = QStringLiteral("/data/traits.sqlite");
  s.calibration_file = QStringLiteral("/data/calibration.json");
  s.view_count = 7;
  s.distance_m = 0.85;
  s.elevation_deg = 27.5;
  s.settle_ms = 450;
  s.speed_override_percent = 25;
  s.pipeline.segmentation.method = core::SegmentationMethod::Thesis;
  s.pipeline.statistical_outliers.k = 17;
  s.pipeline.statistical_outliers.std_multiplier = 1.75;
  s.pipeline.flying_pixels.min_confidence = 0.13f;
  s.pipeline.remove_flying_pixels = false;
  s.pipeline.refine_views_icp = true;
  s.pipeline.segmentation.cluster_tolerance_m = 0.012;
  s.pipeline.crop.wall_margin_m = 0.021;
  s.pipeline.segmentation.min_leaf_points = 9;
  s.pipeline.traits.diameter_method = core::StemDiameterMethod::CylinderFit;
  return s;
}

/// Field-by-field comparison, so a failure names the field.
void expectSame(const StationSettings& a, const StationSettings& b) {
  EXPECT_EQ(a.arm_backend, b.arm_backend);
  EXPECT_EQ(a.arm_host, b.arm_host);
  EXPECT_EQ(a.arm_port, b.arm_port);
  EXPECT_EQ(a.tof_backend, b.tof_backend);
  EXPECT_EQ(a.tof_replay_session, b.tof_replay_session);
  EXPECT_EQ(a.dslr_backend, b.dslr_backend);
  EXPECT_EQ(a.dslr_gphoto2_model, b.dslr_gphoto2_model);
  EXPECT_EQ(a.dslr_gphoto2_port, b.dslr_gphoto2_port);
  EXPECT_EQ(a.dslr_replay_folder, b.dslr_replay_folder);
  EXPECT_EQ(a.diagnosis_model, b.diagnosis_model);
  EXPECT_EQ(a.sessions_folder, b.sessions_folder);
  EXPECT_EQ(a.trait_database, b.trait_database);
  EXPECT_EQ(a.calibration_file, b.calibration_file);
  EXPECT_EQ(a.view_count, b.view_count);
  EXPECT_EQ(a.distance_m, b.distance_m);  // exact: the INI text must round-trip the double
  EXPECT_EQ(a.elevation_deg, b.elevation_deg);
  EXPECT_EQ(a.settle_ms, b.settle_ms);
  EXPECT_EQ(a.speed_override_percent, b.speed_override_percent);
  EXPECT_EQ(core::pipelineParamsToJson(a.pipeline).dump(),
            core::pipelineParamsToJson(b.pipeline).dump());
}

TEST(StationSettings, EveryFieldOfTheFixtureDiffersFromItsDefault) {
  // Otherwise the round trip below could pass with a field that is never written.
  const StationSettings d;
  const StationSettings c = everyFieldChanged();
  EXPECT_NE(c.arm_host, d.arm_host);
  EXPECT_NE(c.arm_port, d.arm_port);
  EXPECT_NE(c.tof_backend, d.tof_backend);
  EXPECT_NE(c.tof_replay_session, d.tof_replay_session);
  EXPECT_NE(c.dslr_backend, d.dslr_backend);
  EXPECT_NE(c.dslr_gphoto2_model, d.dslr_gphoto2_model);
  EXPECT_NE(c.dslr_gphoto2_port, d.dslr_gphoto2_port);
  EXPECT_NE(c.dslr_replay_folder, d.dslr_replay_folder);
  EXPECT_NE(c.sessions_folder, d.sessions_folder);
  EXPECT_NE(c.trait_database, d.trait_database);
  EXPECT_NE(c.calibration_file, d.calibration_file);
  EXPECT_NE(c.view_count, d.view_count);
  EXPECT_NE(c.distance_m, d.distance_m);
  EXPECT_NE(c.elevation_deg, d.elevation_deg);
  EXPECT_NE(c.settle_ms, d.settle_ms);
  EXPECT_NE(c.speed_override_percent, d.speed_override_percent);
  EXPECT_TRUE(pipelineChanged(c, d));
}

TEST(StationSettings, EmptyFileGivesTheDocumentedDefaults) {
  IniFile ini;
  QStringList warnings;
  const StationSettings s = loadStationSettings(*ini.open(), &warnings);
  EXPECT_TRUE(warnings.isEmpty()) << warnings.join('\n').toStdString();
  // The values the brief and the CLI document: melfa-sim on this machine, sim cameras,
  // five views (the thesis took three) at 0.7 m and 40 degrees, 200 ms settle, 10 % override.
  EXPECT_EQ(s.arm_backend, QStringLiteral("tcp"));
  EXPECT_EQ(s.arm_host, QStringLiteral("127.0.0.1"));
  EXPECT_EQ(s.arm_port, 10001);
  EXPECT_EQ(s.tof_backend, QStringLiteral("sim"));
  EXPECT_EQ(s.dslr_backend, QStringLiteral("sim"));
  EXPECT_TRUE(s.tof_replay_session.isEmpty());
  EXPECT_TRUE(s.dslr_replay_folder.isEmpty());
  EXPECT_TRUE(s.diagnosis_model.isEmpty()) << "the built-in model";
  EXPECT_TRUE(s.sessions_folder.isEmpty());
  EXPECT_TRUE(s.trait_database.isEmpty());
  EXPECT_TRUE(s.calibration_file.isEmpty());
  EXPECT_EQ(s.view_count, 5);
  EXPECT_DOUBLE_EQ(s.distance_m, 0.7);
  EXPECT_DOUBLE_EQ(s.elevation_deg, 40.0);
  EXPECT_EQ(s.settle_ms, 200);
  EXPECT_EQ(s.speed_override_percent, 10);
  EXPECT_FALSE(pipelineChanged(s, StationSettings{}));
  EXPECT_EQ(s.pipeline.statistical_outliers.k, 10);  // the thesis's k
  EXPECT_EQ(s.pipeline.segmentation.method, core::SegmentationMethod::Robust);
}

TEST(StationSettings, RoundTripKeepsEveryField) {
  IniFile ini;
  const StationSettings written = everyFieldChanged();
  saveStationSettings(*ini.open(), written);
  QStringList warnings;
  const StationSettings read =
      loadStationSettings(*ini.open(), &warnings);  // a new QSettings: from the file
  EXPECT_TRUE(warnings.isEmpty()) << warnings.join('\n').toStdString();
  expectSame(read, written);
}

TEST(StationSettings, RoundTripKeepsEveryPipelineLeaf) {
  // Every number and flag of PipelineParams changed at once (strings are enum names, covered
  // above): a leaf the store forgot would come back as its default.
  nlohmann::json j = core::pipelineParamsToJson(core::PipelineParams{});
  int leaves = 0;
  std::function<void(nlohmann::json&)> change = [&](nlohmann::json& node) {
    if (node.is_object()) {
      for (auto& child : node) change(child);
    } else if (node.is_boolean()) {
      node = !node.get<bool>(), ++leaves;
    } else if (node.is_number_integer()) {
      node = node.get<std::int64_t>() + 1, ++leaves;
    } else if (node.is_number_float()) {
      node = node.get<double>() * 1.5 + 0.001, ++leaves;
    }
  };
  change(j);
  ASSERT_GT(leaves, 50);  // the Params structs hold well over fifty numbers and flags
  StationSettings written;
  written.pipeline = core::pipelineParamsFromJson(j);
  ASSERT_TRUE(pipelineChanged(written, StationSettings{}));
  IniFile ini;
  saveStationSettings(*ini.open(), written);
  QStringList warnings;
  const StationSettings read = loadStationSettings(*ini.open(), &warnings);
  EXPECT_EQ(core::pipelineParamsToJson(read.pipeline).dump(),
            core::pipelineParamsToJson(written.pipeline).dump());
  // k = 11 and beta = 1.501 stay inside their ranges; anything else out of range would warn.
  EXPECT_TRUE(warnings.isEmpty()) << warnings.join('\n').toStdString();
}

TEST(StationSettings, KeysAreTheDocumentedNames) {
  IniFile ini;
  saveStationSettings(*ini.open(), everyFieldChanged());
  const auto store = ini.open();
  EXPECT_EQ(store->value("devices/arm_host").toString(), QStringLiteral("192.168.0.20"));
  EXPECT_EQ(store->value("devices/arm_port").toInt(), 10002);
  EXPECT_EQ(store->value("devices/tof_backend").toString(), QStringLiteral("replay"));
  EXPECT_EQ(store->value("devices/dslr_backend").toString(), QStringLiteral("gphoto2"));
  EXPECT_EQ(store->value("calibration/file").toString(), QStringLiteral("/data/calibration.json"));
  EXPECT_EQ(store->value("view_plan/views").toInt(), 7);
  EXPECT_EQ(store->value("view_plan/speed_override_percent").toInt(), 25);
  EXPECT_EQ(store->value("pipeline/statistical_outliers/k").toInt(), 17);
  EXPECT_EQ(store->value("pipeline/segmentation/method").toString(), QStringLiteral("thesis"));
}

TEST(StationSettings, ReadsAFileTypedByHand) {
  IniFile ini;
  // As a technician would write it: unquoted values, one with a comma (QSettings reads that
  // as a list), upper-case backend names, spaces around the values.
  std::ofstream(ini.path.toStdString()) << "[devices]\n"
                                           "arm_host = 10.0.0.5\n"
                                           "tof_backend = Replay\n"
                                           "[storage]\n"
                                           "sessions_folder = /data/plants, batch 2\n"
                                           "[view_plan]\n"
                                           "views = 4\n"
                                           "[pipeline]\n"
                                           "statistical_outliers\\k = 12\n"
                                           "segmentation\\method = thesis\n";
  QStringList warnings;
  const StationSettings s = loadStationSettings(*ini.open(), &warnings);
  EXPECT_TRUE(warnings.isEmpty()) << warnings.join('\n').toStdString();
  EXPECT_EQ(s.arm_host, QStringLiteral("10.0.0.5"));
  EXPECT_EQ(s.tof_backend, QStringLiteral("replay"));
  EXPECT_EQ(s.sessions_folder, QStringLiteral("/data/plants, batch 2"));
  EXPECT_EQ(s.view_count, 4);
  EXPECT_EQ(s.pipeline.statistical_outliers.k, 12);
  EXPECT_EQ(s.pipeline.segmentation.method, core::SegmentationMethod::Thesis);
}

TEST(StationSettings, SavingDropsStalePipelineKeys) {
  IniFile ini;
  ini.open()->setValue("pipeline/retired_stage/size", 3);
  saveStationSettings(*ini.open(), StationSettings{});
  EXPECT_FALSE(ini.open()->contains("pipeline/retired_stage/size"));
}

TEST(StationSettings, MalformedValuesFallBackToDefaultsWithAWarningEach) {
  IniFile ini;
  {
    const auto store = ini.open();
    store->setValue("devices/arm_host", "  ");
    store->setValue("devices/arm_port", "ten thousand");
    store->setValue("devices/tof_backend", "kinect");
    store->setValue("devices/dslr_backend", "polaroid");
    store->setValue("view_plan/views", 40);  // above 12
    store->setValue("view_plan/distance_m", "far");
    store->setValue("view_plan/elevation_deg", "nan");        // not finite
    store->setValue("view_plan/speed_override_percent", 31);  // above the 30 % safety limit
    store->setValue("view_plan/settle_ms", 500);              // fine: must survive its neighbours
    store->setValue("pipeline/statistical_outliers/k", 0);
    store->setValue("pipeline/segmentation/method", "magic");
    store->setValue("pipeline/remove_flying_pixels", "maybe");
    store->setValue("pipeline/segmentation/min_leaf_points", -3);  // an unsigned count
    store->setValue("pipeline/crop/wall_margin_m", "wide");
    store->setValue("pipeline/no_such_stage/size", 1);
    store->setValue("pipeline/icp/max_iterations", 25);  // fine
  }
  QStringList warnings;
  const StationSettings s = loadStationSettings(*ini.open(), &warnings);
  const StationSettings d;
  EXPECT_EQ(s.arm_host, d.arm_host);
  EXPECT_EQ(s.arm_port, d.arm_port);
  EXPECT_EQ(s.tof_backend, d.tof_backend);
  EXPECT_EQ(s.dslr_backend, d.dslr_backend);
  EXPECT_EQ(s.view_count, d.view_count);
  EXPECT_EQ(s.distance_m, d.distance_m);
  EXPECT_EQ(s.elevation_deg, d.elevation_deg);
  EXPECT_EQ(s.speed_override_percent, d.speed_override_percent);
  EXPECT_EQ(s.settle_ms, 500);
  EXPECT_EQ(s.pipeline.statistical_outliers.k, d.pipeline.statistical_outliers.k);
  EXPECT_EQ(s.pipeline.segmentation.method, d.pipeline.segmentation.method);
  EXPECT_EQ(s.pipeline.remove_flying_pixels, d.pipeline.remove_flying_pixels);
  EXPECT_EQ(s.pipeline.segmentation.min_leaf_points, d.pipeline.segmentation.min_leaf_points);
  EXPECT_EQ(s.pipeline.crop.wall_margin_m, d.pipeline.crop.wall_margin_m);
  EXPECT_EQ(s.pipeline.icp.max_iterations, 25);

  // One warning per bad key, each naming it.
  const QStringList bad{"devices/arm_host",
                        "devices/arm_port",
                        "devices/tof_backend",
                        "devices/dslr_backend",
                        "view_plan/views",
                        "view_plan/distance_m",
                        "view_plan/elevation_deg",
                        "view_plan/speed_override_percent",
                        "pipeline/statistical_outliers/k",
                        "pipeline/segmentation/method",
                        "pipeline/remove_flying_pixels",
                        "pipeline/segmentation/min_leaf_points",
                        "pipeline/crop/wall_margin_m",
                        "pipeline/no_such_stage/size"};
  EXPECT_EQ(warnings.size(), bad.size()) << warnings.join('\n').toStdString();
  for (const QString& key : bad) {
    EXPECT_EQ(warnings.filter(key + ":").size(), 1) << key.toStdString() << "\n"
                                                    << warnings.join('\n').toStdString();
  }
  EXPECT_EQ(warnings.filter("view_plan/settle_ms").size(), 0);
  // The warning says what was used instead.
  EXPECT_EQ(warnings.filter("using 10001").size(), 1) << warnings.join('\n').toStdString();
}

/// A folder under `root` holding one PNG, as the DSLR replay wants.
QString imageFolder(const std::filesystem::path& root) {
  const auto dir = root / "images";
  std::filesystem::create_directories(dir);
  QImage image(8, 8, QImage::Format_RGB32);
  image.fill(Qt::green);
  image.save(qpath(dir / "img_0001.png"));
  return qpath(dir);
}

TEST(StationSettings, DefaultsAreValid) {
  const QStringList problems = validate(StationSettings{});
  EXPECT_TRUE(problems.isEmpty()) << problems.join('\n').toStdString();
}

TEST(StationSettings, ValidateNamesAMissingOrUnparseableCalibrationFile) {
  TempDir dir{"settings_calibration"};
  StationSettings s;
  s.calibration_file = qpath(dir.path() / "nowhere.json");
  QStringList problems = validate(s);
  ASSERT_EQ(problems.size(), 1) << problems.join('\n').toStdString();
  EXPECT_TRUE(problems[0].contains("nowhere.json")) << problems[0].toStdString();
  EXPECT_TRUE(problems[0].contains("clear the field")) << problems[0].toStdString();

  const auto garbage = dir.path() / "garbage.json";
  std::ofstream(garbage) << "{ not json";
  s.calibration_file = qpath(garbage);
  problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].startsWith("Calibration file:")) << problems[0].toStdString();

  // A file the calibration store wrote passes, and is the calibration in force.
  const auto good = dir.path() / "calibration.json";
  calib::CalibrationSet set = calib::dimensionMethodDefaults();
  set.tof.method = "hand_eye_park";
  ASSERT_TRUE(calib::writeCalibrationFile(good, set));
  s.calibration_file = qpath(good);
  EXPECT_TRUE(validate(s).isEmpty()) << validate(s).join('\n').toStdString();
  auto in_force = calibrationInForce(s);
  ASSERT_TRUE(in_force);
  EXPECT_EQ(in_force->tof.method, "hand_eye_park");
  EXPECT_EQ(calibrationInForce(StationSettings{})->tof.method,
            "dimension");  // no file: the thesis's
}

TEST(StationSettings, ValidateChecksTheToFReplaySession) {
  TempDir dir{"settings_tof_replay"};
  StationSettings s;
  s.tof_backend = kBackendReplay;
  QStringList problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].contains("choose its folder")) << problems[0].toStdString();

  s.tof_replay_session = qpath(dir.path() / "gone");
  problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].contains("does not exist")) << problems[0].toStdString();

  s.tof_replay_session = qpath(dir.path());  // a folder, but no session.json in it
  problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].contains("session.json")) << problems[0].toStdString();

  const auto session = test::writeSphereSession(dir.path(), 1);
  ASSERT_FALSE(session.empty());
  s.tof_replay_session = qpath(session);
  EXPECT_TRUE(validate(s).isEmpty()) << validate(s).join('\n').toStdString();
}

TEST(StationSettings, ValidateChecksTheDslrBackend) {
  TempDir dir{"settings_dslr"};
  StationSettings s;
  s.dslr_backend = kBackendReplay;
  QStringList problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].contains("folder of images")) << problems[0].toStdString();

  s.dslr_replay_folder = qpath(dir.path());  // exists, holds no image
  problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].startsWith("DSLR replay folder")) << problems[0].toStdString();

  s.dslr_replay_folder = imageFolder(dir.path());
  EXPECT_TRUE(validate(s).isEmpty()) << validate(s).join('\n').toStdString();

  s.dslr_backend = kDslrBackendGphoto2;
  problems = validate(s);
  if (devices::Gphoto2Dslr::available()) {
    EXPECT_TRUE(problems.isEmpty()) << problems.join('\n').toStdString();
  } else {
    ASSERT_EQ(problems.size(), 1);
    EXPECT_TRUE(problems[0].contains("libgphoto2-dev")) << problems[0].toStdString();
  }
}

TEST(StationSettings, ValidateChecksTheDiagnosisModel) {
  TempDir dir{"settings_model"};
  StationSettings s;
  s.diagnosis_model = qpath(dir.path() / "missing.json");
  QStringList problems = validate(s);
  ASSERT_EQ(problems.size(), 1);
  EXPECT_TRUE(problems[0].startsWith("Diagnosis model")) << problems[0].toStdString();
  EXPECT_TRUE(problems[0].contains("phenoarm-cli train")) << problems[0].toStdString();
  // The built-in model, written out, is a model file like any other.
  const QString copy = qpath(dir.path() / "builtin.json");
  ASSERT_TRUE(QFile::copy(QStringLiteral(":/phenoarm/diagnosis/sim_leaf_model.json"), copy));
  s.diagnosis_model = copy;
  EXPECT_TRUE(validate(s).isEmpty()) << validate(s).join('\n').toStdString();
  QFile::setPermissions(copy, QFileDevice::ReadOwner | QFileDevice::WriteOwner);  // qrc copies are read-only
  ASSERT_TRUE(QFile(copy).resize(100));  // a truncated file
  EXPECT_EQ(validate(s).size(), 1);
}

TEST(StationSettings, ValidateReportsEveryBadFieldOnce) {
  TempDir dir{"settings_bad"};
  const auto file = dir.path() / "a_file";
  std::ofstream(file) << "x";
  StationSettings s;
  s.arm_backend = QStringLiteral("serial");
  s.arm_host = QStringLiteral(" ");
  s.arm_port = 0;
  s.tof_backend = QStringLiteral("kinect");
  s.dslr_backend = QStringLiteral("polaroid");
  s.sessions_folder = qpath(file);       // a file where a folder belongs
  s.trait_database = qpath(dir.path());  // a folder where a file belongs
  s.view_count = 13;
  s.distance_m = 2.5;
  s.elevation_deg = -45;
  s.settle_ms = -1;
  s.speed_override_percent = 31;
  s.pipeline.statistical_outliers.k = 0;
  s.pipeline.statistical_outliers.std_multiplier = 0.0;
  s.pipeline.flying_pixels.min_confidence = 1.5f;
  s.pipeline.segmentation.cluster_tolerance_m = 0.2;
  const QStringList problems = validate(s);
  EXPECT_EQ(problems.size(), 16) << problems.join('\n').toStdString();
  for (const char* fragment :
       {"serial", "host name", "port 0", "kinect", "polaroid", "is a file", "is a folder",
        "Views: 13", "Distance: 2.5", "Elevation: -45", "Settle time: -1", "Speed override: 31",
        "k: 0", "beta: 0", "confidence: 1.5", "tolerance: 200 mm"})
    EXPECT_EQ(problems.filter(fragment).size(), 1) << fragment << "\n"
                                                   << problems.join('\n').toStdString();
}

TEST(StationSettings, PipelineChangedLooksAtThePipelineOnly) {
  const StationSettings a;
  StationSettings b;
  b.arm_host = QStringLiteral("10.0.0.1");
  b.view_count = 7;
  EXPECT_FALSE(pipelineChanged(a, b));
  b.pipeline.crop.wall_margin_m += 0.001;  // a field the dialog has no widget for
  EXPECT_TRUE(pipelineChanged(a, b));
  EXPECT_TRUE(pipelineChanged(b, a));
}

TEST(StationSettings, ViewArcSpreadsTheViewsOverSeventyDegrees) {
  StationSettings s;
  s.view_count = 5;
  s.distance_m = 0.8;
  s.elevation_deg = 30;
  const devices::sim::ViewArc arc = viewArc(s);
  EXPECT_DOUBLE_EQ(arc.distance_m, 0.8);
  EXPECT_DOUBLE_EQ(arc.elevation_deg, 30.0);
  // Five views over 70 degrees: 17.5 degrees apart, from -35 to 35.
  ASSERT_EQ(arc.azimuths_deg.size(), 5u);
  EXPECT_DOUBLE_EQ(arc.azimuths_deg.front(), -35.0);
  EXPECT_DOUBLE_EQ(arc.azimuths_deg[1], -17.5);
  EXPECT_DOUBLE_EQ(arc.azimuths_deg.back(), 35.0);
}

/// Points XDG_DATA_HOME at a temporary folder for one test (the default database path
/// creates its folder) and puts the old value back.
class ScopedDataHome {
 public:
  ScopedDataHome()
      : old_(qgetenv("XDG_DATA_HOME")), had_(qEnvironmentVariableIsSet("XDG_DATA_HOME")) {
    qputenv("XDG_DATA_HOME", QByteArray::fromStdString(dir_.path().string()));
  }
  ~ScopedDataHome() {
    if (had_)
      qputenv("XDG_DATA_HOME", old_);
    else
      qunsetenv("XDG_DATA_HOME");
  }
  const std::filesystem::path& path() const { return dir_.path(); }

 private:
  TempDir dir_{"settings_data_home"};
  QByteArray old_;
  bool had_;
};

TEST(StationSettings, APostgresServerIsATraitDatabase) {
  // Several stations, one database: the URI goes to core::TraitStore::open unchanged.
  StationSettings s;
  s.trait_database = QStringLiteral("postgresql://phenoarm@db.lab:5432/traits");
  EXPECT_TRUE(validate(s).isEmpty()) << validate(s).join('\n').toStdString();
  EXPECT_EQ(effectiveTraitDatabase(s), s.trait_database);
}

TEST(StationSettings, EmptyStoragePathsMeanTheDefaultsBesideTheTraitDatabase) {
  const ScopedDataHome home;
  StationSettings s;
  // core::defaultTraitDatabasePath(): $XDG_DATA_HOME/phenoarm/traits.sqlite.
  EXPECT_EQ(effectiveTraitDatabase(s), qpath(home.path() / "phenoarm" / "traits.sqlite"));
  const auto database = core::defaultTraitDatabasePath();
  ASSERT_TRUE(database) << database.error().message;
  EXPECT_EQ(effectiveTraitDatabase(s), qpath(*database));
  EXPECT_EQ(effectiveSessionsFolder(s), qpath(database->parent_path() / "sessions"));
  s.sessions_folder = QStringLiteral("/data/sessions");
  s.trait_database = QStringLiteral("/data/traits.sqlite");
  EXPECT_EQ(effectiveSessionsFolder(s), s.sessions_folder);
  EXPECT_EQ(effectiveTraitDatabase(s), s.trait_database);
}

}  // namespace
}  // namespace phenoarm::ui
