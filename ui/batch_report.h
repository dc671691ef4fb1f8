// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <QString>

#include "core/ols_effect_test.h"
#include "core/trait_observations.h"

/// The per-batch report: trait tables, box plots and the effect tests, as a PDF.
namespace phenoarm::ui {

/// The traits the report and the statistics view offer, as core::traitSelection names them.
const std::vector<std::string>& reportTraits();

/// "Stem height (mm)" for "stem_height": the trait's name with the unit of its column.
QString traitTitle(const std::string& name);

/// The effect test as plain text: coefficients with standard errors, t ratios, p-values and
/// the multiplicative effect exp(b), R squared, RMSE and the F test per effect.
QString effectTestText(const core::OlsFit& fit);

/// Writes the report of `table` (header first, as the tidy export) to `pdf_path` through Qt's
/// PDF writer: per trait of reportTraits() the (batch, treatment) statistics table and box
/// plot, and the infection effect test for stem height and leaf length (infection status from
/// `labels` when given, else the table's diagnosis column). The file appears complete or not
/// at all. Returns an empty string, else what went wrong and what to do. Needs a QApplication
/// (the charts are drawn with Qt Charts).
QString writeBatchReport(const std::vector<std::vector<std::string>>& table,
                         const std::optional<core::InfectionLabels>& labels, const QString& pdf_path,
                         const QString& title = QStringLiteral("phenoarm batch report"));

}  // namespace phenoarm::ui
