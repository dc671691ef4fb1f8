// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_scene.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include "core/units.h"
#include "ui/camera_frusta.h"

namespace phenoarm::ui {
namespace {

vtkSmartPointer<vtkUnsignedCharArray> makeColourArray(std::size_t n) {
  auto colours = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colours->SetName("colours");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return colours;
}

vtkSmartPointer<vtkActor> makeActor(vtkPolyData* data) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();
  return actor;
}

// The box holding the central `fraction` of `points` along each axis; empty without points.
Eigen::AlignedBox3d percentileBox(std::vector<Eigen::Vector3d> points, double fraction) {
  Eigen::AlignedBox3d box;
  if (points.empty()) return box;
  const std::size_t n = points.size();
  const auto lo = static_cast<std::size_t>(0.5 * (1.0 - fraction) * static_cast<double>(n - 1));
  const std::size_t hi = n - 1 - lo;
  for (int axis = 0; axis < 3; ++axis) {
    const auto by_axis = [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return a[axis] < b[axis];
    };
    std::nth_element(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(lo), points.end(),
                     by_axis);
    box.min()[axis] = points[lo][axis];
    std::nth_element(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(hi), points.end(),
                     by_axis);
    box.max()[axis] = points[hi][axis];
  }
  return box;
}

// Moves the camera along its view direction until every corner of `box` lies inside the
// view frustum of `aspect` (width / height), with kSegmentedMargin to spare. The focal point
// and direction stay. ResetCamera fits the box's bounding sphere instead, which leaves a
// tall, narrow plant small in a wide view.
void fitBox(vtkCamera* camera, const Eigen::AlignedBox3d& box, double aspect) {
  Eigen::Vector3d focal, position, up;
  camera->GetFocalPoint(focal.data());
  camera->GetPosition(position.data());
  camera->GetViewUp(up.data());
  const Eigen::Vector3d back = (position - focal).normalized();  // towards the camera
  const Eigen::Vector3d right = up.cross(back).normalized();
  const double tan_v = std::tan(0.5 * camera->GetViewAngle() * core::kRadPerDeg);
  const double tan_h = tan_v * (aspect > 0.0 ? aspect : 1.0);
  double distance = 1e-3;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d v = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) - focal;
    const double z = v.dot(back);
    distance = std::max({distance, z + std::abs(v.dot(right)) / tan_h, z + std::abs(v.dot(up)) / tan_v});
  }
  const Eigen::Vector3d eye = focal + SessionScene::kSegmentedMargin * distance * back;
  camera->SetPosition(eye.data());
}

}  // namespace

SessionScene::SessionScene(SceneCloud cloud) : cloud_(std::move(cloud)) {
  const std::size_t n = cloud_.points_base.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> vertices;
  vertices->AllocateExact(static_cast<vtkIdType>(n), static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<vtkIdType>(i);
    points->SetPoint(id, cloud_.points_base[i].data());
    vertices->InsertNextCell(1, &id);
  }
  colours_ = makeColourArray(n);
  points_ = vtkSmartPointer<vtkPolyData>::New();
  points_->SetPoints(points);
  points_->SetVerts(vertices);
  points_->GetPointData()->SetScalars(colours_);
  points_actor_ = makeActor(points_);
  points_actor_->GetProperty()->SetPointSize(kPointSizePx);
  frusta_actor_ = makeActor(makeFrustaPolyData(cloud_.T_base_tof));
  frusta_actor_->GetProperty()->SetLineWidth(kMarkerLineWidthPx);
  flange_axes_actor_ = makeActor(makeAxesPolyData(cloud_.T_base_flange, kFlangeAxisLengthM));
  flange_axes_actor_->GetProperty()->SetLineWidth(kMarkerLineWidthPx);
  setColourMode(ColourMode::View);
}

SessionScene::~SessionScene() = default;

void SessionScene::addTo(vtkRenderer* renderer) {
  renderer->AddActor(points_actor_);
  renderer->AddActor(frusta_actor_);
  renderer->AddActor(flange_axes_actor_);
  for (vtkActor* a : {target_actor_.Get(), tool_actor_.Get()})
    if (a) renderer->AddActor(a);
  if (results_) results_->addTo(renderer);
  renderer_ = renderer;
}

void SessionScene::removeFrom(vtkRenderer* renderer) {
  renderer->RemoveActor(points_actor_);
  renderer->RemoveActor(frusta_actor_);
  renderer->RemoveActor(flange_axes_actor_);
  for (vtkActor* a : {target_actor_.Get(), tool_actor_.Get()})
    if (a) renderer->RemoveActor(a);
  if (results_) results_->removeFrom(renderer);
  if (renderer == renderer_) renderer_ = nullptr;
}

void SessionScene::setResults(std::unique_ptr<ResultsScene> results) {
  if (results_ && renderer_) results_->removeFrom(renderer_);
  results_ = std::move(results);
  if (results_ && renderer_) results_->addTo(renderer_);
  setColourMode(mode_);
}

void SessionScene::setLeafTarget(const std::optional<core::Pose>& T_base_leaf,
                                 const std::optional<core::Pose>& T_base_tool, bool tool_is_camera) {
  for (vtkSmartPointer<vtkActor>* a : {&target_actor_, &tool_actor_}) {
    if (*a && renderer_) renderer_->RemoveActor(*a);
    *a = nullptr;
  }
  if (T_base_leaf) target_actor_ = makeActor(makeAxesPolyData({*T_base_leaf}, kLeafAxisLengthM));
  if (T_base_tool && tool_is_camera) {
    // The DSLR's field of view (36 x 24 mm sensor, 50 mm lens), reaching to the leaf centre.
    FrustumParams dslr;
    dslr.hfov_deg = 39.6;
    dslr.vfov_deg = 27.0;
    dslr.depth_m = T_base_leaf ? (T_base_leaf->translation() - T_base_tool->translation()).norm() : 0.2;
    tool_actor_ = makeActor(makeFrustaPolyData({*T_base_tool}, dslr));
  } else if (T_base_tool) {
    tool_actor_ = makeActor(makeAxesPolyData({*T_base_tool}, kLeafAxisLengthM));
  }
  for (vtkActor* a : {target_actor_.Get(), tool_actor_.Get()}) {
    if (!a) continue;
    a->GetProperty()->SetLineWidth(kTargetLineWidthPx);
    if (renderer_) renderer_->AddActor(a);
  }
}

void SessionScene::setHighlightedLeaf(int leaf_index) {
  if (results_) results_->setHighlightedLeaf(leaf_index);
}

void SessionScene::aimCamera(vtkRenderer* renderer, double aspect) const {
  const bool segmented = mode_ == ColourMode::Segmented && results_;
  std::vector<Eigen::Vector3d> framed;
  if (segmented) {
    for (const core::LabelledPoint& p : results_->cloud()) {
      if (p.label != core::kLabelBackground) framed.emplace_back(p.x, p.y, p.z);
    }
  }
  // Frame what lies inside the workspace crop box (the plant and its pot), not the wall and
  // table around it; without a box, or with nothing in it, frame everything. Percentile
  // bounds, so the few mixed pixels flying between plant and wall do not shrink the plant.
  const core::Workspace& ws = cloud_.workspace;
  const bool has_crop = (ws.crop_max_base - ws.crop_min_base).minCoeff() > 0.0;
  const Eigen::AlignedBox3d crop(ws.crop_min_base, ws.crop_max_base);
  if (framed.empty()) {
    for (const auto& p : cloud_.points_base) {
      if (has_crop && crop.contains(p.cast<double>())) framed.push_back(p.cast<double>());
    }
  }
  if (framed.empty()) {
    for (const auto& p : cloud_.points_base) framed.push_back(p.cast<double>());
  }
  const bool exact_fit = segmented && !framed.empty();
  // The pipeline already removed outliers, so every organ point is framed.
  const Eigen::AlignedBox3d box = percentileBox(framed, exact_fit ? 1.0 : kFramedFraction);
  const Eigen::Vector3d focal =
      box.isEmpty() ? Eigen::Vector3d(Eigen::Vector3d::Zero()) : Eigen::Vector3d(box.center());
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  for (const auto& T : cloud_.T_base_tof) eye += T.translation();
  if (!cloud_.T_base_tof.empty()) eye /= static_cast<double>(cloud_.T_base_tof.size());
  // No cameras, or cameras all around the plant: look from the arm's side (-x), a little above.
  if ((eye - focal).norm() < 1e-3) eye = focal + Eigen::Vector3d(-1.0, 0.0, 0.4);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(focal.data());
  camera->SetPosition(eye.data());
  camera->SetViewUp(0.0, 0.0, 1.0);
  // A little higher and to the side than the cameras were, so the first view shows depth.
  camera->Elevation(exact_fit ? kSegmentedElevationDeg : kExtraElevationDeg);
  camera->Azimuth(kExtraAzimuthDeg);
  camera->OrthogonalizeViewUp();
  if (box.isEmpty()) {
    renderer->ResetCamera();
  } else if (exact_fit) {
    fitBox(camera, box, aspect);
  } else {
    double bounds[6] = {box.min().x(), box.max().x(), box.min().y(),
                        box.max().y(), box.min().z(), box.max().z()};
    renderer->ResetCamera(bounds);
    camera->Zoom(kFramingZoom);
  }
  // Fitting to the box alone would clip the points outside it (wall, table edges).
  renderer->ResetCameraClippingRange();
}

void SessionScene::setColourMode(ColourMode mode) {
  mode_ = mode;
  const bool segmented = mode == ColourMode::Segmented && results_;
  points_actor_->SetVisibility(!segmented);
  if (results_) results_->setVisible(segmented);
  const std::vector<Rgb> colours = colourPoints(cloud_, mode);
  for (std::size_t i = 0; i < colours.size(); ++i) {
    colours_->SetTypedTuple(static_cast<vtkIdType>(i), colours[i].data());
  }
  colours_->Modified();
}

}  // namespace phenoarm::ui
