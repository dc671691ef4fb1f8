// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnosis.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/haralick_features.h"
#include "core/image_io.h"
#include "core/posterior_temperature.h"

namespace phenoarm::core {

namespace {

// The channel's names: every grey name prefixed "<channel>:".
std::vector<std::string> prefixed(const std::vector<std::string>& names, ColourChannel c) {
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(std::string(colourChannelName(c)) + ":" + n);
  return out;
}

// Mean and standard deviation of the window's channel values over its leaf pixels.
std::pair<double, double> leafMeanStd(const TextureWindow& w) {
  double sum = 0, sum2 = 0;
  long n = 0;
  for (std::size_t i = 0; i < w.channel.size(); ++i) {
    if (!w.mask.pixels[i]) continue;
    sum += w.channel[i];
    sum2 += static_cast<double>(w.channel[i]) * w.channel[i];
    ++n;
  }
  if (n == 0) return {0.0, 0.0};
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
}

// The Haralick descriptor of one window's grey values, pairs inside its leaf mask.
Result<std::vector<double>> windowDescriptor(const Image8& grey, const Image8& mask,
                                             const GlcmParams& glcm, bool per_angle) {
  auto levels = quantiseGrey(grey, glcm.levels);
  if (!levels) return levels.error();
  auto g = computeGlcm(*levels, glcm, &mask);
  if (!g) return g.error();
  return textureDescriptor(*g, per_angle).values;
}

}  // namespace

std::vector<std::string> diagnosisFeatureNames(const DiagnosisParams& params) {
  auto names = textureDescriptorNames(params.glcm.distances, params.glcm.angles_rad.size(),
                                      params.per_angle_features);
  const ColourChannel c = params.colour_channel;
  if (c == ColourChannel::None) return names;
  const auto colour = prefixed(names, c);
  names.insert(names.end(), colour.begin(), colour.end());
  if (params.colour_statistics) {
    names.push_back(std::string(colourChannelName(c)) + ":mean");
    names.push_back(std::string(colourChannelName(c)) + ":std");
  }
  if (params.leaf_colour_anomaly) {
    const auto leaf = leafColourAnomalyNames(c);
    names.insert(names.end(), leaf.begin(), leaf.end());
  }
  return names;
}

Result<LeafTexture> extractLeafTexture(const Image8& rgb, const DiagnosisParams& params) {
  auto seg = segmentLeafImage(rgb, params.segmentation);
  if (!seg) return seg.error();
  const ColourChannel channel = params.colour_channel;
  const std::vector<float> colour = computeColourChannel(rgb, channel);
  const std::vector<float>* chan = channel == ColourChannel::None ? nullptr : &colour;
  auto windows = extractTextureWindows(rgb, *seg, params.windows, chan);
  if (!windows && windows.error().code == ErrorCode::NotFound &&
      params.segmentation.split_at_edges) {
    // The target leaf alone is too narrow for a window: the uncut mask, as without the split
    // (its windows may then lie on the neighbouring leaf, of the same plant).
    LeafSegmentationParams uncut = params.segmentation;
    uncut.split_at_edges = false;
    auto whole = segmentLeafImage(rgb, uncut);
    if (whole) {
      auto more = extractTextureWindows(rgb, *whole, params.windows, chan);
      if (more) {
        seg = std::move(whole);
        windows = std::move(more);
      }
    }
  }
  if (!windows) return windows.error();
  GlcmParams glcm = params.glcm;
  glcm.symmetric = true;
  glcm.normalise = true;
  LeafTexture out;
  out.segmentation = std::move(seg.value());
  out.feature_names = diagnosisFeatureNames(params);
  std::vector<double> leaf_features;
  if (params.leaf_colour_anomaly && channel != ColourChannel::None) {
    auto f = leafColourAnomalyFeatures(colour, out.segmentation.mask, channel);
    if (!f) return f.error();
    leaf_features = std::move(f.value());
  }
  for (auto& w : windows.value()) {
    if (params.normalise_brightness) {
      double sum = 0;
      long n = 0;
      for (std::size_t i = 0; i < w.grey.pixels.size(); ++i) {
        if (w.mask.pixels[i]) {
          sum += w.grey.pixels[i];
          ++n;
        }
      }
      const double gain = n > 0 && sum > 0 ? 128.0 * n / sum : 1.0;
      for (auto& v : w.grey.pixels)
        v = static_cast<std::uint8_t>(std::min(255.0, std::round(v * gain)));
    }
    auto values = windowDescriptor(w.grey, w.mask, glcm, params.per_angle_features);
    if (!values) return values.error();
    if (channel != ColourChannel::None) {
      const Image8 grey = colourWindowToGrey(w.channel, w.mask, colourChannelSpan(channel));
      auto more = windowDescriptor(grey, w.mask, glcm, params.per_angle_features);
      if (!more) return more.error();
      values->insert(values->end(), more->begin(), more->end());
      if (params.colour_statistics) {
        const auto [mean, sd] = leafMeanStd(w);
        values->push_back(mean);
        values->push_back(sd);
      }
      values->insert(values->end(), leaf_features.begin(), leaf_features.end());
    }
    out.features.push_back(std::move(values.value()));
    out.windows.push_back(std::move(w));
  }
  return out;
}

Result<std::vector<double>> combinePosteriors(const std::vector<std::vector<double>>& posteriors,
                                              PosteriorCombination rule) {
  if (posteriors.empty()) {
    return makeError(ErrorCode::InvalidInput, "No posteriors to combine.");
  }
  const std::size_t n = posteriors.front().size();
  std::vector<double> acc(n, 0.0);
  for (const auto& p : posteriors) {
    if (p.size() != n) {
      return makeError(ErrorCode::InvalidInput,
                       "Posteriors to combine have different class counts.");
    }
    for (std::size_t c = 0; c < n; ++c) {
      // log of a probability that underflowed to 0 is floored so one window cannot give -inf.
      acc[c] +=
          rule == PosteriorCombination::MeanProbability ? p[c] : std::log(std::max(p[c], 1e-300));
    }
  }
  for (double& v : acc) v /= static_cast<double>(posteriors.size());
  if (rule == PosteriorCombination::MeanLogProbability) {
    const double top = *std::max_element(acc.begin(), acc.end());
    for (double& v : acc) v = std::exp(v - top);
  }
  double sum = 0.0;
  for (double v : acc) sum += v;
  for (double& v : acc) v /= sum;
  return acc;
}

namespace {

std::size_t positiveIndex(const DiagnosisModel& model) {
  const auto& cls = model.classifier.classes;
  return static_cast<std::size_t>(std::find(cls.begin(), cls.end(), model.positive_class) -
                                  cls.begin());
}

}  // namespace

Result<LeafDiagnosis> diagnoseLeafColourOnly(const DiagnosisModel& model, const Image8& rgb) {
  const DiagnosisParams& params = model.params;
  const ColourChannel channel = params.colour_channel;
  // The model's columns of the whole-leaf colour features, all of them or none.
  std::vector<std::size_t> columns;
  const std::vector<std::string> wanted =
      params.leaf_colour_anomaly && channel != ColourChannel::None ? leafColourAnomalyNames(channel)
                                                                   : std::vector<std::string>{};
  const auto& names = model.classifier.feature_names;
  for (const std::string& n : wanted) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it != names.end()) columns.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  if (columns.empty() || columns.size() != wanted.size()) {
    return makeError(ErrorCode::InvalidInput,
                     "The model has no whole-leaf colour features (train it with "
                     "--leaf-features) to call a leaf without texture windows.");
  }
  auto seg = segmentLeafImage(rgb, params.segmentation);
  if (!seg) return seg.error();
  const std::vector<float> colour = computeColourChannel(rgb, channel);
  auto values = leafColourAnomalyFeatures(colour, seg->mask, channel);
  if (!values) return values.error();
  std::vector<double> posterior = model.classifier.logPosteriorOver(columns, *values);
  for (double& v : posterior) v = std::exp(v);
  LeafDiagnosis out;
  out.posterior = applyTemperature(posterior, model.temperature);
  const std::size_t pos = positiveIndex(model);
  out.p_positive = pos < out.posterior.size() ? out.posterior[pos] : 0.0;
  out.positive = out.p_positive > 0.5;
  out.leaf_colour_only = true;
  out.texture.segmentation = std::move(seg.value());
  out.texture.feature_names = model.classifier.feature_names;
  return out;
}

Result<LeafDiagnosis> diagnoseLeaf(const DiagnosisModel& model, const Image8& rgb) {
  auto texture = extractLeafTexture(rgb, model.params);
  if (!texture && texture.error().code == ErrorCode::NotFound) {
    // No window fits (or no leaf at all, which the fallback finds too: the first error).
    auto colour_only = diagnoseLeafColourOnly(model, rgb);
    if (colour_only) return colour_only;
  }
  if (!texture) return texture.error();
  if (texture->feature_names != model.classifier.feature_names) {
    return makeError(ErrorCode::InvalidInput,
                     "The model's feature names differ from what its texture settings produce; "
                     "retrain the model.");
  }
  LeafDiagnosis out;
  for (const auto& f : texture->features)
    out.window_posteriors.push_back(model.classifier.posterior(f));
  auto combined = combinePosteriors(out.window_posteriors, model.params.combine_windows);
  if (!combined) return combined.error();
  out.posterior = applyTemperature(combined.value(), model.temperature);
  const std::size_t pos = positiveIndex(model);
  out.p_positive = pos < out.posterior.size() ? out.posterior[pos] : 0.0;
  out.positive = out.p_positive > 0.5;
  out.texture = std::move(texture.value());
  return out;
}

Result<PlantDiagnosis> diagnosePlant(const DiagnosisModel& model,
                                     const std::vector<LeafDiagnosis>& leaves,
                                     PosteriorCombination rule) {
  if (leaves.empty()) {
    return makeError(ErrorCode::InvalidInput,
                     "A plant diagnosis needs at least one diagnosed leaf.");
  }
  std::vector<std::vector<double>> posteriors;
  for (const auto& l : leaves) posteriors.push_back(l.posterior);
  auto combined = combinePosteriors(posteriors, rule);
  if (!combined) return combined.error();
  PlantDiagnosis out;
  out.posterior = std::move(combined.value());
  const std::size_t pos = positiveIndex(model);
  out.p_positive = pos < out.posterior.size() ? out.posterior[pos] : 0.0;
  out.positive = out.p_positive > 0.5;
  out.leaves = leaves.size();
  return out;
}

void addTrainingImage(TrainingSet& set, const Image8& rgb, int label, const std::string& name,
                      const DiagnosisParams& params) {
  auto texture = extractLeafTexture(rgb, params);
  if (!texture) {
    set.skipped.push_back(name + ": " + texture.error().message);
    return;
  }
  if (set.feature_names.empty()) set.feature_names = texture->feature_names;
  for (auto& f : texture->features) {
    set.x.push_back(std::move(f));
    set.y.push_back(label);
  }
  ++set.images;
}

Result<DiagnosisModel> trainDiagnosis(const TrainingSet& set, const DiagnosisParams& params,
                                      const std::string& positive_class) {
  if (std::find(set.classes.begin(), set.classes.end(), positive_class) == set.classes.end()) {
    return makeError(ErrorCode::InvalidInput, "The positive class '" + positive_class +
                                                  "' is not among the training classes.");
  }
  auto gnb = fitGaussianNaiveBayes(set.x, set.y, set.classes, set.feature_names);
  if (!gnb) return gnb.error();
  DiagnosisModel model;
  model.classifier = std::move(gnb.value());
  model.params = params;
  model.positive_class = positive_class;
  model.training_images = set.images;
  return model;
}

Result<DiagnosisModel> trainDiagnosisFromFolder(const std::filesystem::path& folder,
                                                const DiagnosisParams& params,
                                                const std::string& positive_class) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return makeError(ErrorCode::NotFound, "Training folder " + folder.string() +
                                              " does not exist; give a folder with one subfolder "
                                              "per class (healthy/, infected/).");
  }
  TrainingSet set;
  std::vector<fs::path> class_dirs;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.is_directory()) class_dirs.push_back(e.path());
  }
  std::sort(class_dirs.begin(), class_dirs.end());
  for (const auto& dir : class_dirs) {
    std::vector<fs::path> images;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff") {
        images.push_back(e.path());
      }
    }
    if (images.empty()) continue;
    std::sort(images.begin(), images.end());
    const int label = static_cast<int>(set.classes.size());
    set.classes.push_back(dir.filename().string());
    for (const auto& p : images) {
      auto img = readImage(p);
      if (!img) {
        set.skipped.push_back(img.error().message);
        continue;
      }
      addTrainingImage(set, *img, label, p.string(), params);
    }
  }
  if (set.classes.size() < 2) {
    return makeError(
        ErrorCode::InvalidInput,
        "Training folder " + folder.string() + " needs at least two class subfolders with images.");
  }
  return trainDiagnosis(set, params, positive_class);
}

}  // namespace phenoarm::core
