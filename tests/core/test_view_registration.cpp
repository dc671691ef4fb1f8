// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/view_registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "core/outlier_removal.h"
#include "core/workspace_crop.h"
#include "sim_cloud_fixture.h"

namespace phenoarm::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Eigen::Vector3d kCentre(0.05, 0.05, 0.05);

/// A rotation of `deg` degrees about `axis` through `centre`, then a shift of `shift_m`
/// along `direction`.
Pose perturbation(double deg, const Eigen::Vector3d& axis, const Eigen::Vector3d& centre,
                  double shift_m, const Eigen::Vector3d& direction) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  T.translation() = centre - T.linear() * centre + shift_m * direction.normalized();
  return T;
}

/// A corner of three orthogonal 10 cm squares and a 3 cm sphere in it: every translation and
/// rotation moves some surface along its normal. Sampled at random (about one point per 3 mm
/// square), each view with its own seed, so two views never share a point and there is no
/// lattice for the nearest-neighbour metric to lock onto.
void addCorner(MergedCloud& c, std::uint8_t view, std::uint32_t seed, const Pose& T) {
  std::mt19937 rng(seed);  // mt19937's sequence is fixed by the standard
  const auto u = [&] { return static_cast<double>(rng()) / 4294967296.0; };
  const auto add = [&](const Eigen::Vector3d& p) {
    c.points_base.push_back((T * p).cast<float>());
    c.view_index.push_back(view);
  };
  for (int k = 0; k < 1100; ++k) {
    add({0.1 * u(), 0.1 * u(), 0.0});
    add({0.0, 0.1 * u(), 0.1 * u()});
    add({0.1 * u(), 0.0, 0.1 * u()});
  }
  for (int k = 0; k < 1250; ++k) {
    const double z = 2 * u() - 1, az = 2 * kPi * u();
    const double s = std::sqrt(1 - z * z);
    add(kCentre + 0.03 * Eigen::Vector3d(s * std::cos(az), s * std::sin(az), z));
  }
}

/// Mean displacement |T p - p| over the corner's extent (the cube's 8 vertices and centre).
double meanDisplacement(const Pose& T) {
  double sum = 0;
  int n = 0;
  for (double x : {0.0, 0.1}) {
    for (double y : {0.0, 0.1}) {
      for (double z : {0.0, 0.1}) {
        sum += (T * Eigen::Vector3d(x, y, z) - Eigen::Vector3d(x, y, z)).norm();
        ++n;
      }
    }
  }
  return (sum + (T * kCentre - kCentre).norm()) / (n + 1);
}

const Pose kPerturbation = perturbation(1.0, {0.3, -0.5, 0.8}, kCentre, 0.005, {1.0, 0.4, -0.3});

TEST(ViewRegistration, RecoversAKnownPerturbationPointToPlane) {
  MergedCloud c;
  addCorner(c, 0, 1, kPerturbation);     // the view to correct
  addCorner(c, 1, 2, Pose::Identity());  // the reference (the middle of views {0, 1})
  const IcpResult r = refineViewsIcp(c);
  EXPECT_EQ(r.reference_view, 1);
  ASSERT_EQ(r.views.size(), 1u);
  const ViewCorrection& v = r.views[0];
  EXPECT_TRUE(v.accepted);
  const double before = meanDisplacement(kPerturbation);
  const double after = meanDisplacement(v.T_refined_original * kPerturbation);
  std::printf("[icp] corner: error %.2f -> %.3f mm in %d iterations, fitness %.2f\n", before * 1e3,
              after * 1e3, v.iterations, v.fitness);
  EXPECT_GT(before, 0.005);  // the shift alone is 5 mm
  // Noise-free surfaces sampled on grids offset by half a pitch: the pairs' planes are exact,
  // so what is left is the prior's pull and the convergence threshold, well under 0.3 mm.
  EXPECT_LT(after, 0.0003);
  EXPECT_LT(v.metric_after_m, v.metric_before_m);
  EXPECT_LE(r.metric_after_m, r.metric_before_m);
  EXPECT_GT(v.fitness, 0.5);
  ASSERT_EQ(r.corrections.size(), 2u);
  EXPECT_TRUE(r.corrections[1].isApprox(Pose::Identity()));
  // The returned cloud carries the correction: view 0's first point is back on its square.
  const Eigen::Vector3f first = r.cloud.points_base[0];
  EXPECT_NEAR(first.z(), 0.0f, 0.0005f);
}

TEST(ViewRegistration, RecoversAKnownPerturbationPointToPoint) {
  MergedCloud c;
  addCorner(c, 0, 1, kPerturbation);
  addCorner(c, 1, 2, Pose::Identity());
  IcpParams params;
  params.method = IcpMethod::PointToPoint;
  params.max_iterations = 100;  // point-to-point converges linearly
  const IcpResult r = refineViewsIcp(c, params);
  ASSERT_EQ(r.views.size(), 1u);
  EXPECT_TRUE(r.views[0].accepted);
  // Point pairs are up to half a grid pitch apart on offset grids, so point-to-point stops
  // short: a fifth of the error left is a generous bound.
  EXPECT_LT(meanDisplacement(r.views[0].T_refined_original * kPerturbation),
            0.2 * meanDisplacement(kPerturbation));
}

TEST(ViewRegistration, CorrectPosesNeverWorsenTheMetric) {
  MergedCloud c;
  addCorner(c, 0, 1, Pose::Identity());
  addCorner(c, 1, 2, Pose::Identity());
  const IcpResult r = refineViewsIcp(c);
  ASSERT_EQ(r.views.size(), 1u);
  EXPECT_LE(r.metric_after_m, r.metric_before_m);
  // Accepted or not, whatever is applied moves the view by less than a tenth of a millimetre.
  EXPECT_LT(meanDisplacement(r.corrections[0]), 1e-4);
}

TEST(ViewRegistration, ImplausibleCorrectionFallsBackToTheArmPose) {
  MergedCloud c;
  addCorner(c, 0, 1, kPerturbation);
  addCorner(c, 1, 2, Pose::Identity());
  IcpParams params;
  params.max_correction_translation_m = 0.001;  // the 5 mm correction is now implausible
  const IcpResult r = refineViewsIcp(c, params);
  ASSERT_EQ(r.views.size(), 1u);
  EXPECT_FALSE(r.views[0].accepted);
  EXPECT_TRUE(r.corrections[0].isApprox(Pose::Identity()));
  EXPECT_EQ(r.metric_after_m, r.metric_before_m);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.cloud.points_base, c.points_base);
}

TEST(ViewRegistration, DegenerateInputsGiveIdentityWithWarnings) {
  EXPECT_TRUE(refineViewsIcp(MergedCloud{}).corrections.empty());

  MergedCloud one;
  addCorner(one, 0, 1, Pose::Identity());
  const IcpResult single = refineViewsIcp(one);
  EXPECT_TRUE(single.views.empty());
  ASSERT_EQ(single.warnings.size(), 1u);

  MergedCloud no_index = one;
  no_index.view_index.clear();
  EXPECT_EQ(refineViewsIcp(no_index).warnings.size(), 1u);

  MergedCloud two = one;
  addCorner(two, 2, 3, Pose::Identity());
  IcpParams params;
  params.reference_view = 1;  // no point has view index 1
  const IcpResult missing = refineViewsIcp(two, params);
  ASSERT_EQ(missing.warnings.size(), 1u);
  EXPECT_EQ(missing.corrections.size(), 3u);
  for (const Pose& T : missing.corrections) EXPECT_TRUE(T.isApprox(Pose::Identity()));

  // Two views that do not overlap at all: nothing to align.
  MergedCloud apart = one;
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(1.0, 0, 0);
  addCorner(apart, 1, 2, far);
  const IcpResult disjoint = refineViewsIcp(apart);
  ASSERT_EQ(disjoint.views.size(), 1u);
  EXPECT_FALSE(disjoint.views[0].accepted);
  EXPECT_FALSE(disjoint.warnings.empty());
}

TEST(ApplyViewCorrections, MovesEachPointByItsViewsCorrection) {
  MergedCloud c;
  c.points_base = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  c.view_index = {0, 1, 2};
  Pose shift = Pose::Identity();
  shift.translation() = Eigen::Vector3d(0, 0, 0.5);
  const MergedCloud out = applyViewCorrections(c, {Pose::Identity(), shift});  // view 2 has none
  EXPECT_TRUE(out.points_base[0].isApprox(Eigen::Vector3f(1, 0, 0)));
  EXPECT_TRUE(out.points_base[1].isApprox(Eigen::Vector3f(1, 0, 0.5f)));
  EXPECT_TRUE(out.points_base[2].isApprox(Eigen::Vector3f(1, 0, 0)));
}

// --- simulated sessions -------------------------------------------------------------------

/// Mean |C * D * p - p| over the points of `view` in `truth` (the merge with the exact poses):
/// how far view `view` is from where it belongs after perturbation D and correction C.
double viewError(const MergedCloud& truth, int view, const Pose& D, const Pose& C) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < truth.points_base.size(); ++i) {
    if (truth.view_index[i] != view) continue;
    const Eigen::Vector3d p = truth.points_base[i].cast<double>();
    sum += (C * (D * p) - p).norm();
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

TEST(ViewRegistration, SimulatedPerturbedViewIsPulledBack) {
  // 8 plants (V2..V5 twice); in turn view 0 or view 2 is moved by 1 degree about a tilted axis
  // through the plant plus 5 mm, in a direction that changes with the plant. ICP runs on the
  // crop box (plant, pot and soil: structure in every direction), as the pipeline would.
  testing::TempDir dir("icp");
  double before_sum = 0, after_sum = 0;
  int accepted = 0;
  for (int k = 0; k < 8; ++k) {
    // The thesis's three views, so that view 1 is the middle one and views 0 and 2 its sides.
    devices::sim::SimulatedSessionParams params =
        testing::simParams(static_cast<devices::sim::GrowthStage>(2 + k % 4));
    params.views.azimuths_deg = {-35, 0, 35};
    const testing::SimCase c = testing::simulateCase(params, 6000 + k, dir.path());
    const LoadedSession filtered =
        testing::filterViews(c.session, [](const Cloud& v) { return removeFlyingPixels(v).cloud; });
    const Workspace& ws = c.session.manifest.workspace;
    const MergedCloud truth = cropToWorkspace(mergeViews(filtered, {}), ws).in_box;
    const int moved = k % 2 == 0 ? 0 : 2;
    const double a = 0.7 * k;
    const Pose D = perturbation(1.0, {std::cos(a), std::sin(a), 0.7}, {0.80, 0.0, 0.20}, 0.005,
                                {std::sin(a), std::cos(a), 0.3});
    LoadedSession perturbed = filtered;
    perturbed.manifest.views[static_cast<std::size_t>(moved)].T_base_flange =
        D * perturbed.manifest.views[static_cast<std::size_t>(moved)].T_base_flange;
    const IcpResult r = refineViewsIcp(cropToWorkspace(mergeViews(perturbed, {}), ws).in_box);
    EXPECT_EQ(r.reference_view, 1);
    EXPECT_LE(r.metric_after_m, r.metric_before_m);
    const double before = viewError(truth, moved, D, Pose::Identity());
    const double after = viewError(truth, moved, D, r.corrections[static_cast<std::size_t>(moved)]);
    const int other = 2 - moved;
    const double other_after =
        viewError(truth, other, Pose::Identity(), r.corrections[static_cast<std::size_t>(other)]);
    std::printf(
        "[icp] plant %d: moved view %d error %.2f -> %.2f mm, other view %.2f mm, metric %.2f -> "
        "%.2f mm\n",
        k, moved, before * 1e3, after * 1e3, other_after * 1e3, r.metric_before_m * 1e3,
        r.metric_after_m * 1e3);
    before_sum += before;
    after_sum += after;
    for (const ViewCorrection& v : r.views) accepted += v.view == moved && v.accepted;
    // An applied correction never moves a view by much more than the noise-fitting drift
    // seen from exact poses (up to ~2 mm on these plants).
    EXPECT_LT(after, before + 0.0005);
    EXPECT_LT(other_after, 0.0025);
  }
  // Measured: ~5.3 mm -> ~2.3 mm on average, most views accepted. ICP's optimum on these
  // thin, noisy overlaps lies 1-2 mm from the truth, so it cannot get much closer.
  EXPECT_GE(accepted, 5);
  EXPECT_LT(after_sum, 0.6 * before_sum);
}

TEST(ViewRegistration, SimulatedExactPosesNeverWorsenTheMetric) {
  testing::TempDir dir("icp_exact");
  for (int k = 0; k < 6; ++k) {
    const testing::SimCase c =
        testing::simulateCase(testing::simParams(static_cast<devices::sim::GrowthStage>(2 + k % 4)),
                              7000 + k, dir.path());
    const LoadedSession filtered =
        testing::filterViews(c.session, [](const Cloud& v) { return removeFlyingPixels(v).cloud; });
    const MergedCloud box =
        cropToWorkspace(mergeViews(filtered, {}), c.session.manifest.workspace).in_box;
    const IcpResult r = refineViewsIcp(box);
    EXPECT_LE(r.metric_after_m, r.metric_before_m);
    for (const ViewCorrection& v : r.views) {
      EXPECT_LE(v.accepted ? v.metric_after_m : v.metric_before_m, v.metric_before_m);
      const double moved = viewError(box, v.view, Pose::Identity(), v.T_refined_original);
      std::printf(
          "[icp] exact poses, plant %d view %d: accepted %d, moved %.2f mm (ICP alone %.2f mm), "
          "fitness %.2f\n",
          k, v.view, v.accepted, moved * 1e3,
          viewError(box, v.view, Pose::Identity(), v.T_icp) * 1e3, v.fitness);
      // The 5 % improvement bar keeps most noise fits out; what gets through moves < 2.5 mm.
      EXPECT_LT(moved, 0.0025);
    }
  }
}

}  // namespace
}  // namespace phenoarm::core
