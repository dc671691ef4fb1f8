// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/diagnosis_inputs.h"
#include "app/cli/diagnosis_plant_calls.h"
#include "app/cli/leaf_image_files.h"
#include "app/cli/session_dirs.h"
#include "core/diagnosis_model_json.h"
#include "core/elisa_results.h"
#include "core/trait_table.h"
#include "core/traits_io.h"

namespace phenoarm::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: phenoarm-cli evaluate-diagnosis --elisa ELISA.csv [--threshold OD] [--model "
    "MODEL.json]\n"
    "                                       [--csv OUT.csv] SESSION_DIR_OR_FOLDER...\n"
    "  Compares per-plant diagnosis calls with ELISA results: confusion matrix (TP FP TN FN),\n"
    "  accuracy, sensitivity, specificity, the uncertain calls, and the plants missing from\n"
    "  either side (listed).\n"
    "  --elisa ELISA.csv  the plate reader's table: a header with a plant id column (plant_id,\n"
    "                     plant, sample_id, sample) and an OD405 column (od405, OD405, od_405,\n"
    "                     OD 405 nm, A405), any case; separated by ',' ';' or tabs (';' and\n"
    "                     tab files may write decimal commas); a plant's repeated wells are\n"
    "                     averaged\n"
    "  --threshold OD     OD405 at or above which a plant is infected (default 0.20, the\n"
    "                     thesis's: its healthy plants read below 0.20)\n"
    "  --model MODEL.json diagnose with this model (written by 'phenoarm-cli train') instead of\n"
    "                     reading the calls; the arguments are then as for 'phenoarm-cli\n"
    "                     diagnose': sessions, folders of sessions, leaf image files or folders\n"
    "                     (images named PLANTID_*.png). Nothing is written.\n"
    "                     Without it the arguments are sessions or folders of sessions, and\n"
    "                     the calls come from the diagnosis blocks 'phenoarm-cli diagnose'\n"
    "                     wrote into their results/traits.json (per-leaf probabilities).\n"
    "  --csv OUT.csv      also write the per-plant table: plant_id, od405, truth, call,\n"
    "                     p_infected, sessions, images\n"
    "  A plant's call combines all its leaf images of all its sessions (sampling days, plant id\n"
    "  from session.json), each weighted equally, by the mean log posterior; 'uncertain' when\n"
    "  within 0.1 of 0.5 (as 'phenoarm-cli diagnose'). Uncertain calls are counted apart, not\n"
    "  in the confusion matrix.\n"
    "  Exit code 0; 1 when some sessions or images could not be used (listed with the reason)\n"
    "  or no plant has both an ELISA result and a positive or negative call; 2 on a usage or\n"
    "  input error (a malformed ELISA table, a missing path, a malformed model).\n";

std::string fmt(const char* spec, double v) {
  if (std::isnan(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, spec, v);
  return text;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string joined(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) out += (out.empty() ? "" : ", ") + id;
  return out;
}

/// Collects the calls: with a model, by diagnosing; else from the traits.json blocks. Lists
/// every input that could not be used in `unused`.
class CallSource {
 public:
  CallSource(const core::DiagnosisModel* model, std::vector<std::string>& unused)
      : model_(model), unused_(unused) {}

  void addSession(const fs::path& dir) {
    auto session = sessionLeafImages(dir);
    if (!session) return unusable(dir, session.error().message);
    if (!seen_sessions_.insert(session->session_id).second)
      return unusable(dir, "session " + session->session_id + " given twice; counted once");
    ++sessions_;
    if (model_) {
      if (session->files.empty()) {
        collector_.addUndiagnosed(session->plant_id, session->session_id);
        return unusable(dir,
                        "lists no image with purpose \"diagnosis\"; image the leaves first "
                        "('phenoarm-cli image-leaves " +
                            dir.string() + " --arm HOST:PORT')");
      }
      long used = 0;
      for (const fs::path& file : session->files) {
        auto leaf = diagnoseImageFile(*model_, file);
        if (!leaf) {
          unusable(file, leaf.error().message);
          continue;
        }
        collector_.addLeaf(session->plant_id, session->session_id, leaf->p_positive);
        ++used;
        ++images_;
      }
      if (used == 0) collector_.addUndiagnosed(session->plant_id, session->session_id);
      return;
    }
    auto traits = core::readTraits(dir);
    if (!traits) {
      collector_.addUndiagnosed(session->plant_id, session->session_id);
      return unusable(
          dir, traits.error().message + " (process and diagnose the session, or pass --model)");
    }
    const core::TraitsDiagnosis& d = traits->diagnosis;
    if (d.call == "not_run" || d.call.empty()) {
      collector_.addUndiagnosed(session->plant_id, session->session_id);
      return unusable(dir, "not diagnosed yet; run 'phenoarm-cli diagnose --model MODEL.json " +
                               dir.string() + "', or pass --model");
    }
    long used = 0;
    for (const core::TraitsLeafDiagnosis& leaf : d.per_leaf) {
      if (!leaf.probability) continue;
      collector_.addLeaf(session->plant_id, session->session_id, *leaf.probability);
      ++used;
    }
    // A block without per-leaf probabilities: the session's own counts as one image.
    if (used == 0 && d.infected_probability) {
      collector_.addLeaf(session->plant_id, session->session_id, *d.infected_probability);
      ++used;
    }
    images_ += used;
    if (used == 0) {
      collector_.addUndiagnosed(session->plant_id, session->session_id);
      unusable(dir, "its diagnosis block has no probability (no image could be diagnosed)");
    }
  }

  void addImage(const fs::path& file) {
    const std::string plant = plantIdOfImage(file);
    if (plant.empty()) return unusable(file, "names no plant (name it PLANTID_anything.png)");
    auto leaf = diagnoseImageFile(*model_, file);
    if (!leaf) return unusable(file, leaf.error().message);
    collector_.addLeaf(plant, "", leaf->p_positive);
    ++images_;
  }

  const PlantCallCollector& collector() const { return collector_; }
  long sessions() const { return sessions_; }
  long images() const { return images_; }

 private:
  void unusable(const fs::path& what, const std::string& why) {
    unused_.push_back(what.string() + ": " + why);
  }

  const core::DiagnosisModel* model_;
  std::vector<std::string>& unused_;
  PlantCallCollector collector_;
  std::set<std::string> seen_sessions_;
  long sessions_ = 0, images_ = 0;
};

void printElisa(const core::ElisaResults& elisa, const std::string& file, double threshold) {
  const auto labels = core::elisaLabels(elisa, threshold);
  long infected = 0;
  for (const auto& [id, inf] : labels) infected += inf;
  const std::string sep =
      elisa.separator == '\t' ? "tab" : std::string("'") + elisa.separator + "'";
  std::cout << "ELISA: " << file << ": " << elisa.wells << " wells of " << elisa.plants.size()
            << " plants (separator " << sep << (elisa.decimal_comma ? ", decimal comma" : "")
            << "); threshold OD405 " << fmt("%.3f", threshold)
            << " (at or above: infected): " << infected << " infected, "
            << labels.size() - static_cast<std::size_t>(infected) << " healthy\n";
  const auto repeated = elisa.repeated();
  std::cout << "Repeated wells averaged: " << repeated.size() << " plants";
  for (std::size_t i = 0; i < repeated.size(); ++i) {
    std::cout << (i == 0 ? ": " : ", ") << repeated[i]->plant_id << " (" << repeated[i]->wells
              << " wells, mean " << fmt("%.4g", repeated[i]->od405) << ")";
  }
  std::cout << "\n";
}

std::vector<std::string> csvRow(const core::DiagnosisComparisonRow& r) {
  return {r.plant_id,
          r.od405 ? fmt("%.6g", *r.od405) : "",
          r.truth ? (*r.truth ? "infected" : "healthy") : "",
          r.call,
          r.p_infected ? fmt("%.6g", *r.p_infected) : "",
          std::to_string(r.sessions),
          std::to_string(r.images)};
}

void printComparison(const core::DiagnosisComparison& c) {
  std::cout << "Per plant (all leaves and sampling days combined by mean log posterior):\n";
  const std::vector<std::string> head = {"plant_id",   "od405",    "truth", "call",
                                         "p_infected", "sessions", "images"};
  for (const auto& h : head) std::cout << pad(h, 11);
  std::cout << "\n";
  for (const auto& r : c.rows) {
    auto cells = csvRow(r);
    for (auto& cell : cells) std::cout << pad(cell.empty() ? "-" : cell, 11);
    std::cout << "\n";
  }
  std::cout << "Confusion matrix (ELISA truth against the call; uncertain calls apart): TP "
            << c.true_positive << " FP " << c.false_positive << " TN " << c.true_negative << " FN "
            << c.false_negative << "\n";
  std::cout << "Accuracy " << fmt("%.1f", 100 * c.accuracy()) << " % ("
            << c.true_positive + c.true_negative << " of " << c.decided() << "), sensitivity "
            << fmt("%.1f", 100 * c.sensitivity()) << " % (" << c.true_positive << " of "
            << c.true_positive + c.false_negative << "), specificity "
            << fmt("%.1f", 100 * c.specificity()) << " % (" << c.true_negative << " of "
            << c.true_negative + c.false_positive << ")\n";
  auto list = [](const char* what, const std::vector<std::string>& ids) {
    std::cout << what << ": " << ids.size() << (ids.empty() ? "" : " (" + joined(ids) + ")")
              << "\n";
  };
  list("Uncertain calls (within the margin of 0.5; to the ELISA, not into the matrix)",
       c.uncertain);
  list("Plants with an ELISA result but no call", c.without_call);
  list("Plants diagnosed but missing from the ELISA table", c.without_elisa);
}

}  // namespace

int runEvaluateDiagnosisCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "evaluate-diagnosis", kUsage,
                               {"elisa", "threshold", "model", "csv"}, {}, exit_code);
  if (!args) return exit_code;
  auto fail = [](const std::string& message) {
    std::cerr << "phenoarm-cli evaluate-diagnosis: " << message << "\n";
    return 2;
  };
  const auto elisa_path = args->value("elisa");
  if (!elisa_path) return fail(std::string("--elisa ELISA.csv is required\n") + kUsage);
  if (args->positional().empty())
    return fail(std::string("give sessions, folders of sessions or (with --model) leaf images\n") +
                kUsage);
  auto threshold = args->number("threshold", core::kDefaultElisaThreshold, 0.0, 10.0);
  if (!threshold) return fail(threshold.error().message);
  auto elisa = core::readElisaResults(*elisa_path);
  if (!elisa) return fail(elisa.error().message);

  std::optional<core::DiagnosisModel> model;
  if (auto path = args->value("model")) {
    auto loaded = core::loadDiagnosisModel(*path);
    if (!loaded) {
      return fail(loaded.error().message +
                  " (write a model with 'phenoarm-cli train --images DIR --out MODEL.json')");
    }
    model = std::move(*loaded);
  }

  std::vector<std::string> unused;
  CallSource source(model ? &*model : nullptr, unused);
  if (model) {
    auto inputs = collectDiagnosisInputs(args->positional(), model->classifier.classes);
    if (!inputs) return fail(inputs.error().message);
    for (const auto& dir : inputs->sessions) source.addSession(dir);
    for (const auto& img : inputs->images) source.addImage(img.file);
  } else {
    auto sessions = expandSessionDirs(args->positional());
    if (!sessions) {
      return fail(sessions.error().message + " (leaf image folders need --model MODEL.json)");
    }
    for (const auto& dir : *sessions) source.addSession(dir);
  }

  printElisa(*elisa, *elisa_path, *threshold);
  std::cout << "Diagnosis calls: "
            << (model ? "model " + *args->value("model") + " (nothing written)"
                      : std::string("the diagnosis blocks of results/traits.json"))
            << ", " << source.sessions() << " sessions, " << source.images()
            << " leaf images used\n";
  std::cout << "Not used: " << unused.size() << "\n";
  for (const auto& u : unused) std::cout << "  " << u << "\n";

  const core::SessionDiagnosisParams params;
  auto comparison = core::compareWithElisa(*elisa, source.collector().calls(params), *threshold);
  if (!comparison) return fail(comparison.error().message);
  printComparison(*comparison);

  if (auto csv = args->value("csv")) {
    std::ofstream out(*csv);
    std::vector<std::vector<std::string>> rows;
    for (const auto& r : comparison->rows) rows.push_back(csvRow(r));
    core::writeCsv(out, {"plant_id", "od405", "truth", "call", "p_infected", "sessions", "images"},
                   rows);
    out.close();
    if (!out) return fail("cannot write " + *csv + "; check the folder exists and is writable");
    std::cout << "Per-plant table written to " << *csv << "\n";
  }
  if (!unused.empty()) {
    std::cerr << "phenoarm-cli evaluate-diagnosis: " << unused.size()
              << " sessions or images could not be used (listed above)\n";
    return 1;
  }
  if (comparison->decided() == 0) {
    std::cerr << "phenoarm-cli evaluate-diagnosis: no plant has both an ELISA result and a "
                 "positive or negative call; check that the plant ids match\n";
    return 1;
  }
  return 0;
}

}  // namespace phenoarm::app
