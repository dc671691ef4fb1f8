// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "core/thesis_mountings.h"
#include "core/truth.h"
#include "core/types.h"
#include "devices/dslr/dslr.h"
#include "devices/dslr/sim_leaf_renderer.h"
#include "devices/dslr/sim_plant_shading.h"
#include "devices/dslr/sim_plant_surface.h"
#include "devices/sim/maize_plant.h"

namespace phenoarm::devices {

namespace sim {
class RayCaster;
}

/// Where the flange is now (T_base_flange, metres), e.g. read back from the arm.
using DslrFlangePoseSource = std::function<core::Result<core::Pose>()>;

struct SimPlantDslrOptions {
  /// Where the simulated camera really sits on the flange (what the simulator mounted, not
  /// what a calibration file says).
  core::Pose T_flange_dslr = core::thesisFlangeDslr();
  SimDslrCamera camera;  ///< its stand_off_m is not used: the focus follows the pose
  /// Mixed with the leaf index into each leaf's appearance seed.
  std::uint64_t seed = 1;
  /// Lighting variation and noise of every shot (its seed, infection, severity and extent are
  /// replaced per leaf; max_defocus_px is not used, see max_blur_px).
  SimLeafAppearance look;
  /// The lamp in the camera frame (metres), its ambient share, and the largest defocus blur
  /// (sigma, pixels) of anything far from the plane of focus (SimPlantShot).
  Eigen::Vector3d light_dslr{0.0, -0.05, 0.0};
  double ambient = 0.35;
  double max_blur_px = 4.0;
};

/// The simulated DSLR on the simulated station: it shows the simulated plant from the pose the
/// arm reports. Each capture reads the flange pose and draws the plant's mesh seen from the
/// camera with its intrinsics (rasterizeSimPlant): every leaf in view textured in its own
/// surface coordinates (sim_leaf_texture.h: veins along the midrib, symptoms counted from the
/// leaf base, so the pattern bends and foreshortens with the blade), the stem plain green,
/// the cloth where nothing is hit; lit by a lamp beside the lens (shadeSimPlantFrame), focused
/// where the optical axis meets the plant (else on the leaf pixel nearest the image centre),
/// blurred with the distance from that plane, with sensor noise. Each leaf's infection comes
/// from the plant's truth (leafAppearance).
///
/// The metadata's truth is the leaf the optical axis hits (or, when it hits none, the leaf
/// seen nearest the image centre), where the axis meets it, and its share of the image.
/// Fails with Device when no leaf is in the image (the message says how far the nearest leaf
/// centre is off the optical axis), and with the pose source's error when the pose cannot be
/// read. Not thread-safe.
class SimPlantDslr : public Dslr {
 public:
  /// `plant` as sim::generateMaizePlant made it (regenerateSimulatedPlant makes it again from
  /// a session's truth and seed). Throws std::invalid_argument for a plant whose leaf meshes
  /// are not laid out as sim::buildLeafBlade makes them (buildSimPlantSurface): a bug.
  SimPlantDslr(const sim::MaizePlant& plant, DslrFlangePoseSource flange_pose,
               SimPlantDslrOptions options = {});
  ~SimPlantDslr() override;

  core::Result<DslrImage> capture() override;
  std::string describe() const override { return "sim (simulated plant)"; }

  /// How leaf `leaf_index` of `plant` looks: infected and severity from the plant's truth
  /// (infected unknown counts as healthy; severity unknown as 0.5), the severity varied per
  /// leaf by x0.8..1.2 as simulate-leaves does, symptoms over the whole blade (mosaic is
  /// systemic on the upper leaves); seed from `seed` and the index.
  static SimLeafAppearance leafAppearance(const core::PlantTruth& plant, int leaf_index,
                                          std::uint64_t seed, const SimLeafAppearance& look = {});

 private:
  SimPlantSurface surface_;
  std::unique_ptr<sim::RayCaster> caster_;
  DslrFlangePoseSource flange_pose_;
  SimPlantDslrOptions options_;
  std::vector<SimLeafAppearance> appearances_;  ///< leaf k at k - 1
  std::vector<SimLeafLook> looks_;
  std::uint64_t sequence_ = 0;
  std::map<int, std::uint64_t> shots_of_leaf_;
};

}  // namespace phenoarm::devices
