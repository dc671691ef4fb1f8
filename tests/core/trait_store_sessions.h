// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Processed sessions written to disk as `phenoarm-cli process` leaves them, and the table
// `phenoarm-cli export` makes of them: the fixtures of the trait store tests (SQLite and
// PostgreSQL alike).

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/session.h"
#include "core/trait_table.h"
#include "core/traits_io.h"

namespace phenoarm::testing {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;

/// What a processed session on disk is made of, with values that exercise the table's cells:
/// several leaves, an unmeasured trait, a treatment that needs CSV quoting; `seed` varies the
/// numbers (chosen away from round millimetres so formatting is tested, not just integers).
struct SessionSpec {
  std::string plant = "11A";
  std::string batch = "1";
  std::string created = "2026-12-14T10:03:22Z";
  int leaves = 3;
  double seed = 1;
  /// A diagnosis as 'phenoarm-cli diagnose' records it: positive, leaf 1 diagnosed, leaf 2's
  /// image without a leaf, the others not imaged. Otherwise "not_run".
  bool diagnosed = false;
  /// ... with leaf 1 called from its colour alone (too narrow for a texture window).
  bool colour_only = false;
};

/// Writes session.json and results/traits.json under `root` as `phenoarm-cli process` leaves
/// them; returns the session folder.
inline fs::path writeProcessedSession(const fs::path& root, const SessionSpec& s) {
  core::SessionManifest m;
  m.id = s.created + "_" + s.plant;
  for (char& c : m.id) c = c == ':' ? '-' : c;
  m.created = s.created;
  m.plant.id = s.plant;
  m.plant.batch = s.batch;
  m.plant.treatment = "mock, \"control\"";
  m.plant.days_after_inoculation = static_cast<int>(s.seed) + 13;
  core::ViewRecord view;
  view.file = "views/view_00.pcd";
  m.views.push_back(view);
  const fs::path dir = root / m.id;
  if (!core::writeSessionManifest(dir, m).ok())
    throw std::runtime_error("cannot write " + dir.string());

  core::TraitsDocument doc;
  doc.session_id = m.id;
  doc.plant_id = s.plant;
  doc.software = "phenoarm test";
  doc.traits.leaf_count = s.leaves;
  doc.traits.stem_height_m = 0.11234 * s.seed;
  doc.traits.plant_height_m = 0.40071 + 0.001 * s.seed;
  // stem diameter left unmeasured: an empty cell, not zero
  doc.traits.soil_height_m = 0.14;
  for (int i = 1; i <= s.leaves; ++i) {
    core::LeafTraits leaf;
    leaf.index = i;
    leaf.length_m = 0.1804 + 0.0113 * i * s.seed;
    leaf.width_m = 0.02216 + 0.0001 * i;
    leaf.area_m2 = 0.0029137 * i;
    leaf.inclination_rad = 0.5 - 0.07 * i;
    leaf.azimuth_rad = -1.2 + 0.9 * i;
    leaf.points = static_cast<std::size_t>(700 + 11 * i);
    if (i == s.leaves) leaf.width_m.reset();  // the top leaf's width unmeasured
    doc.traits.leaves.push_back(leaf);
  }
  doc.points_raw = 76032;
  doc.points_kept = 9000;
  doc.timing_ms = {{"total", 1.0}};
  if (s.diagnosed) {
    doc.diagnosis.call = "positive";
    doc.diagnosis.infected_probability = 0.7731 + 0.01 * s.seed;
    core::TraitsLeafDiagnosis leaf1, leaf2;
    leaf1.leaf_index = 1;
    leaf1.file = "images/leaf_01.png";
    leaf1.probability = 0.8754;
    leaf1.call = "positive";
    leaf1.leaf_colour_only = s.colour_only;
    leaf2.leaf_index = 2;
    leaf2.file = "images/leaf_02.png";
    leaf2.error = "no leaf in the image";
    doc.diagnosis.per_leaf = {leaf1, leaf2};
  }
  if (!core::writeTraits(dir, doc).ok())
    throw std::runtime_error("cannot write traits in " + dir.string());
  return dir;
}

/// The rows `phenoarm-cli export` writes for these sessions, in the order given.
inline Rows tableFromFiles(const std::vector<fs::path>& dirs) {
  Rows rows;
  for (const fs::path& dir : dirs) {
    auto m = core::readSessionManifest(dir);
    auto t = core::readTraits(dir);
    if (!m || !t) throw std::runtime_error("cannot read " + dir.string());
    for (auto& row : core::traitTableRows(*m, *t)) rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace phenoarm::testing
