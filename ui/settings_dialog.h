// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <functional>

#include <QDialog>
#include <QString>

#include "ui/station_settings.h"

class QCheckBox;
class QComboBox;
class QDialogButtonBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QWidget;

namespace phenoarm::ui {

/// "Settings…": edits a StationSettings on four tabs (Devices, Calibration, View plan,
/// Pipeline) with Restore defaults, OK and Cancel. OK is refused, with the problems listed in
/// the dialog, while validate() reports any. Pipeline fields the dialog has no widget for keep
/// the values of `current` (or the defaults after Restore defaults), and a value shown rounded
/// in a spin box comes back exact unless it was edited. The caller saves settings() after
/// exec() returns Accepted and reprocesses the open session when reprocessRequested().
/// GUI thread only.
class SettingsDialog : public QDialog {
  Q_OBJECT

 public:
  /// Shows `current`; `session_open` says whether there is a session the new pipeline
  /// parameters could reprocess.
  explicit SettingsDialog(const StationSettings& current, bool session_open,
                          QWidget* parent = nullptr);

  /// The settings as the widgets say.
  StationSettings settings() const;
  /// The "Reprocess the current session…" box is ticked (it can be only while a session is
  /// open and the pipeline parameters differ from the ones the dialog opened with).
  bool reprocessRequested() const;
  /// validate(settings()) as last shown by OK (empty when OK was not refused).
  QStringList problems() const { return problems_; }

  /// Validates and accepts, or shows the problems and stays open.
  void accept() override;
  /// Shows StationSettings{} (every field, the hidden pipeline fields too).
  void restoreDefaults();

  // The widgets, for tests.
  QTabWidget* tabs() const { return tabs_; }
  QComboBox* armBackendCombo() const { return arm_backend_; }
  QLineEdit* armHostEdit() const { return arm_host_; }
  QSpinBox* armPortSpin() const { return arm_port_; }
  QComboBox* tofBackendCombo() const { return tof_backend_; }
  QLineEdit* tofReplayEdit() const { return tof_replay_; }
  QComboBox* dslrBackendCombo() const { return dslr_backend_; }
  QLineEdit* dslrModelEdit() const { return dslr_model_; }
  QLineEdit* dslrPortEdit() const { return dslr_port_; }
  QLineEdit* dslrReplayEdit() const { return dslr_replay_; }
  QLineEdit* diagnosisModelEdit() const { return diagnosis_model_; }
  QLineEdit* sessionsFolderEdit() const { return sessions_folder_; }
  QLineEdit* traitDatabaseEdit() const { return trait_database_; }
  QLineEdit* calibrationFileEdit() const { return calibration_file_; }
  QLabel* calibrationSummaryLabel() const { return calibration_summary_; }
  QSpinBox* viewCountSpin() const { return view_count_; }
  QDoubleSpinBox* distanceSpin() const { return distance_; }
  QDoubleSpinBox* elevationSpin() const { return elevation_; }
  QSpinBox* settleSpin() const { return settle_; }
  QSpinBox* speedSpin() const { return speed_; }
  QLabel* azimuthsLabel() const { return azimuths_; }
  QComboBox* segmentationCombo() const { return segmentation_; }
  QCheckBox* flyingPixelsCheck() const { return flying_pixels_; }
  QDoubleSpinBox* flyingConfidenceSpin() const { return flying_confidence_; }
  QCheckBox* outlierCheck() const { return outliers_; }
  QSpinBox* outlierKSpin() const { return outlier_k_; }
  QDoubleSpinBox* outlierBetaSpin() const { return outlier_beta_; }
  QCheckBox* icpCheck() const { return icp_; }
  QDoubleSpinBox* clusterToleranceSpin() const { return cluster_tolerance_; }
  QCheckBox* reprocessCheck() const { return reprocess_; }
  QLabel* problemsLabel() const { return problems_label_; }
  QDialogButtonBox* buttonBox() const { return buttons_; }

 private:
  QWidget* buildDevicesTab();
  QWidget* buildCalibrationTab();
  QWidget* buildViewPlanTab();
  QWidget* buildPipelineTab();
  /// A line edit with a Browse… button beside it, in one widget (enabled together).
  QWidget* pathRow(QLineEdit*& edit, const std::function<QString(const QString&)>& choose);
  void showSettings(const StationSettings& settings);
  void updateEnabled();
  void updateCalibrationSummary();
  void updateAzimuths();
  void updateReprocess();
  void showProblems(const QStringList& problems);

  StationSettings current_;  ///< as opened: the reference for "pipeline changed"
  StationSettings base_;     ///< the fields without a widget come from here
  bool session_open_ = false;
  QStringList problems_;

  QTabWidget* tabs_ = nullptr;
  QComboBox* arm_backend_ = nullptr;
  QLineEdit* arm_host_ = nullptr;
  QSpinBox* arm_port_ = nullptr;
  QComboBox* tof_backend_ = nullptr;
  QLineEdit* tof_replay_ = nullptr;
  QWidget* tof_replay_row_ = nullptr;
  QComboBox* dslr_backend_ = nullptr;
  QLineEdit* dslr_model_ = nullptr;
  QLineEdit* dslr_port_ = nullptr;
  QLineEdit* dslr_replay_ = nullptr;
  QLineEdit* diagnosis_model_ = nullptr;
  QWidget* dslr_replay_row_ = nullptr;
  QLineEdit* sessions_folder_ = nullptr;
  QLineEdit* trait_database_ = nullptr;
  QLineEdit* calibration_file_ = nullptr;
  QLabel* calibration_summary_ = nullptr;
  QSpinBox* view_count_ = nullptr;
  QDoubleSpinBox* distance_ = nullptr;
  QDoubleSpinBox* elevation_ = nullptr;
  QSpinBox* settle_ = nullptr;
  QSpinBox* speed_ = nullptr;
  QLabel* azimuths_ = nullptr;
  QComboBox* segmentation_ = nullptr;
  QCheckBox* flying_pixels_ = nullptr;
  QDoubleSpinBox* flying_confidence_ = nullptr;
  QCheckBox* outliers_ = nullptr;
  QSpinBox* outlier_k_ = nullptr;
  QDoubleSpinBox* outlier_beta_ = nullptr;
  QCheckBox* icp_ = nullptr;
  QDoubleSpinBox* cluster_tolerance_ = nullptr;
  QCheckBox* reprocess_ = nullptr;
  QLabel* problems_label_ = nullptr;
  QDialogButtonBox* buttons_ = nullptr;
};

}  // namespace phenoarm::ui
