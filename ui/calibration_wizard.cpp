// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/calibration_wizard.h"

#include <QAbstractButton>
#include <QButtonGroup>
#include <QColor>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFont>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPixmap>
#include <QProgressBar>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QWizardPage>

namespace phenoarm::ui {

// The pages only tell QWizard when they are complete and when to start work; the wizard
// holds the state and the widgets.
class CalibrationPlanPage final : public QWizardPage {
 public:
  explicit CalibrationPlanPage(CalibrationWizard* w) : w_(w) {}
  void initializePage() override { w_->startPlan(); }
  bool isComplete() const override { return w_->planned_ok_; }

 private:
  CalibrationWizard* w_;
};

class CalibrationRunPage final : public QWizardPage {
 public:
  explicit CalibrationRunPage(CalibrationWizard* w) : w_(w) {}
  void initializePage() override { w_->startRun(); }
  // Back cancels a run in progress and plans again (a run ends its arm connection).
  void cleanupPage() override {
    if (w_->running_) w_->worker_->cancel();
    ++w_->run_generation_;
    w_->running_ = false;
    w_->startPlan();
  }
  bool isComplete() const override { return w_->run_ok_; }

 private:
  CalibrationWizard* w_;
};

class CalibrationResultPage final : public QWizardPage {
 public:
  explicit CalibrationResultPage(CalibrationWizard* w) : w_(w) {}
  void initializePage() override { w_->showResult(); }
  bool validatePage() override {
    QString error;
    return w_->writeCalibration(error);
  }

 private:
  CalibrationWizard* w_;
};

namespace {

QString mm(double v, int decimals = 3) { return QString::number(v, 'f', decimals); }

QString translationText(const core::Pose& T) {
  const Eigen::Vector3d t = T.translation() * 1e3;
  return QStringLiteral("(%1, %2, %3) mm").arg(mm(t.x()), mm(t.y()), mm(t.z()));
}

QTableWidgetItem* cell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

QString defaultOutput(const StationSettings& settings) {
  if (!settings.calibration_file.isEmpty()) return settings.calibration_file;
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  return QDir(dir.isEmpty() ? QDir::homePath() : dir).filePath(QStringLiteral("calibration.json"));
}

}  // namespace

CalibrationWizard::CalibrationWizard(const StationSettings& settings, QWidget* parent)
    : QWizard(parent), settings_(settings), worker_(std::make_unique<CalibrationWorker>(this)) {
  setWindowTitle(tr("Hand-eye calibration"));
  setWizardStyle(QWizard::ClassicStyle);
  auto in_force = calibrationInForce(settings_);
  in_force_ = in_force ? *in_force : calib::dimensionMethodDefaults();
  buildSetupPage();
  buildPlanPage();
  buildRunPage();
  buildResultPage();
  if (!in_force)
    plan_message_->setText(tr("The calibration file in the settings cannot be read (%1); the "
                              "thesis's dimension-method mounting plans the views.")
                               .arg(QString::fromStdString(in_force.error().message)));
  setButtonText(QWizard::FinishButton, tr("Accept and write"));
  resize(1000, 700);
}

CalibrationWizard::~CalibrationWizard() = default;

std::optional<QString> CalibrationWizard::calibrate(QWidget* parent,
                                                    const StationSettings& settings) {
  CalibrationWizard wizard(settings, parent);
  if (wizard.exec() != QDialog::Accepted || wizard.writtenPath().isEmpty()) return std::nullopt;
  return wizard.writtenPath();
}

void CalibrationWizard::setSimulatedTruth(const Eigen::Vector3d& offset_m,
                                          const Eigen::Vector3d& rotation_rad, std::uint64_t seed) {
  true_offset_m_ = offset_m;
  true_rotation_rad_ = rotation_rad;
  seed_ = seed;
}

void CalibrationWizard::setOutputPath(const QString& path) { output_->setText(path); }

calib::CalibrationSensor CalibrationWizard::sensor() const {
  return tof_->isChecked() ? calib::CalibrationSensor::Tof : calib::CalibrationSensor::Dslr;
}

void CalibrationWizard::reject() {
  worker_->cancel();  // the arm stops; the worker drops the run's answer with this window
  QWizard::reject();
}

void CalibrationWizard::buildSetupPage() {
  auto* page = new QWizardPage;
  page->setTitle(tr("Sensor and controller"));
  page->setSubTitle(tr("The board stands at the calibration station; the arm moves the sensor "
                       "to each planned view of it."));
  dslr_ = new QRadioButton(tr("DSLR (9 x 6 corners of 16 mm; also its intrinsics)"));
  tof_ = new QRadioButton(tr("ToF camera (5 x 4 corners of 40 mm, board pose from 3D points)"));
  dslr_->setChecked(true);
  auto* group = new QButtonGroup(page);
  group->addButton(dslr_);
  group->addButton(tof_);
  host_ = new QLineEdit(settings_.arm_host);
  port_ = new QSpinBox;
  port_->setRange(StationSettingsLimits::kMinPort, StationSettingsLimits::kMaxPort);
  port_->setValue(settings_.arm_port);
  views_ = new QSpinBox;
  views_->setRange(1, 40);  // as `phenoarm-cli calibrate --views`
  views_->setValue(12);
  views_->setToolTip(tr("At least 10 recommended: leave-one-out residuals need spare views."));
  auto* form = new QFormLayout(page);
  form->addRow(tr("Sensor"), dslr_);
  form->addRow(QString(), tof_);
  form->addRow(tr("Controller host"), host_);
  form->addRow(tr("Controller port"), port_);
  form->addRow(tr("Board views"), views_);
  setPage(kSetupPage, page);
}

void CalibrationWizard::buildPlanPage() {
  auto* page = new CalibrationPlanPage(this);
  page->setTitle(tr("Plan"));
  page->setSubTitle(tr("The planned views, the moves the arm takes and the ones it refuses."));
  plan_table_ = new QTableWidget(0, 4);
  plan_table_->setHorizontalHeaderLabels(
      {tr("View"), tr("Camera in base (mm)"), tr("Tilt (deg)"), tr("Arm")});
  plan_table_->horizontalHeader()->setStretchLastSection(true);
  plan_table_->verticalHeader()->hide();
  plan_message_ = new QLabel;
  plan_message_->setWordWrap(true);
  auto* layout = new QVBoxLayout(page);
  layout->addWidget(plan_table_);
  layout->addWidget(plan_message_);
  setPage(kPlanPage, page);
}

void CalibrationWizard::buildRunPage() {
  auto* page = new CalibrationRunPage(this);
  page->setTitle(tr("Run"));
  page->setSubTitle(tr("The arm moves to each view; the board's corners are found in each "
                       "image. Cancel stops the arm; nothing is written."));
  progress_ = new QProgressBar;
  run_message_ = new QLabel;
  run_message_->setWordWrap(true);
  cancel_run_ = new QPushButton(tr("Cancel run"));
  connect(cancel_run_, &QPushButton::clicked, this, [this] {
    worker_->cancel();
    cancel_run_->setEnabled(false);
    run_message_->setText(tr("Cancelling: stopping the arm…"));
  });
  image_ = new QLabel;
  image_->setMinimumSize(600, 400);
  image_->setAlignment(Qt::AlignCenter);
  view_list_ = new QListWidget;
  auto* top = new QHBoxLayout;
  top->addWidget(progress_, 1);
  top->addWidget(cancel_run_);
  auto* middle = new QHBoxLayout;
  middle->addWidget(image_, 3);
  middle->addWidget(view_list_, 2);
  auto* layout = new QVBoxLayout(page);
  layout->addLayout(top);
  layout->addWidget(run_message_);
  layout->addLayout(middle, 1);
  setPage(kRunPage, page);
}

void CalibrationWizard::buildResultPage() {
  auto* page = new CalibrationResultPage(this);
  page->setTitle(tr("Result"));
  page->setSubTitle(tr("Leave-one-out residuals: each view's board pose predicted from the "
                       "others' mounting. Accept writes the calibration file."));
  residuals_ = new QTableWidget(0, 6);
  residuals_->setHorizontalHeaderLabels({tr("Method"), tr("LOO (mm)"), tr("LOO (deg)"),
                                         tr("Spread (mm)"), tr("Spread (deg)"), tr("")});
  residuals_->horizontalHeader()->setStretchLastSection(true);
  residuals_->verticalHeader()->hide();
  summary_ = new QLabel;
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  output_ = new QLineEdit(defaultOutput(settings_));
  auto* browse = new QPushButton(tr("Browse…"));
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Calibration file"),
                                                      output_->text(), tr("JSON (*.json)"));
    if (!path.isEmpty()) output_->setText(path);
  });
  accept_message_ = new QLabel;
  accept_message_->setWordWrap(true);
  auto* file_row = new QHBoxLayout;
  file_row->addWidget(new QLabel(tr("Write to")));
  file_row->addWidget(output_, 1);
  file_row->addWidget(browse);
  auto* layout = new QVBoxLayout(page);
  layout->addWidget(residuals_, 1);
  layout->addWidget(summary_);
  layout->addLayout(file_row);
  layout->addWidget(accept_message_);
  setPage(kResultPage, page);
}

void CalibrationWizard::startPlan() {
  planned_ok_ = false;
  emit page(kPlanPage)->completeChanged();
  plan_table_->setRowCount(0);
  plan_message_->setText(tr("Planning and asking the arm where it stands…"));
  calib::CalibrationSessionParams params;
  params.sensor = sensor();
  params.views = views_->value();
  params.calibration = in_force_;
  params.true_offset_m = true_offset_m_;
  params.true_rotation_rad = true_rotation_rad_;
  params.seed = seed_;
  CalibrationArmAddress arm;
  arm.host = host_->text().trimmed();
  arm.port = port_->value();
  arm.override_percent = settings_.speed_override_percent;
  const int generation = ++plan_generation_;
  worker_->plan(params, arm, [this, generation](CalibrationPlanReport report) {
    if (generation == plan_generation_) showPlan(report);
  });
}

void CalibrationWizard::showPlan(const CalibrationPlanReport& report) {
  plan_table_->setRowCount(static_cast<int>(report.rows.size()));
  for (int r = 0; r < plan_table_->rowCount(); ++r) {
    const CalibrationPlanRow& row = report.rows[static_cast<std::size_t>(r)];
    const Eigen::Vector3d& p = row.camera_base_mm;
    plan_table_->setItem(r, 0, cell(QStringLiteral("view_%1").arg(row.index)));
    plan_table_->setItem(r, 1, cell(QStringLiteral("%1, %2, %3").arg(mm(p.x(), 1), mm(p.y(), 1),
                                                                    mm(p.z(), 1))));
    plan_table_->setItem(r, 2, cell(mm(row.tilt_deg, 1)));
    plan_table_->setItem(r, 3, cell(row.order > 0 ? tr("move %1").arg(row.order)
                                    : row.reason.isEmpty() ? tr("not asked")
                                                           : tr("refused: %1").arg(row.reason)));
  }
  plan_table_->resizeColumnsToContents();
  plan_message_->setText(report.message);
  plan_message_->setStyleSheet(report.ok ? QString() : QStringLiteral("color: #b00000"));
  planned_ok_ = report.ok;
  emit page(kPlanPage)->completeChanged();
  emit planFinished(report.ok);
}

void CalibrationWizard::startRun() {
  run_ok_ = false;
  running_ = true;
  outcome_.reset();
  emit page(kRunPage)->completeChanged();
  view_list_->clear();
  image_->clear();
  progress_->setRange(0, 1);
  progress_->setValue(0);
  cancel_run_->setEnabled(true);
  run_message_->setStyleSheet(QString());
  run_message_->setText(tr("Starting…"));
  const int generation = ++run_generation_;
  worker_->run(
      [this, generation](CalibrationViewUpdate view) {
        if (generation == run_generation_) showView(view);
      },
      [this, generation](QString text) {
        if (generation == run_generation_) run_message_->setText(text);
      },
      [this, generation](CalibrationRunReport report) {
        if (generation == run_generation_) showRunEnd(report);
      });
}

void CalibrationWizard::showView(const CalibrationViewUpdate& view) {
  progress_->setRange(0, view.total);
  progress_->setValue(view.number);
  if (!view.image.isNull()) image_->setPixmap(QPixmap::fromImage(view.image));
  auto* item = new QListWidgetItem(
      view.board_found ? tr("%1: board found, %2 corners").arg(view.name).arg(view.corners)
                       : tr("%1: skipped, %2").arg(view.name, view.problem));
  item->setData(Qt::UserRole, view.name);
  if (!view.board_found) item->setForeground(QColor(176, 0, 0));
  view_list_->addItem(item);
  view_list_->scrollToItem(item);
  emit viewCaptured(view.number, view.total);
}

void CalibrationWizard::showRunEnd(const CalibrationRunReport& report) {
  running_ = false;
  cancel_run_->setEnabled(false);
  run_plan_ = report.plan;
  if (!report.ok) {
    run_message_->setStyleSheet(QStringLiteral("color: #b00000"));
    run_message_->setText(report.error);
    emit runFinished(false, report.error);
    return;
  }
  outcome_ = report.outcome;
  // The solver's verdict per view: used, or skipped and why (e.g. too blurred).
  for (int i = 0; i < view_list_->count(); ++i) {
    QListWidgetItem* item = view_list_->item(i);
    const std::string name = item->data(Qt::UserRole).toString().toStdString();
    for (const calib::CalibrationSkip& s : outcome_->skipped)
      if (s.name == name) {
        item->setText(tr("%1: skipped, %2").arg(QString::fromStdString(name),
                                                 QString::fromStdString(s.reason)));
        item->setForeground(QColor(176, 0, 0));
      }
    for (const std::string& used : outcome_->used)
      if (used == name) item->setText(item->text() + tr(" (used)"));
  }
  run_message_->setText(tr("Solved from %1 of %2 views; Next shows the residuals.")
                            .arg(outcome_->used.size())
                            .arg(view_list_->count()));
  run_ok_ = true;
  emit page(kRunPage)->completeChanged();
  emit runFinished(true, QString());
}

void CalibrationWizard::showResult() {
  accept_message_->clear();
  if (!outcome_) return;
  const calib::CalibrationOutcome& o = *outcome_;
  residuals_->setRowCount(static_cast<int>(o.methods.size()));
  for (int r = 0; r < residuals_->rowCount(); ++r) {
    const calib::CalibrationMethodRow& m = o.methods[static_cast<std::size_t>(r)];
    residuals_->setItem(r, 0, cell(QString::fromStdString(m.method)));
    if (!m.failure.empty()) {
      residuals_->setItem(r, 5, cell(tr("failed: %1").arg(QString::fromStdString(m.failure))));
      continue;
    }
    residuals_->setItem(r, 1, cell(mm(m.loo_translation_rms_mm)));
    residuals_->setItem(r, 2, cell(mm(m.loo_rotation_rms_deg, 4)));
    residuals_->setItem(r, 3, cell(mm(m.spread_translation_rms_mm)));
    residuals_->setItem(r, 4, cell(mm(m.spread_rotation_rms_deg, 4)));
    if (static_cast<std::size_t>(r) == o.best) {
      residuals_->setItem(r, 5, cell(tr("chosen")));
      for (int c = 0; c < 6; ++c) {
        QFont f = residuals_->item(r, c)->font();
        f.setBold(true);
        residuals_->item(r, c)->setFont(f);
      }
    }
  }
  residuals_->resizeColumnsToContents();
  const core::Pose& X = o.recovered;
  const core::Pose& current = run_plan_.nominal;
  QString text =
      tr("Chosen method: <b>%1</b> (lowest leave-one-out score), from %2 views.<br>"
         "Mounting in force: %3 (%4).<br>Recovered mounting: %5.<br>"
         "Recovered vs in force: <b>%6 mm, %7 deg</b>. "
         "Recovered vs the simulated camera's true mounting: %8 mm, %9 deg.")
          .arg(QString::fromStdString(o.methods.at(o.best).method))
          .arg(o.used.size())
          .arg(translationText(current),
               QString::fromStdString(o.sensor == calib::CalibrationSensor::Tof
                                          ? in_force_.tof.method
                                          : in_force_.dslr.method),
               translationText(X), mm(calib::mountingDistanceMm(X, current)),
               mm(calib::mountingAngleDeg(X, current), 4),
               mm(calib::mountingDistanceMm(X, run_plan_.truth)),
               mm(calib::mountingAngleDeg(X, run_plan_.truth), 4));
  if (o.dslr)
    text += tr("<br>Intrinsics: fx %1, fy %2, cx %3, cy %4 px; reprojection %5 px RMS.")
                .arg(mm(o.dslr->intrinsics.fx, 1), mm(o.dslr->intrinsics.fy, 1),
                     mm(o.dslr->intrinsics.cx, 1), mm(o.dslr->intrinsics.cy, 1),
                     mm(o.dslr->reprojection_rms_px));
  if (o.tof)
    text += tr("<br>Board: plane fit %1 mm RMS, corner fit %2 mm RMS, joint solve %3 mm RMS.")
                .arg(mm(o.tof->plane_rms_mm), mm(o.tof->corner_fit_rms_mm),
                     mm(o.tof->joint_rms_mm));
  summary_->setText(text);
}

bool CalibrationWizard::writeCalibration(QString& error) {
  if (!outcome_) {
    error = tr("Nothing to accept: run the calibration first.");
  } else if (output_->text().trimmed().isEmpty()) {
    error = tr("Say where to write the calibration file.");
  } else {
    const QString path = output_->text().trimmed();
    const QFileInfo info(path);
    if (!QDir().mkpath(info.absolutePath())) {
      error = tr("Cannot create the folder %1: choose another place.").arg(info.absolutePath());
    } else if (core::Status s = calib::writeCalibrationFile(info.absoluteFilePath().toStdString(),
                                                            outcome_->calibration);
               !s) {
      error = tr("%1 Choose another place.").arg(QString::fromStdString(s.error().message));
    } else {
      written_ = info.absoluteFilePath();
      accept_message_->setText(tr("Wrote %1.").arg(written_));
      return true;
    }
  }
  accept_message_->setStyleSheet(QStringLiteral("color: #b00000"));
  accept_message_->setText(error);
  return false;
}

}  // namespace phenoarm::ui
