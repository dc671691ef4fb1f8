// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/camera_frusta.h"

#include <cmath>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include "core/units.h"
#include "ui/point_colours.h"

namespace phenoarm::ui {
namespace {

// Points, line cells and one colour per point, filled one segment at a time.
class LineBuilder {
 public:
  LineBuilder() {
    colours_->SetName("colours");
    colours_->SetNumberOfComponents(3);
  }

  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Rgb& colour) {
    const vtkIdType ends[2] = {points_->InsertNextPoint(a.data()),
                               points_->InsertNextPoint(b.data())};
    colours_->InsertNextTypedTuple(colour.data());
    colours_->InsertNextTypedTuple(colour.data());
    lines_->InsertNextCell(2, ends);
  }

  vtkSmartPointer<vtkPolyData> build() {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points_);
    data->SetLines(lines_);
    data->GetPointData()->SetScalars(colours_);
    return data;
  }

 private:
  vtkNew<vtkPoints> points_;
  vtkNew<vtkCellArray> lines_;
  vtkNew<vtkUnsignedCharArray> colours_;
};

}  // namespace

Frustum tofFrustum(const core::Pose& T_base_tof, const FrustumParams& params) {
  const double d = params.depth_m;
  const double x = d * std::tan(0.5 * params.hfov_deg * core::kRadPerDeg);
  const double y = d * std::tan(0.5 * params.vfov_deg * core::kRadPerDeg);
  Frustum f;
  f.apex = T_base_tof.translation();
  f.far_corners = {T_base_tof * Eigen::Vector3d(-x, -y, d), T_base_tof * Eigen::Vector3d(x, -y, d),
                   T_base_tof * Eigen::Vector3d(x, y, d), T_base_tof * Eigen::Vector3d(-x, y, d)};
  return f;
}

AxesTriad poseAxes(const core::Pose& T_base_frame, double length_m) {
  AxesTriad t;
  t.origin = T_base_frame.translation();
  for (int axis = 0; axis < 3; ++axis)
    t.tips[axis] = t.origin + length_m * T_base_frame.linear().col(axis);
  return t;
}

vtkSmartPointer<vtkPolyData> makeFrustaPolyData(const std::vector<core::Pose>& T_base_tof,
                                                const FrustumParams& params) {
  LineBuilder lines;
  for (std::size_t i = 0; i < T_base_tof.size(); ++i) {
    const Frustum f = tofFrustum(T_base_tof[i], params);
    const Rgb colour = paletteColour(i);
    for (std::size_t k = 0; k < f.far_corners.size(); ++k) {
      lines.add(f.apex, f.far_corners[k], colour);
      lines.add(f.far_corners[k], f.far_corners[(k + 1) % f.far_corners.size()], colour);
    }
  }
  return lines.build();
}

vtkSmartPointer<vtkPolyData> makeAxesPolyData(const std::vector<core::Pose>& T_base_frames,
                                              double length_m) {
  // Not pure red/green/blue: a little of the other channels keeps them readable on the dark
  // background, and unlike any palette or height colour.
  constexpr std::uint8_t kOn = 230, kOff = 30;
  const std::array<Rgb, 3> axis_colours{{{kOn, kOff, kOff}, {kOff, kOn, kOff}, {kOff, kOff, kOn}}};
  LineBuilder lines;
  for (const core::Pose& T : T_base_frames) {
    const AxesTriad t = poseAxes(T, length_m);
    for (int axis = 0; axis < 3; ++axis) lines.add(t.origin, t.tips[axis], axis_colours[axis]);
  }
  return lines.build();
}

}  // namespace phenoarm::ui
