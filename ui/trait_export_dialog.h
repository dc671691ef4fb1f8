// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDialog>
#include <QString>

#include "core/trait_store.h"

class QCheckBox;
class QDateEdit;
class QLabel;
class QLineEdit;

namespace phenoarm::ui {

/// Writes the tidy trait table of the sessions in the trait database at `database` that
/// `selection` picks to `out_csv` (the columns of `phenoarm-cli export`, written atomically).
/// Returns the number of rows written, or the error saying what to do.
core::Result<int> exportTraitTable(const QString& database, const core::SessionSelection& selection,
                                   const QString& out_csv);

/// "Export traits…": choose batch, plant and date range (all optional) and the CSV file,
/// then exportTraitTable(). The outcome is shown in the dialog, which stays open on failure.
/// GUI thread only.
class TraitExportDialog : public QDialog {
  Q_OBJECT

 public:
  TraitExportDialog(QString database, QWidget* parent = nullptr);

  /// The selection as the fields say (empty fields and unticked dates select everything).
  core::SessionSelection selection() const;
  /// The fields, for tests.
  QLineEdit* batchEdit() const { return batch_; }
  QLineEdit* plantEdit() const { return plant_; }
  QCheckBox* fromCheck() const { return use_from_; }
  QDateEdit* fromEdit() const { return from_; }
  QCheckBox* toCheck() const { return use_to_; }
  QDateEdit* toEdit() const { return to_; }
  QLineEdit* fileEdit() const { return file_; }
  /// The last outcome shown ("Wrote 12 rows to ...", or the error).
  QString outcome() const;

 public slots:
  /// Exports with the fields' values; on success the dialog is accepted.
  void exportNow();

 private:
  void chooseFile();

  QString database_;
  QLineEdit* batch_ = nullptr;
  QLineEdit* plant_ = nullptr;
  QCheckBox* use_from_ = nullptr;
  QDateEdit* from_ = nullptr;
  QCheckBox* use_to_ = nullptr;
  QDateEdit* to_ = nullptr;
  QLineEdit* file_ = nullptr;
  QLabel* outcome_ = nullptr;
};

}  // namespace phenoarm::ui
