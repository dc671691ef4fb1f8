// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/connection_panel.h"

#include <memory>

#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>

#include <gtest/gtest.h>

#include "gui_test_support.h"

namespace phenoarm::ui {
namespace {

class ConnectionPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveDisplay()) GTEST_SKIP() << "no X display; run under xvfb-run -a";
    test::guiApp();
    // Made here, not as a member: a widget needs the QApplication first.
    owned_ = std::make_unique<ConnectionPanel>();
    owned_->resize(520, 200);
    owned_->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(owned_.get()));
  }

  // Types `text` into the host field, replacing what was there.
  void typeHost(const QString& text) {
    panel().hostEdit()->clear();
    QTest::keyClicks(panel().hostEdit(), text);
  }

  void typePort(const QString& text) {
    panel().portEdit()->selectAll();
    QTest::keyClicks(panel().portEdit(), text);
  }

  ConnectionPanel& panel() { return *owned_; }

  std::unique_ptr<ConnectionPanel> owned_;
};

TEST_F(ConnectionPanelTest, StartsDisconnectedAtTheSimulatorsAddress) {
  EXPECT_EQ(panel().host(), QStringLiteral("127.0.0.1"));
  EXPECT_EQ(panel().port(), 10001);  // the controller's first R-protocol port, melfa-sim's default
  EXPECT_EQ(panel().connectButton()->text(), QStringLiteral("Connect"));
  for (Device d : {Device::Arm, Device::Tof, Device::Dslr}) {
    EXPECT_EQ(panel().deviceState(d), DeviceState::Disconnected);
    EXPECT_EQ(panel().statusText(d), QStringLiteral("Disconnected"));
  }
  EXPECT_FALSE(panel().allReady());
  EXPECT_FALSE(panel().isConnected());
}

TEST_F(ConnectionPanelTest, ConnectSendsTheTypedHostAndPort) {
  QSignalSpy requested(&panel(), &ConnectionPanel::connectRequested);
  typeHost(QStringLiteral(" 192.168.0.20 "));
  typePort(QStringLiteral("10002"));
  QTest::mouseClick(panel().connectButton(), Qt::LeftButton);
  ASSERT_EQ(requested.count(), 1);
  EXPECT_EQ(requested.at(0).at(0).toString(), QStringLiteral("192.168.0.20"));  // trimmed
  EXPECT_EQ(requested.at(0).at(1).value<quint16>(), 10002);

  // Return in the host field connects as well.
  typeHost(QStringLiteral("arm-controller"));
  QTest::keyClick(panel().hostEdit(), Qt::Key_Return);
  ASSERT_EQ(requested.count(), 2);
  EXPECT_EQ(requested.at(1).at(0).toString(), QStringLiteral("arm-controller"));
}

TEST_F(ConnectionPanelTest, HostWithPortIsSplitAndBadHostsAreRefused) {
  QSignalSpy requested(&panel(), &ConnectionPanel::connectRequested);
  typeHost(QStringLiteral("10.0.0.5:10003"));
  QTest::mouseClick(panel().connectButton(), Qt::LeftButton);
  ASSERT_EQ(requested.count(), 1);
  EXPECT_EQ(requested.at(0).at(0).toString(), QStringLiteral("10.0.0.5"));
  EXPECT_EQ(requested.at(0).at(1).value<quint16>(), 10003);
  EXPECT_EQ(panel().port(), 10003);

  typeHost(QString());
  QTest::mouseClick(panel().connectButton(), Qt::LeftButton);
  EXPECT_EQ(requested.count(), 1);
  EXPECT_TRUE(
      panel().summaryLabel()->text().contains(QStringLiteral("Enter the controller's host")))
      << panel().summaryLabel()->text().toStdString();

  typeHost(QStringLiteral("10.0.0.5:port"));
  QTest::mouseClick(panel().connectButton(), Qt::LeftButton);
  EXPECT_EQ(requested.count(), 1);
  EXPECT_TRUE(panel().summaryLabel()->text().contains(QStringLiteral("1..65535")))
      << panel().summaryLabel()->text().toStdString();

  // Editing the host clears the complaint.
  typeHost(QStringLiteral("x"));
  EXPECT_FALSE(panel().summaryLabel()->text().contains(QStringLiteral("65535")));
}

TEST_F(ConnectionPanelTest, ButtonDisconnectsWhileAnyDeviceIsConnected) {
  QSignalSpy connect_requested(&panel(), &ConnectionPanel::connectRequested);
  QSignalSpy disconnect_requested(&panel(), &ConnectionPanel::disconnectRequested);
  panel().setDeviceState(Device::Arm, DeviceState::Connecting);
  EXPECT_TRUE(panel().isConnected());
  EXPECT_EQ(panel().connectButton()->text(), QStringLiteral("Disconnect"));
  EXPECT_FALSE(panel().hostEdit()->isEnabled());
  EXPECT_FALSE(panel().portEdit()->isEnabled());
  QTest::mouseClick(panel().connectButton(), Qt::LeftButton);
  EXPECT_EQ(disconnect_requested.count(), 1);
  EXPECT_EQ(connect_requested.count(), 0);

  // An arm in error with nothing else up: connect again.
  panel().setDeviceState(Device::Arm, DeviceState::Error,
                         QStringLiteral("no answer from 127.0.0.1:10001"));
  EXPECT_FALSE(panel().isConnected());
  EXPECT_EQ(panel().connectButton()->text(), QStringLiteral("Connect"));
  EXPECT_TRUE(panel().hostEdit()->isEnabled());
}

TEST_F(ConnectionPanelTest, ReadinessNeedsArmAndTofButNotTheDslr) {
  QSignalSpy readiness(&panel(), &ConnectionPanel::readinessChanged);
  panel().setDeviceState(Device::Arm, DeviceState::Ready);
  EXPECT_FALSE(panel().allReady());
  EXPECT_TRUE(panel().summaryLabel()->text().contains(QStringLiteral("ToF camera")));
  EXPECT_EQ(readiness.count(), 0);

  panel().setDeviceState(Device::Tof, DeviceState::Ready, QStringLiteral("SR4000 sim"));
  EXPECT_TRUE(panel().allReady());
  EXPECT_EQ(panel().statusText(Device::Tof), QStringLiteral("Ready: SR4000 sim"));
  ASSERT_EQ(readiness.count(), 1);
  EXPECT_TRUE(readiness.at(0).at(0).toBool());

  // The DSLR failing leaves the station ready (it is optional) and says nothing new.
  panel().setDeviceState(Device::Dslr, DeviceState::Error,
                         QStringLiteral("no camera on USB; plug it in"));
  EXPECT_TRUE(panel().allReady());
  EXPECT_EQ(panel().statusText(Device::Dslr),
            QStringLiteral("Error: no camera on USB; plug it in"));
  EXPECT_EQ(readiness.count(), 1);

  // A busy arm (moving) is not ready for another scan.
  panel().setDeviceState(Device::Arm, DeviceState::Busy);
  EXPECT_FALSE(panel().allReady());
  ASSERT_EQ(readiness.count(), 2);
  EXPECT_FALSE(readiness.at(1).at(0).toBool());
  panel().setDeviceState(Device::Arm, DeviceState::Ready);
  ASSERT_EQ(readiness.count(), 3);
  EXPECT_TRUE(readiness.at(2).at(0).toBool());

  panel().setDeviceState(Device::Tof, DeviceState::Error, QStringLiteral("timeout"));
  EXPECT_FALSE(panel().allReady());
  EXPECT_EQ(readiness.count(), 4);
}

TEST_F(ConnectionPanelTest, DotIsPaintedInTheStatesColour) {
  const DeviceState states[] = {DeviceState::Disconnected, DeviceState::Connecting,
                                DeviceState::Ready, DeviceState::Busy, DeviceState::Error};
  for (DeviceState state : states) {
    panel().setDeviceState(Device::Arm, state);
    EXPECT_EQ(panel().statusColour(Device::Arm), deviceStateColour(state));
    QLabel* dot = panel().statusDot(Device::Arm);
    const QImage image = dot->grab().toImage();
    // The centre of the dot is inside its border and its rounded corners.
    const QColor centre = image.pixelColor(image.width() / 2, image.height() / 2);
    EXPECT_EQ(centre.rgb(), deviceStateColour(state).rgb()) << deviceStateText(state).toStdString();
  }
  // Five states, five colours a technician can tell apart.
  for (int a = 0; a < 5; ++a) {
    for (int b = a + 1; b < 5; ++b)
      EXPECT_NE(deviceStateColour(states[a]), deviceStateColour(states[b]));
  }
}

}  // namespace
}  // namespace phenoarm::ui
