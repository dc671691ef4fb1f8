// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/mixed_pixel_recovery.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <Eigen/Dense>

namespace phenoarm::core {
namespace {

enum PixelState : std::uint8_t { kEmpty = 0, kTrusted = 1, kWeak = 2, kRecovered = 3 };

struct ViewImage {
  int w = 0, h = 0;
  std::vector<int> point;  ///< point index per pixel, -1 for none
  std::vector<std::uint8_t> state;
  std::vector<double> range;

  bool solid(int c, int r) const {
    if (c < 0 || r < 0 || c >= w || r >= h) return false;
    const std::uint8_t s = state[static_cast<std::size_t>(r * w + c)];
    return s == kTrusted || s == kRecovered;
  }
  double rangeAt(int c, int r) const { return range[static_cast<std::size_t>(r * w + c)]; }
};

/// Range predicted at pixel (c, r) from the nearest surface among its solid neighbours; NaN
/// when no solid pixel touches it.
double predictRange(const ViewImage& img, int c, int r, const MixedPixelParams& p) {
  int sc = -1, sr = -1;
  double seed = 0;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      if ((dc || dr) && img.solid(c + dc, r + dr) && (sc < 0 || img.rangeAt(c + dc, r + dr) < seed)) {
        sc = c + dc;
        sr = r + dr;
        seed = img.rangeAt(sc, sr);
      }
    }
  }
  if (sc < 0) return std::nan("");
  // Plane r = a + b dc + c dr through the window's pixels of the seed's surface.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (int dr = -p.window; dr <= p.window; ++dr) {
    for (int dc = -p.window; dc <= p.window; ++dc) {
      const int cc = c + dc, rr = r + dr;
      if (!img.solid(cc, rr)) continue;
      const int cheb = std::max(std::abs(cc - sc), std::abs(rr - sr));
      if (std::abs(img.rangeAt(cc, rr) - seed) > p.same_surface_slope_m * (cheb + 1)) continue;
      const Eigen::Vector3d a(1.0, dc, dr);
      AtA += a * a.transpose();
      Atb += a * img.rangeAt(cc, rr);
      ++n;
    }
  }
  if (n >= 4) {
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(AtA);
    if (ldlt.info() == Eigen::Success && std::abs(AtA.determinant()) > 1e-6) return ldlt.solve(Atb)(0);
  }
  return seed;
}

/// Largest range among the trusted 8-neighbours of (c, r) that lie beyond `beyond`;
/// infinity when none does.
double farNeighbourRange(const ViewImage& img, int c, int r, double beyond) {
  double far = -1;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const int cc = c + dc, rr = r + dr;
      if ((!dc && !dr) || cc < 0 || rr < 0 || cc >= img.w || rr >= img.h) continue;
      const std::size_t px = static_cast<std::size_t>(rr * img.w + cc);
      if (img.state[px] == kTrusted && img.range[px] > beyond) far = std::max(far, img.range[px]);
    }
  }
  return far > 0 ? far : std::numeric_limits<double>::infinity();
}

}  // namespace

std::vector<ViewGeometry> viewGeometry(const LoadedSession& session) {
  std::vector<ViewGeometry> views;
  for (std::size_t v = 0; v < session.manifest.views.size(); ++v) {
    ViewGeometry g;
    g.origin_base = (session.manifest.views[v].T_base_flange * session.manifest.calibration.T_flange_tof).translation();
    if (v < session.views.size() && session.views[v].isOrganised()) {
      g.width = session.views[v].width;
      g.height = session.views[v].height;
    }
    views.push_back(g);
  }
  return views;
}

MixedPixelResult recoverMixedPixels(MergedCloud cloud, const std::vector<ViewGeometry>& views,
                                    const MixedPixelParams& params) {
  MixedPixelResult out;
  out.cloud = std::move(cloud);
  const std::size_t n = out.cloud.points_base.size();
  out.recovered.assign(n, 0);
  const MergedCloud& c = out.cloud;
  if (c.view_index.size() != n || c.pixel_index.size() != n || c.confidence.size() != n) return out;
  for (std::size_t i = 0; i < n; ++i) out.weak += c.confidence[i] < params.min_confidence;

  // One pass over the points fills every view's image.
  std::vector<ViewImage> images(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    ViewImage& img = images[v];
    img.w = static_cast<int>(views[v].width);
    img.h = static_cast<int>(views[v].height);
    const std::size_t pixels = static_cast<std::size_t>(img.w) * static_cast<std::size_t>(img.h);
    img.point.assign(pixels, -1);
    img.state.assign(pixels, kEmpty);
    img.range.assign(pixels, 0.0);
  }
  const MergedCloud& in = out.cloud;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t v = in.view_index[i];
    if (v >= views.size() || !in.points_base[i].allFinite()) continue;
    ViewImage& img = images[v];
    const std::size_t px = in.pixel_index[i];
    if (px >= img.point.size()) continue;
    img.point[px] = static_cast<int>(i);
    img.state[px] = in.confidence[i] >= params.min_confidence ? kTrusted : kWeak;
    img.range[px] = (in.points_base[i].cast<double>() - views[v].origin_base).norm();
  }
  for (std::size_t v = 0; v < views.size(); ++v) {
    const ViewGeometry& g = views[v];
    ViewImage& img = images[v];
    const std::size_t pixels = img.point.size();
    if (pixels == 0) continue;
    // Ring by ring: the first ring is every weak pixel touching a trusted one, each next ring
    // the weak pixels touching the last; the whole ring is decided before any of it counts,
    // so the scan order does not matter.
    std::vector<std::size_t> frontier;
    for (std::size_t px = 0; px < pixels; ++px) {
      if (img.state[px] == kWeak) frontier.push_back(px);
    }
    std::vector<std::pair<std::size_t, double>> ring;
    std::vector<std::uint8_t> queued(pixels, 0);
    for (int k = 0; k < params.max_rings && !frontier.empty(); ++k) {
      ring.clear();
      for (std::size_t px : frontier) {
        if (img.state[px] != kWeak) continue;
        const int c = static_cast<int>(px % g.width), r = static_cast<int>(px / g.width);
        const double pred = predictRange(img, c, r, params);
        // A mixed pixel reads at or behind its foreground: a prediction well beyond the
        // measured range is another surface behind this one.
        if (!(pred > 0) || pred > img.range[px] + params.range_tolerance_m) continue;
        // ... and in front of its background: a weak pixel reading as far as a trusted
        // neighbour behind the foreground saw only that background.
        if (img.range[px] >= farNeighbourRange(img, c, r, pred + params.background_gap_m) - params.background_gap_m) {
          continue;
        }
        ring.emplace_back(px, pred);
      }
      frontier.clear();
      for (const auto& [px, pred] : ring) {
        img.state[px] = kRecovered;
        img.range[px] = pred;
        const auto i = static_cast<std::size_t>(img.point[px]);
        const Eigen::Vector3d dir = (out.cloud.points_base[i].cast<double>() - g.origin_base).normalized();
        out.cloud.points_base[i] = (g.origin_base + pred * dir).cast<float>();
        out.cloud.confidence[i] = params.recovered_confidence;
        out.recovered[i] = 1;
        ++out.recovered_count;
      }
      // The next ring: weak pixels touching what this one recovered.
      std::fill(queued.begin(), queued.end(), 0);
      for (const auto& [px, pred] : ring) {
        const int c = static_cast<int>(px % g.width), r = static_cast<int>(px / g.width);
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int cc = c + dc, rr = r + dr;
            if (cc < 0 || rr < 0 || cc >= img.w || rr >= img.h) continue;
            const std::size_t q = static_cast<std::size_t>(rr * img.w + cc);
            if (img.state[q] == kWeak && !queued[q]) {
              queued[q] = 1;
              frontier.push_back(q);
            }
          }
        }
      }
    }
  }
  return out;
}

}  // namespace phenoarm::core
