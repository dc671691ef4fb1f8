// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>

#include <vtkSmartPointer.h>

#include "ui/point_colours.h"
#include "ui/scene_cloud.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;
class vtkUnsignedCharArray;

namespace phenoarm::ui {

/// The VTK actors that show one session: every view's points in the base frame, and a small
/// axes triad (x red, y green, z blue) at each camera pose. GUI thread only.
class SessionScene {
 public:
  /// Builds the actors from a scene cloud, coloured by view.
  explicit SessionScene(SceneCloud cloud);
  ~SessionScene();
  SessionScene(const SessionScene&) = delete;
  SessionScene& operator=(const SessionScene&) = delete;

  /// Adds the actors to `renderer`; call removeFrom() with the same renderer before
  /// destroying the scene or the renderer.
  void addTo(vtkRenderer* renderer);
  /// Removes the actors from `renderer`.
  void removeFrom(vtkRenderer* renderer);

  /// Recolours the points; TruthLabel without truth labels colours everything grey.
  void setColourMode(ColourMode mode);
  /// The mode last set (View after construction).
  ColourMode colourMode() const { return mode_; }

  /// Aims the renderer's camera at the points inside the workspace crop box (all points if
  /// none are) from the side the recording cameras looked from, base +z up, and fits them.
  void aimCamera(vtkRenderer* renderer) const;

  /// The points, camera poses and labels shown.
  const SceneCloud& cloud() const { return cloud_; }
  /// Number of points shown.
  std::size_t pointCount() const { return cloud_.points_base.size(); }

  /// Point size in screen pixels.
  static constexpr float kPointSizePx = 3.0f;
  /// How much higher (degrees) and further round (degrees, about base +z) than the mean
  /// recording camera the first view looks from.
  static constexpr double kExtraElevationDeg = 15.0;
  static constexpr double kExtraAzimuthDeg = 10.0;
  /// Share of the points (per axis, centred) the first view fits into the window.
  static constexpr double kFramedFraction = 0.96;
  /// Zoom after fitting: vtkRenderer::ResetCamera fits the box's bounding sphere, which
  /// leaves a box-shaped plant small in the window.
  static constexpr double kFramingZoom = 1.4;
  /// Length of each camera-pose axis, metres.
  static constexpr double kCameraAxisLengthM = 0.05;

 private:
  SceneCloud cloud_;
  ColourMode mode_ = ColourMode::View;
  vtkSmartPointer<vtkPolyData> points_;
  vtkSmartPointer<vtkUnsignedCharArray> colours_;
  vtkSmartPointer<vtkActor> points_actor_;
  vtkSmartPointer<vtkActor> cameras_actor_;
};

}  // namespace phenoarm::ui
