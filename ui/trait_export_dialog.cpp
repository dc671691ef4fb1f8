// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/trait_export_dialog.h"

#include <sstream>

#include <QCheckBox>
#include <QDateEdit>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>

#include "core/file_io.h"
#include "core/trait_table.h"

namespace phenoarm::ui {

core::Result<int> exportTraitTable(const QString& database, const core::SessionSelection& selection,
                                   const QString& out_csv) {
  if (out_csv.trimmed().isEmpty())
    return core::makeError(core::ErrorCode::InvalidInput, "Choose the CSV file to write.");
  auto store = core::TraitStore::open(database.toStdString());
  if (!store) return store.error();
  auto rows = store->exportRows(selection);
  if (!rows) return rows.error();
  std::ostringstream csv;
  core::writeCsv(csv, core::traitTableColumns(), *rows);
  if (auto st = core::writeFileAtomically(out_csv.toStdString(), csv.str()); !st) return st.error();
  return static_cast<int>(rows->size());
}

TraitExportDialog::TraitExportDialog(QString database, QWidget* parent)
    : QDialog(parent), database_(std::move(database)) {
  setWindowTitle(tr("Export traits"));
  batch_ = new QLineEdit(this);
  batch_->setPlaceholderText(tr("all batches"));
  plant_ = new QLineEdit(this);
  plant_->setPlaceholderText(tr("all plants"));
  auto dateRow = [this](QCheckBox*& check, QDateEdit*& edit, const QString& label) {
    check = new QCheckBox(label, this);
    edit = new QDateEdit(QDate::currentDate(), this);
    edit->setCalendarPopup(true);
    edit->setDisplayFormat(QStringLiteral("yyyy-MM-dd"));
    edit->setEnabled(false);
    connect(check, &QCheckBox::toggled, edit, &QWidget::setEnabled);
    auto* row = new QHBoxLayout;
    row->addWidget(check);
    row->addWidget(edit, 1);
    return row;
  };
  file_ = new QLineEdit(QDir::home().filePath(QStringLiteral("phenoarm-traits.csv")), this);
  auto* browse = new QPushButton(tr("Browse…"), this);
  connect(browse, &QPushButton::clicked, this, &TraitExportDialog::chooseFile);
  auto* file_row = new QHBoxLayout;
  file_row->addWidget(file_, 1);
  file_row->addWidget(browse);
  outcome_ = new QLabel(tr("Database: %1").arg(database_), this);
  outcome_->setWordWrap(true);

  auto* form = new QFormLayout;
  form->addRow(tr("Batch"), batch_);
  form->addRow(tr("Plant"), plant_);
  form->addRow(tr("Scanned"), dateRow(use_from_, from_, tr("from")));
  form->addRow(QString(), dateRow(use_to_, to_, tr("to")));
  form->addRow(tr("CSV file"), file_row);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
  buttons->addButton(tr("Export"), QDialogButtonBox::AcceptRole);
  connect(buttons, &QDialogButtonBox::accepted, this, &TraitExportDialog::exportNow);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(outcome_);
  layout->addWidget(buttons);
}

core::SessionSelection TraitExportDialog::selection() const {
  core::SessionSelection s;
  if (!batch_->text().trimmed().isEmpty()) s.batch = batch_->text().trimmed().toStdString();
  if (!plant_->text().trimmed().isEmpty()) s.plant_id = plant_->text().trimmed().toStdString();
  if (use_from_->isChecked()) s.from_date = from_->date().toString(Qt::ISODate).toStdString();
  if (use_to_->isChecked()) s.to_date = to_->date().toString(Qt::ISODate).toStdString();
  return s;
}

QString TraitExportDialog::outcome() const {
  return outcome_->text();
}

void TraitExportDialog::exportNow() {
  auto rows = exportTraitTable(database_, selection(), file_->text().trimmed());
  if (!rows) {
    outcome_->setText(tr("Not exported: %1").arg(QString::fromStdString(rows.error().message)));
    return;
  }
  outcome_->setText(*rows == 0 ? tr("No stored session matches; wrote the header only to %1").arg(file_->text())
                               : tr("Wrote %1 rows to %2").arg(*rows).arg(file_->text()));
  if (*rows > 0) accept();
}

void TraitExportDialog::chooseFile() {
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Export traits to"), file_->text(), tr("CSV files (*.csv)"));
  if (!path.isEmpty()) file_->setText(path);
}

}  // namespace phenoarm::ui
