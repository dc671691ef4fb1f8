// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>

#include <QMainWindow>
#include <QString>
#include <QStringList>

#include "ui/point_colours.h"

class QAction;
class QActionGroup;
class QComboBox;
class QDockWidget;
class QLabel;
class QListWidget;

namespace phenoarm::ui {

class SessionScene;
class VtkView;

/// The workstation's main window: a 3D view of one session, a colour-mode switch and a
/// list of sessions to switch between. It only assembles and wires; loading is core's,
/// drawing is SessionScene's. GUI thread only.
class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads the session folder `dir` and shows it. On failure the scene shown so far stays,
  /// the error (core's message, naming the file and problem) goes to the status bar and
  /// the log, lastError() returns it, and the result is false. No dialog is shown.
  bool openSession(const QString& dir);

  /// Lists `dirs` in the Sessions dock with the first selected, without opening it; choosing
  /// another entry opens that one. Paths are not checked here.
  void setSessionList(const QStringList& dirs);

  /// Colours the points by `mode` (Height until changed). TruthLabel is refused (returns
  /// false) when the session has no truth labels; the mode then stays as it was.
  bool setColourMode(ColourMode mode);
  /// The colour mode in force.
  ColourMode colourMode() const { return mode_; }
  /// Whether `mode` can be chosen for the session shown (all but TruthLabel always can).
  bool colourModeAvailable(ColourMode mode) const;

  /// The last error shown by openSession(); empty after a success.
  QString lastError() const { return last_error_; }
  /// The status-bar summary: plant id, view count, point count.
  QString summary() const;
  /// The 3D view.
  VtkView* view() const { return view_; }
  /// The scene shown, or nullptr before a session was opened.
  const SessionScene* scene() const { return scene_.get(); }

 signals:
  /// A session was loaded and is now shown.
  void sessionOpened(const QString& dir);

 public slots:
  /// Asks for a session folder and opens it.
  void chooseSession();
  /// Looks at the scene from the recording cameras' side and fits it into the view.
  void resetView();

 private:
  void buildMenusAndToolbar();
  void syncColourControls();
  void showError(const QString& message);

  VtkView* view_ = nullptr;
  QComboBox* colour_combo_ = nullptr;
  QActionGroup* colour_actions_ = nullptr;
  QLabel* summary_label_ = nullptr;
  QDockWidget* sessions_dock_ = nullptr;
  QListWidget* sessions_list_ = nullptr;
  std::unique_ptr<SessionScene> scene_;
  ColourMode mode_ = ColourMode::Height;  ///< the most legible first view of a raw scan
  QString plant_id_;
  QString last_error_;
};

}  // namespace phenoarm::ui
