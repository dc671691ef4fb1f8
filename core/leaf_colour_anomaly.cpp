// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_colour_anomaly.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace phenoarm::core {
namespace {

constexpr double kSmoothSigmaPx = 1.0;
constexpr int kErodePx = 3;
constexpr double kReferenceSigmaPx = 8.0;
constexpr double kOutlierSpan = 0.1;
constexpr double kShareFloor = 1e-3;

// +1 when the chlorotic (yellower, paler) direction raises the channel, -1 when it lowers it.
double chloroticSign(ColourChannel c) {
  return c == ColourChannel::LabA || c == ColourChannel::LabB ? 1.0 : -1.0;
}

const char* const kColumns[] = {"frac_pale_10", "frac_pale_20", "frac_pale_40", "frac_dark_10",
                                "frac_dark_20", "p90",          "p97",          "p99"};

// Gaussian mean of `values` weighted by `weight` (0..1): sum(v w) / sum(w), so pixels of
// weight 0 (the background, outliers) do not leak in. `weight_sum` gets the blurred weight.
cv::Mat maskedMean(const cv::Mat& values, const cv::Mat& weight, double sigma,
                   cv::Mat* weight_sum = nullptr) {
  cv::Mat num = values.mul(weight), den;
  cv::GaussianBlur(num, num, cv::Size(0, 0), sigma);
  cv::GaussianBlur(weight, den, cv::Size(0, 0), sigma);
  cv::Mat out = num / cv::max(den, 1e-6);
  if (weight_sum) *weight_sum = den;
  return out;
}

}  // namespace

std::vector<std::string> leafColourAnomalyNames(ColourChannel channel) {
  std::vector<std::string> out;
  if (channel == ColourChannel::None) return out;
  const std::string prefix = std::string("leaf_") + colourChannelName(channel) + ":";
  for (const char* c : kColumns) out.push_back(prefix + c);
  return out;
}

Result<std::vector<double>> leafColourAnomalyFeatures(const std::vector<float>& channel,
                                                      const Image8& mask,
                                                      ColourChannel channel_kind) {
  if (channel_kind == ColourChannel::None) {
    return makeError(ErrorCode::InvalidInput,
                     "Leaf colour anomaly features need a colour channel; choose one (e.g. hue).");
  }
  if (mask.channels != 1 || mask.empty() ||
      channel.size() != static_cast<std::size_t>(mask.width) * mask.height) {
    return makeError(ErrorCode::InvalidInput,
                     "Leaf colour anomaly features need a 1-channel mask with one channel value "
                     "per pixel.");
  }
  const cv::Mat m8(mask.height, mask.width, CV_8UC1, const_cast<std::uint8_t*>(mask.pixels.data()));
  // Only the leaf's bounding box and a margin the widest Gaussian does not reach across
  // (background has weight 0, so the result is the whole image's).
  const int margin = static_cast<int>(std::ceil(3 * kReferenceSigmaPx)) + 2;
  cv::Rect roi = cv::boundingRect(m8);
  roi = cv::Rect(roi.x - margin, roi.y - margin, roi.width + 2 * margin, roi.height + 2 * margin) &
        cv::Rect(0, 0, mask.width, mask.height);
  if (roi.area() == 0) roi = cv::Rect(0, 0, mask.width, mask.height);
  cv::Mat leaf = m8(roi) > 0;
  cv::Mat inner;
  cv::erode(
      leaf, inner,
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * kErodePx + 1, 2 * kErodePx + 1)));
  // A leaf too thin to erode keeps its full mask rather than giving no feature.
  if (cv::countNonZero(inner) < 16) inner = leaf;
  if (cv::countNonZero(inner) < 16) {
    return makeError(ErrorCode::InvalidInput,
                     "The leaf has fewer than 16 pixels: no colour anomaly features.");
  }
  cv::Mat leaf_f;
  leaf.convertTo(leaf_f, CV_32F, 1.0 / 255.0);
  const cv::Mat ch =
      cv::Mat(mask.height, mask.width, CV_32FC1, const_cast<float*>(channel.data()))(roi);
  const cv::Mat smooth = maskedMean(ch, leaf_f, kSmoothSigmaPx);
  // The reference each pixel departs from: the leaf's own mean about it, so that slow changes
  // of colour along or across the leaf, and a neighbouring leaf of another green left in the
  // mask, are not taken for streaks. Twice: the second time without the pixels that departed
  // by more than kOutlierSpan the first time, so that a streak does not pull its own
  // reference towards it (a 5 px wide dash is ~30 % of a 8 px Gaussian's weight). On
  // bench-diagnosis's 3d renders (seeds 1 and 2) the second pass raised the per-image accuracy
  // from 93.0 to 95.1 % and 90.1 to 92.6 %; against one median of the whole leaf (which a
  // second leaf or a drift of colour moves) the local reference was what made the features
  // help at all. The sigmas and thresholds were set from the streaks' size, not tuned.
  const double scale = chloroticSign(channel_kind) / colourChannelSpan(channel_kind);
  const cv::Mat first = maskedMean(ch, leaf_f, kReferenceSigmaPx);
  cv::Mat typical = leaf_f.clone();
  for (int y = 0; y < leaf.rows; ++y) {
    float* t = typical.ptr<float>(y);
    const float* sm = smooth.ptr<float>(y);
    const float* r = first.ptr<float>(y);
    for (int x = 0; x < leaf.cols; ++x)
      if (std::abs((sm[x] - r[x]) * scale) > kOutlierSpan) t[x] = 0.0f;
  }
  cv::Mat weight;
  const cv::Mat second = maskedMean(ch, typical, kReferenceSigmaPx, &weight);
  std::vector<double> dev;
  dev.reserve(static_cast<std::size_t>(cv::countNonZero(inner)));
  for (int y = 0; y < leaf.rows; ++y) {
    const std::uint8_t* in = inner.ptr<std::uint8_t>(y);
    const float* sm = smooth.ptr<float>(y);
    const float* r1 = first.ptr<float>(y);
    const float* r2 = second.ptr<float>(y);
    const float* w = weight.ptr<float>(y);
    for (int x = 0; x < leaf.cols; ++x) {
      if (!in[x]) continue;
      // Where nearly everything about a pixel departed (a large pale patch), the first pass.
      const float ref = w[x] > 0.05f ? r2[x] : r1[x];
      dev.push_back((sm[x] - ref) * scale);
    }
  }
  // Shares as log10(share + 0.1 %): a healthy leaf's are ~0 with a tiny spread, a mild
  // one's a few percent; on the log scale both classes are nearer normal, as naive Bayes
  // assumes (bench-diagnosis, 3d, seeds 1 and 2, before the window fallback of
  // extractLeafTexture: per plant 100 and 95.8 % against 97.9 and 95.8 % with plain shares).
  const auto share = [&](double t, bool pale) {
    long k = 0;
    for (double v : dev) k += pale ? v > t : v < -t;
    return std::log10(static_cast<double>(k) / static_cast<double>(dev.size()) + kShareFloor);
  };
  const auto quantile = [&](double q) {
    auto it = dev.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(dev.size() - 1));
    std::nth_element(dev.begin(), it, dev.end());
    return *it;
  };
  return std::vector<double>{share(0.1, true),  share(0.2, true),  share(0.4, true),
                             share(0.1, false), share(0.2, false), quantile(0.90),
                             quantile(0.97),    quantile(0.99)};
}

}  // namespace phenoarm::core
