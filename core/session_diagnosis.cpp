// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/session_diagnosis.h"

#include <cmath>

#include "core/file_io.h"
#include "core/image_io.h"
#include "core/session.h"
#include "core/traits_io.h"

namespace phenoarm::core {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr const char* kPurpose = "diagnosis";

fs::path traitsPath(const fs::path& dir) {
  return dir / "results" / "traits.json";
}

Result<ordered_json> readTraitsJson(const fs::path& dir) {
  const fs::path path = traitsPath(dir);
  auto text = readWholeFile(path);
  if (!text) {
    Error e = text.error();
    if (e.code == ErrorCode::NotFound)
      e.message = path.string() +
                  " not found: the diagnosis is recorded with the traits; run "
                  "'phenoarm-cli process " +
                  dir.string() + "' first.";
    return e;
  }
  ordered_json j = ordered_json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return makeError(ErrorCode::InvalidInput,
                     path.string() + " is not a JSON object; reprocess the session to rewrite it.");
  return j;
}

}  // namespace

std::string diagnosisCall(std::optional<double> p, double margin) {
  if (!p || !std::isfinite(*p)) return "uncertain";
  if (*p > 0.5 + margin) return "positive";
  if (*p < 0.5 - margin) return "negative";
  return "uncertain";
}

ordered_json diagnosisBlockJson(const SessionDiagnosis& d, double margin) {
  TraitsDiagnosis block;
  block.call = d.call;
  block.infected_probability = d.infected_probability;
  for (const SessionLeafDiagnosis& l : d.per_leaf) {
    block.per_leaf.push_back({l.leaf_index, l.file, l.probability,
                              l.probability ? diagnosisCall(l.probability, margin) : "", l.error,
                              l.leaf_colour_only});
  }
  return diagnosisToJson(block);
}

Result<SessionDiagnosis> diagnoseSessionImages(const fs::path& dir, const DiagnosisModel& model,
                                               const SessionDiagnosisParams& params) {
  auto manifest = readSessionManifest(dir);
  if (!manifest) return manifest.error();
  SessionDiagnosis out;
  std::vector<LeafDiagnosis> diagnosed;
  for (const ImageRecord& r : manifest->images) {
    if (r.purpose != kPurpose) continue;
    SessionLeafDiagnosis leaf;
    leaf.file = r.file;
    leaf.leaf_index = r.leaf_index;
    auto img = readImage(dir / r.file);
    auto call = img ? diagnoseLeaf(model, *img) : Result<LeafDiagnosis>(img.error());
    if (call) {
      leaf.probability = call->p_positive;
      leaf.leaf_colour_only = call->leaf_colour_only;
      call->texture = {};  // only the posteriors are combined
      diagnosed.push_back(std::move(*call));
    } else {
      leaf.error = (img ? "" : "unreadable: ") + call.error().message;
    }
    out.per_leaf.push_back(std::move(leaf));
  }
  if (out.per_leaf.empty())
    return makeError(ErrorCode::NotFound,
                     (dir / "session.json").string() +
                         " lists no image with purpose \"diagnosis\"; image the leaves first "
                         "('phenoarm-cli image-leaves " +
                         dir.string() + " --arm HOST:PORT').");
  out.leaves_diagnosed = diagnosed.size();
  if (!diagnosed.empty()) {
    auto plant = diagnosePlant(model, diagnosed, params.combine);
    if (!plant) return plant.error();
    out.infected_probability = plant->p_positive;
  }
  out.call = diagnosisCall(out.infected_probability, params.uncertain_margin);
  return out;
}

Status writeDiagnosisBlock(const fs::path& dir, const SessionDiagnosis& diagnosis, double margin) {
  auto j = readTraitsJson(dir);
  if (!j) return j.error();
  (*j)["diagnosis"] = diagnosisBlockJson(diagnosis, margin);  // keeps the key's place
  return writeFileAtomically(traitsPath(dir), j->dump(2) + "\n");
}

Result<SessionDiagnosis> diagnoseSession(const fs::path& dir, const DiagnosisModel& model,
                                         const SessionDiagnosisParams& params) {
  if (auto j = readTraitsJson(dir); !j) return j.error();
  auto d = diagnoseSessionImages(dir, model, params);
  if (!d) return d;
  if (auto s = writeDiagnosisBlock(dir, *d, params.uncertain_margin); !s) return s.error();
  return d;
}

}  // namespace phenoarm::core
