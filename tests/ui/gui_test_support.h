// SPDX-License-Identifier: GPL-3.0-or-later
// Shared helpers of the ui tests: the one QApplication, temporary folders, a synthetic
// session, and frame analysis.
#pragma once

#include <atomic>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <QApplication>
#include <QColor>
#include <QImage>

#include <cstdlib>

#include <unistd.h>

#include "core/pcd_io.h"
#include "core/pipeline.h"
#include "core/progress.h"
#include "core/session.h"
#include "devices/sim/session_simulator.h"
#include "tests/support/temp_dir.h"
#include "ui/vtk_view.h"

namespace phenoarm::ui::test {

/// True when Qt can reach an X display (the tests run under xvfb-run).
inline bool haveDisplay() {
  return !qEnvironmentVariableIsEmpty("DISPLAY");
}

/// The process's QApplication, created on first use with the view's surface format, and
/// XDG_DATA_HOME pointed at a temporary folder (removed at exit).
/// Created lazily so that test discovery (--gtest_list_tests) needs no display.
inline QApplication& guiApp() {
  if (!QApplication::instance()) {
    // The window keeps its trait database and scans in the user's data folder: a temporary one.
    static phenoarm::testing::TempDir data_home{"xdg_data"};
    ::setenv("XDG_DATA_HOME", data_home.path().c_str(), 1);
    static phenoarm::testing::TempDir config_home{"xdg_config"};  // QSettings
    ::setenv("XDG_CONFIG_HOME", config_home.path().c_str(), 1);
    VtkView::setDefaultSurfaceFormat();
    static int argc = 1;
    static char name[] = "test_ui";
    static char* argv[] = {name, nullptr};
    new QApplication(argc, argv);  // lives until the process ends, as widgets may
  }
  return *static_cast<QApplication*>(QApplication::instance());
}

using phenoarm::testing::TempDir;

/// Geometry of the synthetic session: a sphere seen by an orthographic grid camera.
struct SphereSession {
  static constexpr int kWidth = 80;
  static constexpr int kHeight = 60;
  static constexpr double kRadiusM = 0.1;
  static constexpr double kDepthM = 0.6;    ///< sphere centre on the optical axis
  static constexpr double kPitchM = 0.003;  ///< pixel pitch at every depth
};

/// One organised view of the sphere in the tof frame: pixels whose ray misses it are NaN.
inline core::Cloud sphereView() {
  core::Cloud cloud;
  cloud.width = SphereSession::kWidth;
  cloud.height = SphereSession::kHeight;
  cloud.points.resize(cloud.width * cloud.height);
  for (int row = 0; row < SphereSession::kHeight; ++row) {
    for (int col = 0; col < SphereSession::kWidth; ++col) {
      const double x = (col - SphereSession::kWidth / 2.0 + 0.5) * SphereSession::kPitchM;
      const double y = (row - SphereSession::kHeight / 2.0 + 0.5) * SphereSession::kPitchM;
      const double r2 = SphereSession::kRadiusM * SphereSession::kRadiusM - x * x - y * y;
      if (r2 < 0) continue;
      core::TofPoint& p = cloud.at(col, row);
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = static_cast<float>(SphereSession::kDepthM - std::sqrt(r2));
      p.amplitude = 1000.0f;
      p.confidence = 1.0f;
    }
  }
  return cloud;
}

/// Writes a session of `views` sphere views under `root` (camera i shifted by 0.3 m * i
/// along base y, looking along base +x) with plant id "SPHERE"; no truth folder. Returns
/// the session folder, or an empty path if writing failed.
inline std::filesystem::path writeSphereSession(const std::filesystem::path& root, int views) {
  const std::filesystem::path dir = root / "sphere_session";
  std::filesystem::create_directories(dir / "views");
  core::SessionManifest manifest;
  manifest.id = "2026-12-14T10-00-00Z_SPHERE";
  manifest.created = "2026-12-14T10:00:00Z";
  manifest.plant.id = "SPHERE";
  // tof +z (optical axis) along base +x, tof +x along base -y, tof +y along base -z.
  core::Pose T_base_tof = core::Pose::Identity();
  T_base_tof.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  for (int i = 0; i < views; ++i) {
    core::ViewRecord record;
    record.file = "views/view_0" + std::to_string(i) + ".pcd";
    record.T_base_flange = T_base_tof;
    record.T_base_flange.translation() = Eigen::Vector3d(0.0, 0.3 * i, 0.4);
    record.controller_pose = "X;0.00;Y;0.00;Z;400.00;A;0.00;B;0.00;C;0.00";
    record.time = "2026-12-14T10:00:0" + std::to_string(i) + ".000Z";
    if (!core::writeViewPcd(dir / record.file, sphereView())) return {};
    manifest.views.push_back(record);
  }
  if (!core::writeSessionManifest(dir, manifest)) return {};
  return dir;
}

/// Simulates the default plant (V4, three views) of `seed` under `root` and, when `process`,
/// runs the default pipeline on it (writing results/). Returns the session folder, or an
/// empty path with the reason in `error`.
inline std::filesystem::path simulatedSession(const std::filesystem::path& root, std::uint64_t seed, bool process,
                                              std::string& error) {
  core::NullProgress progress;
  const auto dir =
      devices::sim::simulateSession(devices::sim::SimulatedSessionParams{}, seed, root, "2026-12-14T10:00:00Z", progress);
  if (!dir) {
    error = dir.error().message;
    return {};
  }
  if (process) {
    const auto traits = core::processSession(*dir, core::PipelineParams{}, progress);
    if (!traits) {
      error = traits.error().message;
      return {};
    }
  }
  return *dir;
}

/// Fraction of pixels of `image` farther than `tolerance` (any channel) from `background`.
inline double foregroundFraction(const QImage& image, QColor background, int tolerance = 8) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  long long differing = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
    for (int x = 0; x < rgb.width(); ++x) {
      const QRgb c = line[x];
      if (std::abs(qRed(c) - background.red()) > tolerance ||
          std::abs(qGreen(c) - background.green()) > tolerance ||
          std::abs(qBlue(c) - background.blue()) > tolerance) {
        ++differing;
      }
    }
  }
  const long long total = static_cast<long long>(rgb.width()) * rgb.height();
  return total > 0 ? static_cast<double>(differing) / static_cast<double>(total) : 0.0;
}

/// The distinct RGB colours of `image`.
inline std::set<QRgb> distinctColours(const QImage& image) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  std::set<QRgb> colours;
  for (int y = 0; y < rgb.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
    for (int x = 0; x < rgb.width(); ++x) colours.insert(line[x] | 0xff000000u);
  }
  return colours;
}

/// Number of pixels of `image` with exactly the colour (r, g, b).
inline long long countColour(const QImage& image, int r, int g, int b) {
  const QImage rgb = image.convertToFormat(QImage::Format_RGB32);
  const QRgb wanted = qRgb(r, g, b);
  long long n = 0;
  for (int y = 0; y < rgb.height(); ++y) {
    const auto* line = reinterpret_cast<const QRgb*>(rgb.constScanLine(y));
    for (int x = 0; x < rgb.width(); ++x) n += (line[x] | 0xff000000u) == wanted ? 1 : 0;
  }
  return n;
}

}  // namespace phenoarm::ui::test
