// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/tof_camera_sim.h"

#include <cmath>
#include <cstring>
#include <thread>

#include <gtest/gtest.h>
#include <Eigen/Dense>

namespace phenoarm::devices::sim {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// A planar quad centre +- half_u +- half_v, split into n x n cells of two triangles each.
Mesh makeQuad(const Vector3d& centre, const Vector3d& half_u, const Vector3d& half_v,
              std::uint32_t label, float reflectivity, int n = 4) {
  Mesh mesh;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const Vector3d p = centre + half_u * (2.0 * i / n - 1.0) + half_v * (2.0 * j / n - 1.0);
      mesh.vertices.push_back(p.cast<float>());
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      mesh.triangles.emplace_back(a, a + 1, a + n + 2);
      mesh.triangles.emplace_back(a, a + n + 2, a + n + 1);
    }
  }
  mesh.labels.assign(mesh.triangles.size(), label);
  mesh.reflectivity.assign(mesh.triangles.size(), reflectivity);
  return mesh;
}

// A plate perpendicular to the optical axis at depth z, far wider than the field of view.
Mesh makeFacingPlate(double z, std::uint32_t label = 0, float reflectivity = 0.5f) {
  return makeQuad(Vector3d(0, 0, z), Vector3d(2, 0, 0), Vector3d(0, 2, 0), label, reflectivity);
}

// A UV sphere; facets are inside the true sphere by at most r (1 - cos(pi / stacks)).
Mesh makeSphere(const Vector3d& centre, double r, int stacks, int slices) {
  Mesh mesh;
  for (int i = 0; i <= stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2.0 * kPi * j / slices;
      const Vector3d p = centre + r * Vector3d(std::sin(theta) * std::cos(phi),
                                               std::sin(theta) * std::sin(phi), std::cos(theta));
      mesh.vertices.push_back(p.cast<float>());
    }
  }
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const int a = i * slices + j;
      const int b = i * slices + (j + 1) % slices;
      mesh.triangles.emplace_back(a, b, b + slices);
      mesh.triangles.emplace_back(a, b + slices, a + slices);
    }
  }
  mesh.labels.assign(mesh.triangles.size(), 0);
  mesh.reflectivity.assign(mesh.triangles.size(), 0.6f);
  return mesh;
}

// The pinhole model as the header states it, written out independently of the camera code.
struct Pinhole {
  double fx, fy, cx, cy;
  explicit Pinhole(const TofCameraParams& p)
      : fx(0.5 * p.width / std::tan(0.5 * p.hfov_deg * kPi / 180.0)),
        fy(0.5 * p.height / std::tan(0.5 * p.vfov_deg * kPi / 180.0)),
        cx(0.5 * p.width),
        cy(0.5 * p.height) {}
  Vector3d ray(int col, int row) const {
    return Vector3d((col + 0.5 - cx) / fx, (row + 0.5 - cy) / fy, 1.0).normalized();
  }
};

TofCameraParams noiseless() {
  TofCameraParams p;
  p.noise_sigma_at_1m_m = 0.0;
  return p;
}

Vector3d xyz(const core::TofPoint& p) {
  return Vector3d(p.x, p.y, p.z);
}

bool sameBytes(const TofFrame& a, const TofFrame& b) {
  return a.cloud.points.size() == b.cloud.points.size() &&
         std::memcmp(a.cloud.points.data(), b.cloud.points.data(),
                     a.cloud.points.size() * sizeof(core::TofPoint)) == 0 &&
         a.labels.labels == b.labels.labels;
}

TEST(TofCameraSim, OrganisedCloudOfSensorSize) {
  const TofCameraSim cam(makeFacingPlate(1.0), TofCameraParams{});
  const TofFrame f = cam.render(core::Pose::Identity(), 1);
  // SR4000: 176 x 144 (sr4000.md section 1).
  EXPECT_EQ(f.cloud.width, 176u);
  EXPECT_EQ(f.cloud.height, 144u);
  EXPECT_EQ(f.cloud.points.size(), 176u * 144u);
  EXPECT_EQ(f.labels.width, 176u);
  EXPECT_EQ(f.labels.height, 144u);
  EXPECT_EQ(f.labels.labels.size(), 176u * 144u);
}

TEST(TofCameraSim, FlatPlateAtKnownDistances) {
  TofCameraParams params;
  params.noise_amplitude_reference = 0.0;  // sigma is then exactly sigma_1m * d^1.5
  for (const double z0 : {0.6, 0.8, 1.0}) {
    const TofCameraSim cam(makeFacingPlate(z0), params);
    const TofFrame f = cam.render(core::Pose::Identity(), 42);
    // The middle half of the image, well inside the plate (it spans +-2 m).
    std::vector<Vector3d> pts;
    for (std::uint32_t row = 36; row < 108; ++row) {
      for (std::uint32_t col = 44; col < 132; ++col) {
        const core::TofPoint& p = f.cloud.at(col, row);
        ASSERT_TRUE(p.valid()) << "z0 " << z0 << " pixel " << col << "," << row;
        pts.push_back(xyz(p));
      }
    }
    double mean_z = 0;
    for (const Vector3d& p : pts) mean_z += p.z();
    mean_z /= pts.size();
    EXPECT_NEAR(mean_z, z0, 0.001) << "z0 " << z0;

    // Plane z = a + b x + c y by least squares; residuals measured perpendicular to it.
    Eigen::MatrixXd A(pts.size(), 3);
    Eigen::VectorXd b(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      A.row(i) << 1.0, pts[i].x(), pts[i].y();
      b(i) = pts[i].z();
    }
    const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
    const double norm = std::sqrt(1.0 + c(1) * c(1) + c(2) * c(2));
    double ss = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) ss += std::pow((b(i) - A.row(i).dot(c)) / norm, 2);
    const double sigma = std::sqrt(ss / (pts.size() - 3));
    // Noise is along the ray; within 11 deg of the axis the perpendicular share is > 98 %.
    const double expected = params.noise_sigma_at_1m_m * std::pow(z0, params.noise_exponent);
    EXPECT_NEAR(sigma, expected, 0.2 * expected) << "z0 " << z0;
  }
}

TEST(TofCameraSim, WeakReturnsAreNoisierByTheDocumentedFormula) {
  // Reflectivity 0.05 at 1 m: amplitude about 10000 * 0.05 = 500, below the reference 1000,
  // so sigma should grow by about sqrt(2) over the plain distance law.
  const TofCameraParams params;
  const TofCameraSim cam(makeFacingPlate(1.0, 0, 0.05f), params);
  const TofFrame f = cam.render(core::Pose::Identity(), 5);
  const Pinhole pin(params);
  double ss = 0, amp = 0;
  int n = 0;
  for (int row = 52; row < 92; ++row) {
    for (int col = 68; col < 108; ++col) {
      const core::TofPoint& p = f.cloud.at(col, row);
      ASSERT_TRUE(p.valid());
      const double true_range = 1.0 / pin.ray(col, row).z();  // ray to the plane z = 1
      ss += std::pow(xyz(p).norm() - true_range, 2);
      amp += p.amplitude;
      ++n;
    }
  }
  const double sigma = std::sqrt(ss / n);
  const double expected = rangeNoiseSigma(params, 1.0, amp / n);
  EXPECT_GT(expected, 1.3 * params.noise_sigma_at_1m_m);  // the amplitude term is active
  EXPECT_NEAR(sigma, expected, 0.2 * expected);
}

TEST(TofCameraSim, SphereCentreRecovered) {
  const Vector3d centre(0.02, -0.01, 0.8);
  const double radius = 0.1;
  const TofCameraSim cam(makeSphere(centre, radius, 90, 180), TofCameraParams{});
  const TofFrame f = cam.render(core::Pose::Identity(), 3);
  // Sphere x^2 + y^2 + z^2 = 2 c . p + k, linear in (c, k).
  std::vector<Vector3d> pts;
  for (const core::TofPoint& p : f.cloud.points)
    if (p.valid()) pts.push_back(xyz(p));
  // The sphere subtends 2 asin(0.1 / 0.8) = 14.4 deg: about 58 x 61 pixels, ~2700 of them.
  ASSERT_GT(pts.size(), 2000u);
  Eigen::MatrixXd A(pts.size(), 4);
  Eigen::VectorXd b(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    A.row(i) << 2 * pts[i].x(), 2 * pts[i].y(), 2 * pts[i].z(), 1.0;
    b(i) = pts[i].squaredNorm();
  }
  const Eigen::Vector4d s = A.colPivHouseholderQr().solve(b);
  const Vector3d fitted = s.head<3>();
  EXPECT_LT((fitted - centre).norm(), 0.002) << fitted.transpose();
  EXPECT_NEAR(std::sqrt(s(3) + fitted.squaredNorm()), radius, 0.003);
}

TEST(TofCameraSim, MixedPixelsAtAThinStripReadBetweenStripAndWall) {
  Mesh mesh = makeFacingPlate(1.0);
  // A 3 mm wide vertical strip at 0.5 m: wider than one pixel footprint there
  // (0.5 m / fx = 2.3 mm) but narrow enough that its edge pixels also see the wall.
  mesh.append(makeQuad(Vector3d(0.0004, 0, 0.5), Vector3d(0.0015, 0, 0), Vector3d(0, 0.05, 0),
                       core::leafLabel(1), 0.5f, 1));
  const TofCameraSim cam(mesh, noiseless());
  const TofFrame f = cam.render(core::Pose::Identity(), 11);
  // Rows 64..79 see the strip (it spans +-0.05 m = +-23 rows at 0.5 m).
  for (std::uint32_t row = 64; row < 80; ++row) {
    int mixed = 0, strip = 0;
    double wall_conf = 0, mixed_conf = 1;
    for (std::uint32_t col = 80; col < 96; ++col) {
      const core::TofPoint& p = f.cloud.at(col, row);
      ASSERT_TRUE(p.valid());
      const double r = xyz(p).norm();
      if (r < 0.51) {
        ++strip;
      } else if (r < 0.99) {
        ++mixed;
        mixed_conf = std::min<double>(mixed_conf, p.confidence);
      } else {
        wall_conf = std::max<double>(wall_conf, p.confidence);
      }
    }
    EXPECT_GE(mixed, 1) << "row " << row;
    EXPECT_LE(mixed, 2) << "row " << row;  // only the two edges of the strip can mix
    EXPECT_LT(mixed_conf, 0.5 * wall_conf) << "row " << row;
    EXPECT_LE(strip, 2) << "row " << row;
  }
}

TEST(TofCameraSim, DeterministicForSeed) {
  Mesh mesh = makeFacingPlate(1.2);
  mesh.append(makeSphere(Vector3d(0, 0, 0.8), 0.1, 30, 60));
  const TofCameraSim cam(mesh, TofCameraParams{});
  const TofCameraSim twin(mesh, TofCameraParams{});
  const TofFrame a = cam.render(core::Pose::Identity(), 7);
  EXPECT_TRUE(sameBytes(a, cam.render(core::Pose::Identity(), 7)));
  EXPECT_TRUE(sameBytes(a, twin.render(core::Pose::Identity(), 7)));
  EXPECT_FALSE(sameBytes(a, cam.render(core::Pose::Identity(), 8)));
  // render() is const and shares nothing mutable: two threads give the same frames.
  TofFrame t1, t2;
  std::thread th1([&] { t1 = cam.render(core::Pose::Identity(), 7); });
  std::thread th2([&] { t2 = cam.render(core::Pose::Identity(), 7); });
  th1.join();
  th2.join();
  EXPECT_TRUE(sameBytes(a, t1));
  EXPECT_TRUE(sameBytes(a, t2));
}

TEST(TofCameraSim, NothingInViewGivesNaN) {
  // The plate is behind the camera, so no ray can hit it.
  for (const Mesh& mesh : {makeFacingPlate(-1.0), Mesh{}}) {
    const TofCameraSim cam(mesh, TofCameraParams{});
    const TofFrame f = cam.render(core::Pose::Identity(), 1);
    for (std::size_t i = 0; i < f.cloud.points.size(); ++i) {
      const core::TofPoint& p = f.cloud.points[i];
      ASSERT_FALSE(p.valid());
      ASSERT_TRUE(std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.z));
      ASSERT_EQ(p.amplitude, 0.0f);
      ASSERT_EQ(p.confidence, 0.0f);
      ASSERT_EQ(f.labels.labels[i], core::kLabelBackground);
    }
  }
}

TEST(TofCameraSim, RangeAndAmplitudeLimitsGiveNaN) {
  const TofCameraParams params;
  const auto validCount = [&](const Mesh& mesh) {
    const TofFrame f = TofCameraSim(mesh, params).render(core::Pose::Identity(), 1);
    int n = 0;
    for (const core::TofPoint& p : f.cloud.points) n += p.valid() ? 1 : 0;
    return n;
  };
  const int all = params.width * params.height;
  EXPECT_EQ(validCount(makeFacingPlate(0.05)), 0);  // nearer than min_range 0.1 m
  // Reflectivity 0.004 at 1 m: amplitude <= 10000 * 0.004 = 40 < threshold 50.
  EXPECT_EQ(validCount(makeFacingPlate(1.0, 0, 0.004f)), 0);
  // Reflectivity 0.01: amplitude 100 * cos^3(angle off axis); the corner ray is 26.9 deg off
  // axis (tan^2 = 0.400^2 + 0.311^2), so the least is 100 * 0.892^3 = 71 > 50.
  EXPECT_EQ(validCount(makeFacingPlate(1.0, 0, 0.01f)), all);
}

TEST(TofCameraSim, PhaseWrapsBeyondAmbiguityRange) {
  // At 30 MHz the ambiguity range is 5 m (sr4000.md section 2): a bright plate at 5.5 m
  // (amplitude 10000 / 5.5^2 = 330 > 50) reads 0.5 m on the axis.
  const TofCameraSim cam(makeFacingPlate(5.5, 0, 1.0f), noiseless());
  const TofFrame f = cam.render(core::Pose::Identity(), 1);
  const core::TofPoint& p = f.cloud.at(88, 72);
  ASSERT_TRUE(p.valid());
  const double true_range = 5.5 / Pinhole(TofCameraParams{}).ray(88, 72).z();
  EXPECT_NEAR(xyz(p).norm(), true_range - 5.0, 1e-4);
}

TEST(TofCameraSim, AmplitudeFallsWithDistanceAndIncidence) {
  const TofCameraParams params = noiseless();
  const Pinhole pin(params);
  const Vector3d ray = pin.ray(88, 72);
  const auto centreAmplitude = [&](const Mesh& mesh) {
    return TofCameraSim(mesh, params).render(core::Pose::Identity(), 1).cloud.at(88, 72).amplitude;
  };
  // Facing plate at z: d = z / ray.z and cos(incidence) = ray.z, so a = A1 r ray.z^3 / z^2.
  for (const double z : {0.6, 1.0, 2.0}) {
    const double expected = params.amplitude_at_1m * 0.5 * std::pow(ray.z(), 3) / (z * z);
    EXPECT_NEAR(centreAmplitude(makeFacingPlate(z)), expected, 0.01 * expected) << "z " << z;
  }
  // The same plate at 0.8 m turned 60 deg about y: cos(incidence) = n . ray.
  const Vector3d n(std::sin(kPi / 3), 0, std::cos(kPi / 3));
  const Vector3d u = Vector3d::UnitY().cross(n);
  const Mesh tilted = makeQuad(Vector3d(0, 0, 0.8), 2 * u, Vector3d(0, 2, 0), 0, 0.5f);
  const double d = 0.8 * n.z() / n.dot(ray);
  const double expected = params.amplitude_at_1m * 0.5 * n.dot(ray) / (d * d);
  EXPECT_NEAR(expected / (params.amplitude_at_1m * 0.5 / 0.64), 0.5, 0.01);  // ~cos 60 deg
  EXPECT_NEAR(centreAmplitude(tilted), expected, 0.02 * expected);
}

TEST(TofCameraSim, ConfidenceHighForStrongLowForWeak) {
  const TofCameraParams params = noiseless();
  const auto centre = [&](float reflectivity) {
    return TofCameraSim(makeFacingPlate(1.0, 0, reflectivity), params)
        .render(core::Pose::Identity(), 1)
        .cloud.at(88, 72);
  };
  // Amplitude ~5000: 1 - exp(-5000 / 300) is 1 to 7 digits.
  EXPECT_GT(centre(0.5f).confidence, 0.99f);
  // Amplitude ~100: 1 - exp(-100 / 300) = 0.28.
  EXPECT_NEAR(centre(0.01f).confidence, 0.28f, 0.02f);
}

TEST(TofCameraSim, LabelsFollowTheDominantAmplitude) {
  Mesh mesh = makeFacingPlate(1.0, core::kLabelBackground);
  mesh.append(makeQuad(Vector3d(-0.1, 0, 0.7), Vector3d(0.09, 0, 0), Vector3d(0, 0.1, 0),
                       core::kLabelStem, 0.5f));
  mesh.append(makeQuad(Vector3d(0.1, 0, 0.7), Vector3d(0.09, 0, 0), Vector3d(0, 0.1, 0),
                       core::leafLabel(1), 0.5f));
  const TofCameraParams params = noiseless();
  const Pinhole pin(params);
  // A 1 mm strip at 0.5 m centred on column 10 covers 1 / 2.27 = 44 % of that pixel's width:
  // less area than the wall, but 4x the amplitude per area (1 / 0.5^2 vs 1 / 1^2), so it wins.
  // Column 10 passes x = -0.247 at 0.7 m, clear of the stem plate (x >= -0.19).
  const double strip_x = (10 + 0.5 - pin.cx) / pin.fx * 0.5;
  mesh.append(makeQuad(Vector3d(strip_x, 0, 0.5), Vector3d(0.0005, 0, 0), Vector3d(0, 0.1, 0),
                       core::leafLabel(2), 0.5f, 1));
  const TofFrame f = TofCameraSim(mesh, params).render(core::Pose::Identity(), 1);
  const auto label = [&](std::uint32_t col, std::uint32_t row) {
    return f.labels.labels[row * f.labels.width + col];
  };
  // Plate centres (+-0.1, 0, 0.7) project to col = 88 +- 0.1 / 0.7 * fx = 88 +- 31.4.
  EXPECT_EQ(label(57, 72), core::kLabelStem);
  EXPECT_EQ(label(119, 72), core::leafLabel(1));
  EXPECT_EQ(label(88, 20), core::kLabelBackground);  // above both plates: the wall
  EXPECT_EQ(label(10, 72), core::leafLabel(2));
  EXPECT_EQ(label(9, 72), core::kLabelBackground);  // the strip does not reach neighbours
  EXPECT_EQ(label(11, 72), core::kLabelBackground);
}

TEST(TofCameraSim, PointTargetLandsOnItsPixel) {
  const TofCameraParams params = noiseless();
  const Pinhole pin(params);
  // A camera somewhere in the base frame, turned about a skew axis.
  core::Pose T_base_tof = core::Pose::Identity();
  T_base_tof.rotate(Eigen::AngleAxisd(0.7, Vector3d(0.3, -1.0, 0.5).normalized()));
  T_base_tof.pretranslate(Vector3d(0.3, -0.2, 0.5));
  // (150, 20) is right and up of the centre, (30, 100) left and down: x right, y down.
  for (const auto& [col, row] : {std::pair{150, 20}, std::pair{30, 100}}) {
    const Vector3d ray = pin.ray(col, row);
    const Vector3d target_tof = 1.0 * ray;
    // A 3 mm square facing the camera: 3 mrad across, inside the 4.5 mrad pixel.
    const Vector3d su = ray.cross(Vector3d::UnitY()).normalized() * 0.0015;
    const Vector3d sv = ray.cross(su).normalized() * 0.0015;
    Mesh target_base = makeQuad(T_base_tof * target_tof, T_base_tof.linear() * su,
                                T_base_tof.linear() * sv, core::kLabelStem, 1.0f, 1);
    const TofFrame f = TofCameraSim(target_base, params).render(T_base_tof, 1);
    for (int r = 0; r < params.height; ++r) {
      for (int c = 0; c < params.width; ++c) {
        const core::TofPoint& p = f.cloud.at(c, r);
        if (c == col && r == row) {
          ASSERT_TRUE(p.valid());
          EXPECT_LT((xyz(p) - target_tof).norm(), 1e-4);
        } else {
          ASSERT_FALSE(p.valid()) << c << "," << r;
        }
      }
    }
  }
}

}  // namespace
}  // namespace phenoarm::devices::sim
