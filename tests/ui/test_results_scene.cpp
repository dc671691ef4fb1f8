// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/results_scene.h"

#include <gtest/gtest.h>

namespace phenoarm::ui {
namespace {

// Leaf 1 with a three-point skeleton and a normal, leaf 2 with a single skeleton point (no
// tube possible) and leaf 3 with no skeleton at all; points for the stem and leaves 1 and 3.
struct Fixture {
  core::LabelledCloud cloud{{0, 0, 0, core::kLabelStem},
                            {0.1f, 0, 0.1f, core::leafLabel(1)},
                            {0.2f, 0, 0.2f, core::leafLabel(3)}};
  core::PlantTraits traits;
  Fixture() {
    core::LeafTraits one;
    one.index = 1;
    one.skeleton_base = {{0, 0, 0.1}, {0.05, 0, 0.12}, {0.1, 0, 0.1}};
    one.center_base = {0.05, 0, 0.12};
    one.center_normal_base = Eigen::Vector3d(0, 0, 1);
    core::LeafTraits two;
    two.index = 2;
    two.skeleton_base = {{0, 0, 0.2}};
    core::LeafTraits three;
    three.index = 3;
    traits.leaves = {one, two, three};
  }
};

TEST(ResultsScene, TubesOnlyForSkeletonsOfTwoOrMorePoints) {
  Fixture f;
  ResultsScene scene(f.cloud, f.traits);
  EXPECT_EQ(scene.pointCount(), 3u);
  EXPECT_EQ(scene.skeletonCount(), 1u);  // leaf 1 only: leaf 2's one point is no curve
  EXPECT_FALSE(scene.visible());         // hidden until the window picks Segmented
}

TEST(ResultsScene, HighlightsOnlyLeavesItKnows) {
  Fixture f;
  ResultsScene scene(f.cloud, f.traits);
  scene.setHighlightedLeaf(3);  // points, no overlay
  EXPECT_EQ(scene.highlightedLeaf(), 3);
  scene.setHighlightedLeaf(1);
  EXPECT_EQ(scene.highlightedLeaf(), 1);
  scene.setHighlightedLeaf(9);  // neither points nor overlay: nothing to highlight
  EXPECT_EQ(scene.highlightedLeaf(), 0);
  scene.setHighlightedLeaf(1);
  scene.setHighlightedLeaf(0);
  EXPECT_EQ(scene.highlightedLeaf(), 0);
}

}  // namespace
}  // namespace phenoarm::ui
