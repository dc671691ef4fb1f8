// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/calibrate_report.h"

#include <cmath>
#include <iomanip>
#include <iostream>

namespace phenoarm::app {
namespace {

constexpr double kDeg = M_PI / 180.0;

double angleDeg(const core::Pose& a, const core::Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() / kDeg;
}
double distanceMm(const core::Pose& a, const core::Pose& b) {
  return (a.translation() - b.translation()).norm() * 1e3;
}

void printMounting(const char* what, const core::Pose& T) {
  const Eigen::Vector3d t = T.translation() * 1e3;
  std::cout << std::fixed << std::setprecision(3) << what << ": translation (" << t.x() << ", "
            << t.y() << ", " << t.z() << ") mm, rotation rows";
  for (int r = 0; r < 3; ++r)
    std::cout << (r ? "; " : " [") << std::setprecision(5) << T.linear()(r, 0) << " "
              << T.linear()(r, 1) << " " << T.linear()(r, 2);
  std::cout << "]\n";
}

}  // namespace

void printReport(const calib::DslrHandEyeResult& r, const core::Pose& nominal,
                 const core::Pose& truth) {
  std::cout << std::fixed << std::setprecision(3) << "intrinsics: fx " << r.intrinsics.fx << " fy "
            << r.intrinsics.fy << " cx " << r.intrinsics.cx << " cy " << r.intrinsics.cy
            << " px, reprojection " << r.reprojection_rms_px << " px RMS, " << r.used.size()
            << " images used\n";
  std::cout << "method      loo mm   loo deg  spread mm spread deg\n";
  for (std::size_t i = 0; i < r.methods.size(); ++i) {
    const calib::HandEyeMethodResult& m = r.methods[i];
    std::cout << std::left << std::setw(10) << m.method << std::right;
    if (!m.failure.empty()) {
      std::cout << "  failed: " << m.failure.substr(0, 70) << "\n";
      continue;
    }
    std::cout << std::setprecision(3) << std::setw(8) << m.loo_translation_rms_mm
              << std::setprecision(4) << std::setw(10) << m.loo_rotation_rms_deg
              << std::setprecision(3) << std::setw(11) << m.spread_translation_rms_mm
              << std::setprecision(4) << std::setw(11) << m.spread_rotation_rms_deg
              << (i == r.best ? "   <- chosen" : "") << "\n";
  }
  const core::Pose& X = r.methods.at(r.best).T_flange_dslr;
  printMounting("nominal mounting  ", nominal);
  printMounting("recovered mounting", X);
  std::cout << std::setprecision(3) << "recovered vs nominal: " << distanceMm(X, nominal) << " mm, "
            << std::setprecision(4) << angleDeg(X, nominal) << " deg\n"
            << std::setprecision(3)
            << "recovered vs the simulator's true mounting: " << distanceMm(X, truth) << " mm, "
            << std::setprecision(4) << angleDeg(X, truth) << " deg\n";
}

}  // namespace phenoarm::app
