// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "devices/dslr/dslr.h"
#include "devices/dslr/sim_leaf_renderer.h"

namespace phenoarm::devices {

/// The simulated DSLR: each capture renders the leaf set with setLeaf() (renderSimLeaf), with
/// the seed advanced per capture so repeated shots differ in lighting and noise. Never fails.
class SimDslr : public Dslr {
 public:
  explicit SimDslr(SimDslrCamera camera = {}, SimLeafAppearance leaf = {})
      : camera_(camera), leaf_(leaf) {}

  /// The leaf the next captures see (the arm moved to another leaf or plant).
  void setLeaf(const SimLeafAppearance& leaf) {
    leaf_ = leaf;
    shots_of_leaf_ = 0;
  }

  core::Result<DslrImage> capture() override;
  std::string describe() const override { return "sim"; }

 private:
  SimDslrCamera camera_;
  SimLeafAppearance leaf_;
  std::uint64_t sequence_ = 0;
  std::uint64_t shots_of_leaf_ = 0;
};

}  // namespace phenoarm::devices
