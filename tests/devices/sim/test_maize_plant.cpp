// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/maize_plant.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/types.h"
#include "devices/sim/leaf_blade.h"

namespace phenoarm::devices::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Recorded from the first build (see FirstDrawsArePinned).
constexpr double kPinnedStemHeightV3Seed7 = 0.091365758284695925;
constexpr double kPinnedLeaf1LengthV3Seed7 = 0.082439370951931185;
constexpr GrowthStage kStages[] = {GrowthStage::V2, GrowthStage::V3, GrowthStage::V4,
                                   GrowthStage::V5};

MaizePlant plantAt(GrowthStage stage, std::uint64_t seed) {
  MaizePlantParams params;
  params.stage = stage;
  return generateMaizePlant(params, seed);
}

double triangleArea(const Mesh& mesh, const Eigen::Vector3i& t) {
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

double polylineLength(const std::vector<Eigen::Vector3d>& line) {
  double length = 0;
  for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

double angleDiff(double a, double b) {
  return std::atan2(std::sin(a - b), std::cos(a - b));
}

TEST(MaizePlant, SameSeedSameMeshAndTruth) {
  const MaizePlant a = plantAt(GrowthStage::V4, 42);
  const MaizePlant b = plantAt(GrowthStage::V4, 42);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  ASSERT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) {
    ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]) << "vertex " << i;  // bitwise equal
  }
  for (std::size_t i = 0; i < a.mesh.triangles.size(); ++i) {
    ASSERT_EQ(a.mesh.triangles[i], b.mesh.triangles[i]);
  }
  EXPECT_EQ(a.mesh.labels, b.mesh.labels);
  EXPECT_EQ(a.mesh.reflectivity, b.mesh.reflectivity);
  EXPECT_EQ(a.truth.stem_height_m, b.truth.stem_height_m);
  EXPECT_EQ(a.truth.plant_height_m, b.truth.plant_height_m);
  EXPECT_EQ(a.truth.stem_diameter_m, b.truth.stem_diameter_m);
  ASSERT_EQ(a.truth.leaves.size(), b.truth.leaves.size());
  for (std::size_t k = 0; k < a.truth.leaves.size(); ++k) {
    EXPECT_EQ(a.truth.leaves[k].length_m, b.truth.leaves[k].length_m);
    EXPECT_EQ(a.truth.leaves[k].area_m2, b.truth.leaves[k].area_m2);
    EXPECT_EQ(a.truth.leaves[k].tip_base, b.truth.leaves[k].tip_base);
    EXPECT_EQ(a.truth.leaves[k].midrib_base, b.truth.leaves[k].midrib_base);
  }
}

TEST(MaizePlant, DifferentSeedDifferentPlant) {
  const MaizePlant a = plantAt(GrowthStage::V4, 42);
  const MaizePlant b = plantAt(GrowthStage::V4, 43);
  EXPECT_NE(a.truth.stem_height_m, b.truth.stem_height_m);
  EXPECT_NE(a.truth.leaves[0].length_m, b.truth.leaves[0].length_m);
  const bool same_vertices =
      a.mesh.vertices.size() == b.mesh.vertices.size() &&
      std::equal(a.mesh.vertices.begin(), a.mesh.vertices.end(), b.mesh.vertices.begin());
  EXPECT_FALSE(same_vertices);
}

TEST(MaizePlant, FirstDrawsArePinned) {
  // Pins the generator to the standard-fixed mt19937_64 sequence and our own conversions:
  // seed 7 must give the same plant on every platform, so these figures, printed once by
  // this build, must never change (a change means sessions are no longer reproducible).
  const MaizePlant p = plantAt(GrowthStage::V3, 7);
  EXPECT_EQ(p.truth.leaf_count, 4);
  EXPECT_NEAR(p.truth.stem_height_m, kPinnedStemHeightV3Seed7, 1e-12);
  EXPECT_NEAR(p.truth.leaves[0].length_m, kPinnedLeaf1LengthV3Seed7, 1e-12);
}

TEST(MaizePlant, LeafCountAndLabelsPerStage) {
  for (GrowthStage stage : kStages) {
    const int collared = static_cast<int>(stage);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const MaizePlant p = plantAt(stage, seed);
      // n collared leaves plus the whorl leaf.
      EXPECT_EQ(p.truth.leaf_count, collared + 1);
      ASSERT_EQ(static_cast<int>(p.truth.leaves.size()), collared + 1);
      std::set<std::uint32_t> labels(p.mesh.labels.begin(), p.mesh.labels.end());
      std::set<std::uint32_t> expected{core::kLabelStem};
      for (int k = 1; k <= collared + 1; ++k) expected.insert(core::leafLabel(k));
      EXPECT_EQ(labels, expected) << "stage V" << collared << " seed " << seed;
      EXPECT_EQ(p.mesh.labels.size(), p.mesh.triangles.size());
      EXPECT_EQ(p.mesh.reflectivity.size(), p.mesh.triangles.size());
    }
  }
}

TEST(MaizePlant, LeafLengthIsMidribArcLengthAndMidribLiesOnMesh) {
  for (GrowthStage stage : kStages) {
    const MaizePlant p = plantAt(stage, 11);
    for (const core::LeafTruth& leaf : p.truth.leaves) {
      ASSERT_GE(leaf.midrib_base.size(), 9u);
      EXPECT_NEAR(leaf.length_m, polylineLength(leaf.midrib_base), 1e-12);
      EXPECT_EQ(leaf.base_base, leaf.midrib_base.front());
      EXPECT_EQ(leaf.tip_base, leaf.midrib_base.back());
      // Sampled densely enough for a 3.4 mm camera footprint.
      const double step = leaf.length_m / (leaf.midrib_base.size() - 1);
      EXPECT_LE(step, kMidribStepM + 1e-12);
      std::vector<Eigen::Vector3d> leaf_vertices;
      for (std::size_t t = 0; t < p.mesh.triangles.size(); ++t) {
        if (p.mesh.labels[t] != core::leafLabel(leaf.index)) continue;
        for (int c = 0; c < 3; ++c) {
          leaf_vertices.push_back(p.mesh.vertices[p.mesh.triangles[t][c]].cast<double>());
        }
      }
      ASSERT_FALSE(leaf_vertices.empty());
      double worst = 0;
      for (const Eigen::Vector3d& m : leaf.midrib_base) {
        double nearest = 1e9;
        for (const Eigen::Vector3d& v : leaf_vertices) nearest = std::min(nearest, (v - m).norm());
        worst = std::max(worst, nearest);
      }
      // 1 mm: far below the camera footprint; the generator puts the midrib on vertices.
      EXPECT_LT(worst, 0.001) << "leaf " << leaf.index;
    }
  }
}

TEST(MaizePlant, TruthAnglesAndCentreMatchTheMidrib) {
  const MaizePlant p = plantAt(GrowthStage::V5, 3);
  for (const core::LeafTruth& leaf : p.truth.leaves) {
    const Eigen::Vector3d chord = leaf.tip_base - leaf.base_base;
    EXPECT_NEAR(leaf.inclination_rad, std::atan2(chord.z(), chord.head<2>().norm()), 1e-12);
    EXPECT_NEAR(leaf.azimuth_rad, std::atan2(chord.y(), chord.x()), 1e-12);
    // The centre splits the midrib into two halves of equal arc length: its distances to the
    // base and tip along the polyline are both half the length, so the straight distances
    // are at most half the length.
    EXPECT_LE((leaf.center_base - leaf.base_base).norm(), 0.5 * leaf.length_m + 1e-9);
    EXPECT_LE((leaf.center_base - leaf.tip_base).norm(), 0.5 * leaf.length_m + 1e-9);
    EXPECT_GT((leaf.center_base - leaf.base_base).norm(), 0.25 * leaf.length_m);
  }
}

TEST(MaizePlant, LeavesNumberedByBaseHeightWhorlOnTop) {
  for (GrowthStage stage : kStages) {
    for (std::uint64_t seed = 100; seed < 120; ++seed) {
      const MaizePlant p = plantAt(stage, seed);
      for (std::size_t k = 0; k < p.truth.leaves.size(); ++k) {
        EXPECT_EQ(p.truth.leaves[k].index, static_cast<int>(k) + 1);
        if (k > 0) {
          EXPECT_GT(p.truth.leaves[k].base_base.z(), p.truth.leaves[k - 1].base_base.z());
        }
      }
      // The whorl leaf leaves the stem at 78..88 deg and droops by at most 0.45 rad towards
      // its tip, so its chord stays steeper than ~60 deg; 0.9 rad (52 deg) leaves a margin.
      EXPECT_GT(p.truth.leaves.back().inclination_rad, 0.9);
      // It emerges from the stem top, above the top collar (stem height is to that collar;
      // the default stem base is at z = 0.14).
      EXPECT_GT(p.truth.leaves.back().base_base.z() - 0.14, p.truth.stem_height_m);
      EXPECT_NEAR(p.truth.leaves[p.truth.leaves.size() - 2].base_base.z() - 0.14,
                  p.truth.stem_height_m, 1e-12);
    }
  }
}

TEST(MaizePlant, DistichousPhyllotaxy) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const MaizePlant p = plantAt(GrowthStage::V5, seed);
    for (std::size_t k = 1; k < p.truth.leaves.size(); ++k) {
      // The first midrib segment points along the leaf's base azimuth.
      const auto az = [](const core::LeafTruth& l) {
        const Eigen::Vector3d d = l.midrib_base[1] - l.midrib_base[0];
        return std::atan2(d.y(), d.x());
      };
      const double turn = std::abs(angleDiff(az(p.truth.leaves[k]), az(p.truth.leaves[k - 1])));
      // 180 deg, each leaf jittered by at most 20 deg: the turn is at least 140 deg.
      EXPECT_GE(turn, (140.0 - 0.1) * kPi / 180.0) << "seed " << seed << " leaf " << k + 1;
    }
  }
}

TEST(MaizePlant, AreaIsTriangleSumAndPlausible) {
  for (GrowthStage stage : kStages) {
    const MaizePlant p = plantAt(stage, 5);
    std::map<std::uint32_t, double> area;
    for (std::size_t t = 0; t < p.mesh.triangles.size(); ++t) {
      area[p.mesh.labels[t]] += triangleArea(p.mesh, p.mesh.triangles[t]);
    }
    for (const core::LeafTruth& leaf : p.truth.leaves) {
      const double sum = area[core::leafLabel(leaf.index)];
      EXPECT_NEAR(leaf.area_m2, sum, 1e-9 * sum);
      // Maize blades: area ~ 0.75 L W (Montgomery); our width profiles integrate to
      // 0.69..0.80 of L W (whorl: wider base), the mesh chords lose a little.
      const double ratio = leaf.area_m2 / (leaf.length_m * leaf.width_m);
      EXPECT_GT(ratio, 0.6) << "leaf " << leaf.index;
      EXPECT_LT(ratio, 0.82) << "leaf " << leaf.index;
    }
  }
}

struct RangeStats {
  double lo = 1e9, hi = -1e9;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

TEST(MaizePlant, RealisticRangesOverManySeeds) {
  std::map<int, RangeStats> stem_by_stage, longest_by_stage, leaf_by_stage;
  for (GrowthStage stage : kStages) {
    const int n = static_cast<int>(stage);
    for (std::uint64_t seed = 1000; seed < 1050; ++seed) {  // 4 x 50 = 200 plants
      const MaizePlant p = plantAt(stage, seed);
      const core::PlantTruth& t = p.truth;
      EXPECT_GE(t.stem_height_m, 0.030);
      EXPECT_LE(t.stem_height_m, 0.220);
      EXPECT_GE(t.stem_diameter_m, 0.004);
      EXPECT_LE(t.stem_diameter_m, 0.015);
      EXPECT_LT(t.stem_height_m, t.plant_height_m);
      // Leaves reach well above the stem, but a seedling stays under ~0.8 m.
      EXPECT_LT(t.plant_height_m, 0.8);
      stem_by_stage[n].add(t.stem_height_m);
      double longest = 0;
      for (const core::LeafTruth& leaf : t.leaves) {
        EXPECT_GE(leaf.length_m, 0.020);
        EXPECT_LE(leaf.length_m, 0.560);
        // Max width 0.08..0.12 of the length, at least 5 mm (1e-9: rounding).
        EXPECT_GE(leaf.width_m, std::max(0.005, 0.08 * leaf.length_m) * 0.999);
        EXPECT_LE(leaf.width_m, std::max(0.005, 0.12 * leaf.length_m) + 1e-9);
        for (const Eigen::Vector3d& m : leaf.midrib_base) {
          EXPECT_GT(m.z(), 0.14) << "midrib under the soil, seed " << seed;
        }
        leaf_by_stage[n].add(leaf.length_m);
        longest = std::max(longest, leaf.length_m);
      }
      longest_by_stage[n].add(longest);
      // Lower collared leaves are shorter than upper ones (ranks grow by >= 45 mm nominal,
      // jitter +-7% cannot reverse that).
      for (int k = 1; k < n; ++k) EXPECT_LT(t.leaves[k - 1].length_m, t.leaves[k].length_m);
      EXPECT_LT(p.mesh.triangles.size(), 60000u);
    }
  }
  // V2: leaves about 60-180 mm (leaf 1 ~ 70-95 mm, the whorl leaf as short as 55 mm).
  EXPECT_GE(leaf_by_stage[2].lo, 0.050);
  EXPECT_LE(leaf_by_stage[2].hi, 0.180);
  // V5: the upper leaves reach 300..560 mm.
  EXPECT_GE(longest_by_stage[5].lo, 0.300);
  EXPECT_LE(longest_by_stage[5].hi, 0.560);
  // Stem height grows with stage.
  for (int n = 3; n <= 5; ++n) EXPECT_GT(stem_by_stage[n].hi, stem_by_stage[n - 1].hi);
  // The draws spread over the range rather than sticking to one value.
  EXPECT_GT(stem_by_stage[5].hi - stem_by_stage[5].lo, 0.04);
}

TEST(MaizePlant, StemStandsOnTheGivenBase) {
  MaizePlantParams params;
  params.stage = GrowthStage::V3;
  params.stem_base_base = {0.5, 0.1, 0.2};
  params.max_stem_tilt_rad = 0.0;
  const MaizePlant p = generateMaizePlant(params, 9);
  float lo = 1e9f;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  int count = 0;
  for (std::size_t t = 0; t < p.mesh.triangles.size(); ++t) {
    if (p.mesh.labels[t] != core::kLabelStem) continue;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f& v = p.mesh.vertices[p.mesh.triangles[t][c]];
      lo = std::min(lo, v.z());
      centroid += v.head<2>().cast<double>();
      ++count;
    }
  }
  // The tube starts 3 mm under the soil so bumpy soil never shows a gap below it.
  EXPECT_NEAR(lo, 0.2 - 0.003, 1e-6);
  centroid /= count;
  // Untilted: the tube's vertices are symmetric about the axis through the base point
  // (the cap centres add only axis points).
  EXPECT_NEAR(centroid.x(), 0.5, 1e-6);
  EXPECT_NEAR(centroid.y(), 0.1, 1e-6);
  // Heights are measured from this base.
  EXPECT_GT(p.truth.stem_height_m, 0.050 - 0.001);
  EXPECT_LT(p.truth.stem_height_m, 0.100 + 0.001);
}

TEST(MaizePlant, ParsesGrowthStage) {
  ASSERT_TRUE(parseGrowthStage("V2").ok());
  EXPECT_EQ(parseGrowthStage("V2").value(), GrowthStage::V2);
  EXPECT_EQ(parseGrowthStage("v5").value(), GrowthStage::V5);
  EXPECT_FALSE(parseGrowthStage("V6").ok());
  EXPECT_FALSE(parseGrowthStage("").ok());
  EXPECT_NE(parseGrowthStage("V9").error().message.find("V9"), std::string::npos);
}

}  // namespace
}  // namespace phenoarm::devices::sim
