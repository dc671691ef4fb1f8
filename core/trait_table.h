// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "core/result.h"
#include "core/session.h"
#include "core/traits_io.h"

namespace phenoarm::core {

/// The columns of the tidy trait table, units in the names. One row per plant
/// (level "plant", leaf columns empty) and one per leaf (level "leaf", plant columns empty);
/// an unmeasured trait is an empty cell. The last three, diagnosis_call,
/// infected_probability and diagnosis_colour_only, are traits.json's diagnosis: on the plant
/// row the session's call ("positive", "negative", "uncertain" or "not_run") and probability
/// (empty when not run); on a leaf row that leaf's image's (leafDiagnosis), and whether it was
/// called from the leaf's colour alone ("true" / "false"), all empty when no image of the leaf
/// was diagnosed.
const std::vector<std::string>& traitTableColumns();

/// One session's rows: its plant row first, then its leaves bottom to top.
std::vector<std::vector<std::string>> traitTableRows(const SessionManifest& manifest, const TraitsDocument& traits);

/// Writes rows as RFC 4180 CSV (comma separated, quoted where needed, CRLF-free "\n" lines).
void writeCsv(std::ostream& out, const std::vector<std::string>& header,
              const std::vector<std::vector<std::string>>& rows);

/// Parses RFC 4180 CSV text into rows (the header is the first row). Fails on an unterminated
/// quote, naming the line.
Result<std::vector<std::vector<std::string>>> parseCsv(const std::string& text);

}  // namespace phenoarm::core
