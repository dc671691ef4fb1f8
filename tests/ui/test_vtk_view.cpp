// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/vtk_view.h"

#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>

#include <gtest/gtest.h>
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

#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

constexpr int kRed = 230, kGreen = 20, kBlue = 20;

// A 21 x 21 grid of 6-pixel points, 1 cm apart, in one flat unlit colour.
vtkSmartPointer<vtkActor> pointGrid() {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  const unsigned char rgb[3] = {kRed, kGreen, kBlue};
  for (int i = 0; i < 21; ++i) {
    for (int j = 0; j < 21; ++j) {
      const vtkIdType id = points->InsertNextPoint(0.01 * i, 0.01 * j, 0.0);
      vertices->InsertNextCell(1, &id);
      colours->InsertNextTypedTuple(rgb);
    }
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(vertices);
  data->GetPointData()->SetScalars(colours);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  mapper->SetColorModeToDirectScalars();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetPointSize(6.0f);
  actor->GetProperty()->LightingOff();
  return actor;
}

double cameraDistance(vtkCamera* camera) {
  return camera->GetDistance();
}

Eigen::Vector3d position(vtkCamera* camera) {
  return Eigen::Map<const Eigen::Vector3d>(camera->GetPosition());
}

Eigen::Vector3d focalPoint(vtkCamera* camera) {
  return Eigen::Map<const Eigen::Vector3d>(camera->GetFocalPoint());
}

class VtkViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
    view_ = std::make_unique<VtkView>();
    view_->resize(400, 300);
    view_->renderer()->AddActor(pointGrid());
    view_->resetCamera();
    QSignalSpy spy(view_.get(), &VtkView::frameRendered);
    view_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(view_.get()));
    ASSERT_TRUE(spy.count() > 0 || spy.wait(20000)) << "no frame rendered within 20 s";
    ASSERT_TRUE(view_->glError().isEmpty()) << view_->glError().toStdString();
  }
  vtkCamera* camera() { return view_->renderer()->GetActiveCamera(); }
  std::unique_ptr<VtkView> view_;
};

TEST_F(VtkViewTest, RendersActorsIntoTheWidget) {
  const QImage frame = view_->grabFrame();
  EXPECT_EQ(frame.size(), view_->size() * view_->devicePixelRatio());
  // The grid spans about 80 % of the view height after resetCamera, so hundreds of pixels
  // carry the points' exact colour (lighting is off and the blit is 1:1).
  EXPECT_GT(test::countColour(frame, kRed, kGreen, kBlue), 500);
  const double* bg = view_->renderer()->GetBackground();
  const double fraction = test::foregroundFraction(frame, QColor::fromRgbF(bg[0], bg[1], bg[2]));
  EXPECT_GT(fraction, 0.01);
  EXPECT_LT(fraction, 0.99);  // and it is not all one colour either
}

TEST_F(VtkViewTest, FrameIsOpaque) {
  const QImage frame = view_->grabFrame().convertToFormat(QImage::Format_ARGB32);
  long long translucent = 0;
  for (int y = 0; y < frame.height(); ++y) {
    for (int x = 0; x < frame.width(); ++x) translucent += qAlpha(frame.pixel(x, y)) != 255 ? 1 : 0;
  }
  EXPECT_EQ(translucent, 0);
}

TEST_F(VtkViewTest, LeftDragRotatesAroundTheFocalPoint) {
  const Eigen::Vector3d before = position(camera());
  const double distance = cameraDistance(camera());
  QTest::mousePress(view_.get(), Qt::LeftButton, {}, QPoint(200, 150));
  QTest::mouseMove(view_.get(), QPoint(260, 150));
  QTest::mouseRelease(view_.get(), Qt::LeftButton, {}, QPoint(260, 150));
  EXPECT_GT((position(camera()) - before).norm(), 0.01 * distance);
  // A trackball rotation keeps the distance to the focal point.
  EXPECT_NEAR(cameraDistance(camera()), distance, 1e-6 * distance);
}

TEST_F(VtkViewTest, WheelForwardZoomsIn) {
  const double distance = cameraDistance(camera());
  QWheelEvent wheel(QPointF(200, 150), view_->mapToGlobal(QPointF(200, 150)), QPoint(),
                    QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QCoreApplication::sendEvent(view_.get(), &wheel);
  // vtkInteractorStyleTrackballCamera dollies by 1.1^(0.2 * MotionFactor 10) = 1.21 per step.
  EXPECT_NEAR(cameraDistance(camera()), distance / 1.21, 1e-3 * distance);
}

TEST_F(VtkViewTest, ShiftDragPansWithoutTurning) {
  const Eigen::Vector3d focal = focalPoint(camera());
  const Eigen::Vector3d direction = (focal - position(camera())).normalized();
  QTest::mousePress(view_.get(), Qt::LeftButton, Qt::ShiftModifier, QPoint(200, 150));
  QTest::mouseMove(view_.get(), QPoint(240, 170));
  QTest::mouseRelease(view_.get(), Qt::LeftButton, Qt::ShiftModifier, QPoint(240, 170));
  EXPECT_GT((focalPoint(camera()) - focal).norm(), 1e-3);
  const Eigen::Vector3d after = (focalPoint(camera()) - position(camera())).normalized();
  EXPECT_NEAR(after.dot(direction), 1.0, 1e-9);
}

TEST_F(VtkViewTest, ResizeRendersAtTheNewSize) {
  view_->resize(320, 200);
  const QImage frame = view_->grabFrame();
  EXPECT_EQ(frame.size(), QSize(320, 200) * view_->devicePixelRatio());
  EXPECT_GT(test::countColour(frame, kRed, kGreen, kBlue), 100);
}

TEST_F(VtkViewTest, KeepsRenderingAfterMovingToAnotherWindow) {
  // A new top-level window gives the widget a new GL context: VTK must release its
  // resources in the old one and adopt the new one.
  QWidget host;
  host.resize(420, 320);
  view_->setParent(&host);
  view_->move(10, 10);
  view_->show();
  host.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&host));
  const QImage frame = view_->grabFrame();
  EXPECT_TRUE(view_->glError().isEmpty()) << view_->glError().toStdString();
  EXPECT_GT(test::countColour(frame, kRed, kGreen, kBlue), 500);
  view_->setParent(nullptr);  // the fixture owns and destroys it
}

}  // namespace
}  // namespace phenoarm::ui
