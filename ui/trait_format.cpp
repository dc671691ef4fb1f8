// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/trait_format.h"

#include <string>
#include <string_view>

#include <QStringList>

namespace phenoarm::ui {
namespace {

const QString kNoReason = QStringLiteral("Not measured; traits.json gives no reason.");

bool startsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

bool contains(std::string_view text, std::string_view part) {
  return text.find(part) != std::string_view::npos;
}

// Without a warning naming the trait, the plant-wide ones (an empty crop, a failed
// segmentation) are the likely reason, so they are shown rather than nothing.
QString joinedOrAll(const QStringList& lines, const core::PlantTraits& traits) {
  if (!lines.isEmpty()) return lines.join(QLatin1Char('\n'));
  if (traits.warnings.empty()) return kNoReason;
  QStringList all{QStringLiteral("Not measured. The session's warnings:")};
  for (const std::string& w : traits.warnings) all << QString::fromStdString(w);
  return all.join(QLatin1Char('\n'));
}

}  // namespace

QString formatTrait(const std::optional<double>& value, double factor) {
  if (!value) return kUnmeasuredText;
  return QString::number(*value * factor, 'f', 1);
}

QString leafTraitReason(const core::PlantTraits& traits, int leaf_index) {
  // The pipeline prefixes every per-leaf warning with "leaf <index>:" (plant_traits_measure).
  const std::string prefix = "leaf " + std::to_string(leaf_index) + ":";
  QStringList lines;
  for (const std::string& w : traits.warnings) {
    if (startsWith(w, prefix)) lines << QString::fromStdString(w);
  }
  return joinedOrAll(lines, traits);
}

QString plantTraitReason(const core::PlantTraits& traits, PlantTrait trait) {
  QStringList lines;
  for (const std::string& w : traits.warnings) {
    bool about = false;
    switch (trait) {
      case PlantTrait::LeafCount:
        about = startsWith(w, "segmentation") || contains(w, " segmentation:");
        break;
      case PlantTrait::StemHeight:
        about = startsWith(w, "stem:") || contains(w, "stem height");
        break;
      case PlantTrait::PlantHeight:
        about = startsWith(w, "plant height") || contains(w, "plant height");
        break;
      case PlantTrait::StemDiameter:
        about = startsWith(w, "stem:") || contains(w, "diameter");
        break;
    }
    if (about) lines << QString::fromStdString(w);
  }
  return joinedOrAll(lines, traits);
}

}  // namespace phenoarm::ui
