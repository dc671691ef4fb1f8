// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/workspace_crop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "core/outlier_removal.h"
#include "sim_cloud_fixture.h"

namespace phenoarm::core {
namespace {

using testing::PointTruth;

constexpr double kPi = 3.14159265358979323846;

// The analytic station: a pot like the simulator's (axis (0.80, 0), soil at 0.14 m, rim 1 cm
// above it, rim lip radius 79 mm), a stem, two leaves and optionally a wall and a table.
constexpr double kSoilZ = 0.14;
constexpr double kRimZ = 0.15;
constexpr double kLipR = 0.079;
constexpr double kInnerR = 0.072;
const Eigen::Vector2d kAxis(0.80, 0.0);

/// Points tagged plant (true) or background (false), with +-1 mm deterministic jitter.
class SceneBuilder {
 public:
  void add(const Eigen::Vector3d& p, bool plant) {
    // mt19937's sequence is fixed by the standard; the jitter keeps fits honest.
    const auto jitter = [&] { return (static_cast<double>(rng_()) / 4294967296.0 - 0.5) * 0.002; };
    cloud.points_base.push_back((p + Eigen::Vector3d(jitter(), jitter(), jitter())).cast<float>());
    cloud.view_index.push_back(0);
    cloud.pixel_index.push_back(static_cast<std::uint32_t>(plant_.size()));
    cloud.confidence.push_back(1.0f);
    cloud.amplitude.push_back(1000.0f);
    plant_.push_back(plant);
  }
  bool isPlant(const MergedCloud& c, std::size_t i) const { return plant_[c.pixel_index[i]]; }
  std::size_t count(bool plant) const {
    return static_cast<std::size_t>(std::count(plant_.begin(), plant_.end(), plant));
  }

  MergedCloud cloud;

 private:
  std::mt19937 rng_{7};
  std::vector<bool> plant_;
};

Eigen::Vector3d polar(double r, double a, double z) {
  return {kAxis.x() + r * std::cos(a), kAxis.y() + r * std::sin(a), z};
}

void addRing(SceneBuilder& s, double r0, double r1, double z, double step) {
  for (double r = r0; r <= r1 + 1e-9; r += step) {
    const int n = std::max(8, static_cast<int>(2 * kPi * r / step));
    for (int k = 0; k < n; ++k) s.add(polar(r, 2 * kPi * k / n, z), false);
  }
}

void addPot(SceneBuilder& s) {
  addRing(s, 0.0, kInnerR, kSoilZ, 0.003);   // soil
  addRing(s, kInnerR, kLipR, kRimZ, 0.002);  // rim top
  for (double z = kRimZ - 0.01; z < kRimZ; z += 0.003) addRing(s, kLipR, kLipR, z, 0.003);  // skirt
  for (double z = 0.11; z < kRimZ - 0.01; z += 0.003)
    addRing(s, 0.055 + 0.02 * z / 0.15, 0.055 + 0.02 * z / 0.15, z, 0.003);
}

/// A stem of radius 5 mm from the soil to 0.40 m, tilted by `tilt` rad towards +x.
void addStem(SceneBuilder& s, double tilt) {
  const Eigen::Vector3d dir(std::sin(tilt), 0.0, std::cos(tilt));
  const Eigen::Vector3d u = Eigen::Vector3d::UnitY(), v = dir.cross(u);
  for (double t = 0.0; t < 0.26; t += 0.003) {
    for (int k = 0; k < 10; ++k) {
      const double a = 2 * kPi * k / 10;
      s.add(Eigen::Vector3d(kAxis.x(), kAxis.y(), kSoilZ) + t * dir +
                0.005 * (std::cos(a) * u + std::sin(a) * v),
            true);
    }
  }
}

/// Leaf A: a horizontal strip at 0.25 m reaching out to x = 1.05 (towards a wall at 1.10).
/// Leaf B: out at 0.21 m to 10 cm from the axis, then hanging down outside the pot to 0.12 m,
/// below the rim and the soil.
void addLeaves(SceneBuilder& s) {
  for (double x = kAxis.x() + 0.006; x <= 1.05; x += 0.003) {
    for (double y = -0.01; y <= 0.01; y += 0.003) s.add({x, y, 0.25}, true);
  }
  for (double r = 0.006; r <= 0.14; r += 0.003) {
    const double z = r < 0.10 ? 0.21 : 0.21 - (r - 0.10) / 0.04 * 0.09;
    for (double w = -0.01; w <= 0.01; w += 0.003) s.add({kAxis.x() + w, kAxis.y() - r, z}, true);
  }
}

void addWall(SceneBuilder& s, double x) {
  for (double y = -0.4; y <= 0.4; y += 0.005) {
    for (double z = 0.11; z <= 0.6; z += 0.005) s.add({x, y, z}, false);
  }
}

Workspace boxAroundPot() {
  Workspace ws;
  ws.table_height_m = 0.0;
  ws.crop_min_base = Eigen::Vector3d(0.40, -0.40, kSoilZ - 0.03);
  ws.crop_max_base = Eigen::Vector3d(1.20, 0.40, kSoilZ + 0.90);
  return ws;
}

struct Tally {
  std::size_t plant_kept = 0, background_kept = 0;
};

Tally tally(const SceneBuilder& s, const MergedCloud& kept) {
  Tally t;
  for (std::size_t i = 0; i < kept.points_base.size(); ++i)
    (s.isPlant(kept, i) ? t.plant_kept : t.background_kept)++;
  return t;
}

TEST(WorkspaceCrop, EmptyCloudGivesEmptyResultAndWarning) {
  const CropResult r = cropToWorkspace(MergedCloud{}, boxAroundPot());
  EXPECT_TRUE(r.plant.points_base.empty());
  EXPECT_FALSE(r.soil_found);
  EXPECT_TRUE(std::isnan(r.soil_height_m));
  ASSERT_FALSE(r.warnings.empty());
}

TEST(WorkspaceCrop, AllNanCloudGivesEmptyResultAndWarning) {
  MergedCloud c;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points_base.assign(1000, Eigen::Vector3f(nan, nan, nan));
  c.view_index.assign(1000, 0);
  const CropResult r = cropToWorkspace(c, boxAroundPot());
  EXPECT_TRUE(r.plant.points_base.empty());
  EXPECT_EQ(r.outside_box, 1000u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("crop box"), std::string::npos);
}

TEST(WorkspaceCrop, PlantOutsideTheBoxWarns) {
  SceneBuilder s;
  addPot(s);
  addStem(s, 0.0);
  Workspace far = boxAroundPot();
  far.crop_min_base.x() += 2.0;
  far.crop_max_base.x() += 2.0;
  const CropResult r = cropToWorkspace(s.cloud, far);
  EXPECT_TRUE(r.plant.points_base.empty());
  EXPECT_EQ(r.outside_box, s.cloud.points_base.size());
  ASSERT_FALSE(r.warnings.empty());
}

TEST(WorkspaceCrop, AnalyticPotFoundAndRemovedPlantKept) {
  SceneBuilder s;
  addPot(s);
  addStem(s, 0.0);
  addLeaves(s);
  const CropResult r = cropToWorkspace(s.cloud, boxAroundPot());
  ASSERT_TRUE(r.soil_found);
  ASSERT_TRUE(r.pot_found);
  // Jitter is +-1 mm and symmetric, so the fitted plane sits on the soil within a fraction.
  EXPECT_NEAR(r.soil_height_m, kSoilZ, 0.0005);
  EXPECT_LT(r.soil_tilt_rad, 0.01);
  // The rim is a full ring: its centre within 2 mm, its outer edge (the lip) within 3 mm
  // (the edge is the 95th percentile of the outermost points, inside the lip by ~a sample).
  EXPECT_LT((r.pot_center_xy - kAxis).norm(), 0.002);
  EXPECT_NEAR(r.pot_radius_m, kLipR, 0.003);
  EXPECT_NEAR(r.pot_rim_height_m, kRimZ, 0.002);
  EXPECT_LT((r.stem_xy - kAxis).norm(), 0.002);
  EXPECT_TRUE(r.walls.empty());
  EXPECT_TRUE(r.warnings.empty());
  const Tally t = tally(s, r.plant);
  EXPECT_EQ(t.background_kept, 0u);
  // Only the stem's first few mm (below soil + stem_soil_margin_m = 6 mm, 2 rings of 10
  // points at 3 mm spacing plus jitter) may go; both leaves, also the hanging one, stay.
  EXPECT_GE(t.plant_kept + 30, s.count(true));
}

TEST(WorkspaceCrop, WallBehindThePlantRemovedLeafReachingTowardsItKept) {
  SceneBuilder s;
  addPot(s);
  addStem(s, 0.0);
  addLeaves(s);
  addWall(s, 1.10);
  const CropResult r = cropToWorkspace(s.cloud, boxAroundPot());
  ASSERT_EQ(r.walls.size(), 1u);
  // The wall's plane: normal -x (towards the pot), through x = 1.10.
  EXPECT_NEAR(r.walls[0].x(), -1.0, 1e-3);
  EXPECT_NEAR(-r.walls[0][3] / r.walls[0].x(), 1.10, 0.002);
  const Tally t = tally(s, r.plant);
  EXPECT_EQ(t.background_kept, 0u);
  // Leaf A ends 5 cm before the wall, well outside the 15 mm margin: nothing extra is lost.
  EXPECT_GE(t.plant_kept + 30, s.count(true));
}

TEST(WorkspaceCrop, TableInTheBoxRemoved) {
  SceneBuilder s;
  addPot(s);
  addStem(s, 0.0);
  addLeaves(s);
  for (double x = 0.40; x <= 1.20; x += 0.005) {
    for (double y = -0.4; y <= 0.4; y += 0.005) {
      if ((Eigen::Vector2d(x, y) - kAxis).norm() > 0.06) s.add({x, y, 0.0}, false);
    }
  }
  Workspace ws = boxAroundPot();
  ws.crop_min_base.z() = -0.05;
  const CropResult r = cropToWorkspace(s.cloud, ws);
  EXPECT_GT(r.table_points, 20000u);  // 161 x 161 grid minus the pot's footprint
  ASSERT_TRUE(r.soil_found);
  EXPECT_NEAR(r.soil_height_m, kSoilZ, 0.0005);
  EXPECT_EQ(tally(s, r.plant).background_kept, 0u);
}

TEST(WorkspaceCrop, TiltedStemKeepsItsBase) {
  SceneBuilder s;
  addPot(s);
  addStem(s, 0.25);  // 14 degrees, more than the simulator draws
  addLeaves(s);
  const CropResult r = cropToWorkspace(s.cloud, boxAroundPot());
  ASSERT_TRUE(r.pot_found);
  const Tally t = tally(s, r.plant);
  EXPECT_EQ(t.background_kept, 0u);
  // Tilted, the stem leaves the stem cylinder (radius 30 mm) only above the rim's cut.
  EXPECT_GE(t.plant_kept + 30, s.count(true));
}

TEST(WorkspaceCrop, NoSoilWarnsAndKeepsThePlant) {
  SceneBuilder s;
  addStem(s, 0.0);
  CropParams params;
  params.soil_search_height_m = 0.02;  // the stem alone is too sparse to pass for soil
  const CropResult r = cropToWorkspace(s.cloud, boxAroundPot(), params);
  EXPECT_FALSE(r.soil_found);
  EXPECT_TRUE(std::isnan(r.soil_height_m));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("no soil"), std::string::npos);
  EXPECT_EQ(r.plant.points_base.size(), s.cloud.points_base.size());
}

// --- simulated sessions, per-point truth --------------------------------------------------

struct SimFigures {
  std::size_t background_in_box = 0, background_kept = 0;
  std::size_t plant_in_box = 0, plant_kept = 0;
  double max_soil_error_m = 0, max_pot_centre_error_m = 0;
  int plants = 0, pots_found = 0;
};

/// Crops `count` simulated plants (stages V2..V5 in turn) after the per-view flying-pixel
/// filter, as the pipeline does, and tallies truth: background points of the box that
/// survive, and plant-surface points (see sim_cloud_fixture.h) of the box that are lost.
SimFigures cropSimulated(int count, std::uint64_t first_seed, double max_tilt_rad, bool grow_box,
                         bool flying_filter) {
  testing::TempDir dir("crop");
  SimFigures f;
  for (int k = 0; k < count; ++k) {
    auto params = testing::simParams(static_cast<devices::sim::GrowthStage>(2 + k % 4));
    params.plant.max_stem_tilt_rad = max_tilt_rad;
    const testing::SimCase c =
        testing::simulateCase(params, first_seed + static_cast<std::uint64_t>(k), dir.path());
    const LoadedSession views =
        flying_filter ? testing::filterViews(
                            c.session, [](const Cloud& v) { return removeFlyingPixels(v).cloud; })
                      : c.session;
    Workspace ws = c.session.manifest.workspace;
    if (grow_box) {
      ws.crop_max_base.x() = params.scene.wall_x_m + 0.10;
      ws.crop_min_base.z() = params.scene.table_height_m - 0.05;
    }
    const CropResult r = cropToWorkspace(mergeViews(views, {}), ws);
    const testing::TruthCounts box = testing::countTruth(testing::classifyPoints(r.in_box, c));
    const testing::TruthCounts kept = testing::countTruth(testing::classifyPoints(r.plant, c));
    f.background_in_box += box.background;
    f.background_kept += kept.background;
    f.plant_in_box += box.plant_surface;
    f.plant_kept += kept.plant_surface;
    ++f.plants;
    if (r.pot_found) ++f.pots_found;
    f.max_soil_error_m = std::max(f.max_soil_error_m, std::abs(r.soil_height_m - c.soil_height_m));
    f.max_pot_centre_error_m =
        std::max(f.max_pot_centre_error_m, (r.pot_center_xy - params.scene.pot_center_xy).norm());
  }
  std::printf(
      "[crop] %d plants: background kept %zu of %zu in the box (%.2f %%), plant surface lost %zu "
      "of %zu "
      "(%.2f %%), soil height error max %.2f mm, pot axis error max %.2f mm\n",
      f.plants, f.background_kept, f.background_in_box,
      100.0 * f.background_kept / f.background_in_box, f.plant_in_box - f.plant_kept,
      f.plant_in_box, 100.0 * (f.plant_in_box - f.plant_kept) / f.plant_in_box,
      f.max_soil_error_m * 1e3, f.max_pot_centre_error_m * 1e3);
  return f;
}

TEST(WorkspaceCrop, SimulatedPlantsLoseLittlePlantAndKeepLittleBackground) {
  // 20 plants, 5 of each stage; measured: ~1.3 % background kept, ~0.8 % plant lost.
  const SimFigures f = cropSimulated(20, 1000, 0.10, false, true);
  EXPECT_EQ(f.pots_found, f.plants);
  // What survives are mixed pixels between a leaf and the soil, floating above the soil;
  // the outlier filters after the crop take most of them. Seen from 40 degrees the soil lies
  // behind most of the leaves; 2 % of the box's background is about 60 points a plant.
  EXPECT_LT(f.background_kept, 2 * f.background_in_box / 100);
  // Lost are the stem's first ~6 mm above the soil, inside the soil's own noise (2 sigma),
  // and leaf-base pixels mixed with the soil; 3 % leaves room for the stage mix.
  EXPECT_LT(f.plant_in_box - f.plant_kept, 3 * f.plant_in_box / 100);
  // The soil is a 1000-point plane with 3 mm noise and 1.5 mm bumps: its height is known
  // to well under a millimetre (measured: < 0.4 mm).
  EXPECT_LT(f.max_soil_error_m, 0.001);
  EXPECT_LT(f.max_pot_centre_error_m, 0.003);
}

TEST(WorkspaceCrop, SimulatedTiltedPlantsKeepTheirStemBase) {
  // Tilt up to 0.3 rad (17 deg), three times the simulator's default bound.
  const SimFigures f = cropSimulated(8, 2000, 0.30, false, true);
  EXPECT_LT(f.background_kept, 2 * f.background_in_box / 100);
  EXPECT_LT(f.plant_in_box - f.plant_kept, 3 * f.plant_in_box / 100);
}

TEST(WorkspaceCrop, SimulatedWallAndTableInTheBoxRemoved) {
  // The box grown to the wall (x = 1.35 m) and below the table: 55k background points a
  // plant in the box, most of them on the table and the wall. What may stay: the wall's noise
  // tail beyond its 3.5 sigma margin and the leaf-soil mixed pixels the default box keeps too
  // (~50 a plant): measured 0.37 %; 0.5 % fails if a wall or the table stays.
  const SimFigures f = cropSimulated(4, 3000, 0.10, true, true);
  EXPECT_LT(f.background_kept, f.background_in_box / 200);
  EXPECT_LT(f.plant_in_box - f.plant_kept, 3 * f.plant_in_box / 100);
}

TEST(WorkspaceCrop, SimulatedFitsHoldWithoutTheFlyingPixelFilter) {
  // Without the filter, mixed pixels beyond the far rim (between rim and table) surround the
  // pot; the fits use confident points only and must not move. The box then keeps the
  // mixed pixels themselves, which is the flying-pixel filter's job, so only fits are checked.
  const SimFigures f = cropSimulated(4, 4000, 0.10, false, false);
  EXPECT_EQ(f.pots_found, f.plants);
  EXPECT_LT(f.max_soil_error_m, 0.001);
  EXPECT_LT(f.max_pot_centre_error_m, 0.003);
  EXPECT_LT(f.plant_in_box - f.plant_kept, 3 * f.plant_in_box / 100);
}

}  // namespace
}  // namespace phenoarm::core
