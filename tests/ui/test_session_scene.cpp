// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_scene.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

namespace phenoarm::ui {
namespace {

// A raw scene of one point and a camera 1 m in front of the origin along -x, 0.3 m up.
SceneCloud rawScene() {
  SceneCloud cloud;
  cloud.points_base.emplace_back(0.0f, 0.0f, 0.0f);
  cloud.view_index.push_back(0);
  core::Pose T = core::Pose::Identity();
  T.translation() = Eigen::Vector3d(-1.0, 0.0, 0.3);
  cloud.T_base_tof.push_back(T);
  return cloud;
}

// The eight corners of a plant-sized box, 0.6 m wide, 0.2 m deep and 0.45 m tall, labelled
// as stem and leaf 1, plus a far background point that must not be framed.
core::LabelledCloud boxCorners() {
  core::LabelledCloud cloud;
  for (int i = 0; i < 8; ++i) {
    cloud.push_back({(i & 1) ? 0.1f : -0.1f, (i & 2) ? 0.3f : -0.3f, (i & 4) ? 0.45f : 0.0f,
                     i < 4 ? core::kLabelStem : core::leafLabel(1)});
  }
  cloud.push_back({5.0f, 5.0f, 5.0f, core::kLabelBackground});
  return cloud;
}

// Normalised device coordinates of `p` through the renderer's camera for `aspect`.
Eigen::Vector2d project(vtkRenderer* renderer, double aspect, const core::LabelledPoint& p) {
  vtkMatrix4x4* m = renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
  const double in[4] = {p.x, p.y, p.z, 1.0};
  double out[4];
  m->MultiplyPoint(in, out);
  return {out[0] / out[3], out[1] / out[3]};
}

TEST(SessionScene, SegmentedModeFitsTheOrganPointsExactly) {
  const core::LabelledCloud organs = boxCorners();
  for (double aspect : {0.6, 1.0, 1.8}) {
    SessionScene scene(rawScene());
    scene.setResults(std::make_unique<ResultsScene>(organs, core::PlantTraits{}));
    scene.setColourMode(ColourMode::Segmented);
    vtkNew<vtkRenderer> renderer;
    scene.aimCamera(renderer, aspect);
    double extent = 0.0;
    for (std::size_t i = 0; i + 1 < organs.size(); ++i) {
      const Eigen::Vector2d ndc = project(renderer, aspect, organs[i]);
      EXPECT_LE(ndc.cwiseAbs().maxCoeff(), 1.0) << "corner " << i << " outside the view at aspect " << aspect;
      extent = std::max(extent, ndc.cwiseAbs().maxCoeff());
    }
    // The fitted corner touches the frustum before the 6 % margin moves the camera back:
    // its coordinate then shrinks to about 1 / 1.06 = 0.94 (a little more, as near corners
    // shrink less under perspective). The old sphere fit left the box near 0.6.
    EXPECT_GT(extent, 0.9) << "aspect " << aspect;
  }
}

TEST(SessionScene, RawModesHideTheResults) {
  SessionScene scene(rawScene());
  scene.setResults(std::make_unique<ResultsScene>(boxCorners(), core::PlantTraits{}));
  scene.setColourMode(ColourMode::Segmented);
  EXPECT_TRUE(scene.results()->visible());
  scene.setColourMode(ColourMode::Height);
  EXPECT_FALSE(scene.results()->visible());
  scene.setHighlightedLeaf(1);
  EXPECT_EQ(scene.results()->highlightedLeaf(), 1);
}

}  // namespace
}  // namespace phenoarm::ui
