// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/diagnosis_inputs.h"
#include "app/cli/leaf_image_files.h"
#include "core/diagnosis.h"
#include "core/diagnosis_model_json.h"
#include "core/session_diagnosis.h"

namespace phenoarm::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: phenoarm-cli diagnose --model MODEL.json IMAGE_DIR_OR_SESSION...\n"
    "  Diagnoses leaf images with a model written by 'phenoarm-cli train': per image the\n"
    "  posterior of each class (normalised, the texture windows combined) and the call.\n"
    "  A folder contributes its leaf images (PNG, JPEG, TIFF) and those of its subfolders named\n"
    "  after the model's classes (healthy/, infected/): these are labelled, and the accuracy\n"
    "  against the labels is printed.\n"
    "  Plants: images named PLANTID_*.png (the name up to the first '_', e.g.\n"
    "  P017_leaf2_day3.png is plant P017) are combined into one call per plant over all the\n"
    "  arguments (all its leaves and sampling days, each weighted equally, by the mean log\n"
    "  posterior); images whose name has no '_' get no plant call.\n"
    "  A folder without leaf images stands for the session folders inside it.\n"
    "  A session folder (with session.json) contributes the images 'image-leaves' recorded\n"
    "  (purpose \"diagnosis\"): they are combined into the plant's call the same way, and the\n"
    "  diagnosis block of its results/traits.json is written (infected_probability, call\n"
    "  positive/negative/uncertain - uncertain within 0.1 of 0.5 -, per_leaf).\n"
    "  Exit code 0; 1 when some images could not be diagnosed (each is listed with the\n"
    "  reason); 2 on a usage or input error (missing path, a folder without images, a\n"
    "  malformed model file).\n";

std::string fmt(const char* spec, double v) {
  char text[64];
  std::snprintf(text, sizeof text, spec, v);
  return text;
}

double pct(long a, long b) {
  return b > 0 ? 100.0 * static_cast<double>(a) / b : 0.0;
}

std::string posteriorText(const core::DiagnosisModel& model, const std::vector<double>& p) {
  std::string out;
  for (std::size_t c = 0; c < p.size(); ++c)
    out += "p(" + model.classifier.classes[c] + ")=" + fmt("%.4g", p[c]) + " ";
  return out;
}

/// The class a call names: the positive class, else the other one of a two-class model.
std::string callName(const core::DiagnosisModel& model, bool positive) {
  if (positive) return model.positive_class;
  for (const auto& c : model.classifier.classes)
    if (c != model.positive_class && model.classifier.classes.size() == 2) return c;
  return "not-" + model.positive_class;
}

/// Diagnoses each session's leaf images and writes its traits.json diagnosis block; prints
/// one line per image and one per session. Adds the undiagnosable images to `failed_images`;
/// returns how many sessions got no block.
long diagnoseSessions(const core::DiagnosisModel& model, const std::vector<fs::path>& sessions,
                      long& failed_images) {
  long failed = 0;
  const core::SessionDiagnosisParams params;
  for (const fs::path& dir : sessions) {
    auto d = core::diagnoseSession(dir, model, params);
    if (!d) {
      std::cout << dir.string() << "  not diagnosed: " << d.error().message << "\n";
      ++failed;
      continue;
    }
    for (const auto& leaf : d->per_leaf) {
      std::cout << (dir / leaf.file).string() << "  leaf "
                << (leaf.leaf_index ? std::to_string(*leaf.leaf_index) : std::string("?")) << "  ";
      if (leaf.probability) {
        std::cout << "p(" << model.positive_class << ")=" << fmt("%.4g", *leaf.probability)
                  << " call=" << core::diagnosisCall(leaf.probability, params.uncertain_margin)
                  << (leaf.leaf_colour_only ? "  (whole-leaf colour only: no texture window fits)"
                                            : "")
                  << "\n";
      } else {
        std::cout << "not diagnosed: " << leaf.error << "\n";
        ++failed_images;
      }
    }
    std::cout << "session " << dir.string() << "  infected_probability="
              << (d->infected_probability ? fmt("%.4g", *d->infected_probability) : "null")
              << " call=" << d->call << " images=" << d->leaves_diagnosed << " of "
              << d->per_leaf.size() << " (written to results/traits.json)\n";
  }
  return failed;
}

}  // namespace

int runDiagnoseCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(argc, argv, "diagnose", kUsage, {"model"}, {}, exit_code);
  if (!args) return exit_code;
  auto fail = [](const std::string& message) {
    std::cerr << "phenoarm-cli diagnose: " << message << "\n";
    return 2;
  };
  const auto model_path = args->value("model");
  if (!model_path) return fail(std::string("--model MODEL.json is required\n") + kUsage);
  if (args->positional().empty())
    return fail(std::string("give leaf images or folders\n") + kUsage);
  auto model = core::loadDiagnosisModel(*model_path);
  if (!model) {
    return fail(model.error().message +
                " (write a model with 'phenoarm-cli train --images DIR --out MODEL.json')");
  }
  const auto& classes = model->classifier.classes;
  const auto positive = static_cast<std::size_t>(
      std::find(classes.begin(), classes.end(), model->positive_class) - classes.begin());

  auto collected = collectDiagnosisInputs(args->positional(), classes);
  if (!collected) return fail(collected.error().message);
  const std::vector<DiagnosisImage>& inputs = collected->images;
  const std::vector<fs::path>& sessions = collected->sessions;

  long failed = 0, labelled = 0, correct = 0, tp = 0, fn = 0, fp = 0, tn = 0;
  std::map<std::string, std::vector<core::LeafDiagnosis>> by_plant;
  std::map<std::string, std::vector<int>> plant_labels;
  for (const auto& in : inputs) {
    auto leaf = diagnoseImageFile(*model, in.file);
    if (!leaf) {
      std::cout << in.file.string() << "  not diagnosed: " << leaf.error().message << "\n";
      ++failed;
      continue;
    }
    std::cout << in.file.string() << "  " << posteriorText(*model, leaf->posterior)
              << "call=" << callName(*model, leaf->positive)
              << " windows=" << leaf->window_posteriors.size()
              << (leaf->leaf_colour_only ? " (whole-leaf colour only)" : "");
    if (in.label >= 0) {
      const bool truth = static_cast<std::size_t>(in.label) == positive;
      std::cout << " truth=" << classes[static_cast<std::size_t>(in.label)];
      ++labelled;
      correct += leaf->positive == truth;
      (truth ? (leaf->positive ? tp : fn) : (leaf->positive ? fp : tn))++;
    }
    std::cout << "\n";
    if (const auto plant = plantIdOfImage(in.file); !plant.empty()) {
      leaf->texture = {};  // only the posteriors are combined
      by_plant[plant].push_back(std::move(*leaf));
      plant_labels[plant].push_back(in.label);
    }
  }

  long plants_labelled = 0, plants_correct = 0;
  if (!by_plant.empty()) std::cout << "Plants (leaves and days combined by mean log posterior):\n";
  for (const auto& [plant, leaves] : by_plant) {
    auto call = core::diagnosePlant(*model, leaves);
    if (!call) return fail(call.error().message);
    std::cout << "plant " << plant << "  " << posteriorText(*model, call->posterior)
              << "call=" << callName(*model, call->positive) << " images=" << call->leaves;
    // A plant's truth is known when all its images carry the same label.
    const auto& labels = plant_labels[plant];
    if (labels.front() >= 0 &&
        std::all_of(labels.begin(), labels.end(), [&](int l) { return l == labels.front(); })) {
      const bool truth = static_cast<std::size_t>(labels.front()) == positive;
      std::cout << " truth=" << classes[static_cast<std::size_t>(labels.front())];
      ++plants_labelled;
      plants_correct += call->positive == truth;
    }
    std::cout << "\n";
  }
  if (labelled > 0) {
    std::cout << "Accuracy per image: " << fmt("%.1f", pct(correct, labelled)) << " % (" << correct
              << " of " << labelled << "); sensitivity " << fmt("%.1f", pct(tp, tp + fn))
              << " %, specificity " << fmt("%.1f", pct(tn, tn + fp)) << " %\n";
  }
  if (plants_labelled > 0) {
    std::cout << "Accuracy per plant: " << fmt("%.1f", pct(plants_correct, plants_labelled))
              << " % (" << plants_correct << " of " << plants_labelled << ")\n";
  }
  const long sessions_failed = diagnoseSessions(*model, sessions, failed);
  if (failed > 0 || sessions_failed > 0) {
    std::cerr << "phenoarm-cli diagnose: " << failed << " images";
    if (sessions.empty())
      std::cerr << " of " << inputs.size();
    else
      std::cerr << " and " << sessions_failed << " of " << sessions.size() << " sessions";
    std::cerr << " could not be diagnosed (listed above)\n";
    return 1;
  }
  return 0;
}

}  // namespace phenoarm::app
