// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include <QString>

#include "core/batch_statistics.h"
#include "core/plant_history.h"

class QChart;

/// Qt Charts for the growth history and the batch statistics. Each function returns a new
/// chart the caller owns (a QChartView takes it over).
namespace phenoarm::ui {

/// Stem height and plant height (mm) against the sampling day, one point per session; each
/// session's diagnosis marks its day (red infected, green healthy, grey not diagnosed).
QChart* heightHistoryChart(const core::PlantHistory& history);

/// Each tracked leaf's length (mm) against the day, one line per leaf identity, in the 3D
/// view's leaf colours.
QChart* leafLengthHistoryChart(const core::PlantHistory& history);

/// One box per (batch, treatment) group: whiskers at min and max, box from q1 to q3, the
/// median line. `title` names the trait with its unit.
QChart* boxPlotChart(const std::vector<core::GroupStatistics>& groups, const QString& title);

/// The groups' histograms side by side on shared bins (one bar set per group).
QChart* histogramChart(const std::vector<core::GroupStatistics>& groups, const QString& title);

/// "batch / treatment", the group's label in charts and tables.
QString groupLabel(const core::GroupStatistics& group);

}  // namespace phenoarm::ui
