// SPDX-License-Identifier: GPL-3.0-or-later
// DSLR hand-eye calibration on simulated board images: per OpenCV method, the error against the
// true mounting, the leave-one-out residuals and the timings, for several view counts and noise
// levels. Figures only; the pass/fail bounds are in tests/calibration/test_dslr_hand_eye.cpp.
#include <chrono>
#include <cstdio>

#include "calibration/dslr_hand_eye.h"
#include "core/pose.h"
#include "tests/calibration/board_scene_fixture.h"

namespace {

using namespace phenoarm;
using Clock = std::chrono::steady_clock;

// The pose as the controller reports it: XYZ ABC with two decimals (0.01 mm, 0.01 degree).
core::Pose throughController(const core::Pose& T) {
  return core::poseFromController(
      core::parseControllerPoseString(core::formatControllerPoseString(core::controllerFromPose(T)))
          .value());
}

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

int main() {
  const calib::testing::BoardScene scene;
  std::printf(
      "DSLR hand-eye on simulated %dx%d px images (EOS 6D 50 mm, downscaled); true mounting is "
      "%.1f mm / %.2f deg off the drawing\n",
      scene.camera.width, scene.camera.height,
      (scene.T_flange_dslr_true.translation() - scene.T_flange_dslr_nominal.translation()).norm() *
          1e3,
      Eigen::AngleAxisd(scene.T_flange_dslr_true.linear().transpose() *
                        scene.T_flange_dslr_nominal.linear())
              .angle() *
          180.0 / M_PI);
  for (const int views : {10, 14, 20}) {
    for (const double noise : {1.0, 2.0, 4.0}) {
      for (const bool rounded : {false, true}) {
        // Controller rounding (0.01 mm, 0.01 deg) once, at the default view count and noise.
        if (rounded && (views != 14 || noise != 2.0)) continue;
        calib::ChessboardRenderParams render;
        render.noise_sigma = noise;
        const auto t0 = Clock::now();
        std::vector<calib::BoardImage> images = scene.images(views, render);
        if (rounded) {
          for (calib::BoardImage& im : images)
            im.T_base_flange = throughController(im.T_base_flange);
        }
        const auto t1 = Clock::now();
        const core::Result<calib::DslrHandEyeResult> r = calib::calibrateDslrHandEye(images);
        const auto t2 = Clock::now();
        std::printf(
            "\n%d views, noise %.0f grey levels%s: render %.0f ms/image, calibrate %.0f ms total\n",
            views, noise, rounded ? ", arm poses as the controller reports them" : "",
            ms(t0, t1) / views, ms(t1, t2));
        if (!r) {
          std::printf("  failed: %s\n", r.error().message.c_str());
          continue;
        }
        std::printf("  reprojection %.3f px, fx %.1f (true %.1f), %zu used, %zu skipped\n",
                    r->reprojection_rms_px, r->intrinsics.fx, scene.camera.fx, r->used.size(),
                    r->skipped.size());
        std::printf("  %-10s %10s %10s %10s %10s %9s\n", "method", "err mm", "err deg", "loo mm",
                    "loo deg", "solve ms");
        for (std::size_t i = 0; i < r->methods.size(); ++i) {
          const calib::HandEyeMethodResult& m = r->methods[i];
          if (!m.failure.empty()) {
            std::printf("  %-10s failed (%.60s)\n", m.method.c_str(), m.failure.c_str());
            continue;
          }
          const core::Pose& X = m.T_flange_dslr;
          std::printf("  %-10s %10.3f %10.4f %10.3f %10.4f %9.3f%s\n", m.method.c_str(),
                      (X.translation() - scene.T_flange_dslr_true.translation()).norm() * 1e3,
                      Eigen::AngleAxisd(X.linear().transpose() * scene.T_flange_dslr_true.linear())
                              .angle() *
                          180.0 / M_PI,
                      m.loo_translation_rms_mm, m.loo_rotation_rms_deg, m.solve_ms,
                      i == r->best ? "  <- chosen" : "");
        }
      }
    }
  }
  return 0;
}
