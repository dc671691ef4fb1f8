// SPDX-License-Identifier: GPL-3.0-or-later
// Loading and normalising seg4maize plants (core/seg4maize_plant.h), and stem/leaf
// segmentation of a few real plants scored against their organ partition.
#include "core/seg4maize_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>

#include <Eigen/Geometry>

#include "core/organ_segmentation_score.h"
#include "core/stem_leaf_segmentation.h"
#include "core/types.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::core {
namespace {

namespace fs = std::filesystem;
using phenoarm::testing::TempDir;

constexpr double kPi = 3.14159265358979323846;

void writePly(const fs::path& path, const std::vector<Eigen::Vector3d>& pts) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  out.precision(10);
  for (const auto& p : pts) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
}

/// A synthetic seedling in the plant frame, centimetres: a stem cylinder of radius 0.3 cm
/// and length 5 cm standing on the origin, and two flat leaves 6 cm long and 1 cm wide
/// leaving it at 45 degrees from heights 3 and 4 cm on opposite sides.
struct SyntheticPlant {
  std::vector<Eigen::Vector3d> stem;
  std::vector<std::vector<Eigen::Vector3d>> leaves;
};

SyntheticPlant syntheticPlantCm() {
  SyntheticPlant p;
  for (int ring = 0; ring <= 50; ++ring) {
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * kPi * k / 16;
      p.stem.emplace_back(0.3 * std::cos(a), 0.3 * std::sin(a), 0.1 * ring);
    }
  }
  for (int leaf = 0; leaf < 2; ++leaf) {
    const double side = leaf == 0 ? 1 : -1;
    const Eigen::Vector3d start(0.3 * side, 0, 3.0 + leaf);
    const Eigen::Vector3d along = Eigen::Vector3d(side, 0, 1).normalized();
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i <= 60; ++i) {
      for (int j = -5; j <= 5; ++j)
        pts.push_back(start + along * (0.1 * i) + Eigen::Vector3d(0, 0.1 * j, 0));
    }
    p.leaves.push_back(std::move(pts));
  }
  return p;
}

/// Writes the synthetic plant into `dir` in a raw frame whose up axis is not z: rotated
/// by `R_raw_plant`, shifted, units centimetres.
void writeSynthetic(const fs::path& dir, const Eigen::Matrix3d& R_raw_plant) {
  fs::create_directories(dir);
  const SyntheticPlant p = syntheticPlantCm();
  const Eigen::Vector3d shift(12.5, -40, 7);
  const auto toRaw = [&](std::vector<Eigen::Vector3d> v) {
    for (auto& x : v) x = R_raw_plant * x + shift;
    return v;
  };
  writePly(dir / "1.ply", toRaw(p.stem));
  // Numbered with a gap, as nothing says the leaf files are consecutive.
  writePly(dir / "2.ply", toRaw(p.leaves[0]));
  writePly(dir / "5.ply", toRaw(p.leaves[1]));
}

TEST(Seg4MaizePlant, NormalisesATiltedCentimetrePlant) {
  TempDir dir("seg4maize");
  // Up in the raw frame along -y and a bit of x, as a scanner lying on its side would give.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.5 * kPi - 0.2, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  writeSynthetic(dir.path() / "plant_3", R);
  auto plant = loadSeg4MaizePlant(dir.path() / "plant_3");
  ASSERT_TRUE(plant) << plant.error().message;
  EXPECT_EQ(plant->name, "plant_3");
  EXPECT_EQ(plant->unit, "cm");  // a 6 mm stem read as 0.6 units
  EXPECT_DOUBLE_EQ(plant->metres_per_unit, 0.01);
  EXPECT_EQ(plant->leaf_count, 2);
  EXPECT_EQ(plant->organ_files, (std::vector<std::string>{"1.ply", "2.ply", "5.ply"}));
  // The narrower width of a 16-point ring of radius 3 mm is 2 r cos(11.25 deg) or 2 r.
  EXPECT_NEAR(plant->stem_diameter_m, 0.006, 0.0002);
  EXPECT_NEAR(plant->stem_length_m, 0.05, 1e-6);
  EXPECT_NEAR(plant->up_raw.dot(R * Eigen::Vector3d::UnitZ()), 1.0, 1e-6);
  // Leaf 2 tops out at 4 cm + 6 cm * sin(45 deg).
  EXPECT_NEAR(plant->height_m, 0.04 + 0.06 * std::sqrt(0.5), 1e-6);
  EXPECT_EQ(plant->points_below_base, 0u);
  ASSERT_EQ(plant->points.size(), plant->truth_labels.size());
  std::size_t stem = 0;
  for (std::size_t i = 0; i < plant->points.size(); ++i) {
    const Eigen::Vector3f& q = plant->points[i];
    if (plant->truth_labels[i] != kLabelStem) {
      EXPECT_TRUE(isLeafLabel(plant->truth_labels[i]));
      continue;
    }
    ++stem;
    // Upright on the origin: every stem point within the 3 mm radius of the z axis, 0..5 cm.
    EXPECT_NEAR(q.head<2>().norm(), 0.003, 1e-5);
    EXPECT_GE(q.z(), -1e-6);
    EXPECT_LE(q.z(), 0.05 + 1e-6);
  }
  EXPECT_EQ(stem, 51u * 16u);
}

TEST(Seg4MaizePlant, UpsideDownScanKeepsTheBaseAtTheBottom) {
  TempDir dir("seg4maize");
  // Turned over: the stem base is the raw frame's highest stem point.
  writeSynthetic(dir.path() / "p",
                 Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix());
  auto plant = loadSeg4MaizePlant(dir.path() / "p");
  ASSERT_TRUE(plant) << plant.error().message;
  EXPECT_NEAR(plant->up_raw.z(), -1.0, 1e-6);
  EXPECT_NEAR(plant->height_m, 0.04 + 0.06 * std::sqrt(0.5), 1e-6);
}

TEST(Seg4MaizePlant, BadFoldersGiveClearErrors) {
  TempDir dir("seg4maize");
  auto absent = loadSeg4MaizePlant(dir.path() / "nothing");
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().code, ErrorCode::NotFound);

  const SyntheticPlant p = syntheticPlantCm();
  fs::create_directories(dir.path() / "no_stem");
  writePly(dir.path() / "no_stem" / "2.ply", p.leaves[0]);
  auto no_stem = loadSeg4MaizePlant(dir.path() / "no_stem");
  ASSERT_FALSE(no_stem);
  EXPECT_NE(no_stem.error().message.find("1.ply"), std::string::npos) << no_stem.error().message;

  fs::create_directories(dir.path() / "only_stem");
  writePly(dir.path() / "only_stem" / "1.ply", p.stem);
  auto only_stem = loadSeg4MaizePlant(dir.path() / "only_stem");
  ASSERT_FALSE(only_stem);
  EXPECT_EQ(only_stem.error().code, ErrorCode::InvalidInput);

  fs::create_directories(dir.path() / "broken");
  writePly(dir.path() / "broken" / "1.ply", p.stem);
  std::ofstream(dir.path() / "broken" / "2.ply")
      << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n1 2 3\n";
  auto broken = loadSeg4MaizePlant(dir.path() / "broken");
  ASSERT_FALSE(broken);
  EXPECT_NE(broken.error().message.find("truncated"), std::string::npos) << broken.error().message;
}

TEST(Seg4MaizePlant, ListsPlantFoldersInNumericOrder) {
  TempDir dir("seg4maize");
  for (const char* name : {"plant_10", "plant_2", "plant_1", "notes", "plant_x"})
    fs::create_directories(dir.path() / name);
  const auto list = listSeg4MaizePlants(dir.path());
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].filename(), "plant_1");
  EXPECT_EQ(list[1].filename(), "plant_2");
  EXPECT_EQ(list[2].filename(), "plant_10");
  EXPECT_TRUE(listSeg4MaizePlants(dir.path() / "absent").empty());
}

fs::path realDataDir() {
  return fs::path(PHENOARM_SHARED_DIR) / "data" / "seg4maize";
}

#define SKIP_WITHOUT_REAL_PLANTS()                                                              \
  if (!fs::is_directory(realDataDir() / "plant_1")) {                                           \
    GTEST_SKIP() << "the seg4maize plants are not at " << realDataDir().string()                \
                 << " (../shared/data/seg4maize beside the checkout); nothing to test against"; \
  }

TEST(Seg4MaizeRealPlants, UnitsAndUpAxisFromTheGeometry) {
  SKIP_WITHOUT_REAL_PLANTS();
  const auto folders = listSeg4MaizePlants(realDataDir());
  ASSERT_EQ(folders.size(), 40u);
  for (const fs::path& folder : folders) {
    auto plant = loadSeg4MaizePlant(folder);
    ASSERT_TRUE(plant) << plant.error().message;
    // The data set's README: plants 1-30 are in millimetres, 31-40 in centimetres; the loader
    // is never told, it judges from the stem's thickness.
    const int n = std::atoi(plant->name.c_str() + 6);
    EXPECT_EQ(plant->unit, n <= 30 ? "mm" : "cm")
        << plant->name << ", stem " << plant->stem_diameter_m;
    // ... and they span seedlings of 9 cm to plants of about 1.75 m.
    EXPECT_GT(plant->height_m, 0.05) << plant->name;
    EXPECT_LT(plant->height_m, 2.0) << plant->name;
    // Leaves hang, but not below the soil: were up reversed, most of the plant would be.
    EXPECT_LT(static_cast<double>(plant->points_below_base),
              0.01 * static_cast<double>(plant->points.size()))
        << plant->name;
  }
}

TEST(Seg4MaizeRealPlants, SegmentationMatchesTheOrganPartition) {
  SKIP_WITHOUT_REAL_PLANTS();
  // Three plants in mm and two in cm, all under 0.65 m (the station frames up to 0.5 m),
  // taken from the start of each group rather than for their scores.
  const std::vector<std::string> names = {"plant_1", "plant_11", "plant_24", "plant_36",
                                          "plant_39"};
  double robust_organ = 0, thesis_organ = 0;
  for (const std::string& name : names) {
    auto plant = loadSeg4MaizePlant(realDataDir() / name);
    ASSERT_TRUE(plant) << plant.error().message;
    SegmentationParams params;
    params.method = SegmentationMethod::Robust;
    const auto robust = scoreOrganSegmentation(
        plant->truth_labels, segmentStemLeaves(plant->points, 0.0, params).labels);
    params.method = SegmentationMethod::Thesis;
    const auto thesis = scoreOrganSegmentation(
        plant->truth_labels, segmentStemLeaves(plant->points, 0.0, params).labels);
    // Measured with the defaults of this commit (bench-seg4maize): stem/leaf 88-95 %, organ
    // 80-91 % on these five. Five points below the lowest is room for small changes in the
    // segmentation; a real regression (a lost stem, merged leaves) costs far more. Part of
    // every leaf's sheath wraps the stem and is called stem, so 100 % is out of reach.
    EXPECT_GE(robust.stem_leaf_accuracy, 0.83) << name;
    EXPECT_GE(robust.organ_accuracy, 0.75) << name;
    // Leaf counts were exact or one short (the youngest leaves merge into the whorl).
    EXPECT_LE(std::abs(robust.predicted_leaves - robust.truth_leaves), 1) << name;
    robust_organ += robust.organ_accuracy;
    thesis_organ += thesis.organ_accuracy;
  }
  // The robust method is the default because it measures better; on these plants by about
  // 30 points of organ accuracy (the thesis method merges or drops leaves).
  EXPECT_GT(robust_organ, thesis_organ + 0.1 * static_cast<double>(names.size()));
}

TEST(Seg4MaizeRealPlants, TallPlantsAreSegmentedAtTheDesignHeight) {
  SKIP_WITHOUT_REAL_PLANTS();
  // The three tallest plants, 1.6 to 1.75 m with 9 or 10 leaves, their points 7.5-9.4 mm apart.
  for (const std::string name : {"plant_27", "plant_23", "plant_28"}) {
    auto plant = loadSeg4MaizePlant(realDataDir() / name);
    ASSERT_TRUE(plant) << plant.error().message;
    const StemLeafSegmentation seg = segmentStemLeaves(plant->points, 0.0);
    EXPECT_GT(seg.length_scale, 2.5) << name;
    const auto score = scoreOrganSegmentation(plant->truth_labels, seg.labels);
    // Measured (bench-seg4maize): exact on plants 23 and 27, plant 28 one leaf short (two of
    // its top leaves merged in the whorl).
    EXPECT_LE(std::abs(score.predicted_leaves - score.truth_leaves), 1) << name;
    EXPECT_GE(score.organ_accuracy, 0.8) << name;
    // At the seedlings' lengths their leaves break into pieces: 13 to 26 were counted.
    SegmentationParams as_is;
    as_is.design_plant_height_m = 0;
    const auto unscaled =
        scoreOrganSegmentation(plant->truth_labels, segmentStemLeaves(plant->points, 0.0, as_is).labels);
    EXPECT_GE(unscaled.predicted_leaves - unscaled.truth_leaves, 3) << name;
  }
}

/// Each plant gets its exact leaf count at the defaults, and `off_by` leaves more than its
/// truth with `rule_off` (the defaults with one rule switched off); the rule gives more of
/// the points their own organ's label (so it joins or splits the right points).
void expectExactOnlyWithTheRule(std::initializer_list<const char*> names, const SegmentationParams& rule_off,
                                int off_by) {
  for (const char* name : names) {
    auto plant = loadSeg4MaizePlant(realDataDir() / name);
    ASSERT_TRUE(plant) << plant.error().message;
    const auto with = scoreOrganSegmentation(plant->truth_labels, segmentStemLeaves(plant->points, 0.0).labels);
    EXPECT_EQ(with.predicted_leaves, with.truth_leaves) << name;
    const auto without =
        scoreOrganSegmentation(plant->truth_labels, segmentStemLeaves(plant->points, 0.0, rule_off).labels);
    EXPECT_EQ(without.predicted_leaves, without.truth_leaves + off_by) << name;
    EXPECT_GT(with.organ_accuracy, without.organ_accuracy) << name;
  }
}

TEST(Seg4MaizeRealPlants, AForkedWhorlCountsAsTwoLeaves) {
  SKIP_WITHOUT_REAL_PLANTS();
  // The four plants whose whorl forks into the unfolding leaf and the next one's tip (a 0.25 m
  // seedling and three tall plants): each exact, and one leaf short with the whorl kept whole.
  SegmentationParams whole;
  whole.split_whorl = false;
  expectExactOnlyWithTheRule({"plant_7", "plant_23", "plant_25", "plant_27"}, whole, -1);
}

TEST(Seg4MaizeRealPlants, AWhorlThatLinesTheTopLeafIsItsLowerPart) {
  SKIP_WITHOUT_REAL_PLANTS();
  // The four plants whose youngest leaf has opened and rises steeply from the top of the
  // stem column, which keeps only a sliver of it: each exact, and one leaf over when that
  // sliver counts as a whorl of its own.
  SegmentationParams apart;
  apart.whorl_sliver_max_share = 0;
  expectExactOnlyWithTheRule({"plant_9", "plant_12", "plant_20", "plant_21"}, apart, +1);
}

TEST(Seg4MaizeRealPlants, AShortFirstLeafBelowTheOthersIsALeaf) {
  SKIP_WITHOUT_REAL_PLANTS();
  // The three seedlings (0.18-0.29 m) whose first leaf is short and rises close to the stem,
  // 12-15 mm beyond the trunk: each exact, and one leaf short when that leaf is stem.
  SegmentationParams as_stem;
  as_stem.min_bottom_leaf_reach_m = 0;
  expectExactOnlyWithTheRule({"plant_8", "plant_24", "plant_26"}, as_stem, -1);
}

TEST(Seg4MaizeRealPlants, ABladeLeavingTheWhorlsTopIsTheWhorlsTip) {
  SKIP_WITHOUT_REAL_PLANTS();
  // The seedling whose youngest leaf rises in the stem column and bends out at the column's
  // top: exact, and one leaf over when its bent-out tip counts as an unfolded leaf.
  SegmentationParams tip_apart;
  tip_apart.unfolded_max_base_share = 1;
  expectExactOnlyWithTheRule({"plant_8"}, tip_apart, +1);
}

}  // namespace
}  // namespace phenoarm::core
