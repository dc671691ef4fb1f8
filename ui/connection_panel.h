// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>

#include <QColor>
#include <QString>
#include <QWidget>

class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace phenoarm::ui {

/// The station's devices, as the connection panel lists them.
enum class Device { Arm, Tof, Dslr };

/// What a device worker reports about its device.
enum class DeviceState { Disconnected, Connecting, Ready, Busy, Error };

/// The state's word ("Disconnected", "Connecting…", "Ready", "Busy", "Error").
QString deviceStateText(DeviceState state);
/// The colour of the state's dot: grey, amber, green, blue, red.
QColor deviceStateColour(DeviceState state);

/// The controller's address and the devices' states: host and port fields, one
/// Connect/Disconnect button, and a line per device (arm, ToF camera, DSLR) with a coloured
/// dot and "Ready", "Error: <message>", ... The panel does no networking: the window
/// connects connectRequested()/disconnectRequested() to the device workers and reports
/// their states back through setDeviceState(). GUI thread only.
class ConnectionPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr quint16 kDefaultPort = 10001;            ///< the MELFA controller's TCP port
  static constexpr const char* kDefaultHost = "127.0.0.1";  ///< melfa-sim on this machine

  explicit ConnectionPanel(QWidget* parent = nullptr);

  /// Shows `device` in `state`; `detail` follows the state's word ("Error: <detail>",
  /// "Ready: <detail>") and is the line's tooltip. For Error, the detail should say what to
  /// do. Emits readinessChanged() when allReady() changes.
  void setDeviceState(Device device, DeviceState state, const QString& detail = {});
  DeviceState deviceState(Device device) const;
  /// The device's line as shown, e.g. "Ready" or "Error: <detail>".
  QString statusText(Device device) const;
  /// The colour of the device's dot.
  QColor statusColour(Device device) const;

  /// The controller's host as typed, without surrounding spaces.
  QString host() const;
  /// The controller's TCP port (1 to 65535).
  quint16 port() const;
  void setHost(const QString& host);
  void setPort(quint16 port);

  /// True while any device is Connecting, Ready or Busy: the button then reads
  /// "Disconnect" and the address fields are locked. Device workers should report
  /// Connecting as soon as they start, so the button cannot ask twice.
  bool isConnected() const;
  /// True when the arm and the ToF camera are Ready, so a scan can start (the DSLR is
  /// optional: without it the scan has no texture).
  bool allReady() const;

  /// The widgets, for tests and the window's layout.
  QLineEdit* hostEdit() const { return host_; }
  QSpinBox* portEdit() const { return port_; }
  QPushButton* connectButton() const { return connect_; }
  /// The device's coloured dot.
  QLabel* statusDot(Device device) const { return lineOf(device).dot; }
  /// The line under the devices: what a scan still waits for, or why Connect did nothing.
  QLabel* summaryLabel() const { return summary_; }

 signals:
  /// The user asked to connect to the controller at `host`:`port`.
  void connectRequested(const QString& host, quint16 port);
  /// The user asked to disconnect every device.
  void disconnectRequested();
  /// allReady() changed to `ready`.
  void readinessChanged(bool ready);

 private:
  struct DeviceLine {
    DeviceState state = DeviceState::Disconnected;
    QString detail;
    QLabel* dot = nullptr;
    QLabel* text = nullptr;
  };
  static constexpr int kDevices = 3;

  void toggleConnection();
  void updateLine(DeviceLine& line);
  void updateControls();
  DeviceLine& lineOf(Device device) { return lines_[static_cast<std::size_t>(device)]; }
  const DeviceLine& lineOf(Device device) const { return lines_[static_cast<std::size_t>(device)]; }

  std::array<DeviceLine, kDevices> lines_{};
  QLineEdit* host_ = nullptr;
  QSpinBox* port_ = nullptr;
  QPushButton* connect_ = nullptr;
  QLabel* summary_ = nullptr;
  QString host_error_;  // why the last Connect click did nothing, until the host is edited
  bool ready_ = false;
};

}  // namespace phenoarm::ui
