// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/plant_queue_model.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <utility>

#include <QDir>
#include <QFileInfo>

#include "core/trait_table.h"

namespace phenoarm::ui {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::string lowered(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool isBlank(const std::vector<std::string>& row) {
  return std::all_of(row.begin(), row.end(),
                     [](const std::string& cell) { return trimmed(cell).empty(); });
}

core::Error csvError(const std::string& message) {
  return core::makeError(core::ErrorCode::InvalidInput, message);
}

std::string lineName(std::size_t line) {
  return "Line " + std::to_string(line);
}

}  // namespace

QString plantStatusText(PlantStatus status) {
  switch (status) {
    case PlantStatus::Waiting:
      return QStringLiteral("Waiting");
    case PlantStatus::Scanning:
      return QStringLiteral("Scanning\u2026");
    case PlantStatus::Scanned:
      return QStringLiteral("Scanned");
    case PlantStatus::Failed:
      return QStringLiteral("Failed");
  }
  return {};
}

bool isValidPlantId(const QString& id) {
  // UTF-8 bytes of a non-ASCII letter are not alphanumeric to the core rule, so they fail.
  return core::isValidPlantId(id.toStdString());
}

core::Result<std::vector<QueuedPlant>> parsePlantQueueCsv(const std::string& text) {
  // Spreadsheets often start a UTF-8 CSV with a byte order mark; it is not part of the header.
  const std::string kBom = "\xEF\xBB\xBF";
  const bool has_bom = text.compare(0, kBom.size(), kBom) == 0;
  auto parsed = core::parseCsv(has_bom ? text.substr(kBom.size()) : text);
  if (!parsed) return parsed.error();
  const std::vector<std::vector<std::string>>& rows = *parsed;

  // parseCsv gives rows, not lines: a row starts one line after the previous one's end,
  // and a quoted cell may span lines.
  std::vector<std::size_t> lines(rows.size());
  std::size_t line = 1;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    lines[r] = line;
    for (const std::string& cell : rows[r])
      line += static_cast<std::size_t>(std::count(cell.begin(), cell.end(), '\n'));
    ++line;
  }

  std::size_t header_row = 0;
  while (header_row < rows.size() && isBlank(rows[header_row])) ++header_row;
  if (header_row == rows.size()) {
    return csvError(
        "The CSV is empty: its first line must name the columns, e.g. plant_id,batch,treatment.");
  }
  const std::vector<std::string>& header = rows[header_row];
  const std::size_t header_line = lines[header_row];
  std::map<std::string, std::size_t> column_of;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string name = lowered(trimmed(header[c]));
    if (name.empty()) continue;  // an unnamed column (e.g. a trailing comma) is ignored
    if (!column_of.emplace(name, c).second) {
      return csvError(lineName(header_line) + ": the column \"" + name +
                      "\" appears twice in the header; keep one.");
    }
  }
  const auto id_column = column_of.find("plant_id");
  if (id_column == column_of.end()) {
    return csvError(lineName(header_line) +
                    ": the header has no plant_id column; the first line must name the columns, "
                    "e.g. plant_id,batch,treatment (batch and treatment are optional).");
  }
  auto cellOf = [&](const std::vector<std::string>& row, const char* column) -> QString {
    const auto it = column_of.find(column);
    if (it == column_of.end() || it->second >= row.size()) return {};
    return QString::fromStdString(trimmed(row[it->second]));
  };

  std::vector<QueuedPlant> plants;
  std::map<QString, std::size_t> line_of_id;
  for (std::size_t r = header_row + 1; r < rows.size(); ++r) {
    const std::vector<std::string>& row = rows[r];
    if (isBlank(row)) continue;
    const std::string where = lineName(lines[r]);
    if (row.size() > header.size()) {
      return csvError(
          where + " has " + std::to_string(row.size()) + " cells but the header (line " +
          std::to_string(header_line) + ") names " + std::to_string(header.size()) +
          " columns: quote cells that contain a comma, or name the extra column in the header.");
    }
    QueuedPlant plant;
    plant.id = cellOf(row, "plant_id");
    if (plant.id.isEmpty()) {
      return csvError(where +
                      ": the plant_id cell is empty; fill in the plant's id or delete the line.");
    }
    if (!isValidPlantId(plant.id)) {
      return csvError(
          where + ": the plant id \"" + plant.id.toStdString() +
          "\" cannot name a session folder; use 1 to 64 letters, digits, '.', '_' or '-' "
          "(no spaces).");
    }
    const auto [seen, inserted] = line_of_id.emplace(plant.id, lines[r]);
    if (!inserted) {
      return csvError(where + ": the plant id \"" + plant.id.toStdString() +
                      "\" is already on line " + std::to_string(seen->second) +
                      "; give every plant its own id.");
    }
    plant.batch = cellOf(row, "batch");
    plant.treatment = cellOf(row, "treatment");
    plants.push_back(std::move(plant));
  }
  if (plants.empty()) {
    return csvError(
        "The CSV has a header but no plants; add one line per plant under the header (line " +
        std::to_string(header_line) + ").");
  }
  return plants;
}

PlantQueueModel::PlantQueueModel(QObject* parent) : QAbstractTableModel(parent) {}

core::Status PlantQueueModel::loadCsv(const std::string& text) {
  auto plants = parsePlantQueueCsv(text);
  if (!plants) return plants.error();
  setPlants(std::move(plants).value());
  return core::Ok{};
}

void PlantQueueModel::setPlants(std::vector<QueuedPlant> plants) {
  beginResetModel();
  plants_ = std::move(plants);
  current_ = plants_.empty() ? -1 : 0;
  endResetModel();
  emit currentRowChanged(current_);
}

void PlantQueueModel::clear() {
  setPlants({});
}

const QueuedPlant& PlantQueueModel::plantAt(int row) const {
  return plants_.at(static_cast<std::size_t>(row));
}

core::PlantInfo PlantQueueModel::plantInfo(int row) const {
  const QueuedPlant& plant = plantAt(row);
  core::PlantInfo info;
  info.id = plant.id.toStdString();
  info.batch = plant.batch.toStdString();
  info.treatment = plant.treatment.toStdString();
  return info;
}

int PlantQueueModel::rowOfPlant(const QString& id) const {
  const auto it = std::find_if(plants_.begin(), plants_.end(),
                               [&](const QueuedPlant& p) { return p.id == id; });
  return it == plants_.end() ? -1 : static_cast<int>(it - plants_.begin());
}

bool PlantQueueModel::setCurrentRow(int row) {
  if (row < 0 || row >= rowCount()) return false;
  if (row != current_) changeCurrent(row);
  return true;
}

bool PlantQueueModel::next() {
  if (current_ < 0 || current_ + 1 >= rowCount()) return false;
  changeCurrent(current_ + 1);
  return true;
}

bool PlantQueueModel::previous() {
  if (current_ <= 0) return false;
  changeCurrent(current_ - 1);
  return true;
}

void PlantQueueModel::changeCurrent(int row) {
  const int old = current_;
  current_ = row;
  // The marker in the vertical header moves from the old row to the new one.
  const int first = old < 0 ? row : std::min(old, row);
  emit headerDataChanged(Qt::Vertical, first, std::max(old, row));
  emit currentRowChanged(current_);
}

bool PlantQueueModel::setStatus(int row, PlantStatus status, const QString& message,
                                const QString& session_dir, const QDateTime& time) {
  if (row < 0 || row >= rowCount()) return false;
  QueuedPlant& plant = plants_[static_cast<std::size_t>(row)];
  plant.status = status;
  plant.message = message;
  if (!session_dir.isEmpty()) plant.session_dir = session_dir;
  if (time.isValid()) plant.last_scan = time;
  emit dataChanged(index(row, 0), index(row, ColumnCount - 1));
  return true;
}

int PlantQueueModel::todaysScans(const QDate& today) const {
  return static_cast<int>(std::count_if(plants_.begin(), plants_.end(), [&](const QueuedPlant& p) {
    return p.status == PlantStatus::Scanned && p.last_scan.isValid() &&
           p.last_scan.toLocalTime().date() == today;
  }));
}

int PlantQueueModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(plants_.size());
}

int PlantQueueModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant PlantQueueModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || index.column() >= ColumnCount) return {};
  const QueuedPlant& plant = plants_[static_cast<std::size_t>(index.row())];
  switch (role) {
    case Qt::DisplayRole:
      return display(plant, index.column());
    case Qt::ToolTipRole:
      return toolTip(plant, index.column());
    case kStatusRole:
      return static_cast<int>(plant.status);
    default:
      return {};
  }
}

QVariant PlantQueueModel::display(const QueuedPlant& plant, int column) const {
  switch (column) {
    case PlantId:
      return plant.id;
    case Batch:
      return plant.batch;
    case Treatment:
      return plant.treatment;
    case Status:
      return plantStatusText(plant.status);
    // The folder's name (the session id); the tooltip has the whole path.
    case Session:
      return plant.session_dir.isEmpty() ? QString()
                                         : QFileInfo(QDir::cleanPath(plant.session_dir)).fileName();
    case LastScan:
      return plant.last_scan.isValid()
                 ? plant.last_scan.toLocalTime().toString(QStringLiteral("yyyy-MM-dd HH:mm"))
                 : QString();
    default:
      return {};
  }
}

QVariant PlantQueueModel::toolTip(const QueuedPlant& plant, int column) const {
  switch (column) {
    case Status:
      return plant.message.isEmpty() ? QVariant() : QVariant(plant.message);
    case Session:
      return plant.session_dir.isEmpty() ? QVariant() : QVariant(plant.session_dir);
    case LastScan:
      return plant.last_scan.isValid()
                 ? QVariant(plant.last_scan.toLocalTime().toString(Qt::ISODate))
                 : QVariant();
    default:
      return {};
  }
}

QVariant PlantQueueModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole) return {};
  if (orientation == Qt::Vertical) {
    if (section < 0 || section >= rowCount()) return {};
    const QString number = QString::number(section + 1);
    return section == current_ ? QStringLiteral("\u25B6 ") + number : number;
  }
  switch (section) {
    case PlantId:
      return tr("Plant");
    case Batch:
      return tr("Batch");
    case Treatment:
      return tr("Treatment");
    case Status:
      return tr("Status");
    case Session:
      return tr("Last session");
    case LastScan:
      return tr("Last scan");
    default:
      return {};
  }
}

}  // namespace phenoarm::ui
