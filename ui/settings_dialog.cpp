// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/settings_dialog.h"

#include <utility>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QVBoxLayout>

#include "devices/acquisition/view_planner.h"
#include "devices/dslr/gphoto2_dslr.h"

namespace phenoarm::ui {
namespace {

using Limits = StationSettingsLimits;

// A spin box shows its value rounded to its decimals; these properties remember the exact
// value behind what is shown, so an untouched box gives it back unrounded.
constexpr const char* kExactProperty = "phenoarm_exact";
constexpr const char* kShownProperty = "phenoarm_shown";
/// Numbers need no more room than this (pixels); full-width spin boxes look like text fields.
constexpr int kSpinWidth = 160;

void showExact(QDoubleSpinBox* spin, double value) {
  spin->setValue(value);
  spin->setProperty(kExactProperty, value);
  spin->setProperty(kShownProperty, spin->value());
}

/// The box no longer shows what showExact() put there.
bool edited(const QDoubleSpinBox* spin) {
  const QVariant shown = spin->property(kShownProperty);
  return !shown.isValid() || shown.toDouble() != spin->value();
}

double exactValue(const QDoubleSpinBox* spin) {
  return edited(spin) ? spin->value() : spin->property(kExactProperty).toDouble();
}

/// Selects the item whose data is `value`, adding one for a value the list does not know (so
/// that validate() can name it rather than the dialog silently replacing it).
void selectData(QComboBox* combo, const QString& value) {
  int index = combo->findData(value);
  if (index < 0) {
    combo->addItem(value, value);
    index = combo->count() - 1;
  }
  combo->setCurrentIndex(index);
}

QString comboData(const QComboBox* combo) {
  return combo->currentData().toString();
}

QDoubleSpinBox* doubleSpin(QWidget* parent, double lo, double hi, int decimals, double step,
                           const QString& suffix) {
  auto* spin = new QDoubleSpinBox(parent);
  spin->setRange(lo, hi);
  spin->setDecimals(decimals);
  spin->setSingleStep(step);
  spin->setSuffix(suffix);
  spin->setMaximumWidth(kSpinWidth);
  return spin;
}

QSpinBox* intSpin(QWidget* parent, int lo, int hi, const QString& suffix) {
  auto* spin = new QSpinBox(parent);
  spin->setRange(lo, hi);
  spin->setSuffix(suffix);
  spin->setMaximumWidth(kSpinWidth);
  return spin;
}

QString describeMounting(const QString& sensor, const calib::MountingCalibration& m) {
  const Eigen::Vector3d t = m.T_flange_sensor.translation() * 1e3;
  QString line = QStringLiteral("%1 mounting: %2").arg(sensor, QString::fromStdString(m.method));
  if (!m.date.empty()) line += QStringLiteral(", %1").arg(QString::fromStdString(m.date));
  line += QStringLiteral("; offset (%1, %2, %3) mm")
              .arg(t.x(), 0, 'f', 1)
              .arg(t.y(), 0, 'f', 1)
              .arg(t.z(), 0, 'f', 1);
  for (const auto& [name, value] : m.residuals)
    line += QStringLiteral("; %1 %2").arg(QString::fromStdString(name)).arg(value, 0, 'g', 3);
  return line;
}

QLabel* noteLabel(const QString& text, QWidget* parent) {
  auto* label = new QLabel(text, parent);
  label->setWordWrap(true);
  label->setForegroundRole(QPalette::PlaceholderText);
  return label;
}

}  // namespace

SettingsDialog::SettingsDialog(const StationSettings& current, bool session_open, QWidget* parent)
    : QDialog(parent), current_(current), base_(current), session_open_(session_open) {
  setWindowTitle(tr("Settings"));
  tabs_ = new QTabWidget(this);
  tabs_->addTab(buildDevicesTab(), tr("Devices"));
  tabs_->addTab(buildCalibrationTab(), tr("Calibration"));
  tabs_->addTab(buildViewPlanTab(), tr("View plan"));
  tabs_->addTab(buildPipelineTab(), tr("Pipeline"));

  reprocess_ =
      new QCheckBox(tr("Reprocess the current session with the new pipeline parameters"), this);
  problems_label_ = new QLabel(this);
  problems_label_->setWordWrap(true);
  problems_label_->setTextFormat(Qt::PlainText);
  problems_label_->setStyleSheet(QStringLiteral("color: #b00020;"));
  problems_label_->hide();

  buttons_ = new QDialogButtonBox(
      QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
  connect(buttons_, &QDialogButtonBox::accepted, this, &SettingsDialog::accept);
  connect(buttons_, &QDialogButtonBox::rejected, this, &SettingsDialog::reject);
  connect(buttons_->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this,
          &SettingsDialog::restoreDefaults);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tabs_);
  layout->addWidget(reprocess_);
  layout->addWidget(problems_label_);
  layout->addWidget(buttons_);

  showSettings(current_);
  setMinimumWidth(560);
}

QWidget* SettingsDialog::pathRow(QLineEdit*& edit,
                                 const std::function<QString(const QString&)>& choose) {
  auto* row = new QWidget(this);
  edit = new QLineEdit(row);
  auto* browse = new QPushButton(tr("Browse…"), row);
  QLineEdit* target = edit;
  connect(browse, &QPushButton::clicked, this, [target, choose] {
    const QString chosen = choose(target->text());
    if (!chosen.isEmpty()) target->setText(chosen);
  });
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(edit, 1);
  layout->addWidget(browse);
  return row;
}

QWidget* SettingsDialog::buildDevicesTab() {
  auto* page = new QWidget(this);
  auto chooseFolder = [this](const QString& title) {
    return [this, title](const QString& start) {
      return QFileDialog::getExistingDirectory(this, title, start);
    };
  };

  auto* arm = new QGroupBox(tr("Arm (Mitsubishi RV-3SD)"), page);
  arm_backend_ = new QComboBox(arm);
  arm_backend_->addItem(tr("tcp: the controller, or melfa-sim"), kArmBackendTcp);
  arm_host_ = new QLineEdit(arm);
  arm_host_->setPlaceholderText(QStringLiteral("127.0.0.1"));
  arm_port_ = intSpin(arm, Limits::kMinPort, Limits::kMaxPort, QString());
  auto* arm_form = new QFormLayout(arm);
  arm_form->addRow(tr("Backend"), arm_backend_);
  arm_form->addRow(tr("Controller host"), arm_host_);
  arm_form->addRow(tr("Port"), arm_port_);

  auto* tof = new QGroupBox(tr("ToF camera (SR4000)"), page);
  tof_backend_ = new QComboBox(tof);
  tof_backend_->addItem(tr("sim: the simulated camera"), kBackendSim);
  tof_backend_->addItem(tr("replay: a recorded session"), kBackendReplay);
  tof_replay_row_ = pathRow(tof_replay_, chooseFolder(tr("Session to replay")));
  tof_replay_->setPlaceholderText(tr("the session folder holding session.json"));
  auto* tof_form = new QFormLayout(tof);
  tof_form->addRow(tr("Backend"), tof_backend_);
  tof_form->addRow(tr("Replay session"), tof_replay_row_);

  auto* dslr = new QGroupBox(tr("DSLR (Canon)"), page);
  dslr_backend_ = new QComboBox(dslr);
  dslr_backend_->addItem(tr("sim: the simulated camera"), kBackendSim);
  dslr_backend_->addItem(devices::Gphoto2Dslr::available() ? tr("gphoto2: the camera on USB")
                                                           : tr("gphoto2 (not in this build)"),
                         kDslrBackendGphoto2);
  dslr_backend_->addItem(tr("replay: a folder of images"), kBackendReplay);
  dslr_model_ = new QLineEdit(dslr);
  dslr_model_->setPlaceholderText(tr("autodetect (e.g. Canon EOS 6D)"));
  dslr_port_ = new QLineEdit(dslr);
  dslr_port_->setPlaceholderText(tr("autodetect (e.g. usb:001,005)"));
  dslr_replay_row_ = pathRow(dslr_replay_, chooseFolder(tr("Images to replay")));
  dslr_replay_->setPlaceholderText(tr("a folder of PNG, JPEG or TIFF images"));
  auto* dslr_form = new QFormLayout(dslr);
  dslr_form->addRow(tr("Backend"), dslr_backend_);
  dslr_form->addRow(tr("gphoto2 model"), dslr_model_);
  dslr_form->addRow(tr("gphoto2 port"), dslr_port_);
  dslr_form->addRow(tr("Replay images"), dslr_replay_row_);
  QWidget* model_row = pathRow(diagnosis_model_, [this](const QString& start) {
    return QFileDialog::getOpenFileName(this, tr("Diagnosis model"), start, tr("Models (*.json)"));
  });
  diagnosis_model_->setPlaceholderText(tr("built-in: trained on simulated leaves"));
  dslr_form->addRow(tr("Diagnosis model"), model_row);

  auto* storage = new QGroupBox(tr("Storage"), page);
  QWidget* sessions_row = pathRow(sessions_folder_, chooseFolder(tr("Sessions folder")));
  QWidget* database_row = pathRow(trait_database_, [this](const QString& start) {
    return QFileDialog::getSaveFileName(this, tr("Trait database"), start,
                                        tr("SQLite database (*.sqlite *.db)"), nullptr,
                                        QFileDialog::DontConfirmOverwrite);
  });
  StationSettings defaults;
  // The default paths are long: the tooltip shows what the placeholder cuts off.
  for (auto [edit, path] : {std::pair{sessions_folder_, effectiveSessionsFolder(defaults)},
                            std::pair{trait_database_, effectiveTraitDatabase(defaults)}}) {
    edit->setPlaceholderText(tr("default: %1").arg(path));
    edit->setToolTip(tr("Empty: %1").arg(path));
  }
  // Several stations share one database through a PostgreSQL server (core::TraitStore).
  trait_database_->setToolTip(trait_database_->toolTip() +
                              tr("\nA file is an SQLite database; postgresql://user:password@host:5432/db "
                                 "names a PostgreSQL server shared by several stations."));
  auto* storage_form = new QFormLayout(storage);
  storage_form->addRow(tr("Sessions folder"), sessions_row);
  storage_form->addRow(tr("Trait database"), database_row);

  for (QComboBox* combo : {tof_backend_, dslr_backend_})
    connect(combo, &QComboBox::currentIndexChanged, this, &SettingsDialog::updateEnabled);

  auto* layout = new QVBoxLayout(page);
  layout->addWidget(arm);
  layout->addWidget(tof);
  layout->addWidget(dslr);
  layout->addWidget(storage);
  layout->addStretch(1);
  return page;
}

QWidget* SettingsDialog::buildCalibrationTab() {
  auto* page = new QWidget(this);
  QWidget* file_row = pathRow(calibration_file_, [this](const QString& start) {
    return QFileDialog::getOpenFileName(this, tr("Calibration file"), start,
                                        tr("Calibration (*.json);;All files (*)"));
  });
  calibration_file_->setPlaceholderText(tr("the thesis's dimension-method mounting"));
  auto* use_default = new QPushButton(tr("Use the thesis mounting"), page);
  connect(use_default, &QPushButton::clicked, calibration_file_, &QLineEdit::clear);
  calibration_summary_ = new QLabel(page);
  calibration_summary_->setWordWrap(true);
  calibration_summary_->setTextFormat(Qt::PlainText);
  calibration_summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  connect(calibration_file_, &QLineEdit::textChanged, this,
          &SettingsDialog::updateCalibrationSummary);

  auto* form = new QFormLayout;
  form->addRow(tr("Calibration file"), file_row);
  auto* layout = new QVBoxLayout(page);
  layout->addLayout(form);
  layout->addWidget(use_default, 0, Qt::AlignLeft);
  layout->addWidget(
      noteLabel(tr("A phenoarm.calibration/1 file as phenoarm-cli calibrate writes it: the "
                   "ToF, DSLR and gripper mountings on the flange and the DSLR intrinsics. "
                   "New sessions record the calibration in force."),
                page));
  auto* in_force = new QGroupBox(tr("In force"), page);
  auto* in_force_layout = new QVBoxLayout(in_force);
  in_force_layout->addWidget(calibration_summary_);
  layout->addWidget(in_force);
  layout->addStretch(1);
  return page;
}

QWidget* SettingsDialog::buildViewPlanTab() {
  auto* page = new QWidget(this);
  view_count_ = intSpin(page, Limits::kMinViews, Limits::kMaxViews, QString());
  distance_ = doubleSpin(page, Limits::kMinDistanceM, Limits::kMaxDistanceM, 2, 0.05, tr(" m"));
  elevation_ =
      doubleSpin(page, Limits::kMinElevationDeg, Limits::kMaxElevationDeg, 1, 5.0, tr(" °"));
  settle_ = intSpin(page, Limits::kMinSettleMs, Limits::kMaxSettleMs, tr(" ms"));
  settle_->setSingleStep(50);
  speed_ = intSpin(page, Limits::kMinSpeedPercent, Limits::kMaxSpeedPercent, tr(" %"));
  azimuths_ = new QLabel(page);
  azimuths_->setWordWrap(true);
  connect(view_count_, &QSpinBox::valueChanged, this, &SettingsDialog::updateAzimuths);

  auto* form = new QFormLayout;
  form->addRow(tr("Views"), view_count_);
  form->addRow(tr("Azimuths"), azimuths_);
  form->addRow(tr("Camera distance"), distance_);
  form->addRow(tr("Elevation"), elevation_);
  form->addRow(tr("Settle time per view"), settle_);
  form->addRow(tr("Speed override"), speed_);
  auto* layout = new QVBoxLayout(page);
  layout->addLayout(form);
  layout->addWidget(
      noteLabel(tr("The views are spread evenly over 70° around the plant, seen from the arm "
                   "(the thesis took three, at -35°, 0° and 35°; five measure leaves better). "
                   "The distance is from the camera to a point 0.27 m above the soil. Every "
                   "view and the path to it is checked against the keep-out around the plant "
                   "before the arm moves. "
                   "The speed override is limited to 30 % by the station's safety settings."),
                page));
  layout->addStretch(1);
  return page;
}

QWidget* SettingsDialog::buildPipelineTab() {
  auto* page = new QWidget(this);
  segmentation_ = new QComboBox(page);
  segmentation_->addItem(tr("robust: stem column, leaves rooted at the stem"),
                         QStringLiteral("robust"));
  segmentation_->addItem(tr("thesis: densest column, Euclidean clusters"),
                         QStringLiteral("thesis"));
  flying_pixels_ = new QCheckBox(tr("Remove flying pixels in each view"), page);
  flying_confidence_ =
      doubleSpin(page, Limits::kMinConfidence, Limits::kMaxConfidence, 2, 0.01, QString());
  outliers_ = new QCheckBox(tr("Statistical outlier removal"), page);
  outlier_k_ = intSpin(page, Limits::kMinOutlierK, Limits::kMaxOutlierK, QString());
  outlier_beta_ =
      doubleSpin(page, Limits::kMinOutlierBeta, Limits::kMaxOutlierBeta, 2, 0.1, QString());
  icp_ = new QCheckBox(tr("Refine the view alignment with ICP"), page);
  cluster_tolerance_ = doubleSpin(page, Limits::kMinClusterToleranceM * 1e3,
                                  Limits::kMaxClusterToleranceM * 1e3, 1, 0.5, tr(" mm"));
  connect(flying_pixels_, &QCheckBox::toggled, flying_confidence_, &QWidget::setEnabled);
  connect(outliers_, &QCheckBox::toggled, outlier_k_, &QWidget::setEnabled);
  connect(outliers_, &QCheckBox::toggled, outlier_beta_, &QWidget::setEnabled);

  auto* cleaning = new QGroupBox(tr("Cleaning"), page);
  auto* cleaning_form = new QFormLayout(cleaning);
  cleaning_form->addRow(flying_pixels_);
  cleaning_form->addRow(tr("    Minimum confidence"), flying_confidence_);
  cleaning_form->addRow(outliers_);
  cleaning_form->addRow(tr("    Neighbours k"), outlier_k_);
  cleaning_form->addRow(tr("    Std multiplier β"), outlier_beta_);
  cleaning_form->addRow(icp_);

  auto* segmentation = new QGroupBox(tr("Segmentation"), page);
  auto* segmentation_form = new QFormLayout(segmentation);
  segmentation_form->addRow(tr("Method"), segmentation_);
  segmentation_form->addRow(tr("Cluster tolerance"), cluster_tolerance_);

  auto changed = [this] { updateReprocess(); };
  connect(segmentation_, &QComboBox::currentIndexChanged, this, changed);
  for (QCheckBox* box : {flying_pixels_, outliers_, icp_})
    connect(box, &QCheckBox::toggled, this, changed);
  for (QDoubleSpinBox* spin : {flying_confidence_, outlier_beta_, cluster_tolerance_})
    connect(spin, &QDoubleSpinBox::valueChanged, this, changed);
  connect(outlier_k_, &QSpinBox::valueChanged, this, changed);

  auto* layout = new QVBoxLayout(page);
  layout->addWidget(cleaning);
  layout->addWidget(segmentation);
  layout->addWidget(
      noteLabel(tr("The thesis used k = 10 and β = 1. Every other pipeline parameter keeps its "
                   "value (see \"parameters\" in results/traits.json)."),
                page));
  layout->addStretch(1);
  return page;
}

void SettingsDialog::showSettings(const StationSettings& s) {
  base_ = s;
  selectData(arm_backend_, s.arm_backend);
  arm_host_->setText(s.arm_host);
  arm_port_->setValue(s.arm_port);
  selectData(tof_backend_, s.tof_backend);
  tof_replay_->setText(s.tof_replay_session);
  selectData(dslr_backend_, s.dslr_backend);
  dslr_model_->setText(s.dslr_gphoto2_model);
  dslr_port_->setText(s.dslr_gphoto2_port);
  dslr_replay_->setText(s.dslr_replay_folder);
  diagnosis_model_->setText(s.diagnosis_model);
  sessions_folder_->setText(s.sessions_folder);
  trait_database_->setText(s.trait_database);
  calibration_file_->setText(s.calibration_file);
  view_count_->setValue(s.view_count);
  showExact(distance_, s.distance_m);
  showExact(elevation_, s.elevation_deg);
  settle_->setValue(s.settle_ms);
  speed_->setValue(s.speed_override_percent);
  const core::PipelineParams& p = s.pipeline;
  selectData(segmentation_, p.segmentation.method == core::SegmentationMethod::Thesis
                                ? QStringLiteral("thesis")
                                : QStringLiteral("robust"));
  flying_pixels_->setChecked(p.remove_flying_pixels);
  showExact(flying_confidence_, p.flying_pixels.min_confidence);
  outliers_->setChecked(p.statistical_outlier_removal);
  outlier_k_->setValue(p.statistical_outliers.k);
  showExact(outlier_beta_, p.statistical_outliers.std_multiplier);
  icp_->setChecked(p.refine_views_icp);
  showExact(cluster_tolerance_, p.segmentation.cluster_tolerance_m * 1e3);
  flying_confidence_->setEnabled(p.remove_flying_pixels);
  outlier_k_->setEnabled(p.statistical_outlier_removal);
  outlier_beta_->setEnabled(p.statistical_outlier_removal);
  updateEnabled();
  updateCalibrationSummary();
  updateAzimuths();
  updateReprocess();
}

StationSettings SettingsDialog::settings() const {
  StationSettings s = base_;
  s.arm_backend = comboData(arm_backend_);
  s.arm_host = arm_host_->text().trimmed();
  s.arm_port = arm_port_->value();
  s.tof_backend = comboData(tof_backend_);
  s.tof_replay_session = tof_replay_->text().trimmed();
  s.dslr_backend = comboData(dslr_backend_);
  s.dslr_gphoto2_model = dslr_model_->text().trimmed();
  s.dslr_gphoto2_port = dslr_port_->text().trimmed();
  s.dslr_replay_folder = dslr_replay_->text().trimmed();
  s.diagnosis_model = diagnosis_model_->text().trimmed();
  s.sessions_folder = sessions_folder_->text().trimmed();
  s.trait_database = trait_database_->text().trimmed();
  s.calibration_file = calibration_file_->text().trimmed();
  s.view_count = view_count_->value();
  s.distance_m = exactValue(distance_);
  s.elevation_deg = exactValue(elevation_);
  s.settle_ms = settle_->value();
  s.speed_override_percent = speed_->value();
  core::PipelineParams& p = s.pipeline;
  p.segmentation.method = comboData(segmentation_) == QLatin1String("thesis")
                              ? core::SegmentationMethod::Thesis
                              : core::SegmentationMethod::Robust;
  p.remove_flying_pixels = flying_pixels_->isChecked();
  p.flying_pixels.min_confidence = static_cast<float>(exactValue(flying_confidence_));
  p.statistical_outlier_removal = outliers_->isChecked();
  p.statistical_outliers.k = outlier_k_->value();
  p.statistical_outliers.std_multiplier = exactValue(outlier_beta_);
  p.refine_views_icp = icp_->isChecked();
  // An edited value in millimetres: division by 1000 gives the double nearest its metres.
  p.segmentation.cluster_tolerance_m = edited(cluster_tolerance_)
                                           ? cluster_tolerance_->value() / 1000.0
                                           : base_.pipeline.segmentation.cluster_tolerance_m;
  return s;
}

bool SettingsDialog::reprocessRequested() const {
  return reprocess_->isEnabled() && reprocess_->isChecked();
}

void SettingsDialog::accept() {
  const QStringList problems = validate(settings());
  showProblems(problems);
  if (problems.isEmpty()) QDialog::accept();
}

void SettingsDialog::restoreDefaults() {
  showSettings(StationSettings{});
  showProblems({});
}

void SettingsDialog::updateEnabled() {
  tof_replay_row_->setEnabled(comboData(tof_backend_) == kBackendReplay);
  const QString dslr = comboData(dslr_backend_);
  dslr_model_->setEnabled(dslr == kDslrBackendGphoto2);
  dslr_port_->setEnabled(dslr == kDslrBackendGphoto2);
  dslr_replay_row_->setEnabled(dslr == kBackendReplay);
}

void SettingsDialog::updateCalibrationSummary() {
  StationSettings s;
  s.calibration_file = calibration_file_->text().trimmed();
  auto calibration = calibrationInForce(s);
  if (!calibration) {
    calibration_summary_->setText(tr("This file cannot be used: %1")
                                      .arg(QString::fromStdString(calibration.error().message)));
    return;
  }
  QStringList lines;
  lines << (s.calibration_file.isEmpty() ? tr("The thesis's dimension-method values (no file).")
                                         : tr("From %1.").arg(s.calibration_file));
  lines << describeMounting(tr("ToF"), calibration->tof);
  lines << describeMounting(tr("DSLR"), calibration->dslr);
  const calib::DslrIntrinsics& k = calibration->dslr_intrinsics;
  if (k.method == "none") {
    lines << tr("DSLR intrinsics: not calibrated");
  } else {
    QString line = tr("DSLR intrinsics: %1, %2 x %3 px, fx %4 px")
                       .arg(QString::fromStdString(k.method))
                       .arg(k.width)
                       .arg(k.height)
                       .arg(k.fx, 0, 'f', 1);
    for (const auto& [name, value] : k.residuals)
      line += QStringLiteral("; %1 %2").arg(QString::fromStdString(name)).arg(value, 0, 'g', 3);
    lines << line;
  }
  calibration_summary_->setText(lines.join(QLatin1Char('\n')));
}

void SettingsDialog::updateAzimuths() {
  QStringList parts;
  for (double a : devices::spreadAzimuths(view_count_->value()))
    parts << QString::number(a, 'f', 1);
  azimuths_->setText(parts.join(QStringLiteral(", ")) + QStringLiteral(" °"));
}

void SettingsDialog::updateReprocess() {
  const bool changed = pipelineChanged(current_, settings());
  reprocess_->setEnabled(session_open_ && changed);
  if (!session_open_)
    reprocess_->setToolTip(tr("Open a session to reprocess it."));
  else if (!changed)
    reprocess_->setToolTip(tr("Change a pipeline parameter to reprocess the session with it."));
  else
    reprocess_->setToolTip(
        tr("Runs the pipeline again on the session shown and replaces its results."));
}

void SettingsDialog::showProblems(const QStringList& problems) {
  problems_ = problems;
  problems_label_->setText(problems.join(QLatin1Char('\n')));
  problems_label_->setVisible(!problems.isEmpty());
}

}  // namespace phenoarm::ui
