// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnosis_model_json.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/file_io.h"

namespace phenoarm::core {
namespace {

constexpr const char* kKind = "phenoarm-leaf-diagnosis";

const char* layoutName(WindowLayout l) {
  return l == WindowLayout::Centre ? "centre" : "along_leaf";
}
const char* methodName(LeafSegmentationMethod m) {
  return m == LeafSegmentationMethod::HsvThreshold ? "hsv" : "excess_green_otsu";
}
const char* combineName(PosteriorCombination c) {
  return c == PosteriorCombination::MeanLogProbability ? "mean_log_probability"
                                                       : "mean_probability";
}

Error bad(const std::string& origin, const std::string& what) {
  return makeError(ErrorCode::InvalidInput,
                   "Diagnosis model " + origin + ": " + what + "; retrain or fix the file.");
}

}  // namespace

std::string diagnosisModelToJson(const DiagnosisModel& m) {
  nlohmann::ordered_json j;
  j["schema_version"] = DiagnosisModel::kSchemaVersion;
  j["kind"] = kKind;
  j["classifier"] = "gaussian_naive_bayes";
  j["classes"] = m.classifier.classes;
  j["positive_class"] = m.positive_class;
  j["feature_names"] = m.classifier.feature_names;
  j["prior"] = m.classifier.prior;
  j["class_count"] = m.classifier.class_count;
  j["mean"] = m.classifier.mean;
  j["variance"] = m.classifier.variance;
  j["epsilon"] = m.classifier.epsilon;
  j["training_images"] = m.training_images;
  j["temperature"] = m.temperature;
  const auto& p = m.params;
  nlohmann::ordered_json t;
  t["levels"] = p.glcm.levels;
  t["distances"] = p.glcm.distances;
  t["angles_rad"] = p.glcm.angles_rad;
  t["window_layout"] = layoutName(p.windows.layout);
  t["window_side_px"] = p.windows.side_px;
  t["window_count"] = p.windows.count;
  t["min_leaf_fraction"] = p.windows.min_leaf_fraction;
  t["combine_windows"] = combineName(p.combine_windows);
  t["normalise_brightness"] = p.normalise_brightness;
  t["per_angle_features"] = p.per_angle_features;
  t["colour_channel"] = colourChannelName(p.colour_channel);
  t["colour_statistics"] = p.colour_statistics;
  t["leaf_colour_anomaly"] = p.leaf_colour_anomaly;
  t["segmentation"] = {{"method", methodName(p.segmentation.method)},
                       {"min_exg", p.segmentation.min_exg},
                       {"max_exg", p.segmentation.max_exg},
                       {"min_brightness", p.segmentation.min_brightness},
                       {"hsv_low", p.segmentation.hsv_low},
                       {"hsv_high", p.segmentation.hsv_high},
                       {"open_px", p.segmentation.open_px},
                       {"close_px", p.segmentation.close_px},
                       {"fill_holes", p.segmentation.fill_holes},
                       {"min_area_fraction", p.segmentation.min_area_fraction},
                       {"split_at_edges", p.segmentation.split_at_edges},
                       {"edge_low", p.segmentation.edge_low},
                       {"edge_high", p.segmentation.edge_high},
                       {"edge_width_px", p.segmentation.edge_width_px}};
  j["texture"] = t;
  return j.dump(2) + "\n";
}

Result<DiagnosisModel> diagnosisModelFromJson(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return bad(origin, std::string("not JSON (") + e.what() + ")");
  }
  DiagnosisModel m;
  try {
    if (!j.is_object() || !j.contains("schema_version") ||
        !j["schema_version"].is_number_integer()) {
      return bad(origin, "no integer \"schema_version\"");
    }
    const int version = j["schema_version"].get<int>();
    if (version > DiagnosisModel::kSchemaVersion) {
      return makeError(ErrorCode::Unsupported,
                       "Diagnosis model " + origin + " has schema_version " +
                           std::to_string(version) +
                           ", written by a newer phenoarm; update phenoarm.");
    }
    if (version < 1) return bad(origin, "schema_version must be >= 1");
    if (j.value("kind", "") != kKind)
      return bad(origin, std::string("\"kind\" is not \"") + kKind + "\"");
    auto& c = m.classifier;
    c.classes = j.at("classes").get<std::vector<std::string>>();
    c.feature_names = j.at("feature_names").get<std::vector<std::string>>();
    c.prior = j.at("prior").get<std::vector<double>>();
    c.class_count = j.at("class_count").get<std::vector<long>>();
    c.mean = j.at("mean").get<std::vector<std::vector<double>>>();
    c.variance = j.at("variance").get<std::vector<std::vector<double>>>();
    c.epsilon = j.value("epsilon", 0.0);
    m.positive_class = j.at("positive_class").get<std::string>();
    m.training_images = j.value("training_images", 0L);
    // Added after schema 1 without a version bump: it changes how sure a call is, never the
    // call, so an older phenoarm that ignores it still calls the same.
    if (j.contains("temperature")) {
      if (!j["temperature"].is_number()) return bad(origin, "temperature must be a positive number");
      m.temperature = j["temperature"].get<double>();
    }
    const auto& t = j.at("texture");
    auto& p = m.params;
    p.glcm.levels = t.at("levels").get<int>();
    p.glcm.distances = t.at("distances").get<std::vector<int>>();
    p.glcm.angles_rad = t.at("angles_rad").get<std::vector<double>>();
    const std::string layout = t.at("window_layout").get<std::string>();
    if (layout != "centre" && layout != "along_leaf")
      return bad(origin, "unknown window_layout '" + layout + "'");
    p.windows.layout = layout == "centre" ? WindowLayout::Centre : WindowLayout::AlongLeaf;
    p.windows.side_px = t.at("window_side_px").get<int>();
    p.windows.count = t.at("window_count").get<int>();
    p.windows.min_leaf_fraction = t.at("min_leaf_fraction").get<double>();
    p.combine_windows = t.value("combine_windows", "mean_probability") == "mean_log_probability"
                            ? PosteriorCombination::MeanLogProbability
                            : PosteriorCombination::MeanProbability;
    p.normalise_brightness = t.at("normalise_brightness").get<bool>();
    p.per_angle_features = t.at("per_angle_features").get<bool>();
    // Added after schema 1 without a version bump: a file without it is grey-only (all
    // files before it were), and an older phenoarm reading a colour model rejects it by its
    // feature_names instead of misreading it.
    const std::string channel = t.value("colour_channel", "none");
    const auto parsed = colourChannelFromName(channel);
    if (!parsed) {
      return bad(origin, "unknown colour_channel '" + channel +
                             "' (none, greenness, hue, lab_a, lab_b, saturation)");
    }
    p.colour_channel = *parsed;
    p.colour_statistics = t.value("colour_statistics", false);
    // Added later, like colour_channel: a file without them reads as before they existed
    // (no whole-leaf features, the uncut leaf mask).
    p.leaf_colour_anomaly = t.value("leaf_colour_anomaly", false);
    const auto& s = t.at("segmentation");
    p.segmentation.method = s.at("method").get<std::string>() == "hsv"
                                ? LeafSegmentationMethod::HsvThreshold
                                : LeafSegmentationMethod::ExcessGreenOtsu;
    p.segmentation.min_exg = s.at("min_exg").get<double>();
    p.segmentation.max_exg = s.at("max_exg").get<double>();
    p.segmentation.min_brightness = s.at("min_brightness").get<int>();
    const auto lo = s.at("hsv_low").get<std::vector<int>>(),
               hi = s.at("hsv_high").get<std::vector<int>>();
    if (lo.size() != 3 || hi.size() != 3) return bad(origin, "hsv_low and hsv_high need 3 values");
    for (int k = 0; k < 3; ++k) {
      p.segmentation.hsv_low[k] = lo[k];
      p.segmentation.hsv_high[k] = hi[k];
    }
    p.segmentation.open_px = s.at("open_px").get<int>();
    p.segmentation.close_px = s.at("close_px").get<int>();
    p.segmentation.fill_holes = s.at("fill_holes").get<bool>();
    p.segmentation.min_area_fraction = s.at("min_area_fraction").get<double>();
    p.segmentation.split_at_edges = s.value("split_at_edges", false);
    p.segmentation.edge_low = s.value("edge_low", p.segmentation.edge_low);
    p.segmentation.edge_high = s.value("edge_high", p.segmentation.edge_high);
    p.segmentation.edge_width_px = s.value("edge_width_px", p.segmentation.edge_width_px);
  } catch (const nlohmann::json::exception& e) {
    return bad(origin, std::string("missing or mistyped field (") + e.what() + ")");
  }
  if (!(m.temperature > 0.0) || !std::isfinite(m.temperature))
    return bad(origin, "temperature must be a positive number");
  const auto& c = m.classifier;
  const std::size_t nc = c.classes.size(), nf = c.feature_names.size();
  if (nc < 2 || c.prior.size() != nc || c.class_count.size() != nc || c.mean.size() != nc ||
      c.variance.size() != nc) {
    return bad(origin, "classes, prior, class_count, mean and variance disagree in length");
  }
  for (std::size_t k = 0; k < nc; ++k) {
    if (c.mean[k].size() != nf || c.variance[k].size() != nf) {
      return bad(origin,
                 "mean/variance of class '" + c.classes[k] + "' do not have one value per feature");
    }
    if (!(c.prior[k] > 0.0))
      return bad(origin, "prior of class '" + c.classes[k] + "' is not positive");
    for (double v : c.variance[k]) {
      if (!(v > 0.0) || !std::isfinite(v))
        return bad(origin, "a variance is not positive and finite");
    }
  }
  if (std::find(c.classes.begin(), c.classes.end(), m.positive_class) == c.classes.end()) {
    return bad(origin, "positive_class '" + m.positive_class + "' is not one of the classes");
  }
  // The texture settings must produce exactly the stored feature columns.
  if (diagnosisFeatureNames(m.params) != c.feature_names) {
    return bad(origin,
               "feature_names do not match the texture settings (distances, angles, "
               "per_angle_features, colour_channel, colour_statistics, leaf_colour_anomaly)");
  }
  return m;
}

Status saveDiagnosisModel(const std::filesystem::path& path, const DiagnosisModel& model) {
  return writeFileAtomically(path, diagnosisModelToJson(model));
}

Result<DiagnosisModel> loadDiagnosisModel(const std::filesystem::path& path) {
  auto text = readWholeFile(path);
  if (!text) return text.error();
  return diagnosisModelFromJson(*text, path.string());
}

}  // namespace phenoarm::core
