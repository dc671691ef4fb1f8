// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/gaussian_naive_bayes.h"
#include "core/glcm.h"
#include "core/image8.h"
#include "core/leaf_colour_anomaly.h"
#include "core/leaf_colour_channel.h"
#include "core/leaf_image_segmentation.h"
#include "core/result.h"
#include "core/texture_windows.h"

namespace phenoarm::core {

/// How several posteriors (windows of a leaf; leaves and days of a plant) become one.
enum class PosteriorCombination {
  /// Mean of the probabilities (soft voting): bounded influence of any one observation, so
  /// one odd window or leaf cannot outvote the rest; but a few clearly symptomatic windows
  /// near the leaf base are diluted by the healthy-looking rest of the leaf.
  MeanProbability,
  /// Mean of the log posteriors, renormalised (a geometric mean; a probability that
  /// underflowed is floored at 1e-300): each observation is evidence of equal weight, and a
  /// confident one counts fully. The default: on bench-diagnosis's simulated leaves (severity
  /// 0.05-1, half with symptoms only near the base) it was the better or equal rule for
  /// windows (per leaf 87 % against 77 %) and for plants (90 % against 80 % with the centre
  /// window, equal with windows along the leaf). Its risk is an over-confident outlier, which
  /// naive Bayes produces with correlated features; watch it on real data.
  MeanLogProbability,
};

/// Everything between a colour image and a feature vector. Stored in the model file, since
/// a model is only valid with the extraction it was trained with.
struct DiagnosisParams {
  /// With split_at_edges on: the 3D-rendered station images mostly show the target leaf
  /// merged in one green region with a blurred leaf behind or beside it. On bench-diagnosis's
  /// 3d renders (48 + 48 plants, 2 top leaves, 3 days, the odd plants held out), with the
  /// whole-leaf features and per-angle windows, the split raised the accuracy per image from
  /// 89.2 to 91.7 % (seed 1) and 87.8 to 89.9 % (seed 2), per plant from 91.7 to 95.8 % and
  /// 89.6 to 89.6 %. Model files without the key read with it off.
  LeafSegmentationParams segmentation = [] {
    LeafSegmentationParams s;
    s.split_at_edges = true;
    return s;
  }();
  TextureWindowParams windows;
  /// Levels, distances, angles; always symmetric and normalised. Distances 1 and 3 px (0.2
  /// and 0.6 mm at the sim's scale): 3 reaches across a streak's edge; bench-diagnosis had
  /// them ahead of 1 alone (the thesis's setting).
  GlcmParams glcm = [] {
    GlcmParams g;
    g.distances = {1, 3};
    return g;
  }();
  /// Scale each window's grey values so that their mean over the leaf is 128 before
  /// quantising. Removes the overall lighting gain (the sim's +-25 %, sun or flash changes in
  /// the station), which otherwise moves every grey-level feature; contrast relative to the
  /// mean, which the streaks make, is kept. The thesis used raw grey levels (false).
  bool normalise_brightness = true;
  /// Features of each direction separately instead of their mean (textureDescriptor's
  /// per_angle): windows are aligned with the leaf, so "across the veins" is one fixed angle.
  /// It was on while windows were the only features. With the whole-leaf features it is off,
  /// as in the thesis: 4 times fewer, strongly correlated window columns (54 against 210),
  /// which naive Bayes otherwise counts as that many independent votes against the 8
  /// whole-leaf ones. bench-diagnosis 3d, with the whole-leaf features and the edge split:
  /// per plant 97.9 against 95.8 % (seed 1) and 95.8 against 89.6 % (seed 2), per image 95.8
  /// against 91.7 % and 93.4 against 89.9 %.
  bool per_angle_features = false;
  /// A colour channel whose GLCM features (same levels, distances, angles, per_angle_features)
  /// follow the grey ones, named "<channel>:<grey name>", e.g. "greenness:contrast_d1_a0".
  /// The window's channel values become grey levels by colourWindowToGrey with
  /// colourChannelSpan. None: grey only (the thesis, and model files without the key).
  /// Hue by default: on bench-diagnosis's 3d renders (48 + 48 plants, 2 top leaves, 3 days,
  /// the odd plants held out) grey + hue called per plant 87.5 % right against grey-only's
  /// 81.2 % (per image 80.9 % against 76.4 %) with seed 1, 85.4 % against 75.0 % (81.9 %
  /// against 67.4 %) with seed 2 and, on seed 3 not used to choose channel or span, 83.3 %
  /// against 70.8 % (80.7 % against 67.4 %); on the flat renders 93.8 % against 89.6 % (per
  /// image 88.5 % against 89.2 %). Mild symptoms (severity < 0.25) stay mostly missed either
  /// way. Greenness, a*, b* and saturation were no better than grey on 3d. The hue does not
  /// change with the shading of a curved leaf, which grey does.
  ColourChannel colour_channel = ColourChannel::Hue;
  /// With a colour channel, also its mean and standard deviation over the window's leaf
  /// pixels in channel units ("<channel>:mean", "<channel>:std"): how pale the window is
  /// overall, which the median-centred GLCM does not see. Two columns next to the GLCM ones (208
  /// then): in bench-diagnosis they changed no call (nor did they help alone with grey); kept on as
  /// they cost nothing and carry the absolute colour a real camera's leaves may differ in.
  bool colour_statistics = true;
  /// With a colour channel, also leafColourAnomalyFeatures of the whole segmented leaf on
  /// that channel, the same values appended to every window of the leaf (so a leaf's
  /// combined posterior, the windows' mean log, counts them once). Mild mosaic's sparse dashes
  /// mostly miss the windows but not the whole leaf. On bench-diagnosis's 3d renders they
  /// alone raised the per-plant accuracy from 87.5 to 91.7 % (seed 1) and 85.4 to 89.6 %
  /// (seed 2); with the edge split and angle-averaged windows, to 97.9 and 95.8 % (mild plants,
  /// severity < 0.25: 40 to 80 %, 0 to 60 %), and on seeds 3 and 4, not used for any choice,
  /// from 83.3 to 97.9 % each (mild 0 to 80 %). Off: windows only (model files without the key).
  bool leaf_colour_anomaly = true;
  PosteriorCombination combine_windows = PosteriorCombination::MeanLogProbability;
};

/// The feature columns extractLeafTexture produces with `params`: the grey descriptor's names
/// (textureDescriptorNames), then the colour channel's, then its statistics.
std::vector<std::string> diagnosisFeatureNames(const DiagnosisParams& params);

/// The texture of one leaf image: one descriptor per window.
struct LeafTexture {
  LeafImageSegmentation segmentation;
  std::vector<TextureWindow> windows;  ///< in the order of `features`
  std::vector<std::string> feature_names;
  std::vector<std::vector<double>> features;  ///< [window][feature], diagnosisFeatureNames
};

/// Segments the leaf, cuts the windows and computes their Haralick descriptors (grey levels
/// quantised uniformly, pairs counted inside the leaf mask only), on the grey image and, with
/// params.colour_channel, on that channel, then the whole-leaf columns
/// (params.leaf_colour_anomaly). When the leaf cut by segmentation.split_at_edges is too
/// narrow for any window, the uncut mask is used instead. Fails as segmentLeafImage and
/// extractTextureWindows do.
Result<LeafTexture> extractLeafTexture(const Image8& rgb, const DiagnosisParams& params = {});

/// Combines posteriors (each over the same classes, summing to 1) by `rule`; the result sums
/// to 1. Fails with InvalidInput for no posteriors or posteriors of different lengths.
Result<std::vector<double>> combinePosteriors(const std::vector<std::vector<double>>& posteriors,
                                              PosteriorCombination rule);

/// A trained diagnosis: the classifier and the extraction it expects.
struct DiagnosisModel {
  static constexpr int kSchemaVersion = 1;
  GaussianNaiveBayes classifier;
  DiagnosisParams params;
  std::string positive_class = "infected";  ///< the class a positive call names
  long training_images = 0;
  /// Each leaf's combined posterior is tempered by this (applyTemperature) before it is
  /// reported or combined into the plant's, so the plant's probability, and its "uncertain"
  /// band, mean what they say. `train` fits it on the cross-validation folds' held-out
  /// plants (fitTemperature). 1: as the classifier gives it (model files without the key).
  double temperature = 1.0;
};

/// The call for one leaf image.
struct LeafDiagnosis {
  std::vector<double> posterior;  ///< per class of the model, windows combined, tempered
  std::vector<std::vector<double>> window_posteriors;  ///< as the classifier gives them
  double p_positive = 0;                               ///< posterior of the model's positive class
  bool positive = false;                               ///< p_positive > 0.5
  /// No texture window fits the leaf: the call is from the whole-leaf colour features alone
  /// (window_posteriors and texture.windows are empty).
  bool leaf_colour_only = false;
  LeafTexture texture;
};

/// Diagnoses one leaf image with `model`. A leaf too narrow for any texture window (a
/// seedling's narrow or rolled leaf) is called from the model's whole-leaf colour features
/// alone, the window features integrated out (GaussianNaiveBayes::logPosteriorOver), when the
/// model has them; else it fails as extractLeafTexture does.
Result<LeafDiagnosis> diagnoseLeaf(const DiagnosisModel& model, const Image8& rgb);

/// That call from the whole-leaf colour features alone, whether or not windows fit (the
/// benchmark measures it on every image). Fails with InvalidInput for a model without them.
Result<LeafDiagnosis> diagnoseLeafColourOnly(const DiagnosisModel& model, const Image8& rgb);

/// The per-plant call: the leaves' posteriors (all leaves of all sampling days, each
/// weighted equally) combined by `rule`.
struct PlantDiagnosis {
  std::vector<double> posterior;
  double p_positive = 0;
  bool positive = false;
  std::size_t leaves = 0;
};
Result<PlantDiagnosis> diagnosePlant(
    const DiagnosisModel& model, const std::vector<LeafDiagnosis>& leaves,
    PosteriorCombination rule = PosteriorCombination::MeanLogProbability);

/// Labelled texture samples for training: one row per window, labelled with its image's class.
struct TrainingSet {
  std::vector<std::string> classes;
  std::vector<std::string> feature_names;
  std::vector<std::vector<double>> x;
  std::vector<int> y;
  long images = 0;
  std::vector<std::string> skipped;  ///< images without a usable leaf, with the reason
};

/// Adds the windows of one image of class `label` to `set` (an image whose leaf is not found
/// goes to `skipped`, not an error).
void addTrainingImage(TrainingSet& set, const Image8& rgb, int label, const std::string& name,
                      const DiagnosisParams& params);

/// Trains from a folder with one subfolder per class ("healthy/", "infected/") holding PNG,
/// JPEG or TIFF leaf images; classes are the subfolder names, sorted. Fails with NotFound
/// for a missing folder, InvalidInput when fewer than two classes have images or the
/// positive class is not among them.
Result<DiagnosisModel> trainDiagnosisFromFolder(const std::filesystem::path& folder,
                                                const DiagnosisParams& params = {},
                                                const std::string& positive_class = "infected");

/// Fits the classifier to `set`.
Result<DiagnosisModel> trainDiagnosis(const TrainingSet& set, const DiagnosisParams& params,
                                      const std::string& positive_class = "infected");

}  // namespace phenoarm::core
