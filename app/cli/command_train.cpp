// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/leaf_image_files.h"
#include "app/cli/session_dirs.h"
#include "core/diagnosis.h"
#include "core/diagnosis_cross_validation.h"
#include "core/diagnosis_model_json.h"
#include "core/elisa_results.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/leaf_colour_channel.h"
#include "core/posterior_temperature.h"
#include "core/truth.h"

namespace phenoarm::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: phenoarm-cli train --images DIR --out MODEL.json [OPTIONS]\n"
    "       phenoarm-cli train --sessions SESSION_DIR... --labels ELISA.csv|truth\n"
    "                          [--threshold OD] --out MODEL.json [OPTIONS]\n"
    "  options: [--windows centre|along] [--window-px N] [--window-count N] [--grey-levels G]\n"
    "           [--distances D1,D2,...] [--channel none|greenness|hue|lab_a|lab_b|saturation]\n"
    "           [--leaf-features anomaly|none] [--split-leaves on|off] [--angles each|mean]\n"
    "           [--folds K]\n"
    "  Trains the leaf diagnosis (Gaussian naive Bayes on Haralick texture features) from DIR,\n"
    "  which holds healthy/ and infected/ with leaf images (PNG, JPEG, TIFF), e.g. written by\n"
    "  'phenoarm-cli simulate-leaves', or from sessions (or folders of them):\n"
    "  --sessions      the leaf images 'phenoarm-cli image-leaves' recorded in each session\n"
    "                  (purpose \"diagnosis\"), labelled by the session's plant (session.json)\n"
    "  --labels        ELISA.csv: the plate reader's OD405 table (plant id and OD405 columns,\n"
    "                  as 'phenoarm-cli evaluate-diagnosis --elisa' reads it; repeated wells\n"
    "                  averaged), infected at or above --threshold (default 0.20), or a\n"
    "                  plant_id,infected CSV; truth: simulated sessions' truth/truth.json.\n"
    "                  Sessions without images or without a label are skipped and listed.\n"
    "  Each leaf is segmented, its texture windows cut and their GLCM features computed;\n"
    "  images without a usable leaf are skipped and listed.\n"
    "  Prints the images per class and the k-fold cross-validated accuracy, and writes the\n"
    "  versioned model file MODEL.json (for 'phenoarm-cli diagnose').\n"
    "  --windows       centre: the thesis's single square at the centre; along: windows along\n"
    "                  the leaf (default)\n"
    "  --window-px N   window side in pixels (default 48); --window-count N windows along (5)\n"
    "  --grey-levels G GLCM grey levels, 2..256 (default 32)\n"
    "  --distances     GLCM pixel distances (default 1,3)\n"
    "  --channel C     also the GLCM features, mean and std of colour channel C (greenness\n"
    "                  g/(r+g+b), HSV hue or saturation, CIELAB a* or b*), where the mosaic's\n"
    "                  chlorotic streaks show better than in grey (default hue, the best\n"
    "                  on simulated leaves); none: grey only (the thesis)\n"
    "  --leaf-features anomaly: also features of the whole leaf on the colour channel (the\n"
    "                  share of pixels paler than the leaf about them, its upper percentiles),\n"
    "                  which catch sparse mild streaks that windows miss (default); none: off\n"
    "  --split-leaves  on: cut the leaf mask along sharp edges, so that a blurred leaf behind\n"
    "                  or beside the target leaf is left out (default); off: the plain mask\n"
    "  --angles        each: GLCM features per direction; mean: averaged over directions\n"
    "                  (default: fewer, less correlated columns)\n"
    "  --folds K       cross-validation folds (default 5). Images named PLANTID_*.png, and the\n"
    "                  sessions of one plant, are kept in one fold per plant, so the accuracy is\n"
    "                  that on unseen plants. The held-out calls also calibrate the\n"
    "                  probabilities: a temperature (stored in the model) that makes a call\n"
    "                  of 0.8 right about 80 % of the time; the calls themselves stay the same.\n"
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
  if (auto c = args.value("channel")) {
    const auto channel = core::colourChannelFromName(*c);
    if (!channel) {
      return core::makeError(
          core::ErrorCode::InvalidInput,
          "--channel must be none, greenness, hue, lab_a, lab_b or saturation, not '" + *c + "'");
    }
    params.colour_channel = *channel;
  }
  if (auto f = args.value("leaf-features")) {
    if (*f != "anomaly" && *f != "none") {
      return core::makeError(core::ErrorCode::InvalidInput,
                             "--leaf-features must be 'anomaly' or 'none', not '" + *f + "'");
    }
    params.leaf_colour_anomaly = *f == "anomaly";
  }
  if (auto sl = args.value("split-leaves")) {
    if (*sl != "on" && *sl != "off") {
      return core::makeError(core::ErrorCode::InvalidInput,
                             "--split-leaves must be 'on' or 'off', not '" + *sl + "'");
    }
    params.segmentation.split_at_edges = *sl == "on";
  }
  if (auto a = args.value("angles")) {
    if (*a != "each" && *a != "mean") {
      return core::makeError(core::ErrorCode::InvalidInput,
                             "--angles must be 'each' or 'mean', not '" + *a + "'");
    }
    params.per_angle_features = *a == "each";
  }
  if (params.colour_channel == core::ColourChannel::None) {
    // Whole-leaf features are of the colour channel: grey only has none.
    if (args.value("leaf-features") == std::optional<std::string>("anomaly")) {
      return core::makeError(core::ErrorCode::InvalidInput,
                             "--leaf-features anomaly needs a colour channel: give --channel "
                             "(e.g. hue) or --leaf-features none");
    }
    params.leaf_colour_anomaly = false;
  }
  if (auto d = args.value("distances")) {
    auto distances = parseDistances(*d);
    if (!distances) return distances.error();
    params.glcm.distances = *distances;
  }
  return core::Ok{};
}

/// One training image, its plant (the cross-validation group; "" for none) and class.
struct TrainingImage {
  fs::path file;
  std::string name;  ///< unique, for messages and as the group of an image without plant
  std::string plant;
  int label = 0;
};

/// The images of DIR/healthy and DIR/infected; the plant from the file name (PLANTID_*).
core::Result<std::vector<TrainingImage>> imagesFromFolder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return core::makeError(core::ErrorCode::NotFound,
                           dir.string() +
                               " is not a folder; give one with healthy/ and infected/ "
                               "subfolders of leaf images");
  }
  std::vector<TrainingImage> out;
  for (int label = 0; label < 2; ++label) {
    const char* cls = kClasses[label];
    if (!fs::is_directory(dir / cls, ec)) {
      return core::makeError(
          core::ErrorCode::InvalidInput,
          dir.string() + " has no " + cls + "/ subfolder; put the " + cls +
              " leaf images there (phenoarm-cli simulate-leaves writes an example)");
    }
    const auto files = listLeafImages(dir / cls);
    if (files.empty()) {
      return core::makeError(core::ErrorCode::InvalidInput,
                             (dir / cls).string() + " holds no leaf images (PNG, JPEG or TIFF)");
    }
    for (const auto& f : files) out.push_back({f, f.filename().string(), plantIdOfImage(f), label});
  }
  return out;
}

/// Where the sessions' labels come from: a labels file (plant id -> infected) or, when
/// empty, each session's truth/truth.json.
using SessionLabels = std::optional<core::InfectionLabels>;

/// The diagnosis images of each session labelled by its plant; sessions that cannot be used
/// go to `skipped` with the reason.
std::vector<TrainingImage> imagesFromSessions(const std::vector<fs::path>& sessions,
                                              const SessionLabels& labels,
                                              const std::string& labels_name,
                                              std::vector<std::string>& skipped) {
  std::vector<TrainingImage> out;
  for (const fs::path& dir : sessions) {
    auto session = sessionLeafImages(dir);
    if (!session) {
      skipped.push_back(dir.string() + ": " + session.error().message);
      continue;
    }
    if (session->files.empty()) {
      skipped.push_back(dir.string() +
                        ": no leaf images (purpose \"diagnosis\"); image the leaves "
                        "with 'phenoarm-cli image-leaves' or leave the session out");
      continue;
    }
    std::optional<bool> infected;
    if (labels) {
      const auto it = labels->find(session->plant_id);
      if (it != labels->end())
        infected = it->second;
      else
        skipped.push_back(dir.string() + ": plant " + session->plant_id + " is not in " +
                          labels_name + "; add its result or leave the session out");
    } else {
      auto truth = core::readTruth(dir);
      if (truth && truth->infected)
        infected = truth->infected;
      else
        skipped.push_back(dir.string() + ": " +
                          (truth ? "truth/truth.json does not say whether the plant is infected"
                                 : truth.error().message) +
                          " (--labels truth is for simulated sessions; give an ELISA table)");
    }
    if (!infected) continue;
    for (const auto& f : session->files) {
      out.push_back({f, session->session_id + "/" + f.filename().string(), session->plant_id,
                     *infected ? 1 : 0});
    }
  }
  return out;
}

}  // namespace

int runTrainCommand(int argc, char** argv) {
  int exit_code = 0;
  auto args =
      parseCommandArgs(argc, argv, "train", kUsage,
                       {"images", "sessions", "labels", "threshold", "out", "windows", "window-px",
                        "window-count", "grey-levels", "distances", "channel", "leaf-features",
                        "split-leaves", "angles", "folds"},
                       {}, exit_code);
  if (!args) return exit_code;
  auto fail = [](const std::string& message) {
    std::cerr << "phenoarm-cli train: " << message << "\n";
    return 2;
  };
  const auto images = args->value("images");
  const auto out = args->value("out");
  const bool from_sessions = args->has("sessions");
  if (images && from_sessions)
    return fail("give either --images DIR or --sessions SESSION_DIR..., not both");
  if ((!images && !from_sessions) || !out) {
    return fail(std::string("--images DIR (or --sessions SESSION_DIR... --labels ELISA.csv) and "
                            "--out MODEL.json are required\n") +
                kUsage);
  }
  if (images && !args->positional().empty())
    return fail("unexpected argument '" + args->positional().front() + "'");
  if (images && (args->has("labels") || args->has("threshold")))
    return fail(
        "--labels and --threshold go with --sessions; --images takes its labels from the "
        "healthy/ and infected/ subfolders");
  core::DiagnosisParams params;
  if (auto st = readTextureOptions(*args, params); !st) return fail(st.error().message);
  auto folds = args->integer("folds", 5, 2, 1000);
  if (!folds) return fail(folds.error().message);

  std::vector<TrainingImage> inputs;
  std::vector<std::string> skipped, feature_names;
  if (images) {
    auto found = imagesFromFolder(*images);
    if (!found) return fail(found.error().message);
    inputs = std::move(*found);
    std::cout << "Training images in " << *images << ":\n";
  } else {
    const auto labels_arg = args->value("labels");
    if (!labels_arg) {
      return fail(
          "--sessions needs --labels ELISA.csv (the plate reader's OD405 table) or "
          "--labels truth (simulated sessions)");
    }
    auto threshold = args->number("threshold", core::kDefaultElisaThreshold, 0.0, 10.0);
    if (!threshold) return fail(threshold.error().message);
    SessionLabels labels;
    std::string labels_source = "truth/truth.json";
    if (*labels_arg == "truth" && args->has("threshold"))
      return fail("--threshold applies to an ELISA OD405 table, not to --labels truth");
    if (*labels_arg != "truth") {
      auto text = core::readWholeFile(*labels_arg);
      if (!text) return fail(text.error().message + " (--labels takes an ELISA CSV or 'truth')");
      if (core::looksLikeElisaTable(*text)) {
        auto elisa = core::parseElisaResults(*text, *labels_arg);
        if (!elisa) return fail(elisa.error().message);
        labels = core::elisaLabels(*elisa, *threshold);
        char od[160];
        std::snprintf(od, sizeof od,
                      " (%zu wells of %zu plants, %zu with repeated wells averaged; OD405 at or "
                      "above %.3f: infected)",
                      elisa->wells, elisa->plants.size(), elisa->repeated().size(), *threshold);
        labels_source = *labels_arg + od;
      } else {
        auto parsed = core::parseInfectionLabels(*text, *labels_arg);
        if (!parsed) return fail(parsed.error().message);
        labels = std::move(*parsed);
        labels_source = *labels_arg;
      }
    }
    std::vector<std::string> names = {*args->value("sessions")};
    names.insert(names.end(), args->positional().begin(), args->positional().end());
    auto sessions = expandSessionDirs(names);
    if (!sessions) return fail(sessions.error().message);
    std::vector<std::string> skipped_sessions;
    inputs = imagesFromSessions(*sessions, labels, *labels_arg, skipped_sessions);
    std::cout << "Training sessions: " << sessions->size() << ", labels from " << labels_source
              << "; skipped sessions: " << skipped_sessions.size() << "\n";
    for (const auto& s : skipped_sessions) std::cout << "  " << s << "\n";
    if (inputs.empty()) return fail("no session has both leaf images and a label (listed above)");
  }

  // Features once per image; training and every fold reuse them.
  std::vector<core::LabelledLeaf> leaves;
  for (int label = 0; label < 2; ++label) {
    long count = 0, used = 0, windows = 0;
    for (const auto& in : inputs) {
      if (in.label != label) continue;
      ++count;
      auto img = core::readImage(in.file);
      if (!img) {
        skipped.push_back(in.file.string() + ": unreadable: " + img.error().message);
        continue;
      }
      auto texture = core::extractLeafTexture(*img, params);
      if (!texture) {
        skipped.push_back(in.file.string() + ": " + texture.error().message);
        continue;
      }
      if (feature_names.empty()) feature_names = texture->feature_names;
      windows += static_cast<long>(texture->features.size());
      leaves.push_back({in.name, in.plant, label, std::move(texture->features)});
      ++used;
    }
    std::cout << "  " << kClasses[label] << ": " << count << " images, " << used << " used, "
              << windows << " texture windows\n";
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

  auto cv = core::crossValidateDiagnosis(leaves, set.classes, feature_names, params, kClasses[1],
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
    auto fit = core::fitTemperature(cv->log_odds, cv->truth_positive);
    if (!fit) {
      std::cout << "Probabilities not calibrated (temperature 1): " << fit.error().message << "\n";
    } else {
      model->temperature = fit->temperature;
      std::snprintf(line, sizeof line,
                    "Calibration: temperature %.3g fitted on the %ld held-out %s calls (mean log "
                    "loss %.3f -> %.3f)\n",
                    fit->temperature, fit->calls, cv->plants > 0 ? "plant" : "image",
                    fit->log_loss_before, fit->log_loss_after);
      std::cout << line;
    }
  }
  if (auto st = core::saveDiagnosisModel(*out, *model); !st) return fail(st.error().message);
  std::cout << "Model written to " << *out << " (schema version "
            << core::DiagnosisModel::kSchemaVersion << ")\n";
  return 0;
}

}  // namespace phenoarm::app
