// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/haralick_features.h"

#include <cmath>
#include <stdexcept>

namespace phenoarm::core {
namespace {

double xlogx(double p) {
  return p > 0.0 ? p * std::log(p) : 0.0;
}

}  // namespace

std::vector<double> HaralickFeatures::values() const {
  return {asm_,
          energy,
          contrast,
          dissimilarity,
          homogeneity,
          correlation,
          variance,
          sum_average,
          sum_variance,
          sum_entropy,
          entropy,
          difference_variance,
          difference_entropy};
}

const std::vector<std::string>& haralickFeatureNames() {
  static const std::vector<std::string> names{"asm",
                                              "energy",
                                              "contrast",
                                              "dissimilarity",
                                              "homogeneity",
                                              "correlation",
                                              "variance",
                                              "sum_average",
                                              "sum_variance",
                                              "sum_entropy",
                                              "entropy",
                                              "difference_variance",
                                              "difference_entropy"};
  return names;
}

HaralickFeatures haralickFeatures(const Glcm& glcm, std::size_t d, std::size_t a) {
  if (d >= glcm.distances.size() || a >= glcm.angles_rad.size()) {
    throw std::out_of_range("haralickFeatures: matrix index out of range");
  }
  const int L = glcm.levels;
  const double* raw = &glcm.p[glcm.offset(d, a)];
  double total = 0.0;
  for (int k = 0; k < L * L; ++k) total += raw[k];

  HaralickFeatures f;
  if (total <= 0.0) {
    f.correlation = 1.0;
    return f;
  }
  std::vector<double> P(raw, raw + static_cast<std::size_t>(L) * L);
  for (auto& v : P) v /= total;

  std::vector<double> px(L, 0.0), py(L, 0.0), psum(2 * L - 1, 0.0), pdiff(L, 0.0);
  for (int i = 0; i < L; ++i) {
    for (int j = 0; j < L; ++j) {
      const double p = P[static_cast<std::size_t>(i) * L + j];
      px[i] += p;
      py[j] += p;
      psum[i + j] += p;
      pdiff[std::abs(i - j)] += p;
      const double diff = i - j;
      f.asm_ += p * p;
      f.contrast += diff * diff * p;
      f.dissimilarity += std::abs(diff) * p;
      f.homogeneity += p / (1.0 + diff * diff);
      f.entropy -= xlogx(p);
    }
  }
  f.energy = std::sqrt(f.asm_);

  double mu_x = 0.0, mu_y = 0.0;
  for (int i = 0; i < L; ++i) {
    mu_x += i * px[i];
    mu_y += i * py[i];
  }
  // Centred sums, as scikit-image computes them, so the two agree to rounding.
  double var_x = 0.0, var_y = 0.0, cov = 0.0;
  for (int i = 0; i < L; ++i) {
    for (int j = 0; j < L; ++j) {
      const double p = P[static_cast<std::size_t>(i) * L + j];
      var_x += (i - mu_x) * (i - mu_x) * p;
      var_y += (j - mu_y) * (j - mu_y) * p;
      cov += (i - mu_x) * (j - mu_y) * p;
    }
  }
  f.variance = var_x;
  const double sx = std::sqrt(var_x), sy = std::sqrt(var_y);
  f.correlation = (sx < 1e-15 || sy < 1e-15) ? 1.0 : cov / (sx * sy);

  for (int k = 0; k < 2 * L - 1; ++k) {
    f.sum_average += k * psum[k];
    f.sum_entropy -= xlogx(psum[k]);
  }
  for (int k = 0; k < 2 * L - 1; ++k)
    f.sum_variance += (k - f.sum_average) * (k - f.sum_average) * psum[k];
  double mean_diff = 0.0;
  for (int k = 0; k < L; ++k) {
    mean_diff += k * pdiff[k];
    f.difference_entropy -= xlogx(pdiff[k]);
  }
  for (int k = 0; k < L; ++k) f.difference_variance += (k - mean_diff) * (k - mean_diff) * pdiff[k];
  return f;
}

std::vector<std::string> textureDescriptorNames(const std::vector<int>& distances,
                                                std::size_t angles, bool per_angle) {
  std::vector<std::string> out;
  for (int d : distances) {
    const std::string ds = "_d" + std::to_string(d);
    if (per_angle) {
      for (std::size_t a = 0; a < angles; ++a) {
        for (const auto& n : haralickFeatureNames())
          out.push_back(n + ds + "_a" + std::to_string(a));
      }
    } else {
      for (const auto& n : haralickFeatureNames()) out.push_back(n + ds);
    }
  }
  return out;
}

TextureDescriptor textureDescriptor(const Glcm& glcm, bool per_angle) {
  TextureDescriptor out;
  out.names = textureDescriptorNames(glcm.distances, glcm.angles_rad.size(), per_angle);
  const std::size_t nf = haralickFeatureNames().size();
  for (std::size_t d = 0; d < glcm.distances.size(); ++d) {
    std::vector<double> mean(nf, 0.0);
    for (std::size_t a = 0; a < glcm.angles_rad.size(); ++a) {
      const auto v = haralickFeatures(glcm, d, a).values();
      if (per_angle) out.values.insert(out.values.end(), v.begin(), v.end());
      for (std::size_t k = 0; k < nf; ++k) mean[k] += v[k] / glcm.angles_rad.size();
    }
    if (!per_angle) out.values.insert(out.values.end(), mean.begin(), mean.end());
  }
  return out;
}

}  // namespace phenoarm::core
