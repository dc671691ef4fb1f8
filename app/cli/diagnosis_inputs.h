// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/diagnosis.h"
#include "core/result.h"

namespace phenoarm::app {

/// A leaf image file to diagnose.
struct DiagnosisImage {
  std::filesystem::path file;
  int label = -1;  ///< class index of the model when a class subfolder names it, else -1
};

/// What the command-line arguments of 'phenoarm-cli diagnose' (and evaluate-diagnosis
/// --model) stand for.
struct DiagnosisInputs {
  std::vector<DiagnosisImage> images;
  std::vector<std::filesystem::path> sessions;
};

/// Sorts arguments into sessions and leaf images: a folder holding session.json is a session;
/// a file is a leaf image; another folder contributes its leaf images (PNG, JPEG, TIFF) and
/// those of its subfolders named after `classes` (labelled with the class index), or, when
/// it holds none, the sessions directly inside it (sorted). Fails with NotFound for a missing
/// path and InvalidInput for a folder with neither images nor sessions, naming it.
core::Result<DiagnosisInputs> collectDiagnosisInputs(const std::vector<std::string>& args,
                                                     const std::vector<std::string>& classes);

/// Reads `file` and diagnoses it (core::diagnoseLeaf); a file that cannot be read fails with
/// a message starting "unreadable: ".
core::Result<core::LeafDiagnosis> diagnoseImageFile(const core::DiagnosisModel& model,
                                                    const std::filesystem::path& file);

}  // namespace phenoarm::app
