// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <functional>
#include <map>

#include "core/thesis_mountings.h"
#include "core/truth.h"
#include "core/types.h"
#include "devices/dslr/dslr.h"
#include "devices/dslr/sim_leaf_renderer.h"

namespace phenoarm::devices {

/// Where the flange is now (T_base_flange, metres), e.g. read back from the arm.
using DslrFlangePoseSource = std::function<core::Result<core::Pose>()>;

struct SimPlantDslrOptions {
  /// Where the simulated camera really sits on the flange (what the simulator mounted, not
  /// what a calibration file says).
  core::Pose T_flange_dslr = core::thesisFlangeDslr();
  SimDslrCamera camera;
  /// Mixed with the leaf index into each leaf's appearance seed.
  std::uint64_t seed = 1;
  /// Lighting, blur and noise of every shot (its seed, infection, severity and extent are
  /// replaced per leaf).
  SimLeafAppearance look;
};

/// The simulated DSLR on the simulated station: it shows the leaf of the simulated plant it is
/// pointed at. Each capture reads the flange pose, finds the truth leaf whose centre appears in
/// the image nearest the optical axis, and renders it (renderSimLeaf, at that leaf's distance)
/// with the plant's infection from the truth (leafAppearance). Fails with Device when no leaf
/// centre is in the image (the message says how far off the nearest one is), and with the pose
/// source's error when the pose cannot be read. Not thread-safe.
class SimPlantDslr : public Dslr {
 public:
  SimPlantDslr(core::PlantTruth plant, DslrFlangePoseSource flange_pose,
               SimPlantDslrOptions options = {});

  core::Result<DslrImage> capture() override;
  std::string describe() const override { return "sim (simulated plant)"; }

  /// How leaf `leaf_index` of `plant` looks: infected and severity from the plant's truth
  /// (infected unknown counts as healthy; severity unknown as 0.5), the severity varied per
  /// leaf by x0.8..1.2 as simulate-leaves does, symptoms over the whole view (mosaic is
  /// systemic on the upper leaves); seed from `seed` and the index.
  static SimLeafAppearance leafAppearance(const core::PlantTruth& plant, int leaf_index,
                                          std::uint64_t seed, const SimLeafAppearance& look = {});

 private:
  core::PlantTruth plant_;
  DslrFlangePoseSource flange_pose_;
  SimPlantDslrOptions options_;
  std::uint64_t sequence_ = 0;
  std::map<int, std::uint64_t> shots_of_leaf_;
};

}  // namespace phenoarm::devices
