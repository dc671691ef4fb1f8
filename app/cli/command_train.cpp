// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/diagnosis_cross_validation.h"
#include "app/cli/leaf_image_files.h"
#include "core/diagnosis.h"
#include "core/diagnosis_model_json.h"
#include "core/image_io.h"

namespace phenoarm::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: phenoarm-cli train --images DIR --out MODEL.json [--windows centre|along]\n"
    "                          [--window-px N] [--window-count N] [--grey-levels G]\n"
    "                          [--distances D1,D2,...] [--folds K]\n"
    "  Trains the leaf diagnosis (Gaussian naive Bayes on Haralick texture features) from DIR,\n"
    "  which holds healthy/ and infected/ with leaf images (PNG, JPEG, TIFF), e.g. written by\n"
    "  'phenoarm-cli simulate-leaves'. Each leaf is segmented, its texture windows cut and\n"
    "  their GLCM features computed; images without a usable leaf are skipped and listed.\n"
    "  Prints the images per class and the k-fold cross-validated accuracy, and writes the\n"
    "  versioned model file MODEL.json (for 'phenoarm-cli diagnose').\n"
    "  --windows       centre: the thesis's single square at the centre; along: windows along\n"
    "                  the leaf (default)\n"
    "  --window-px N   window side in pixels (default 96); --window-count N windows along (5)\n"
    "  --grey-levels G GLCM grey levels, 2..256 (default 32)\n"
    "  --distances     GLCM pixel distances (default 1,3)\n"
    "  --folds K       cross-validation folds (default 5). Images named PLANTID_*.png are kept\n"
    "                  in one fold per plant, so the accuracy is that on unseen plants.\n"
    "  Exit code 0, 2 on a usage or input error (message on stderr).\n";

const char* const kClasses[] = {"healthy", "infected"};

core::Result<std::vector<int>> parseDistances(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const int d = std::stoi(item, &used);
      if (used == item.size() && d >= 1 && d <= 64) {
        out.push_back(d);
        continue;
      }
    } catch (const std::exception&) {
    }
    return core::makeError(core::ErrorCode::InvalidInput,
                           "--distances takes pixel distances 1..64 separated by commas, e.g. 1,3; "
                           "not \"" + text + "\"");
  }
  if (out.empty())
    return core::makeError(core::ErrorCode::InvalidInput, "--distances is empty; e.g. 1,3");
  return out;
}

double pct(long a, long b) { return b > 0 ? 100.0 * static_cast<double>(a) / b : 0.0; }

/// Reads the texture options (see kUsage) into `params`.
core::Status readTextureOptions(const Args& args, core::DiagnosisParams& params) {
  const std::string layout = args.value("windows").value_or("along");
  if (layout == "centre" || layout == "center") {
    params.windows.layout = core::WindowLayout::Centre;
  } else if (layout == "along") {
    params.windows.layout = core::WindowLayout::AlongLeaf;
  } else {
    return core::makeError(core::ErrorCode::InvalidInput,
                           "--windows must be 'centre' or 'along', not '" + layout + "'");
  }
  auto side = args.integer("window-px", params.windows.side_px, 8, 4096);
  if (!side) return side.error();
  params.windows.side_px = static_cast<int>(*side);
  auto count = args.integer("window-count", params.windows.count, 1, 100);
  if (!count) return count.error();
  params.windows.count = static_cast<int>(*count);
  auto levels = args.integer("grey-levels", params.glcm.levels, 2, 256);
  if (!levels) return levels.error();
  params.glcm.levels = static_cast<int>(*levels);
  if (auto d = args.value("distances")) {
    auto distances = parseDistances(*d);
    if (!distances) return distances.error();
    params.glcm.distances = *distances;
  }
  return core::Ok{};
}

}  // namespace

int runTrainCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args = parseCommandArgs(
      argc, argv, "train", kUsage,
      {"images", "out", "windows", "window-px", "window-count", "grey-levels", "distances", "folds"},
      {}, exit_code);
  if (!args) return exit_code;
  auto fail = [](const std::string& message) {
    std::cerr << "phenoarm-cli train: " << message << "\n";
    return 2;
  };
  const auto images = args->value("images");
  const auto out = args->value("out");
  if (!images || !out) return fail(std::string("--images DIR and --out MODEL.json are required\n") + kUsage);
  if (!args->positional().empty())
    return fail("unexpected argument '" + args->positional().front() + "'");
  core::DiagnosisParams params;
  if (auto st = readTextureOptions(*args, params); !st) return fail(st.error().message);
  auto folds = args->integer("folds", 5, 2, 1000);
  if (!folds) return fail(folds.error().message);

  std::error_code ec;
  const fs::path dir = *images;
  if (!fs::is_directory(dir, ec))
    return fail(dir.string() + " is not a folder; give one with healthy/ and infected/ subfolders of leaf images");
  for (const char* cls : kClasses) {
    if (!fs::is_directory(dir / cls, ec)) {
      return fail(dir.string() + " has no " + cls + "/ subfolder; put the " + cls +
                  " leaf images there (phenoarm-cli simulate-leaves writes an example)");
    }
    if (listLeafImages(dir / cls).empty())
      return fail((dir / cls).string() + " holds no leaf images (PNG, JPEG or TIFF)");
  }

  // Features once per image; training and every fold reuse them.
  std::vector<LabelledLeaf> leaves;
  std::vector<std::string> skipped, feature_names;
  std::cout << "Training images in " << dir.string() << ":\n";
  for (int label = 0; label < 2; ++label) {
    const auto files = listLeafImages(dir / kClasses[label]);
    long used = 0, windows = 0;
    for (const auto& file : files) {
      auto img = core::readImage(file);
      if (!img) {
        skipped.push_back(file.string() + ": unreadable: " + img.error().message);
        continue;
      }
      auto texture = core::extractLeafTexture(*img, params);
      if (!texture) {
        skipped.push_back(file.string() + ": " + texture.error().message);
        continue;
      }
      if (feature_names.empty()) feature_names = texture->feature_names;
      windows += static_cast<long>(texture->features.size());
      leaves.push_back({file.filename().string(), plantIdOfImage(file), label,
                        std::move(texture->features)});
      ++used;
    }
    std::cout << "  " << kClasses[label] << ": " << files.size() << " images, " << used
              << " used, " << windows << " texture windows\n";
  }
  std::cout << "Skipped images: " << skipped.size() << "\n";
  for (const auto& s : skipped) std::cout << "  " << s << "\n";

  core::TrainingSet set;
  set.classes = {kClasses[0], kClasses[1]};
  set.feature_names = feature_names;
  for (const auto& l : leaves) {
    for (const auto& x : l.features) {
      set.x.push_back(x);
      set.y.push_back(l.label);
    }
    ++set.images;
  }
  auto model = core::trainDiagnosis(set, params, kClasses[1]);
  if (!model) return fail("cannot train: " + model.error().message + " (add usable leaf images)");
  std::cout << "Model: " << set.images << " images, " << set.x.size() << " windows, "
            << feature_names.size() << " features per window\n";

  auto cv = crossValidateDiagnosis(leaves, set.classes, feature_names, params, kClasses[1],
                                   static_cast<int>(*folds));
  if (!cv) {
    std::cout << "Cross-validation not possible: " << cv.error().message << "\n";
  } else {
    char line[256];
    std::snprintf(line, sizeof line,
                  "Cross-validation (%d folds, by %s): per image accuracy %.1f %% (%ld of %ld); "
                  "sensitivity %.1f %%, specificity %.1f %%\n",
                  cv->folds, cv->plants > 0 ? "plant" : "image", pct(cv->images_correct, cv->images), cv->images_correct, cv->images,
                  pct(cv->true_positive, cv->true_positive + cv->false_negative),
                  pct(cv->true_negative, cv->true_negative + cv->false_positive));
    std::cout << line;
    std::cout << "  confusion (truth -> call): infected->infected " << cv->true_positive
              << ", infected->healthy " << cv->false_negative << ", healthy->infected "
              << cv->false_positive << ", healthy->healthy " << cv->true_negative << "\n";
    if (cv->plants > 0) {
      std::snprintf(line, sizeof line, "  per plant accuracy %.1f %% (%ld of %ld)\n",
                    pct(cv->plants_correct, cv->plants), cv->plants_correct, cv->plants);
      std::cout << line;
    }
  }
  if (auto st = core::saveDiagnosisModel(*out, *model); !st) return fail(st.error().message);
  std::cout << "Model written to " << *out << " (schema version "
            << core::DiagnosisModel::kSchemaVersion << ")\n";
  return 0;
}

}  // namespace phenoarm::app
