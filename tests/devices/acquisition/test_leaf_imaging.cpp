// SPDX-License-Identifier: GPL-3.0-or-later
// Leaf imaging against melfa-sim on loopback (in-process) with the simulated DSLR showing the
// simulated plant from the pose the simulated arm really has, on a simulated session processed
// by the real pipeline.
#include "devices/acquisition/leaf_imaging.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>

#include "core/image_io.h"
#include "core/leaf_image_segmentation.h"
#include "core/pipeline.h"
#include "core/texture_windows.h"
#include "core/thesis_mountings.h"
#include "core/traits_io.h"
#include "core/truth.h"
#include "core/units.h"
#include "devices/arm/melfa_client.h"
#include "devices/arm/melfa_sim_server.h"
#include "devices/dslr/sim_plant_dslr.h"
#include "devices/sim/session_simulator.h"
#include "tests/support/temp_dir.h"

namespace phenoarm::devices {
namespace {

namespace fs = std::filesystem;
using core::ErrorCode;
using phenoarm::testing::TempDir;
using std::chrono::milliseconds;

// The simulated plant the tests image (SimulatedSessionParams' defaults: a V4 plant).
constexpr std::uint64_t kSeed = 5;

/// A processed simulated session, made once; each test works on a copy.
const fs::path& processedTemplate() {
  static TempDir root("leafimg_template");
  static const fs::path dir = [] {
    core::NullProgress quiet;
    auto d = sim::simulateSession(sim::SimulatedSessionParams{}, kSeed, root.path(),
                                  "2026-12-14T10:00:00Z", quiet);
    EXPECT_TRUE(d.ok()) << d.error().message;
    auto t = core::processSession(*d, core::PipelineParams{}, quiet);
    EXPECT_TRUE(t.ok()) << t.error().message;
    return *d;
  }();
  return dir;
}

fs::path copyOf(const fs::path& from, const fs::path& to_root) {
  fs::create_directories(to_root);
  const fs::path to = to_root / from.filename();
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

/// melfa-sim, a client with the leaf-imaging safety, the plant-showing DSLR.
struct Bench {
  explicit Bench(const fs::path& session_dir, LeafImagingOptions o = {}) : session(session_dir) {
    options = o;
    options.settle = milliseconds(0);
    MelfaSimServerOptions so;
    so.port = 0;
    so.sim.time_scale = 20;
    so.sim.servo_on_time_s = 0;
    server = std::make_unique<MelfaSimServer>(so);
    EXPECT_TRUE(server->start().ok());
    auto traits = core::readTraits(session);
    EXPECT_TRUE(traits.ok());
    auto truth = core::readTruth(session);
    EXPECT_TRUE(truth.ok());
    plant = *truth;
    safety = leafImagingSafety(station, traits->traits, core::thesisFlangeDslr(), options);
    auto meshes = regenerateSimulatedPlant(plant, kSeed);  // the plant the session shows
    EXPECT_TRUE(meshes.ok()) << meshes.error().message;
    dslr = std::make_unique<SimPlantDslr>(
        *meshes, [this] { return core::Result<core::Pose>(server->pose()); });
  }

  LeafImagingResult run(core::Progress& progress) {
    MelfaClientOptions co;
    co.port = server->port();
    co.move_timeout = milliseconds(30000);
    co.safety = safety;
    arm = std::make_unique<MelfaClient>(co);  // a new connection per run, as the CLI has
    auto c = arm->connect();
    EXPECT_TRUE(c.ok()) << c.error().message;
    return imageLeaves(*arm, *dslr, station, session, options, progress);
  }
  LeafImagingResult run() {
    core::NullProgress none;
    return run(none);
  }

  fs::path session;
  StationConfig station = simulatedStationConfig();
  LeafImagingOptions options;
  SafetyConfig safety;
  core::PlantTruth plant;
  std::unique_ptr<MelfaSimServer> server;
  std::unique_ptr<MelfaClient> arm;
  std::unique_ptr<SimPlantDslr> dslr;
};

void printOutcomes(const LeafImagingResult& r) {
  for (const auto& o : r.leaves)
    std::cout << "leaf " << o.leaf_index << ": "
              << (o.state == LeafImageState::Imaged ? o.file : o.message) << "\n";
}

const core::LeafTraits& leafOf(const core::PlantTraits& t, int index) {
  for (const auto& l : t.leaves)
    if (l.index == index) return l;
  ADD_FAILURE() << "no leaf " << index;
  return t.leaves.front();
}

/// No temporary image file was left behind in images/.
void expectNoTemporaryFiles(const fs::path& session) {
  std::error_code ec;
  if (!fs::exists(session / "images", ec)) return;
  for (const auto& e : fs::directory_iterator(session / "images"))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

TEST(LeafImaging, TopLeavesImagedFacingTheirCentresAtTheStandOff) {
  TempDir tmp("leafimg");
  const fs::path session = copyOf(processedTemplate(), tmp.path());
  const auto views_before = core::readSessionManifest(session)->views.size();
  Bench b(session);
  const LeafImagingResult r = b.run();
  printOutcomes(r);
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  // Two leaves of this plant are reachable (the top collared leaf and the whorl, taken after
  // the collared ones; tilts printed below); with fewer the pose checks would have less to check.
  ASSERT_EQ(r.images_recorded, 2);

  auto manifest = core::readSessionManifest(session);
  ASSERT_TRUE(manifest.ok()) << manifest.error().message;
  EXPECT_EQ(manifest->views.size(), views_before);
  ASSERT_EQ(manifest->images.size(), 2u);
  EXPECT_EQ(manifest->devices["dslr"]["backend"], "sim");  // the simulator's, kept
  auto traits = core::readTraits(session);
  ASSERT_TRUE(traits.ok());
  // Imaged in the order of chooseLeavesToImage: collared leaves top first, then the whorl.
  std::vector<int> order;
  for (const LeafChoice& c :
       chooseLeavesToImage(traits->traits, static_cast<int>(traits->traits.leaves.size()), b.options.viewpoint_base))
    order.push_back(c.leaf_index);
  std::vector<int> imaged;
  for (const core::ImageRecord& rec : manifest->images) imaged.push_back(rec.leaf_index.value_or(0));
  std::vector<int> expected;
  for (int index : order)
    if (std::find(imaged.begin(), imaged.end(), index) != imaged.end()) expected.push_back(index);
  EXPECT_EQ(imaged, expected);
  EXPECT_TRUE(leafOf(traits->traits, imaged.back()).whorl) << "this plant's second reachable leaf is its whorl";
  LeafFrameOptions fo;
  fo.viewpoint_base = b.options.viewpoint_base;
  for (std::size_t i = 0; i < manifest->images.size(); ++i) {
    const core::ImageRecord& rec = manifest->images[i];
    SCOPED_TRACE(rec.file);
    EXPECT_EQ(rec.purpose, "diagnosis");
    ASSERT_TRUE(rec.leaf_index);
    EXPECT_EQ(rec.file, "images/leaf_0" + std::to_string(i) + ".png");
    EXPECT_EQ(rec.time.size(), 24u);  // 2026-12-14T10:04:02.500Z
    auto img = core::readImage(session / rec.file);
    ASSERT_TRUE(img.ok()) << img.error().message;
    EXPECT_EQ(img->width, SimDslrCamera{}.intrinsics().width);
    // What the diagnosis needs from the image of the leaf seen from this pose: the leaf
    // segmented and texture windows on it.
    auto seg = core::segmentLeafImage(*img);
    ASSERT_TRUE(seg.ok()) << seg.error().message;
    auto windows = core::extractTextureWindows(*img, *seg);
    EXPECT_TRUE(windows.ok()) << windows.error().message;

    // The recorded (read back) flange pose puts the DSLR on the leaf normal (tilted by the
    // planned angle), looking at the centre from the planned stand-off. Bounds: the controller
    // reports 0.01 mm and 0.01 deg, so 0.1 mm and 0.05 deg leave room for rounding only.
    auto frame = leafTargetFrame(leafOf(traits->traits, *rec.leaf_index), fo);
    ASSERT_TRUE(frame.ok());
    const core::Pose T_base_dslr = rec.T_base_flange * core::thesisFlangeDslr();
    const Eigen::Vector3d axis = T_base_dslr.linear().col(2);
    const double angle_deg =
        std::acos(std::clamp(-axis.dot(frame->normal()), -1.0, 1.0)) * core::kDegPerRad;
    ASSERT_TRUE(rec.extra.contains("tilt_deg"));
    const double tilt = rec.extra.at("tilt_deg").get<double>();
    EXPECT_LE(tilt, 40 + 1e-9);  // the largest tilt searched
    EXPECT_NEAR(angle_deg, tilt, 0.05);
    const Eigen::Vector3d to_centre = frame->center() - T_base_dslr.translation();
    const double along = to_centre.dot(axis);
    const double lateral = (to_centre - along * axis).norm();
    ASSERT_TRUE(rec.extra.contains("standoff_m"));
    const double standoff = rec.extra.at("standoff_m").get<double>();
    EXPECT_GE(standoff, 0.18 - 1e-9);  // the focus range searched
    EXPECT_LE(standoff, 0.25 + 1e-9);
    EXPECT_NEAR(along, standoff, 1e-4);
    EXPECT_LT(lateral, 1e-4);
    std::cout << rec.file << ": leaf " << *rec.leaf_index << " at " << along * 1e3 << " mm, axis "
              << angle_deg << " deg off the normal (planned " << tilt << "), centre "
              << lateral * 1e3 << " mm off the axis\n";
  }
  expectNoTemporaryFiles(session);
  // Back at the start, out of the plant: melfa-sim's power-up pose.
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(LeafImaging, UnreachableLeafIsSkippedWithTheReasonAndTheOthersImaged) {
  TempDir tmp("leafimg");
  const fs::path session = copyOf(processedTemplate(), tmp.path());
  auto doc = core::readTraits(session);
  ASSERT_TRUE(doc.ok());
  // This test is about skipping, not about the whorl coming last: with the whorl marked as a
  // collared leaf the leaves are taken by index alone, and the top two are reachable.
  for (auto& l : doc->traits.leaves) l.whorl = false;
  // The top leaf moved 2 m forward: beyond the working volume (x <= 642 mm).
  core::LeafTraits* top = &doc->traits.leaves.front();
  for (auto& l : doc->traits.leaves)
    if (l.index > top->index) top = &l;
  const int top_index = top->index;
  for (auto& p : top->skeleton_base) p.x() += 2.0;
  top->center_base.x() += 2.0;
  ASSERT_TRUE(core::writeTraits(session, *doc).ok());

  // First only the top two leaves: the other is imaged.
  const fs::path copy = copyOf(session, tmp.path() / "again");
  LeafImagingOptions only_top;
  only_top.next_lower_when_skipped = false;
  Bench b(session, only_top);
  const LeafImagingResult r = b.run();
  printOutcomes(r);
  ASSERT_TRUE(r.status.ok()) << r.status.error().message;
  ASSERT_EQ(r.leaves.size(), 2u);
  EXPECT_EQ(r.leaves[0].leaf_index, top_index);
  EXPECT_EQ(r.leaves[0].state, LeafImageState::Skipped);
  EXPECT_NE(r.leaves[0].message.find("Leaf " + std::to_string(top_index) + " skipped"),
            std::string::npos)
      << r.leaves[0].message;
  EXPECT_NE(r.leaves[0].message.find("No DSLR pose"), std::string::npos) << r.leaves[0].message;
  EXPECT_EQ(r.leaves[1].state, LeafImageState::Imaged);
  auto manifest = core::readSessionManifest(session);
  ASSERT_TRUE(manifest.ok());
  ASSERT_EQ(manifest->images.size(), 1u);
  EXPECT_EQ(manifest->images[0].leaf_index, std::optional<int>(top_index - 1));

  // By default a lower leaf is tried in the skipped one's place, top down, until two are
  // imaged or no leaf is left.
  Bench lower(copy);
  const LeafImagingResult l = lower.run();
  printOutcomes(l);
  ASSERT_TRUE(l.status.ok()) << l.status.error().message;
  ASSERT_GE(l.leaves.size(), 2u);
  EXPECT_EQ(l.leaves[0].state, LeafImageState::Skipped);
  for (std::size_t i = 1; i < l.leaves.size(); ++i)
    EXPECT_LT(l.leaves[i].leaf_index, l.leaves[i - 1].leaf_index);
  EXPECT_GE(l.images_recorded, 1);
  if (l.images_recorded < 2) {
    EXPECT_EQ(l.leaves.size(), doc->traits.leaves.size());  // every leaf tried
  } else {
    EXPECT_EQ(l.leaves.back().state, LeafImageState::Imaged);  // stopped at the second image
  }
}

/// Cancels when the second leaf's move starts (the flag is polled during the move).
class CancelAtSecondMove final : public core::Progress {
 public:
  void report(double, std::string_view stage) override {
    if (stage.find(": moving") != std::string_view::npos && ++moves_ == 2) cancelled_ = true;
  }
  bool cancelled() const override { return cancelled_; }

 private:
  int moves_ = 0;
  std::atomic<bool> cancelled_{false};
};

TEST(LeafImaging, CancelMidwayKeepsAValidManifestWithTheImagesTakenAndResumes) {
  TempDir tmp("leafimg");
  const fs::path session = copyOf(processedTemplate(), tmp.path());
  Bench b(session);
  CancelAtSecondMove cancel;
  const LeafImagingResult r = b.run(cancel);
  printOutcomes(r);
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::Cancelled);
  EXPECT_NE(r.status.error().message.find("1 image recorded"), std::string::npos)
      << r.status.error().message;
  auto manifest = core::readSessionManifest(session);
  ASSERT_TRUE(manifest.ok()) << manifest.error().message;
  ASSERT_EQ(manifest->images.size(), 1u);
  EXPECT_TRUE(fs::exists(session / manifest->images[0].file));
  expectNoTemporaryFiles(session);

  // Again, to the end: the first leaf is not imaged twice, the second gets the next file.
  const LeafImagingResult again = b.run();
  printOutcomes(again);
  ASSERT_TRUE(again.status.ok()) << again.status.error().message;
  ASSERT_GE(again.leaves.size(), 2u);  // with the unreachable leaves between the two
  EXPECT_EQ(again.leaves.front().state, LeafImageState::AlreadyImaged);
  EXPECT_EQ(again.leaves.back().state, LeafImageState::Imaged);
  manifest = core::readSessionManifest(session);
  ASSERT_TRUE(manifest.ok());
  ASSERT_EQ(manifest->images.size(), 2u);
  EXPECT_EQ(manifest->images[1].file, "images/leaf_01.png");
  EXPECT_NE(manifest->images[0].leaf_index, manifest->images[1].leaf_index);
}

TEST(LeafImaging, RefusedBeforeMovingWithoutTraitsOrMounting) {
  TempDir tmp("leafimg");
  const fs::path session = copyOf(processedTemplate(), tmp.path());
  Bench b(session);
  fs::remove(session / "results" / "traits.json");
  const LeafImagingResult r = b.run();
  ASSERT_FALSE(r.status.ok());
  EXPECT_EQ(r.status.error().code, ErrorCode::NotFound);
  EXPECT_NE(r.status.error().message.find("phenoarm-cli process"), std::string::npos)
      << r.status.error().message;

  core::SessionManifest m;
  EXPECT_FALSE(leafImagingMounting(m, {}).ok());  // identity: no DSLR calibration recorded
  LeafImagingOptions o;
  o.T_flange_dslr = core::thesisFlangeDslr();
  EXPECT_TRUE(leafImagingMounting(m, o).ok());
}

TEST(LeafImaging, ChoosesTheTopLeavesWithAFrameAndSaysWhyOthersArePassedOver) {
  core::PlantTraits t;
  for (int k = 1; k <= 4; ++k) {
    core::LeafTraits l;
    l.index = k;
    for (int i = 0; i <= 4; ++i)
      l.skeleton_base.push_back(
          Eigen::Vector3d(0.7 + 0.02 * i, 0.01 * k, 0.05 * k + 0.01 * (i % 2)));
    l.center_normal_base = Eigen::Vector3d::UnitZ();
    t.leaves.push_back(l);
  }
  t.leaves[3].center_normal_base.reset();  // the top leaf: no normal measured
  const auto c = chooseLeavesToImage(t, 2, Eigen::Vector3d(0, 0, 0.6));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].leaf_index, 4);
  EXPECT_FALSE(c[0].frame);
  EXPECT_NE(c[0].reason.find("normal"), std::string::npos) << c[0].reason;
  EXPECT_EQ(c[1].leaf_index, 3);
  EXPECT_TRUE(c[1].frame);
  EXPECT_EQ(c[2].leaf_index, 2);
  EXPECT_TRUE(c[2].frame);
}

TEST(LeafImaging, TheWhorlLeafIsImagedOnlyAfterTheCollaredLeaves) {
  core::PlantTraits t;
  for (int k = 1; k <= 4; ++k) {
    core::LeafTraits l;
    l.index = k;
    l.whorl = k == 4;
    for (int i = 0; i <= 4; ++i)
      l.skeleton_base.push_back(Eigen::Vector3d(0.7 + 0.02 * i, 0.01 * k, 0.05 * k + 0.01 * (i % 2)));
    l.center_normal_base = Eigen::Vector3d::UnitZ();
    t.leaves.push_back(l);
  }
  const auto two = chooseLeavesToImage(t, 2, Eigen::Vector3d(0, 0, 0.6));
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].leaf_index, 3);
  EXPECT_EQ(two[1].leaf_index, 2);
  const auto all = chooseLeavesToImage(t, 4, Eigen::Vector3d(0, 0, 0.6));
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[2].leaf_index, 1);
  EXPECT_EQ(all[3].leaf_index, 4) << "the whorl last";
}

TEST(LeafImaging, SafetyKeepsTheStemOutAndLetsTheCameraDownToTheSoil) {
  const StationConfig station = simulatedStationConfig();
  core::PlantTraits t;
  t.stem_diameter_m = 0.012;
  t.plant_height_m = 0.3;
  t.soil_height_m = station.plant_base_base.z();
  const SafetyConfig s = leafImagingSafety(station, t, core::thesisFlangeDslr(), {});
  EXPECT_NEAR(s.plant.radius_m, 0.006 + 0.01, 1e-12);  // stem radius + clearance
  EXPECT_NEAR(s.plant.z_max_m, t.soil_height_m + 0.3 + 0.02, 1e-12);
  EXPECT_EQ(s.plant.centre_xy_m, station.safety.plant.centre_xy_m);
  EXPECT_NEAR(s.camera_box.min_m.z(), station.plant_base_base.z(), 1e-12);
  // The plant's crop box is inside both boxes (the thesis box stops at x = 642 mm, the pot
  // axis is at 800 mm).
  for (const SafetyBox* box : {&s.flange_box, &s.camera_box}) {
    EXPECT_GE(box->max_m.x(), station.workspace.crop_max_base.x());
    EXPECT_LE(box->min_m.y(), station.workspace.crop_min_base.y());
    EXPECT_GE(box->max_m.z(), station.workspace.crop_max_base.z());
  }
  EXPECT_TRUE(s.T_flange_camera.isApprox(core::thesisFlangeDslr()));
  // Unmeasured stem: the default radius, and the station keep-out's height.
  const SafetyConfig d =
      leafImagingSafety(station, core::PlantTraits{}, core::thesisFlangeDslr(), {});
  EXPECT_EQ(d.plant.radius_m, kDefaultStemRadiusM);
  EXPECT_EQ(d.plant.z_max_m, station.safety.plant.z_max_m);
}

}  // namespace
}  // namespace phenoarm::devices
