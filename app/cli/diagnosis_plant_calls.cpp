// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/diagnosis_plant_calls.h"

#include "core/diagnosis.h"

namespace phenoarm::app {

void PlantCallCollector::addLeaf(const std::string& plant, const std::string& session,
                                 double p_infected) {
  Plant& p = plants_[plant];
  p.posteriors.push_back({1.0 - p_infected, p_infected});
  if (!session.empty()) p.sessions.insert(session);
}

void PlantCallCollector::addUndiagnosed(const std::string& plant, const std::string& session) {
  Plant& p = plants_[plant];
  if (!session.empty()) p.sessions.insert(session);
}

std::vector<core::PlantDiagnosisCall> PlantCallCollector::calls(
    const core::SessionDiagnosisParams& params) const {
  std::vector<core::PlantDiagnosisCall> out;
  for (const auto& [id, plant] : plants_) {
    core::PlantDiagnosisCall c;
    c.plant_id = id;
    c.sessions = static_cast<int>(plant.sessions.size());
    c.images = static_cast<int>(plant.posteriors.size());
    if (!plant.posteriors.empty()) {
      // Cannot fail: at least one posterior, all of length 2.
      auto combined = core::combinePosteriors(plant.posteriors, params.combine);
      if (combined) c.p_infected = (*combined)[1];
    }
    c.call = core::diagnosisCall(c.p_infected, params.uncertain_margin);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace phenoarm::app
