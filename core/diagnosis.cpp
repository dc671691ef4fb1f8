// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/diagnosis.h"

#include <algorithm>
#include <cmath>

#include "core/haralick_features.h"
#include "core/image_io.h"

namespace phenoarm::core {

Result<LeafTexture> extractLeafTexture(const Image8& rgb, const DiagnosisParams& params) {
  auto seg = segmentLeafImage(rgb, params.segmentation);
  if (!seg) return seg.error();
  auto windows = extractTextureWindows(rgb, *seg, params.windows);
  if (!windows) return windows.error();
  GlcmParams glcm = params.glcm;
  glcm.symmetric = true;
  glcm.normalise = true;
  LeafTexture out;
  out.segmentation = std::move(seg.value());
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
    auto levels = quantiseGrey(w.grey, glcm.levels);
    if (!levels) return levels.error();
    auto g = computeGlcm(*levels, glcm, &w.mask);
    if (!g) return g.error();
    auto desc = textureDescriptor(*g, params.per_angle_features);
    if (out.feature_names.empty()) out.feature_names = desc.names;
    out.features.push_back(std::move(desc.values));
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

Result<LeafDiagnosis> diagnoseLeaf(const DiagnosisModel& model, const Image8& rgb) {
  auto texture = extractLeafTexture(rgb, model.params);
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
  out.posterior = std::move(combined.value());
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
