// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/leaf_image_segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace phenoarm::core {
namespace {

// ExG mapped to 8 bits over [-0.5, 1.0], the range leaves and backgrounds occupy.
constexpr double kExgLow = -0.5, kExgHigh = 1.0;

double exgFromByte(double b) {
  return kExgLow + b / 255.0 * (kExgHigh - kExgLow);
}

cv::Mat excessGreen8(const cv::Mat& rgb, int min_brightness) {
  cv::Mat out(rgb.rows, rgb.cols, CV_8UC1);
  for (int y = 0; y < rgb.rows; ++y) {
    const cv::Vec3b* in = rgb.ptr<cv::Vec3b>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      const double R = in[x][0], G = in[x][1], B = in[x][2];
      const double s = R + G + B;
      double exg = kExgLow;
      if (s >= min_brightness) exg = (2 * G - R - B) / s;
      const double b =
          (std::clamp(exg, kExgLow, kExgHigh) - kExgLow) / (kExgHigh - kExgLow) * 255.0;
      o[x] = static_cast<std::uint8_t>(std::lround(b));
    }
  }
  return out;
}

void morph(cv::Mat& mask, int op, int size) {
  if (size <= 1) return;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
  cv::morphologyEx(mask, mask, op, k);
}

int area(const cv::Mat& stats, int label) {
  return stats.at<int>(label, cv::CC_STAT_AREA);
}

// The largest component of at least min_area pixels; 0 when there is none.
int largestComponent(const cv::Mat& stats, int n, long min_area) {
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (area(stats, i) >= min_area && (best == 0 || area(stats, i) > area(stats, best))) best = i;
  return best;
}

// The component of at least min_area pixels with the pixel nearest the image centre (0 for
// one that contains it); ties go to the larger one. 0 when there is none.
int componentNearestCentre(const cv::Mat& labels, const cv::Mat& stats, int n, long min_area) {
  std::vector<double> d2(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  const double cx = (labels.cols - 1) / 2.0, cy = (labels.rows - 1) / 2.0;
  for (int y = 0; y < labels.rows; ++y) {
    const int* row = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) {
      const double d = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      double& best = d2[static_cast<std::size_t>(row[x])];
      if (d < best) best = d;
    }
  }
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (area(stats, i) < min_area) continue;
    const double di = d2[static_cast<std::size_t>(i)], db = d2[static_cast<std::size_t>(best)];
    // Within a pixel counts as equally near: the centre pixel itself, or both touching it.
    if (best == 0 || di < db - 1.0 || (di <= db + 1.0 && area(stats, i) > area(stats, best)))
      best = i;
  }
  return best;
}

// The part of `leaf` (0/255) that splitAtEdges keeps: see LeafSegmentationParams::
// split_at_edges.
cv::Mat splitAtEdges(const cv::Mat& rgb, const cv::Mat& leaf, const LeafSegmentationParams& params,
                     long min_area) {
  cv::Mat grey, edges;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  cv::GaussianBlur(grey, grey, cv::Size(0, 0), 1.5);
  cv::Canny(grey, edges, params.edge_low, params.edge_high, 3, true);
  const int w = std::max(1, params.edge_width_px | 1);
  if (w > 1) cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(w, w)));
  cv::Mat cut = leaf.clone();
  cut.setTo(0, edges);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(cut, labels, stats, centroids, 4, CV_32S);
  const int best = componentNearestCentre(labels, stats, n, min_area);
  if (best == 0) return leaf;
  cv::Mat part = labels == best;
  // Grow back over the removed edge band, inside the uncut leaf only.
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  for (int i = 0; i < w; ++i) {
    cv::dilate(part, part, k3);
    part &= leaf;
  }
  return part;
}

}  // namespace

Result<LeafImageSegmentation> segmentLeafImage(const Image8& image,
                                               const LeafSegmentationParams& params) {
  if (image.channels != 3 || image.empty()) {
    return makeError(ErrorCode::InvalidInput, "Leaf segmentation needs a non-empty RGB image.");
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  LeafImageSegmentation out;
  cv::Mat mask;
  if (params.method == LeafSegmentationMethod::ExcessGreenOtsu) {
    const cv::Mat exg = excessGreen8(rgb, params.min_brightness);
    cv::Mat ignored;
    const double otsu = cv::threshold(exg, ignored, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    out.threshold = std::clamp(exgFromByte(otsu), params.min_exg, params.max_exg);
    const double t8 = (out.threshold - kExgLow) / (kExgHigh - kExgLow) * 255.0;
    cv::threshold(exg, mask, t8, 255, cv::THRESH_BINARY);
  } else {
    cv::Mat hsv;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
    cv::inRange(hsv, cv::Scalar(params.hsv_low[0], params.hsv_low[1], params.hsv_low[2]),
                cv::Scalar(params.hsv_high[0], params.hsv_high[1], params.hsv_high[2]), mask);
  }
  morph(mask, cv::MORPH_OPEN, params.open_px);
  morph(mask, cv::MORPH_CLOSE, params.close_px);

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const long min_area = static_cast<long>(params.min_area_fraction * image.width * image.height);
  const int best = params.prefer_centre ? componentNearestCentre(labels, stats, n, min_area)
                                        : largestComponent(stats, n, min_area);
  if (best == 0) {
    return makeError(ErrorCode::NotFound,
                     "No leaf in view (largest green region below " +
                         std::to_string(static_cast<int>(params.min_area_fraction * 100)) +
                         " % of the image): aim the camera at a leaf or check the lighting.");
  }
  cv::Mat leaf = (labels == best);
  if (params.split_at_edges) leaf = splitAtEdges(rgb, leaf, params, min_area);
  if (params.fill_holes) {
    // Background reachable from the border stays background; everything else is leaf.
    cv::Mat padded;
    cv::copyMakeBorder(leaf, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    cv::floodFill(padded, cv::Point(0, 0), 128);
    leaf = padded(cv::Rect(1, 1, leaf.cols, leaf.rows)) != 128;
  }

  const cv::Moments m = cv::moments(leaf, true);
  out.area_px = static_cast<long>(m.m00);
  out.centroid_x = m.m10 / m.m00;
  out.centroid_y = m.m01 / m.m00;
  const double a = m.mu20 / m.m00, b = m.mu11 / m.m00, c = m.mu02 / m.m00;
  out.axis_angle_rad = 0.5 * std::atan2(2 * b, a - c);
  const double common = std::sqrt(4 * b * b + (a - c) * (a - c));
  const double l1 = (a + c + common) / 2, l2 = std::max((a + c - common) / 2, 1e-9);
  out.elongation = std::sqrt(l1 / l2);

  out.mask = Image8::zeros(image.width, image.height, 1);
  cv::Mat view(image.height, image.width, CV_8UC1, out.mask.pixels.data());
  leaf.copyTo(view);
  return out;
}

}  // namespace phenoarm::core
