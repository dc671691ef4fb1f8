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

// Each method's residuals, the chosen one marked (DSLR and ToF results share the fields).
template <class Methods>
void printMethodTable(const Methods& methods, std::size_t best) {
  std::cout << "method      loo mm   loo deg  spread mm spread deg\n";
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const auto& m = methods[i];
    std::cout << std::left << std::setw(10) << m.method << std::right;
    if (!m.failure.empty()) {
      std::cout << "  failed: " << m.failure.substr(0, 70) << "\n";
      continue;
    }
    std::cout << std::setprecision(3) << std::setw(8) << m.loo_translation_rms_mm
              << std::setprecision(4) << std::setw(10) << m.loo_rotation_rms_deg
              << std::setprecision(3) << std::setw(11) << m.spread_translation_rms_mm
              << std::setprecision(4) << std::setw(11) << m.spread_rotation_rms_deg
              << (i == best ? "   <- chosen" : "") << "\n";
  }
}

// The recovered mounting `X` against the one in force (`reference`, named `what`) and the truth.
void printComparison(const core::Pose& X, const char* what, const char* label, const core::Pose& reference,
                     const core::Pose& truth) {
  printMounting(label, reference);
  printMounting("recovered mounting", X);
  std::cout << std::setprecision(3) << "recovered vs " << what << ": " << distanceMm(X, reference) << " mm, "
            << std::setprecision(4) << angleDeg(X, reference) << " deg\n"
            << std::setprecision(3)
            << "recovered vs the simulator's true mounting: " << distanceMm(X, truth) << " mm, "
            << std::setprecision(4) << angleDeg(X, truth) << " deg\n";
}

}  // namespace

void printReport(const calib::DslrHandEyeResult& r, const core::Pose& nominal,
                 const core::Pose& truth) {
  std::cout << std::fixed << std::setprecision(3) << "intrinsics: fx " << r.intrinsics.fx << " fy "
            << r.intrinsics.fy << " cx " << r.intrinsics.cx << " cy " << r.intrinsics.cy
            << " px, reprojection " << r.reprojection_rms_px << " px RMS, " << r.used.size()
            << " images used\n";
  printMethodTable(r.methods, r.best);
  printComparison(r.methods.at(r.best).T_flange_dslr, "nominal", "nominal mounting  ", nominal, truth);
}

void printTofReport(const calib::TofHandEyeResult& r, const core::Pose& dimension,
                    const core::Pose& truth) {
  std::cout << std::fixed << std::setprecision(3) << "board: " << r.used.size()
            << " views used, plane fit " << r.plane_rms_mm << " mm RMS, corner fit "
            << r.corner_fit_rms_mm << " mm RMS, joint solve " << r.joint_rms_mm << " mm RMS\n";
  printMethodTable(r.methods, r.best);
  printComparison(r.methods.at(r.best).T_flange_tof, "dimension method", "dimension method  ", dimension, truth);
}

}  // namespace phenoarm::app
