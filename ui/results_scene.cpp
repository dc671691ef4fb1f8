// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/results_scene.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include <vtkActor.h>
#include <vtkAlgorithmOutput.h>
#include <vtkArrowSource.h>
#include <vtkCellArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

#include "ui/point_colours.h"

namespace phenoarm::ui {
namespace {

constexpr double kWhite[3] = {1.0, 1.0, 1.0};
constexpr int kTubeSides = 12;

vtkSmartPointer<vtkActor> actorFor(vtkAlgorithmOutput* port) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(port);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

// vtkTubeFilter cannot orient a tube across repeated points, so they are dropped.
vtkSmartPointer<vtkPolyData> polyline(const std::vector<Eigen::Vector3d>& points) {
  vtkNew<vtkPoints> kept;
  const Eigen::Vector3d* last = nullptr;
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite() || (last && (p - *last).norm() < 1e-6)) continue;
    kept->InsertNextPoint(p.data());
    last = &p;
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(kept);
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(kept->GetNumberOfPoints());
  for (vtkIdType i = 0; i < kept->GetNumberOfPoints(); ++i) lines->InsertCellPoint(i);
  data->SetLines(lines);
  return data;
}

vtkSmartPointer<vtkActor> tubeActor(vtkPolyData* line, double radius) {
  vtkNew<vtkTubeFilter> tube;
  tube->SetInputData(line);
  tube->SetRadius(radius);
  tube->SetNumberOfSides(kTubeSides);
  tube->CappingOn();
  return actorFor(tube->GetOutputPort());
}

vtkSmartPointer<vtkActor> centreActor(const Eigen::Vector3d& centre) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(centre.data());
  sphere->SetRadius(ResultsScene::kCentreRadiusM);
  sphere->SetThetaResolution(16);
  sphere->SetPhiResolution(12);
  auto actor = actorFor(sphere->GetOutputPort());
  actor->GetProperty()->SetColor(kWhite[0], kWhite[1], kWhite[2]);
  return actor;
}

// vtkArrowSource points along +x from the origin with unit length; the actor's matrix
// maps that onto `normal` at `centre`, scaled to the arrow length.
vtkSmartPointer<vtkActor> normalActor(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal) {
  vtkNew<vtkArrowSource> arrow;
  arrow->SetShaftRadius(0.05);
  arrow->SetTipRadius(0.13);
  arrow->SetTipLength(0.3);
  arrow->SetShaftResolution(12);
  arrow->SetTipResolution(12);
  auto actor = actorFor(arrow->GetOutputPort());
  actor->GetProperty()->SetColor(kWhite[0], kWhite[1], kWhite[2]);
  const Eigen::Vector3d x = normal.normalized();
  const Eigen::Vector3d helper = std::abs(x.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = helper.cross(x).normalized();
  const Eigen::Vector3d z = x.cross(y);
  vtkNew<vtkMatrix4x4> m;
  for (int r = 0; r < 3; ++r) {
    m->SetElement(r, 0, ResultsScene::kNormalLengthM * x[r]);
    m->SetElement(r, 1, ResultsScene::kNormalLengthM * y[r]);
    m->SetElement(r, 2, ResultsScene::kNormalLengthM * z[r]);
    m->SetElement(r, 3, centre[r]);
  }
  actor->SetUserMatrix(m);
  return actor;
}

}  // namespace

ResultsScene::ResultsScene(const core::LabelledCloud& segmented, const core::PlantTraits& traits)
    : segmented_(segmented) {
  const std::size_t n = segmented_.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  vtkNew<vtkCellArray> vertices;
  vertices->AllocateExact(static_cast<vtkIdType>(n), static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<vtkIdType>(i);
    points->SetPoint(id, segmented_[i].x, segmented_[i].y, segmented_[i].z);
    vertices->InsertNextCell(1, &id);
  }
  colours_ = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colours_->SetName("colours");
  colours_->SetNumberOfComponents(3);
  colours_->SetNumberOfTuples(static_cast<vtkIdType>(n));
  points_ = vtkSmartPointer<vtkPolyData>::New();
  points_->SetPoints(points);
  points_->SetVerts(vertices);
  points_->GetPointData()->SetScalars(colours_);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(points_);
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  points_actor_ = vtkSmartPointer<vtkActor>::New();
  points_actor_->SetMapper(mapper);
  // Flat colours, so a leaf's points are exactly its table swatch colour.
  points_actor_->GetProperty()->LightingOff();
  points_actor_->GetProperty()->SetPointSize(kPointSizePx);

  for (const core::LeafTraits& leaf : traits.leaves) {
    LeafOverlay overlay;
    overlay.leaf_index = leaf.index;
    if (leaf.skeleton_base.size() >= 2) {
      const auto line = polyline(leaf.skeleton_base);
      if (line->GetNumberOfPoints() >= 2) {
        const Rgb c = leafColour(leaf.index);
        auto tube = tubeActor(line, kSkeletonRadiusM);
        tube->GetProperty()->SetColor(kSkeletonShade * c[0] / 255.0, kSkeletonShade * c[1] / 255.0,
                                      kSkeletonShade * c[2] / 255.0);
        // An inverted hull: only its far side is drawn, so it shows as a rim around the tube.
        auto outline = tubeActor(line, kOutlineRadiusM);
        outline->GetProperty()->SetColor(kWhite[0], kWhite[1], kWhite[2]);
        outline->GetProperty()->LightingOff();
        outline->GetProperty()->FrontfaceCullingOn();
        overlay.actors.push_back(tube);
        overlay.actors.push_back(outline);
        overlay.has_skeleton = true;
      }
    }
    if (leaf.center_base.allFinite() && !leaf.skeleton_base.empty()) {
      overlay.actors.push_back(centreActor(leaf.center_base));
      if (leaf.center_normal_base && leaf.center_normal_base->allFinite() &&
          leaf.center_normal_base->norm() > 1e-9) {
        overlay.actors.push_back(normalActor(leaf.center_base, *leaf.center_normal_base));
      }
    }
    if (!overlay.actors.empty()) overlays_.push_back(std::move(overlay));
  }
  recolour();
  applyVisibility();
}

ResultsScene::~ResultsScene() = default;

void ResultsScene::addTo(vtkRenderer* renderer) {
  renderer->AddActor(points_actor_);
  for (const LeafOverlay& overlay : overlays_) {
    for (const auto& actor : overlay.actors) renderer->AddActor(actor);
  }
}

void ResultsScene::removeFrom(vtkRenderer* renderer) {
  renderer->RemoveActor(points_actor_);
  for (const LeafOverlay& overlay : overlays_) {
    for (const auto& actor : overlay.actors) renderer->RemoveActor(actor);
  }
}

void ResultsScene::setVisible(bool visible) {
  visible_ = visible;
  applyVisibility();
}

void ResultsScene::setHighlightedLeaf(int leaf_index) {
  const bool known = std::any_of(segmented_.begin(), segmented_.end(),
                                 [&](const core::LabelledPoint& p) { return p.label == core::leafLabel(leaf_index); }) ||
                     std::any_of(overlays_.begin(), overlays_.end(),
                                 [&](const LeafOverlay& o) { return o.leaf_index == leaf_index; });
  highlighted_ = leaf_index > 0 && known ? leaf_index : 0;
  recolour();
  applyVisibility();
}

std::size_t ResultsScene::skeletonCount() const {
  return static_cast<std::size_t>(
      std::count_if(overlays_.begin(), overlays_.end(), [](const LeafOverlay& o) { return o.has_skeleton; }));
}

void ResultsScene::applyVisibility() {
  points_actor_->SetVisibility(visible_);
  for (const LeafOverlay& overlay : overlays_) {
    const bool shown = visible_ && (highlighted_ == 0 || overlay.leaf_index == highlighted_);
    for (const auto& actor : overlay.actors) actor->SetVisibility(shown);
  }
}

void ResultsScene::recolour() {
  const std::vector<Rgb> colours = segmentedColours(segmented_, highlighted_);
  for (std::size_t i = 0; i < colours.size(); ++i) {
    colours_->SetTypedTuple(static_cast<vtkIdType>(i), colours[i].data());
  }
  colours_->Modified();
}

}  // namespace phenoarm::ui
