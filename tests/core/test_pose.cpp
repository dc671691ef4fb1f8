// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace phenoarm::core {
namespace {

// Smallest difference of two angles in degrees, modulo 360.
double angleDiffDeg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return std::fabs(d);
}

double rotationDiff(const Pose& a, const Pose& b) {
  return (a.linear() - b.linear()).cwiseAbs().maxCoeff();
}

TEST(PoseFromController, HandCheckedToolDown) {
  // A = 180, B = 0, C = 90: Rx(180) = diag(1, -1, -1); Rz(90) maps x -> y and y -> -x, so
  // R = Rz(90) * Rx(180) has columns (0 1 0), (1 0 0), (0 0 -1): flange x -> base +y,
  // flange y -> base +x, flange z -> base -z (the tool looks down at the plant).
  const Pose T = poseFromController({550.0, -300.0, 400.0, 180.0, 0.0, 90.0});
  Eigen::Matrix3d expected;
  expected << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  EXPECT_LT((T.linear() - expected).cwiseAbs().maxCoeff(), 1e-12);
  // mm -> m.
  EXPECT_NEAR(T.translation().x(), 0.55, 1e-12);
  EXPECT_NEAR(T.translation().y(), -0.30, 1e-12);
  EXPECT_NEAR(T.translation().z(), 0.40, 1e-12);
  // 0.1 m along flange x lands 0.1 m along base +y from the flange origin: (0.55, -0.2, 0.4).
  const Eigen::Vector3d p_base = T * Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_LT((p_base - Eigen::Vector3d(0.55, -0.2, 0.4)).norm(), 1e-12);
}

TEST(PoseFromController, RotationOrderIsZThenYThenXFixedAxes) {
  // Rz(90) * Ry(90): Ry(90) turns x into -z, which Rz(90) leaves alone; Ry(90) leaves y alone
  // and Rz(90) turns it into -x. The reversed order Ry(90) * Rz(90) would send x to +y.
  const Pose T = poseFromController({0, 0, 0, 0, 90, 90});
  EXPECT_LT((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((T.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
}

TEST(ControllerFromPose, RoundTripsRandomAngles) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ac(-179.9, 179.9);
  std::uniform_real_distribution<double> b(-89.5, 89.5);
  std::uniform_real_distribution<double> xyz(-1000.0, 1000.0);
  for (int i = 0; i < 2000; ++i) {
    const ControllerPose in{xyz(rng), xyz(rng), xyz(rng), ac(rng), b(rng), ac(rng)};
    const ControllerPose out = controllerFromPose(poseFromController(in));
    // Away from B = +-90 the angles are unique (with B in [-90, 90]), so they come back.
    EXPECT_LT(angleDiffDeg(out.a_deg, in.a_deg), 1e-8) << i;
    EXPECT_NEAR(out.b_deg, in.b_deg, 1e-8) << i;
    EXPECT_LT(angleDiffDeg(out.c_deg, in.c_deg), 1e-8) << i;
    EXPECT_NEAR(out.x_mm, in.x_mm, 1e-9);
    EXPECT_NEAR(out.y_mm, in.y_mm, 1e-9);
    EXPECT_NEAR(out.z_mm, in.z_mm, 1e-9);
  }
}

TEST(ControllerFromPose, GimbalLockGivesTheSameRotation) {
  // At B = +-90 only A - C (or A + C) is defined; any answer is right if it rebuilds the same
  // rotation and B stays at +-90.
  for (const double b : {90.0, -90.0, 90.0 - 1e-7, -90.0 + 1e-7, 89.999, -89.999}) {
    for (const double a : {-150.0, 0.0, 35.0, 179.0}) {
      const Pose T = poseFromController({10, 20, 30, a, b, 60.0});
      const ControllerPose p = controllerFromPose(T);
      ASSERT_TRUE(std::isfinite(p.a_deg) && std::isfinite(p.b_deg) && std::isfinite(p.c_deg));
      EXPECT_NEAR(p.b_deg, b, 1e-4) << "a=" << a << " b=" << b;
      EXPECT_LT(rotationDiff(poseFromController(p), T), 1e-12) << "a=" << a << " b=" << b;
    }
  }
}

TEST(ControllerFromPose, ChoosesBWithinPlusMinus90) {
  // B = 120 is the same rotation as (A + 180, 60, C + 180); the inverse must return the latter.
  const Pose T = poseFromController({0, 0, 0, 10, 120, 20});
  const ControllerPose p = controllerFromPose(T);
  EXPECT_NEAR(p.b_deg, 60.0, 1e-9);
  EXPECT_LT(angleDiffDeg(p.a_deg, 190.0), 1e-9);
  EXPECT_LT(angleDiffDeg(p.c_deg, 200.0), 1e-9);
  EXPECT_LT(rotationDiff(poseFromController(p), T), 1e-12);
}

TEST(PoseChaining, BaseTofEqualsFlangeThenTof) {
  const Pose T_base_flange = poseFromController({550.0, -300.0, 400.0, 180.0, 0.0, 90.0});
  Pose T_flange_tof = Pose::Identity();
  T_flange_tof.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  T_flange_tof.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Pose T_base_tof = T_base_flange * T_flange_tof;
  const Eigen::Vector3d p_tof(0.01, -0.02, 0.6);
  const Eigen::Vector3d one_after_other = T_base_flange * (T_flange_tof * p_tof);
  EXPECT_LT((T_base_tof * p_tof - one_after_other).norm(), 1e-12);
  // The camera sits 5 cm along flange z, which points down (see HandCheckedToolDown), so its
  // origin is 5 cm below the flange: (0.55, -0.30, 0.35).
  EXPECT_LT((T_base_tof.translation() - Eigen::Vector3d(0.55, -0.30, 0.35)).norm(), 1e-12);
}

TEST(ControllerPoseString, FormatsWithTwoDecimalsInFixedOrder) {
  EXPECT_EQ(formatControllerPoseString({550.0, -300.0, 400.0, 180.0, 0.0, 90.0}),
            "X;550.00;Y;-300.00;Z;400.00;A;180.00;B;0.00;C;90.00");
  // -0.001 rounds to zero and must not print as "-0.00"; 1.006 rounds up to 1.01.
  EXPECT_EQ(formatControllerPoseString({-0.001, 1.006, 0, 0, 0, -12.345678}),
            "X;0.00;Y;1.01;Z;0.00;A;0.00;B;0.00;C;-12.35");
}

TEST(ControllerPoseString, ParsesTheSpecExample) {
  auto p = parseControllerPoseString("X;550.00;Y;-300.00;Z;400.00;A;180.00;B;0.00;C;90.00");
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_EQ(p->x_mm, 550.0);
  EXPECT_EQ(p->y_mm, -300.0);
  EXPECT_EQ(p->z_mm, 400.0);
  EXPECT_EQ(p->a_deg, 180.0);
  EXPECT_EQ(p->b_deg, 0.0);
  EXPECT_EQ(p->c_deg, 90.0);
  // Formatting what was parsed gives the same text back.
  EXPECT_EQ(formatControllerPoseString(*p), "X;550.00;Y;-300.00;Z;400.00;A;180.00;B;0.00;C;90.00");
}

TEST(ControllerPoseString, RejectsBadInputNamingTheField) {
  struct Case {
    const char* text;
    const char* must_mention;
  };
  const Case cases[] = {
      {"X;1;Y;2;Z;3;A;4;B;5", "field C missing"},
      {"X;1;Y;2;Z;3;A;4;B;5;C", "field C has no value"},
      {"X;1;Y;2;Q;3;A;4;B;5;C;6", "field Z expected"},
      {"X;1;Y;2;Z;3;A;4;B;abc;C;6", "field B value \"abc\""},
      {"X;;Y;2;Z;3;A;4;B;5;C;6", "field X value"},
      {"X;1;Y;2;Z;3;A;4;B;5;C;6;D;7", "extra field \"D\""},
      {"Y;1;X;2;Z;3;A;4;B;5;C;6", "field X expected"},
      {"", "field X missing"},
      {"X;1;Y;2;Z;3;A;4;B;5e999;C;6", "field B value"},
  };
  for (const Case& c : cases) {
    auto p = parseControllerPoseString(c.text);
    ASSERT_FALSE(p.ok()) << c.text;
    EXPECT_EQ(p.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(p.error().message.find(c.must_mention), std::string::npos) << p.error().message;
  }
}

TEST(PoseRowMajor, RoundTripsExactly) {
  const Pose T = poseFromController({123.4, -56.7, 890.1, 12.0, -34.0, 56.0});
  const std::array<double, 16> m = poseToRowMajor(T);
  // Row-major: element 3 is the x translation, in metres.
  EXPECT_EQ(m[3], T.translation().x());
  EXPECT_EQ(m[15], 1.0);
  auto back = poseFromRowMajor(m);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->matrix(), T.matrix());
}

TEST(PoseRowMajor, AcceptsSmallRoundingWithinTolerance) {
  std::array<double, 16> m = poseToRowMajor(Pose::Identity());
  m[1] = 2e-5;  // within the 1e-4 default tolerance, e.g. from 6-digit printing
  EXPECT_TRUE(poseFromRowMajor(m).ok());
}

TEST(PoseRowMajor, RejectsNonRigidMatricesSayingWhy) {
  struct Case {
    std::array<double, 16> m;
    const char* must_mention;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Case cases[] = {
      // A mirror: orthonormal but det -1.
      {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1}, "det = -1"},
      // Scaled by 1.1: R^T R = 1.21 I.
      {{1.1, 0, 0, 0, 0, 1.1, 0, 0, 0, 0, 1.1, 0, 0, 0, 0, 1}, "orthonormal"},
      {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1}, "last row"},
      {{1, 0, 0, nan, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, "element 3 is not finite"},
  };
  for (const Case& c : cases) {
    auto T = poseFromRowMajor(c.m);
    ASSERT_FALSE(T.ok()) << c.must_mention;
    EXPECT_EQ(T.error().code, ErrorCode::InvalidInput);
    EXPECT_NE(T.error().message.find(c.must_mention), std::string::npos) << T.error().message;
  }
}

}  // namespace
}  // namespace phenoarm::core
