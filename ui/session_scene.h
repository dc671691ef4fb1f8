// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <memory>
#include <optional>

#include <vtkSmartPointer.h>

#include "ui/point_colours.h"
#include "ui/results_scene.h"
#include "ui/scene_cloud.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;
class vtkUnsignedCharArray;

namespace phenoarm::ui {

/// The VTK actors that show one session: every view's points in the base frame, each view's
/// ToF camera frustum (a wire pyramid in the view's palette colour) and flange axes triad
/// (x red, y green, z blue), both unlit and shown in every colour mode, and, once the session
/// was processed, its ResultsScene (shown instead of the raw points in Segmented mode).
/// Replacing or destroying the results frees GL resources: do it while the view's context
/// is current. GUI thread only.
class SessionScene {
 public:
  /// Builds the actors from a scene cloud, coloured by view.
  explicit SessionScene(SceneCloud cloud);
  ~SessionScene();
  SessionScene(const SessionScene&) = delete;
  SessionScene& operator=(const SessionScene&) = delete;

  /// Adds the actors to `renderer`; call removeFrom() with the same renderer before
  /// destroying the scene or the renderer. The scene remembers it for setResults().
  void addTo(vtkRenderer* renderer);
  /// Removes the actors from `renderer`.
  void removeFrom(vtkRenderer* renderer);

  /// Replaces the processing results shown in Segmented mode (nullptr: none), adding them to
  /// the renderer the scene was added to, if any.
  void setResults(std::unique_ptr<ResultsScene> results);
  /// The results shown in Segmented mode, or nullptr.
  const ResultsScene* results() const { return results_.get(); }
  /// Highlights one leaf of the results (see ResultsScene::setHighlightedLeaf); 0 for none.
  void setHighlightedLeaf(int leaf_index);

  /// The leaf target the last leaf action found: the leaf's centre frame as axes (40 mm) and
  /// the tool there, the DSLR as a frustum reaching to the leaf centre or the gripper as axes;
  /// unset parts are not drawn. clearLeafTarget() removes both.
  void setLeafTarget(const std::optional<core::Pose>& T_base_leaf,
                     const std::optional<core::Pose>& T_base_tool, bool tool_is_camera);
  void clearLeafTarget() { setLeafTarget(std::nullopt, std::nullopt, false); }
  /// Whether a leaf frame or tool pose is drawn.
  bool hasLeafTarget() const { return target_actor_ != nullptr || tool_actor_ != nullptr; }

  /// Recolours the points; TruthLabel without truth labels colours everything grey.
  /// Segmented hides the raw points and shows the results (the raw points in grey when
  /// there are none).
  void setColourMode(ColourMode mode);
  /// The mode last set (View after construction).
  ColourMode colourMode() const { return mode_; }

  /// Aims the renderer's camera at the points inside the workspace crop box (all points if
  /// none are) from the side the recording cameras looked from, base +z up, and fits them.
  /// In Segmented mode it frames the plant's organ points (stem and leaves) instead, from
  /// higher up so the leaves' spread shows, and fits them exactly into a view of `aspect`
  /// (width / height).
  void aimCamera(vtkRenderer* renderer, double aspect = 1.0) const;

  /// The points, camera and flange poses and labels shown.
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
  /// Segmented framing: how much higher than the cameras (degrees) and the margin around the
  /// plant (a factor on the fitted camera distance).
  static constexpr double kSegmentedElevationDeg = 30.0;
  static constexpr double kSegmentedMargin = 1.06;
  /// Length of each flange axis, metres.
  static constexpr double kFlangeAxisLengthM = 0.05;
  /// Width of the frustum and flange-axis lines, screen pixels: thin, so they do not hide
  /// the points.
  static constexpr float kMarkerLineWidthPx = 1.0f;
  /// The leaf target stands out: thicker lines, 40 mm axes (a leaf is 30-100 mm wide).
  static constexpr float kTargetLineWidthPx = 3.0f;
  static constexpr double kLeafAxisLengthM = 0.04;

 private:
  SceneCloud cloud_;
  ColourMode mode_ = ColourMode::View;
  vtkSmartPointer<vtkPolyData> points_;
  vtkSmartPointer<vtkUnsignedCharArray> colours_;
  vtkSmartPointer<vtkActor> points_actor_;
  vtkSmartPointer<vtkActor> frusta_actor_;
  vtkSmartPointer<vtkActor> flange_axes_actor_;
  vtkSmartPointer<vtkActor> target_actor_;  ///< the leaf frame's axes, or null
  vtkSmartPointer<vtkActor> tool_actor_;    ///< the DSLR frustum or gripper axes, or null
  std::unique_ptr<ResultsScene> results_;
  vtkRenderer* renderer_ = nullptr;  ///< the renderer added to; not owned
};

}  // namespace phenoarm::ui
