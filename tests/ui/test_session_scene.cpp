// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_scene.h"

#include <algorithm>
#include <cmath>

#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

#include "gui_test_support.h"
#include "ui/camera_frusta.h"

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

// A camera at (0, 0, 0.5) looking along base +x (image top at base +z), with a column of
// points of rising height on its optical axis, 4 to 10 cm in front of it.
SceneCloud cameraWithPointsOnItsAxis() {
  SceneCloud cloud;
  for (int i = 0; i <= 12; ++i) {
    cloud.points_base.emplace_back(0.04f + 0.005f * static_cast<float>(i), 0.0f,
                                   0.46f + 0.01f * static_cast<float>(i));
    cloud.view_index.push_back(0);
  }
  core::Pose T = core::Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.0, 0.0, 0.5);
  cloud.T_base_tof.push_back(T);
  cloud.T_base_flange.push_back(T);
  return cloud;
}

// Whether a pixel within `radius` of display point (x, y) (VTK: origin bottom left) has `c`.
bool colourNear(const QImage& image, double x, double y, const Rgb& c, int radius = 2) {
  const int cx = static_cast<int>(std::lround(x));
  const int cy = image.height() - 1 - static_cast<int>(std::lround(y));
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      if (!image.valid(cx + dx, cy + dy)) continue;
      const QRgb pixel = image.pixel(cx + dx, cy + dy) | 0xff000000u;
      if (pixel == qRgb(c[0], c[1], c[2])) return true;
    }
  }
  return false;
}

TEST(SessionScene, DrawsTheCameraFrustumInItsViewColourInHeightMode) {
  if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
  test::guiApp();
  VtkView view;
  view.resize(400, 300);
  const SceneCloud cloud = cameraWithPointsOnItsAxis();
  SessionScene scene(cloud);
  scene.setColourMode(ColourMode::Height);  // the points take height colours, none view 0's
  scene.addTo(view.renderer());
  // Look at the frustum from above and a little to the side, so its four side edges part.
  const Frustum frustum = tofFrustum(cloud.T_base_tof[0]);
  const Eigen::Vector3d centre = frustum.apex + Eigen::Vector3d(0.06, 0.0, 0.0);
  vtkCamera* camera = view.renderer()->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  const Eigen::Vector3d eye = centre + Eigen::Vector3d(0.0, -0.15, 0.35);
  camera->SetPosition(eye.data());
  camera->SetViewUp(1.0, 0.0, 0.0);
  view.renderer()->ResetCamera();
  QSignalSpy spy(&view, &VtkView::frameRendered);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  ASSERT_TRUE(spy.count() > 0 || spy.wait(20000)) << "no frame rendered within 20 s";
  ASSERT_TRUE(view.glError().isEmpty()) << view.glError().toStdString();
  const QImage frame = view.grabFrame().convertToFormat(QImage::Format_RGB32);

  const Rgb c = paletteColour(0);
  // The lines are drawn unlit in the exact palette colour; a 0.12 m frustum filling most of
  // a 400 x 300 view has edges of a hundred pixels or more each.
  EXPECT_GT(test::countColour(frame, c[0], c[1], c[2]), 300);
  // Along each edge from the apex to a far corner, the colour is where the edge projects.
  vtkRenderer* renderer = view.renderer();
  for (int k = 0; k < 4; ++k) {
    for (double t : {0.3, 0.5, 0.7, 0.9}) {
      const Eigen::Vector3d p = frustum.apex + t * (frustum.far_corners[k] - frustum.apex);
      renderer->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
      renderer->WorldToDisplay();
      const double* d = renderer->GetDisplayPoint();
      EXPECT_TRUE(colourNear(frame, d[0], d[1], c)) << "edge " << k << " at " << t << " not drawn";
    }
  }
  scene.removeFrom(view.renderer());
}

}  // namespace
}  // namespace phenoarm::ui
