// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/elisa_results.h"
#include "core/session_diagnosis.h"

namespace phenoarm::app {

/// Leaf-image probabilities gathered per plant over its sessions (sampling days) and image
/// files, and the plant's one call from them: every leaf image of every day weighted equally
/// and combined by the mean log posterior, as 'phenoarm-cli diagnose' combines a plant's
/// images (the thesis averaged 3 days).
class PlantCallCollector {
 public:
  /// One diagnosed leaf image of `plant`, p_infected its probability of the positive class;
  /// `session` names its session ("" for an image file).
  void addLeaf(const std::string& plant, const std::string& session, double p_infected);
  /// A session of `plant` none of whose images could be used: the plant is known to the
  /// diagnosis side (and counted as missing a call unless another session has images).
  void addUndiagnosed(const std::string& plant, const std::string& session);

  /// One call per plant, sorted by id: p_infected from core::combinePosteriors of [1 - p, p]
  /// per leaf by params.combine (the session diagnosis's rule, mean log probability), which
  /// for a two-class model is what core::diagnosePlant gives on the full posteriors; call
  /// core::diagnosisCall(p, params.uncertain_margin). A plant without a diagnosed leaf has no
  /// probability.
  std::vector<core::PlantDiagnosisCall> calls(const core::SessionDiagnosisParams& params) const;

 private:
  struct Plant {
    std::vector<std::vector<double>> posteriors;  ///< [leaf] = {1 - p, p}
    std::set<std::string> sessions;
  };
  std::map<std::string, Plant> plants_;
};

}  // namespace phenoarm::app
