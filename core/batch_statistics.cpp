// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/batch_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace phenoarm::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxBins = 1e6;

// Moves bin `i` until edges[i] <= v < edges[i+1] (the last bin closed), so that floating-point
// rounding in the index arithmetic never disagrees with the edges reported.
std::size_t settle(const std::vector<double>& edges, double v, long long i) {
  const long long last = static_cast<long long>(edges.size()) - 2;
  i = std::clamp(i, 0LL, last);
  while (i > 0 && v < edges[i]) --i;
  while (i < last && v >= edges[i + 1]) ++i;
  return static_cast<std::size_t>(i);
}

}  // namespace

double linearQuantile(const std::vector<double>& sorted, double p) {
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

Result<Histogram> computeHistogram(const std::vector<double>& values,
                                   const HistogramParams& params) {
  Histogram h;
  if (params.bin_width != 0.0) {
    if (!(params.bin_width > 0.0) || !std::isfinite(params.bin_width)) {
      return makeError(ErrorCode::InvalidInput,
                       "histogram: the bin width must be a positive number, not " +
                           std::to_string(params.bin_width));
    }
    if (values.empty()) return h;
    const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
    const double w = params.bin_width;
    double k0 = std::floor(*mn / w), k1 = std::floor(*mx / w);
    if (k1 - k0 + 1 > kMaxBins) {
      return makeError(ErrorCode::InvalidInput,
                       "histogram: a bin width of " + std::to_string(w) +
                           " needs more than a million bins for this data; use a "
                           "wider bin");
    }
    // The division may round across an edge: make sure edges[0] <= min < max < edges.back().
    if (k0 * w > *mn) k0 -= 1;
    if ((k1 + 1) * w <= *mx) k1 += 1;
    const auto n = static_cast<std::size_t>(k1 - k0 + 1);
    for (std::size_t i = 0; i <= n; ++i) h.edges.push_back((k0 + static_cast<double>(i)) * w);
    h.counts.assign(n, 0);
    for (double v : values)
      ++h.counts[settle(h.edges, v, static_cast<long long>(std::floor(v / w) - k0))];
    return h;
  }
  if (params.bin_count < 1) {
    return makeError(ErrorCode::InvalidInput, "histogram: the bin count must be at least 1, not " +
                                                  std::to_string(params.bin_count));
  }
  double lo = 0, hi = 1;
  if (params.range) {
    std::tie(lo, hi) = *params.range;
    if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
      return makeError(ErrorCode::InvalidInput,
                       "histogram: the range must be finite with lo < hi, not [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  } else if (!values.empty()) {
    const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
    lo = *mn;
    hi = *mx;
    if (lo == hi) {  // numpy.histogram's rule for a constant sample
      lo -= 0.5;
      hi += 0.5;
    }
  } else {
    return h;
  }
  const int n = params.bin_count;
  for (int i = 0; i <= n; ++i) h.edges.push_back(i == n ? hi : lo + (hi - lo) * i / n);
  h.counts.assign(static_cast<std::size_t>(n), 0);
  for (double v : values) {
    if (v < lo) {
      ++h.below;
    } else if (v > hi) {
      ++h.above;
    } else {
      ++h.counts[settle(h.edges, v, static_cast<long long>((v - lo) / (hi - lo) * n))];
    }
  }
  return h;
}

Result<SummaryStatistics> summarise(const std::vector<double>& values,
                                    const HistogramParams& params) {
  SummaryStatistics s;
  std::vector<double> x;
  x.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (std::isnan(v)) {
      ++s.missing;
    } else if (std::isinf(v)) {
      return makeError(ErrorCode::InvalidInput,
                       "statistics: value " + std::to_string(i + 1) +
                           " is infinite; a missing measurement must be NaN (an "
                           "empty cell), anything else must be finite");
    } else {
      x.push_back(v);
    }
  }
  std::sort(x.begin(), x.end());
  s.count = x.size();
  auto hist = computeHistogram(x, params);
  if (!hist) return hist.error();
  s.histogram = std::move(*hist);
  if (x.empty()) {
    s.min = s.max = s.mean = s.range = s.sd = s.q1 = s.median = s.q3 = kNaN;
    return s;
  }
  s.min = x.front();
  s.max = x.back();
  s.range = s.max - s.min;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  // Two passes: the deviations are summed after the mean is known, which keeps precision for
  // values far from zero (e.g. stem heights in mm with small spread).
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : kNaN;
  s.q1 = linearQuantile(x, 0.25);
  s.median = linearQuantile(x, 0.5);
  s.q3 = linearQuantile(x, 0.75);
  return s;
}

Result<std::vector<GroupStatistics>> computeBatchStatistics(const std::vector<GroupedValue>& values,
                                                            const HistogramParams& params) {
  std::map<std::pair<std::string, std::string>, std::vector<double>> groups;
  for (const auto& v : values) groups[{v.batch, v.treatment}].push_back(v.value);
  std::vector<GroupStatistics> out;
  for (const auto& [key, group] : groups) {
    auto s = summarise(group, params);
    if (!s) {
      return makeError(s.error().code, "batch '" + key.first + "', treatment '" + key.second +
                                           "': " + s.error().message);
    }
    out.push_back({key.first, key.second, std::move(*s)});
  }
  return out;
}

}  // namespace phenoarm::core
