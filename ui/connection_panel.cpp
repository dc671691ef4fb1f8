// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/connection_panel.h"

#include <algorithm>

#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStringList>
#include <QVBoxLayout>

#include "devices/arm/arm_address.h"

namespace phenoarm::ui {
namespace {

constexpr int kDotSize = 12;  // px; a dot the size of a line of text

QString deviceName(Device device) {
  switch (device) {
    case Device::Arm:
      return ConnectionPanel::tr("Arm");
    case Device::Tof:
      return ConnectionPanel::tr("ToF camera");
    case Device::Dslr:
      return ConnectionPanel::tr("DSLR (optional)");
  }
  return {};
}

QString dotStyle(QColor colour) {
  return QStringLiteral("background-color: %1; border: 1px solid %2; border-radius: %3px;")
      .arg(colour.name(), colour.darker(140).name())
      .arg(kDotSize / 2);
}

}  // namespace

QString deviceStateText(DeviceState state) {
  switch (state) {
    case DeviceState::Disconnected:
      return ConnectionPanel::tr("Disconnected");
    case DeviceState::Connecting:
      return ConnectionPanel::tr("Connecting\u2026");
    case DeviceState::Ready:
      return ConnectionPanel::tr("Ready");
    case DeviceState::Busy:
      return ConnectionPanel::tr("Busy");
    case DeviceState::Error:
      return ConnectionPanel::tr("Error");
  }
  return {};
}

QColor deviceStateColour(DeviceState state) {
  switch (state) {
    case DeviceState::Disconnected:
      return QColor(0x9e, 0x9e, 0x9e);
    case DeviceState::Connecting:
      return QColor(0xf0, 0xa3, 0x0a);
    case DeviceState::Ready:
      return QColor(0x2e, 0x9d, 0x3a);
    case DeviceState::Busy:
      return QColor(0x1e, 0x88, 0xe5);
    case DeviceState::Error:
      return QColor(0xd3, 0x2f, 0x2f);
  }
  return {};
}

ConnectionPanel::ConnectionPanel(QWidget* parent) : QWidget(parent) {
  host_ = new QLineEdit(QString::fromLatin1(kDefaultHost), this);
  host_->setObjectName(QStringLiteral("controller_host"));
  host_->setPlaceholderText(tr("host name or IP address"));
  host_->setToolTip(tr("The arm controller's address (127.0.0.1 for melfa-sim on this computer)."));
  port_ = new QSpinBox(this);
  port_->setObjectName(QStringLiteral("controller_port"));
  port_->setRange(1, 65535);
  port_->setValue(kDefaultPort);
  port_->setToolTip(tr("The controller's TCP port (10001 is the first R-protocol port)."));
  connect_ = new QPushButton(tr("Connect"), this);
  connect_->setDefault(true);

  auto* address = new QHBoxLayout;
  address->addWidget(new QLabel(tr("Controller"), this));
  address->addWidget(host_, 1);
  address->addWidget(new QLabel(tr("Port"), this));
  address->addWidget(port_);
  address->addWidget(connect_);

  auto* devices = new QGridLayout;
  devices->setColumnStretch(2, 1);
  for (int i = 0; i < kDevices; ++i) {
    DeviceLine& line = lines_[static_cast<std::size_t>(i)];
    line.dot = new QLabel(this);
    line.dot->setFixedSize(kDotSize, kDotSize);
    line.text = new QLabel(this);
    line.text->setWordWrap(true);
    line.text->setTextInteractionFlags(Qt::TextSelectableByMouse);
    // Top-aligned, so a two-line error keeps the dot and the name on its first line.
    auto* dot_cell = new QWidget(this);
    auto* dot_layout = new QVBoxLayout(dot_cell);
    const int first_line = fontMetrics().height();
    dot_layout->setContentsMargins(0, std::max(0, (first_line - kDotSize) / 2), 0, 0);
    dot_layout->addWidget(line.dot);
    devices->addWidget(dot_cell, i, 0, Qt::AlignTop);
    devices->addWidget(new QLabel(deviceName(static_cast<Device>(i)), this), i, 1, Qt::AlignTop);
    devices->addWidget(line.text, i, 2, Qt::AlignTop);
    updateLine(line);
  }
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("connection_summary"));
  summary_->setWordWrap(true);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(address);
  layout->addSpacing(fontMetrics().height() / 2);
  layout->addLayout(devices);
  layout->addWidget(summary_);
  layout->addStretch(1);

  connect(connect_, &QPushButton::clicked, this, &ConnectionPanel::toggleConnection);
  connect(host_, &QLineEdit::returnPressed, this, [this] {
    if (!isConnected()) toggleConnection();
  });
  connect(host_, &QLineEdit::textEdited, this, [this] {
    host_error_.clear();
    updateControls();
  });
  updateControls();
}

void ConnectionPanel::setDeviceState(Device device, DeviceState state, const QString& detail) {
  DeviceLine& line = lineOf(device);
  line.state = state;
  line.detail = detail.trimmed();
  updateLine(line);
  updateControls();
  const bool ready = allReady();
  if (ready != ready_) {
    ready_ = ready;
    emit readinessChanged(ready);
  }
}

DeviceState ConnectionPanel::deviceState(Device device) const {
  return lineOf(device).state;
}

QString ConnectionPanel::statusText(Device device) const {
  return lineOf(device).text->text();
}

QColor ConnectionPanel::statusColour(Device device) const {
  return deviceStateColour(lineOf(device).state);
}

QString ConnectionPanel::host() const {
  return host_->text().trimmed();
}

quint16 ConnectionPanel::port() const {
  return static_cast<quint16>(port_->value());
}

void ConnectionPanel::setHost(const QString& host) {
  host_->setText(host);
  host_error_.clear();
  updateControls();
}

void ConnectionPanel::setPort(quint16 port) {
  port_->setValue(std::max<int>(port, 1));
}

bool ConnectionPanel::isConnected() const {
  return std::any_of(lines_.begin(), lines_.end(), [](const DeviceLine& line) {
    return line.state == DeviceState::Connecting || line.state == DeviceState::Ready ||
           line.state == DeviceState::Busy;
  });
}

bool ConnectionPanel::allReady() const {
  return deviceState(Device::Arm) == DeviceState::Ready &&
         deviceState(Device::Tof) == DeviceState::Ready;
}

void ConnectionPanel::toggleConnection() {
  if (isConnected()) {
    emit disconnectRequested();
    return;
  }
  // "HOST:PORT" pasted into the host field is split, as the command line's --arm takes it.
  QString text = host();
  if (text.contains(QLatin1Char(':'))) {
    const auto address = devices::parseArmAddress(text.toStdString());
    if (!address) {
      host_error_ = QString::fromStdString(address.error().message);
      updateControls();
      return;
    }
    text = QString::fromStdString(address->host);
    host_->setText(text);
    port_->setValue(address->port);
  }
  if (text.isEmpty()) {
    host_error_ = tr(
        "Enter the controller's host name or IP address (127.0.0.1 for melfa-sim), then Connect.");
  } else if (text.contains(QLatin1Char(' '))) {
    host_error_ =
        tr("The host \"%1\" contains a space; enter one host name or IP address.").arg(text);
  } else {
    host_error_.clear();
  }
  updateControls();
  if (host_error_.isEmpty()) emit connectRequested(host(), port());
}

void ConnectionPanel::updateLine(DeviceLine& line) {
  const QString word = deviceStateText(line.state);
  line.text->setText(line.detail.isEmpty() ? word : tr("%1: %2").arg(word, line.detail));
  line.text->setToolTip(line.detail);
  line.dot->setStyleSheet(dotStyle(deviceStateColour(line.state)));
}

void ConnectionPanel::updateControls() {
  const bool connected = isConnected();
  connect_->setText(connected ? tr("Disconnect") : tr("Connect"));
  host_->setEnabled(!connected);
  port_->setEnabled(!connected);

  QString summary;
  if (!host_error_.isEmpty()) {
    summary = host_error_;
  } else if (allReady()) {
    summary = deviceState(Device::Dslr) == DeviceState::Ready
                  ? tr("Ready to scan.")
                  : tr("Ready to scan, without the DSLR: scans will have no DSLR photos.");
  } else if (!connected) {
    summary = tr("Not connected: check the controller's address and press Connect.");
  } else {
    QStringList waiting;
    for (Device d : {Device::Arm, Device::Tof}) {
      if (deviceState(d) != DeviceState::Ready) waiting << deviceName(d);
    }
    summary = tr("A scan waits for: %1.").arg(waiting.join(QStringLiteral(", ")));
  }
  summary_->setText(summary);
}

}  // namespace phenoarm::ui
