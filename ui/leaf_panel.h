// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>

#include <QString>
#include <QWidget>

#include "core/traits_io.h"
#include "ui/leaf_work.h"

class QComboBox;
class QLabel;
class QPushButton;

namespace phenoarm::ui {

class LeafImageView;

/// The leaf work of the session shown: a leaf selector (top leaf first), the thesis's
/// "Acquire" (locate the leaf target), "Take color image", "Diagnose" and "Gripping"
/// buttons, the leaf's colour image with the centre crosshair, what the last action did, and
/// the diagnosis per leaf and per plant. It asks for the actions (signals); the window runs
/// them. GUI thread only.
class LeafPanel : public QWidget {
  Q_OBJECT

 public:
  explicit LeafPanel(QWidget* parent = nullptr);

  /// The processed session `dir` with its traits (nullptr: not processed, the panel is
  /// cleared and says so). Lists its leaves and shows the selected leaf's latest image.
  void setSession(const QString& dir, const core::TraitsDocument* traits);
  /// The leaf chosen, 0 for none.
  int selectedLeaf() const;
  /// Chooses leaf `leaf_index` (if listed) without emitting leafChosen().
  void selectLeaf(int leaf_index);
  /// Enables the buttons: Acquire and Diagnose need only a processed session (and Diagnose an
  /// image), Take color image and Gripping also the connected arm; nothing while `busy`.
  void setStationState(bool arm_ready, bool busy);
  /// Shows what a leaf action did; an Image outcome's file is shown in the image view.
  void showOutcome(const LeafOutcome& outcome);
  /// Shows the diagnosis block (per leaf and per plant).
  void showDiagnosis(const core::TraitsDiagnosis& diagnosis);
  /// Shows a line in the action area (e.g. why an action did not start).
  void showNote(const QString& text);

  QPushButton* acquireButton() const { return acquire_; }
  QPushButton* imageButton() const { return image_; }
  QPushButton* diagnoseButton() const { return diagnose_; }
  QPushButton* gripButton() const { return grip_; }
  QComboBox* leafSelector() const { return leaves_; }
  LeafImageView* imageView() const { return view_; }
  QString actionText() const;
  QString diagnosisText() const;
  /// Files of the session's leaf images (purpose "diagnosis"), latest per leaf, absolute.
  const std::map<int, QString>& leafImages() const { return images_; }

 signals:
  void leafChosen(int leaf_index);
  void actionRequested(phenoarm::ui::LeafAction action);
  void diagnoseRequested();
  /// showOutcome() showed `outcome` (the window's leaf action ended).
  void outcomeShown(const phenoarm::ui::LeafOutcome& outcome);

 private:
  void showLeafImage(int leaf_index);
  void readLeafImages();
  void syncButtons();

  QComboBox* leaves_ = nullptr;
  QPushButton* acquire_ = nullptr;
  QPushButton* image_ = nullptr;
  QPushButton* diagnose_ = nullptr;
  QPushButton* grip_ = nullptr;
  LeafImageView* view_ = nullptr;
  QLabel* action_ = nullptr;
  QLabel* diagnosis_ = nullptr;
  QString session_dir_;
  std::map<int, QString> images_;
  bool processed_ = false;
  bool arm_ready_ = false;
  bool busy_ = false;
};

}  // namespace phenoarm::ui
