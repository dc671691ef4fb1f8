// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/diagnosis.h"
#include "core/result.h"

/// The diagnosis of a session: its leaf images called, combined into the plant's call, and
/// written to results/traits.json's "diagnosis" block.
namespace phenoarm::core {

struct SessionDiagnosisParams {
  /// How the leaves' posteriors become the plant's (as 'phenoarm-cli diagnose' combines a
  /// plant's images).
  PosteriorCombination combine = PosteriorCombination::MeanLogProbability;
  /// A plant probability within this of 0.5 is called "uncertain" rather than positive or
  /// negative: a coin-flip call should go to the ELISA, not into the statistics (which skip
  /// "uncertain", core/trait_observations.h). A guess, not a measured threshold.
  double uncertain_margin = 0.1;
};

/// One diagnosed (or undiagnosable) leaf image of the session.
struct SessionLeafDiagnosis {
  std::string file;  ///< relative to the session
  std::optional<int> leaf_index;
  std::optional<double> probability;  ///< of the model's positive class; empty when not diagnosed
  std::string error;                  ///< why not diagnosed
  bool leaf_colour_only = false;      ///< called without texture windows (LeafDiagnosis)
};

/// The "diagnosis" block of traits.json.
struct SessionDiagnosis {
  std::optional<double> infected_probability;  ///< empty when no image could be diagnosed
  std::string call;                            ///< "positive", "negative" or "uncertain"
  std::vector<SessionLeafDiagnosis> per_leaf;
  std::size_t leaves_diagnosed = 0;
};

/// "positive" when p > 0.5 + margin, "negative" when p < 0.5 - margin, else (and without a
/// probability) "uncertain".
std::string diagnosisCall(std::optional<double> p, double uncertain_margin);

/// The block as JSON, each leaf called by diagnosisCall (see core::diagnosisToJson).
nlohmann::ordered_json diagnosisBlockJson(const SessionDiagnosis& diagnosis,
                                          double uncertain_margin);

/// Diagnoses the session's images whose purpose is "diagnosis" (session.json, in acquisition
/// order) with `model`, each as diagnoseLeaf, the plant as diagnosePlant over the images that
/// could be diagnosed; an image that cannot be read or has no leaf is listed with the reason.
/// Reads nothing else: not truth/. Fails with NotFound when the session has no such image
/// (image the leaves first) and as readSessionManifest does.
Result<SessionDiagnosis> diagnoseSessionImages(const std::filesystem::path& session_dir,
                                               const DiagnosisModel& model,
                                               const SessionDiagnosisParams& params = {});

/// Replaces the "diagnosis" block of `<session>/results/traits.json`, keeping every other
/// key and its order, and writes the file atomically. Fails with NotFound when the session
/// has not been processed and InvalidInput when traits.json is not a JSON object.
Status writeDiagnosisBlock(const std::filesystem::path& session_dir,
                           const SessionDiagnosis& diagnosis, double uncertain_margin);

/// diagnoseSessionImages, then writeDiagnosisBlock. Checks traits.json is there before
/// diagnosing, so an unprocessed session fails fast.
Result<SessionDiagnosis> diagnoseSession(const std::filesystem::path& session_dir,
                                         const DiagnosisModel& model,
                                         const SessionDiagnosisParams& params = {});

}  // namespace phenoarm::core
