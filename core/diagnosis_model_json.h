// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>

#include "core/diagnosis.h"
#include "core/result.h"

namespace phenoarm::core {

/// The model file: JSON with "schema_version" (DiagnosisModel::kSchemaVersion), "kind"
/// ("phenoarm-leaf-diagnosis"), "classes", "positive_class", "feature_names", the classifier
/// ("prior", "class_count", "mean", "variance", "epsilon": [class][feature]) and the
/// extraction settings ("texture": levels, distances, angles_rad, window layout/side/count,
/// colour_channel, colour_statistics and leaf_colour_anomaly, segmentation method, thresholds
/// and split_at_edges with its edge thresholds). A file without "colour_channel" (written
/// before it existed) reads as grey-only; one without "leaf_colour_anomaly" or
/// "split_at_edges" reads without whole-leaf features or without the edge cut.
std::string diagnosisModelToJson(const DiagnosisModel& model);

/// Parses a model file's text; `origin` names it in messages. Fails with Unsupported for a
/// newer schema_version ("written by a newer phenoarm; update") and InvalidInput for anything
/// malformed or inconsistent (sizes of mean/variance against classes and feature_names, a
/// non-positive variance, feature names that the texture settings would not produce).
Result<DiagnosisModel> diagnosisModelFromJson(const std::string& text, const std::string& origin);

/// Writes the model file atomically.
Status saveDiagnosisModel(const std::filesystem::path& path, const DiagnosisModel& model);
/// Reads a model file.
Result<DiagnosisModel> loadDiagnosisModel(const std::filesystem::path& path);

}  // namespace phenoarm::core
