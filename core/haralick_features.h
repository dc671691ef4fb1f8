// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/glcm.h"

namespace phenoarm::core {

/// Texture features of one co-occurrence matrix p(i, j) (normalised to sum 1 first), after
/// Haralick, Shanmugam and Dinstein, "Textural features for image classification", IEEE
/// SMC-3(6), 1973, with grey levels numbered 0..L-1 as in scikit-image (Haralick numbers them
/// 1..L, which moves sum_average up by 2 and changes nothing else). Logarithms are natural;
/// 0 log 0 = 0 (Haralick adds no epsilon). p_x is the row marginal, mu and sigma its mean and
/// standard deviation; p_{x+y}(k) sums p over i + j = k (k = 0..2L-2), p_{x-y}(k) over
/// |i - j| = k (k = 0..L-1).
struct HaralickFeatures {
  double asm_ = 0;           ///< f1 angular second moment, sum p^2 (scikit-image "ASM")
  double energy = 0;         ///< sqrt(ASM), scikit-image's "energy"
  double contrast = 0;       ///< f2, sum (i - j)^2 p (= sum k^2 p_{x-y}(k))
  double dissimilarity = 0;  ///< sum |i - j| p (not Haralick's; scikit-image has it)
  double homogeneity = 0;    ///< f5 inverse difference moment, sum p / (1 + (i - j)^2)
  /// f3, sum (i - mu_x)(j - mu_y) p / (sigma_x sigma_y); 1 when either sigma < 1e-15 (a
  /// flat window), the convention of scikit-image.
  double correlation = 0;
  double variance = 0;     ///< f4 sum of squares, sum (i - mu_x)^2 p
  double sum_average = 0;  ///< f6, sum k p_{x+y}(k)
  /// f7, sum (k - f6)^2 p_{x+y}(k): the paper prints f8 (sum entropy) in place of f6, a
  /// known misprint; we use f6 as most implementations do.
  double sum_variance = 0;
  double sum_entropy = 0;          ///< f8, -sum p_{x+y} log p_{x+y}
  double entropy = 0;              ///< f9, -sum p log p
  double difference_variance = 0;  ///< f10, the variance of p_{x-y} about its own mean
  double difference_entropy = 0;   ///< f11, -sum p_{x-y} log p_{x-y}

  /// The features in the order of haralickFeatureNames().
  std::vector<double> values() const;
};

/// Names of HaralickFeatures::values(), e.g. "contrast", "asm".
const std::vector<std::string>& haralickFeatureNames();

/// The features of matrix (distance index d, angle index a) of `glcm`. A matrix with no pairs
/// gives all zeros except correlation 1. Indices out of range are a bug (std::out_of_range).
HaralickFeatures haralickFeatures(const Glcm& glcm, std::size_t d, std::size_t a);

/// A texture descriptor: each feature averaged over the angles (Haralick's rotation-invariant
/// mean) for every distance in turn, names "<feature>_d<distance>" (e.g. "contrast_d1"); or,
/// with per_angle, every (distance, angle) matrix's features, names "<feature>_d<distance>_a<k>"
/// with k the angle index, for windows aligned with the leaf where direction means something
/// (streaks along the veins, contrast across them).
struct TextureDescriptor {
  std::vector<std::string> names;
  std::vector<double> values;
};

/// The descriptor of `glcm`.
TextureDescriptor textureDescriptor(const Glcm& glcm, bool per_angle = false);

/// The names textureDescriptor() gives for these distances and angle count.
std::vector<std::string> textureDescriptorNames(const std::vector<int>& distances,
                                                std::size_t angles, bool per_angle);

}  // namespace phenoarm::core
