// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/batch_report.h"

#include <cmath>
#include <set>
#include <utility>

#include <QChart>
#include <QChartView>
#include <QDateTime>
#include <QImage>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextDocument>
#include <QUrl>

#include "core/trait_analysis.h"
#include "ui/history_charts.h"

namespace phenoarm::ui {
namespace {

QString number(double v, int decimals) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("\u2014");
}

QString pValue(double p) {
  return p < 1e-4 ? QString::number(p, 'e', 2) : QString::number(p, 'f', 4);
}

// The chart drawn off screen at a printable size.
QImage chartImage(QChart* chart, const QSize& size) {
  QChartView view(chart);  // takes the chart
  view.setAttribute(Qt::WA_DontShowOnScreen);
  view.setRenderHint(QPainter::Antialiasing);
  view.resize(size);
  view.show();
  return view.grab().toImage();
}

QString statisticsTableHtml(const std::vector<core::GroupStatistics>& groups) {
  QString html = QStringLiteral(
      "<table border='1' cellspacing='0' cellpadding='3'><tr><th>Batch / treatment</th><th>n</th>"
      "<th>missing</th><th>min</th><th>max</th><th>mean</th><th>range</th><th>SD</th><th>median</th></tr>");
  for (const core::GroupStatistics& g : groups) {
    const auto& s = g.stats;
    html += QStringLiteral("<tr><td>%1</td><td align='right'>%2</td><td align='right'>%3</td>")
                .arg(groupLabel(g).toHtmlEscaped())
                .arg(s.count)
                .arg(s.missing);
    for (const double v : {s.min, s.max, s.mean, s.range, s.sd, s.median})
      html += QStringLiteral("<td align='right'>%1</td>").arg(number(v, 1));
    html += QStringLiteral("</tr>");
  }
  return html + QStringLiteral("</table>");
}

}  // namespace

const std::vector<std::string>& reportTraits() {
  static const std::vector<std::string> traits{"stem_height", "plant_height", "stem_diameter", "leaf_count",
                                               "leaf_length", "leaf_width",   "leaf_area"};
  return traits;
}

QString traitTitle(const std::string& name) {
  static const std::vector<std::pair<std::string, QString>> titles{
      {"stem_height", QStringLiteral("Stem height (mm)")},   {"plant_height", QStringLiteral("Plant height (mm)")},
      {"stem_diameter", QStringLiteral("Stem diameter (mm)")}, {"leaf_count", QStringLiteral("Leaf count")},
      {"leaf_length", QStringLiteral("Leaf length (mm)")},   {"leaf_width", QStringLiteral("Leaf width (mm)")},
      {"leaf_area", QStringLiteral("Leaf area (mm\u00b2)")}};
  for (const auto& [key, title] : titles)
    if (key == name) return title;
  return QString::fromStdString(name);
}

QString effectTestText(const core::OlsFit& fit) {
  QString text = QStringLiteral("log(trait) ~ days + infected, %1 observations\n").arg(fit.observations);
  text += QStringLiteral("%1 %2 %3 %4 %5 %6\n")
              .arg(QStringLiteral("term"), -10)
              .arg(QStringLiteral("estimate"), 10)
              .arg(QStringLiteral("std err"), 10)
              .arg(QStringLiteral("t"), 9)
              .arg(QStringLiteral("p"), 10)
              .arg(QStringLiteral("exp(b)"), 8);
  for (const core::OlsCoefficient& c : fit.coefficients)
    text += QStringLiteral("%1 %2 %3 %4 %5 %6\n")
                .arg(QString::fromStdString(c.name), -10)
                .arg(c.estimate, 10, 'f', 4)
                .arg(c.std_error, 10, 'f', 4)
                .arg(c.t, 9, 'f', 2)
                .arg(pValue(c.p), 10)
                .arg(std::exp(c.estimate), 8, 'f', 3);
  text += QStringLiteral("R squared %1, adjusted %2, RMSE %3 (log units), F %4 (p %5)\n")
              .arg(fit.r_squared, 0, 'f', 3)
              .arg(fit.adj_r_squared, 0, 'f', 3)
              .arg(fit.rmse, 0, 'f', 4)
              .arg(fit.f, 0, 'f', 2)
              .arg(pValue(fit.f_p));
  for (const core::OlsEffectTest& e : fit.effects)
    text += QStringLiteral("F test %1: F(%2, %3) = %4, p %5\n")
                .arg(QString::fromStdString(e.name))
                .arg(e.df)
                .arg(fit.df_resid)
                .arg(e.f, 0, 'f', 2)
                .arg(pValue(e.p));
  return text;
}

QString writeBatchReport(const std::vector<std::vector<std::string>>& table,
                         const std::optional<core::InfectionLabels>& labels, const QString& pdf_path,
                         const QString& title) {
  if (table.size() < 2) return QStringLiteral("The trait table is empty: record processed sessions first.");
  QTextDocument doc;
  std::set<std::string> sessions, plants;
  for (std::size_t r = 1; r < table.size(); ++r) {
    sessions.insert(table[r][0]);
    plants.insert(table[r][1]);
  }
  QString html = QStringLiteral("<h1>%1</h1><p>%2 sessions of %3 plants. Generated %4 UTC. Infection status: %5.</p>")
                     .arg(title.toHtmlEscaped())
                     .arg(sessions.size())
                     .arg(plants.size())
                     .arg(QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyy-MM-dd HH:mm")))
                     .arg(labels ? QStringLiteral("ELISA labels") : QStringLiteral("the diagnosis column, if any"));
  int image_count = 0;
  std::vector<std::pair<QString, QImage>> images;
  for (const std::string& name : reportTraits()) {
    auto analysis = core::analyseTrait(table, name, core::DaySource::SessionDate, labels);
    if (!analysis) return QStringLiteral("The trait table cannot be analysed: %1").arg(QString::fromStdString(analysis.error().message));
    const QString heading = traitTitle(name);
    html += QStringLiteral("<h2>%1</h2>").arg(heading.toHtmlEscaped());
    html += statisticsTableHtml(analysis->groups);
    bool measured = false;
    for (const core::GroupStatistics& g : analysis->groups) measured = measured || g.stats.count > 0;
    if (measured) {  // no empty plot for a trait nobody measured
      const QString image_name = QStringLiteral("chart%1.png").arg(++image_count);
      images.emplace_back(image_name, chartImage(boxPlotChart(analysis->groups, heading), QSize(900, 420)));
      html += QStringLiteral("<p><img src='%1' width='600'></p>").arg(image_name);
    }
    if (name == "stem_height" || name == "leaf_length") {
      html += QStringLiteral("<h3>Infection effect on %1</h3>").arg(heading.toHtmlEscaped());
      html += analysis->effect ? QStringLiteral("<pre>%1</pre>").arg(effectTestText(*analysis->effect).toHtmlEscaped())
                               : QStringLiteral("<p>Not computed: %1.</p>")
                                     .arg(QString::fromStdString(analysis->effect_note).toHtmlEscaped());
    }
  }
  doc.setHtml(html);
  // After setHtml, which starts the document afresh; images are looked up as it is laid out.
  for (const auto& [name, image] : images) doc.addResource(QTextDocument::ImageResource, QUrl(name), image);

  QSaveFile file(pdf_path);
  if (!file.open(QIODevice::WriteOnly))
    return QStringLiteral("Cannot write the report %1: %2. Choose another folder.").arg(pdf_path, file.errorString());
  {
    QPdfWriter writer(&file);
    writer.setPageSize(QPageSize(QPageSize::A4));
    writer.setTitle(title);
    writer.setCreator(QStringLiteral("phenoarm"));
    doc.print(&writer);
  }
  if (!file.commit())
    return QStringLiteral("Cannot write the report %1: %2. Check the disk.").arg(pdf_path, file.errorString());
  return {};
}

}  // namespace phenoarm::ui
