// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

#include <vtkSmartPointer.h>

#include "core/plant_traits.h"
#include "core/types.h"

class vtkActor;
class vtkPolyData;
class vtkRenderer;
class vtkUnsignedCharArray;

namespace phenoarm::ui {

/// The VTK actors that show a processed session: the segmented cloud coloured by organ
/// (labelColour(): stem, each leaf in its palette colour, background grey) and, per leaf,
/// its skeleton as a tube in a darker shade of the leaf colour inside a white outline, its
/// centre point as a white sphere and its centre surface normal as a white arrow. Built
/// without an OpenGL context; destroy it (and remove it) while the view's context is
/// current. GUI thread only.
class ResultsScene {
 public:
  /// Builds the actors; `traits` gives the overlays, `segmented` the points (base frame).
  ResultsScene(const core::LabelledCloud& segmented, const core::PlantTraits& traits);
  ~ResultsScene();
  ResultsScene(const ResultsScene&) = delete;
  ResultsScene& operator=(const ResultsScene&) = delete;

  /// Adds the actors to `renderer`; removeFrom() the same renderer before destroying either.
  void addTo(vtkRenderer* renderer);
  /// Removes the actors from `renderer`.
  void removeFrom(vtkRenderer* renderer);

  /// Shows or hides every actor (hidden after construction).
  void setVisible(bool visible);
  /// Whether the actors are shown.
  bool visible() const { return visible_; }

  /// Highlights leaf `leaf_index` (1-based): every other organ's points are dimmed and only
  /// its overlays are shown. 0 (or a leaf without points and overlays) highlights nothing.
  void setHighlightedLeaf(int leaf_index);
  /// The leaf highlighted, 0 for none.
  int highlightedLeaf() const { return highlighted_; }

  /// The segmented points shown (base frame, organ labels).
  const core::LabelledCloud& cloud() const { return segmented_; }
  /// Number of segmented points shown.
  std::size_t pointCount() const { return segmented_.size(); }
  /// Number of leaves with a skeleton overlay.
  std::size_t skeletonCount() const;

  /// Point size in screen pixels: a pixel larger than the raw views', as the cleaned cloud
  /// of a 176 x 144 camera is sparse on a thin leaf.
  static constexpr float kPointSizePx = 4.0f;
  /// Radius of the skeleton tube and of its white outline, metres: about 8 and 12 pixels wide
  /// when a half-metre plant fills a 700-pixel view.
  static constexpr double kSkeletonRadiusM = 0.0028;
  static constexpr double kOutlineRadiusM = 0.0042;
  /// Share of the leaf colour the skeleton keeps (darker than the leaf's points).
  static constexpr double kSkeletonShade = 0.6;
  /// Radius of the centre sphere and length of the normal arrow, metres.
  static constexpr double kCentreRadiusM = 0.005;
  static constexpr double kNormalLengthM = 0.03;

 private:
  struct LeafOverlay {
    int leaf_index = 0;
    bool has_skeleton = false;
    std::vector<vtkSmartPointer<vtkActor>> actors;
  };

  void applyVisibility();
  void recolour();

  core::LabelledCloud segmented_;
  std::vector<LeafOverlay> overlays_;
  vtkSmartPointer<vtkPolyData> points_;
  vtkSmartPointer<vtkUnsignedCharArray> colours_;
  vtkSmartPointer<vtkActor> points_actor_;
  bool visible_ = false;
  int highlighted_ = 0;
};

}  // namespace phenoarm::ui
