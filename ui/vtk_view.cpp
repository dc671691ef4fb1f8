// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/vtk_view.h"

#include <cmath>
#include <string>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

namespace phenoarm::ui {
namespace {

// Collects VTK errors raised while it adopts Qt's context; an observer also keeps them
// off stderr, so the view can report them once in its own words.
class ErrorCatcher final : public vtkCommand {
 public:
  static ErrorCatcher* New() { return new ErrorCatcher; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    message += call_data ? static_cast<const char*>(call_data) : "unknown VTK error";
  }
  std::string message;
};

}  // namespace

void VtkView::setDefaultSurfaceFormat() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") &&
      !qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "xcb");
  }
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setRedBufferSize(8);
  format.setGreenBufferSize(8);
  format.setBlueBufferSize(8);
  format.setAlphaBufferSize(8);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
  QSurfaceFormat::setDefaultFormat(format);
}

VtkView::VtkView(QWidget* parent)
    : QOpenGLWidget(parent),
      render_window_(vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New()),
      renderer_(vtkSmartPointer<vtkRenderer>::New()),
      interactor_(vtkSmartPointer<vtkGenericRenderWindowInteractor>::New()) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(200, 150);
  renderer_->SetBackground(0.11, 0.12, 0.15);
  render_window_->SetMultiSamples(0);
  // paintGL copies each frame into Qt's current framebuffer itself: VTK's own copy targets
  // the framebuffer it saw bound at start-up, which Qt replaces on every resize.
  render_window_->SetFrameBlitModeToNoBlit();
  render_window_->SetReadyForRendering(false);
  render_window_->AddRenderer(renderer_);
  render_window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this,
                              &VtkView::onRenderWindowEvent);
  render_window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this,
                              &VtkView::onRenderWindowEvent);
  interactor_->SetRenderWindow(render_window_);
  // VTK may only draw inside paintGL; a render request from the interactor becomes a repaint.
  interactor_->EnableRenderOff();
  interactor_->AddObserver(vtkCommand::RenderEvent, this, &VtkView::onRenderWindowEvent);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor_->SetInteractorStyle(style);
}

VtkView::~VtkView() {
  releaseGraphics();
  // ~QOpenGLWidget destroys the context after this body; its signal must not reach us.
  if (context()) disconnect(context(), nullptr, this, nullptr);
  // The render window and interactor outlive this body; they must not call back into it.
  render_window_->RemoveObservers(vtkCommand::WindowMakeCurrentEvent);
  render_window_->RemoveObservers(vtkCommand::WindowIsCurrentEvent);
  interactor_->RemoveObservers(vtkCommand::RenderEvent);
}

vtkRenderer* VtkView::renderer() const {
  return renderer_;
}

void VtkView::resetCamera() {
  renderer_->ResetCamera();
  renderer_->ResetCameraClippingRange();
  update();
}

QImage VtkView::grabFrame() {
  return grabFramebuffer();
}

void VtkView::initializeGL() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &VtkView::releaseGraphics,
          Qt::UniqueConnection);
  vtkNew<ErrorCatcher> catcher;
  const unsigned long id = render_window_->AddObserver(vtkCommand::ErrorEvent, catcher);
  render_window_->SetOwnContext(false);
  render_window_->OpenGLInitContext();
  render_window_->RemoveObserver(id);
  gl_ready_ = catcher->message.empty();
  gl_error_ =
      gl_ready_
          ? QString()
          : QStringLiteral("VTK rejected the OpenGL context (%1 %2): %3")
                .arg(
                    reinterpret_cast<const char*>(context()->functions()->glGetString(GL_RENDERER)))
                .arg(reinterpret_cast<const char*>(context()->functions()->glGetString(GL_VERSION)))
                .arg(QString::fromStdString(catcher->message).trimmed());
  if (!gl_ready_) qWarning("%s", qPrintable(gl_error_));
  interactor_->Initialize();
}

void VtkView::resizeGL(int w, int h) {
  const qreal dpr = devicePixelRatioF();
  interactor_->UpdateSize(static_cast<int>(std::lround(w * dpr)),
                          static_cast<int>(std::lround(h * dpr)));
}

void VtkView::paintGL() {
  QOpenGLFunctions* f = context()->functions();
  if (!gl_ready_) {
    f->glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    f->glClear(GL_COLOR_BUFFER_BIT);
    return;
  }
  render_window_->SetReadyForRendering(true);
  render_window_->Render();
  render_window_->SetReadyForRendering(false);

  // Copy VTK's display framebuffer into the widget's; VTK's state cache must see every
  // change, so all GL state goes through it.
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(std::lround(width() * dpr));
  const int h = static_cast<int>(std::lround(height() * dpr));
  vtkOpenGLState* state = render_window_->GetState();
  state->Reset();
  state->Push();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  state->vtkglDisable(GL_SCISSOR_TEST);
  const int* size = render_window_->GetRenderFramebuffer()->GetLastSize();
  render_window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, w, h, GL_COLOR_BUFFER_BIT,
                                         GL_LINEAR);
  // Opaque alpha, or the compositor blends the view with what lies behind the window.
  state->vtkglBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
  state->vtkglViewport(0, 0, w, h);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  state->vtkglClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->Pop();
  emit frameRendered();
}

void VtkView::onRenderWindowEvent(vtkObject*, unsigned long event, void* call_data) {
  QOpenGLContext* own = context();
  switch (event) {
    case vtkCommand::WindowMakeCurrentEvent:
      // Not QOpenGLWidget::makeCurrent(): that rebinds Qt's framebuffer behind VTK's cache.
      if (own && QOpenGLContext::currentContext() != own) own->makeCurrent(own->surface());
      break;
    case vtkCommand::WindowIsCurrentEvent:
      *static_cast<bool*>(call_data) = own && QOpenGLContext::currentContext() == own;
      break;
    case vtkCommand::RenderEvent:
      update();
      break;
    default:
      break;
  }
}

void VtkView::releaseGraphics() {
  if (!gl_ready_) return;
  makeCurrent();
  render_window_->Finalize();
  doneCurrent();
  gl_ready_ = false;
}

void VtkView::forwardMouse(QMouseEvent* event, unsigned long vtk_event, int repeat) {
  const QPointF p = event->position() * devicePixelRatioF();
  const Qt::KeyboardModifiers mods = event->modifiers();
  interactor_->SetAltKey(mods.testFlag(Qt::AltModifier) ? 1 : 0);
  interactor_->SetEventInformationFlipY(static_cast<int>(std::lround(p.x())),
                                        static_cast<int>(std::lround(p.y())),
                                        mods.testFlag(Qt::ControlModifier) ? 1 : 0,
                                        mods.testFlag(Qt::ShiftModifier) ? 1 : 0, 0, repeat);
  interactor_->InvokeEvent(vtk_event, event);
}

namespace {

unsigned long pressEventFor(Qt::MouseButton button) {
  switch (button) {
    case Qt::LeftButton:
      return vtkCommand::LeftButtonPressEvent;
    case Qt::MiddleButton:
      return vtkCommand::MiddleButtonPressEvent;
    case Qt::RightButton:
      return vtkCommand::RightButtonPressEvent;
    default:
      return vtkCommand::NoEvent;
  }
}

unsigned long releaseEventFor(Qt::MouseButton button) {
  switch (button) {
    case Qt::LeftButton:
      return vtkCommand::LeftButtonReleaseEvent;
    case Qt::MiddleButton:
      return vtkCommand::MiddleButtonReleaseEvent;
    case Qt::RightButton:
      return vtkCommand::RightButtonReleaseEvent;
    default:
      return vtkCommand::NoEvent;
  }
}

}  // namespace

void VtkView::mousePressEvent(QMouseEvent* event) {
  if (const auto id = pressEventFor(event->button()); id != vtkCommand::NoEvent)
    forwardMouse(event, id);
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  if (const auto id = releaseEventFor(event->button()); id != vtkCommand::NoEvent)
    forwardMouse(event, id);
}

void VtkView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (const auto id = pressEventFor(event->button()); id != vtkCommand::NoEvent)
    forwardMouse(event, id, 1);
}

void VtkView::mouseMoveEvent(QMouseEvent* event) {
  forwardMouse(event, vtkCommand::MouseMoveEvent);
}

void VtkView::wheelEvent(QWheelEvent* event) {
  const int dy = event->angleDelta().y();
  if (dy == 0) return;
  const QPointF p = event->position() * devicePixelRatioF();
  const Qt::KeyboardModifiers mods = event->modifiers();
  interactor_->SetEventInformationFlipY(
      static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())),
      mods.testFlag(Qt::ControlModifier) ? 1 : 0, mods.testFlag(Qt::ShiftModifier) ? 1 : 0);
  interactor_->InvokeEvent(
      dy > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, event);
  event->accept();
}

void VtkView::forwardKey(QKeyEvent* event, bool press) {
  const QByteArray text = event->text().toLatin1();
  const char key = text.size() == 1 ? text[0] : '\0';
  const QByteArray keysym = key ? text : QByteArray();
  const Qt::KeyboardModifiers mods = event->modifiers();
  interactor_->SetKeyEventInformation(mods.testFlag(Qt::ControlModifier) ? 1 : 0,
                                      mods.testFlag(Qt::ShiftModifier) ? 1 : 0, key,
                                      event->isAutoRepeat() ? 1 : 0, keysym.constData());
  interactor_->InvokeEvent(press ? vtkCommand::KeyPressEvent : vtkCommand::KeyReleaseEvent, event);
  if (press && key) interactor_->InvokeEvent(vtkCommand::CharEvent, event);
}

void VtkView::keyPressEvent(QKeyEvent* event) {
  forwardKey(event, true);
}

void VtkView::keyReleaseEvent(QKeyEvent* event) {
  forwardKey(event, false);
}

}  // namespace phenoarm::ui
