// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_dslr.h"

namespace phenoarm::devices {

core::Result<DslrImage> SimDslr::capture() {
  SimLeafAppearance shot = leaf_;
  // Same leaf, new shot: the seed moves so lighting, placement and noise change, not the leaf's
  // symptoms' severity or extent.
  shot.seed = leaf_.seed + 0x9E3779B97F4A7C15ull * shots_of_leaf_++;
  DslrImage out;
  out.rgb = renderSimLeaf(camera_, shot);
  out.metadata.camera = "sim";
  out.metadata.sequence = sequence_++;
  out.metadata.intrinsics = camera_.intrinsics();
  DslrSimTruth truth;
  truth.infected = leaf_.infected;
  truth.severity = leaf_.infected ? leaf_.severity : 0.0;
  truth.extent = leaf_.infected ? leaf_.extent : 0.0;
  out.metadata.truth = truth;
  return out;
}

}  // namespace phenoarm::devices
