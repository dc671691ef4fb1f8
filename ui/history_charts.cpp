// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/history_charts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QBoxPlotSeries>
#include <QBoxSet>
#include <QChart>
#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>

#include "ui/point_colours.h"

namespace phenoarm::ui {
namespace {

QColor toQColor(const Rgb& c) {
  return QColor(c[0], c[1], c[2]);
}

QChart* newChart(const QString& title) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setAnimationOptions(QChart::NoAnimation);  // the technician wants the numbers now
  chart->setMargins(QMargins(4, 4, 4, 4));
  return chart;
}

// Day axis and value axis covering every point of `chart`'s XY series, with some air.
void addXYAxes(QChart* chart, const QString& x_title, const QString& y_title) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (QAbstractSeries* s : chart->series()) {
    for (const QPointF& p : static_cast<QXYSeries*>(s)->points()) {
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  auto* x = new QValueAxis;
  x->setTitleText(x_title);
  x->setRange(x0 - 0.5, x1 + 0.5);
  x->setLabelFormat(QStringLiteral("%.0f"));
  auto* y = new QValueAxis;
  y->setTitleText(y_title);
  y->setRange(std::max(0.0, y0 - 0.1 * (y1 - y0) - 1), y1 + 0.1 * (y1 - y0) + 1);
  y->setLabelFormat(QStringLiteral("%.0f"));
  y->applyNiceNumbers();
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (QAbstractSeries* s : chart->series()) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
}

QLineSeries* lineOf(const QString& name, const QColor& colour) {
  auto* line = new QLineSeries;
  line->setName(name);
  line->setPointsVisible(true);
  QPen pen(colour);
  pen.setWidthF(2.0);
  line->setPen(pen);
  return line;
}

}  // namespace

QString groupLabel(const core::GroupStatistics& group) {
  const QString batch = group.batch.empty() ? QStringLiteral("(no batch)") : QString::fromStdString(group.batch);
  const QString treatment =
      group.treatment.empty() ? QStringLiteral("(no treatment)") : QString::fromStdString(group.treatment);
  return batch + QStringLiteral(" / ") + treatment;
}

QChart* heightHistoryChart(const core::PlantHistory& history) {
  QChart* chart = newChart(QStringLiteral("Plant %1: heights").arg(QString::fromStdString(history.plant_id)));
  QLineSeries* stem = lineOf(QStringLiteral("Stem height"), QColor(0x5d, 0x40, 0x37));
  QLineSeries* plant = lineOf(QStringLiteral("Plant height"), QColor(0x2e, 0x7d, 0x32));
  auto marks = [](const QString& name, const QColor& colour) {
    auto* s = new QScatterSeries;
    s->setName(name);
    s->setColor(colour);
    s->setBorderColor(colour.darker());
    s->setMarkerSize(11);
    return s;
  };
  QScatterSeries* infected = marks(QStringLiteral("Diagnosed infected"), QColor(0xd3, 0x2f, 0x2f));
  QScatterSeries* healthy = marks(QStringLiteral("Diagnosed healthy"), QColor(0x43, 0xa0, 0x47));
  QScatterSeries* unknown = marks(QStringLiteral("Not diagnosed"), QColor(0x9e, 0x9e, 0x9e));
  for (const core::HistoryDay& d : history.days) {
    if (!std::isnan(d.stem_height_mm)) stem->append(d.day, d.stem_height_mm);
    if (std::isnan(d.plant_height_mm)) continue;
    plant->append(d.day, d.plant_height_mm);
    QScatterSeries* mark = !d.infected ? unknown : (*d.infected ? infected : healthy);
    mark->append(d.day, d.plant_height_mm);
  }
  for (QXYSeries* s : std::initializer_list<QXYSeries*>{stem, plant, infected, healthy, unknown}) {
    if (s->count() == 0 && s != stem && s != plant) {
      delete s;
      continue;
    }
    chart->addSeries(s);
  }
  addXYAxes(chart, QStringLiteral("Day"), QStringLiteral("Height (mm)"));
  return chart;
}

QChart* leafLengthHistoryChart(const core::PlantHistory& history) {
  QChart* chart = newChart(QStringLiteral("Plant %1: leaf length").arg(QString::fromStdString(history.plant_id)));
  for (int id = 1; id <= history.leaf_identities; ++id) {
    QLineSeries* line = lineOf(QStringLiteral("Leaf %1").arg(id), toQColor(leafColour(id)));
    for (const core::HistoryDay& d : history.days)
      for (const core::HistoryLeaf& l : d.leaves)
        if (l.identity == id && !std::isnan(l.length_mm)) line->append(d.day, l.length_mm);
    chart->addSeries(line);
  }
  addXYAxes(chart, QStringLiteral("Day"), QStringLiteral("Leaf length (mm)"));
  return chart;
}

QChart* boxPlotChart(const std::vector<core::GroupStatistics>& groups, const QString& title) {
  QChart* chart = newChart(title);
  auto* series = new QBoxPlotSeries;
  series->setName(title);
  QStringList labels;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const core::GroupStatistics& g : groups) {
    if (g.stats.count == 0) continue;  // nothing measured: no box to draw
    const auto& s = g.stats;
    series->append(new QBoxSet(s.min, s.q1, s.median, s.q3, s.max, groupLabel(g)));
    labels << groupLabel(g);
    lo = std::min(lo, s.min), hi = std::max(hi, s.max);
  }
  chart->addSeries(series);
  chart->legend()->hide();
  auto* x = new QBarCategoryAxis;
  x->append(labels);
  auto* y = new QValueAxis;
  y->setTitleText(title);
  if (std::isfinite(lo)) y->setRange(std::max(0.0, lo - 0.1 * (hi - lo) - 1), hi + 0.1 * (hi - lo) + 1);
  y->applyNiceNumbers();
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
  return chart;
}

QChart* histogramChart(const std::vector<core::GroupStatistics>& groups, const QString& title) {
  QChart* chart = newChart(title);
  auto* series = new QBarSeries;
  // Bins: the first group's edges; computeBatchStatistics is given a shared layout.
  const core::Histogram* first = nullptr;
  for (const core::GroupStatistics& g : groups)
    if (!g.stats.histogram.counts.empty()) {
      first = &g.stats.histogram;
      break;
    }
  QStringList bins;
  if (first)
    for (std::size_t i = 0; i < first->counts.size(); ++i)
      bins << QStringLiteral("%1").arg(0.5 * (first->edges[i] + first->edges[i + 1]), 0, 'f', 0);
  std::size_t tallest = 1;
  std::size_t index = 0;
  for (const core::GroupStatistics& g : groups) {
    if (g.stats.histogram.counts.empty()) continue;
    auto* set = new QBarSet(groupLabel(g));
    set->setColor(toQColor(paletteColour(index++)));
    for (const std::size_t c : g.stats.histogram.counts) {
      *set << static_cast<double>(c);
      tallest = std::max(tallest, c);
    }
    series->append(set);
  }
  chart->addSeries(series);
  auto* x = new QBarCategoryAxis;
  x->append(bins);
  x->setTitleText(title + QStringLiteral(", bin centre"));
  auto* y = new QValueAxis;
  y->setTitleText(QStringLiteral("Count"));
  y->setRange(0, static_cast<double>(tallest) + 1);
  y->setLabelFormat(QStringLiteral("%.0f"));
  // Whole counts on the grid lines.
  if (tallest < 10) y->setTickCount(static_cast<int>(tallest) + 2);
  else y->applyNiceNumbers();
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  series->attachAxis(x);
  series->attachAxis(y);
  return chart;
}

}  // namespace phenoarm::ui
