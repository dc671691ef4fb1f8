// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QImage>
#include <QOpenGLWidget>
#include <QString>

#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkObject;
class vtkRenderer;

namespace phenoarm::ui {

/// A 3D view: a QOpenGLWidget that lends its OpenGL context to a VTK render window.
/// Debian's VTK Qt module links Qt5, so this replaces QVTKOpenGLNativeWidget (see
/// docs/qt6-vtk-pcl-on-debian12.md). Left drag rotates, wheel or right drag zooms, middle
/// or shift+left drag pans (vtkInteractorStyleTrackballCamera). GUI thread only.
class VtkView : public QOpenGLWidget {
  Q_OBJECT

 public:
  /// Prepares the process for the view; call once before constructing QApplication.
  /// Sets the default surface format VTK needs (OpenGL 3.2 core, depth 24, stencil 8, no
  /// multisampling) and, under Wayland, QT_QPA_PLATFORM=xcb unless the user set it
  /// (Debian's VTK uses GLX and fails on EGL contexts).
  static void setDefaultSurfaceFormat();

  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  /// The renderer actors are added to. Valid for the widget's lifetime.
  vtkRenderer* renderer() const;

  /// Fits the camera to the visible actors, keeping its direction, and schedules a repaint.
  void resetCamera();

  /// Renders a frame now and returns it (widget size times device pixel ratio).
  QImage grabFrame();

  /// Empty while VTK accepts Qt's OpenGL context; otherwise why it did not (after the
  /// widget was first shown). The view stays blank in that case.
  QString glError() const { return gl_error_; }

 signals:
  /// A frame was rendered and copied to the widget (emitted from paintGL).
  void frameRendered();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void keyReleaseEvent(QKeyEvent* event) override;

 private:
  void onRenderWindowEvent(vtkObject* caller, unsigned long event, void* call_data);
  void forwardMouse(QMouseEvent* event, unsigned long vtk_event, int repeat = 0);
  void forwardKey(QKeyEvent* event, bool press);
  void releaseGraphics();

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> render_window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  QString gl_error_;
  bool gl_ready_ = false;
};

}  // namespace phenoarm::ui
