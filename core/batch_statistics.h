// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/result.h"

namespace phenoarm::core {

/// How histogram bins are laid out.
struct HistogramParams {
  /// Number of equal-width bins over the data's [min, max] (or over `range`), numpy.histogram's
  /// rule: every bin half-open [lo, hi) except the last, which is closed. A constant sample
  /// gets numpy's range [v - 0.5, v + 0.5]. Used when `bin_width` is 0.
  int bin_count = 10;
  /// When > 0: bins of this width on a grid anchored at 0 (edges k * bin_width, bins half-open
  /// [lo, hi)), just enough of them to cover the data, so histograms of different groups line
  /// up. Same unit as the values. `bin_count` is then ignored.
  double bin_width = 0.0;
  /// Fixed [lo, hi] for the `bin_count` layout (e.g. shared by every group); values outside it
  /// are counted in `below` / `above`, not in a bin. Ignored with `bin_width`.
  std::optional<std::pair<double, double>> range;
};

/// A histogram: counts[i] values in [edges[i], edges[i+1]).
struct Histogram {
  std::vector<double> edges;        ///< counts.size() + 1 increasing edges
  std::vector<std::size_t> counts;  ///< one per bin
  std::size_t below = 0;            ///< values below edges.front() (only with a fixed range)
  std::size_t above = 0;            ///< values above edges.back() (only with a fixed range)
};

/// Summary of one sample. Missing values (NaN) are left out of every statistic and counted in
/// `missing`. With no value left every statistic is NaN and the histogram empty; with one
/// value `sd` is NaN (the sample standard deviation needs two).
struct SummaryStatistics {
  std::size_t count = 0;    ///< values used (not missing)
  std::size_t missing = 0;  ///< NaN values left out
  double min = 0, max = 0, mean = 0;
  double range = 0;  ///< max - min
  double sd = 0;     ///< sample standard deviation (divisor count - 1), numpy's std(ddof=1)
  /// Quartiles by linear interpolation between order statistics (Hyndman & Fan type 7, numpy's
  /// default percentile method and R's quantile type 7): with sorted x[0..n-1], the p-quantile
  /// is x[h] interpolated at h = (n - 1) p. q2 is the median.
  double q1 = 0, median = 0, q3 = 0;
  Histogram histogram;
};

/// One value of a trait with the group it belongs to.
struct GroupedValue {
  std::string batch;
  std::string treatment;
  double value = 0;  ///< NaN for a missing measurement
};

/// The summary of one (batch, treatment) group.
struct GroupStatistics {
  std::string batch;
  std::string treatment;
  SummaryStatistics stats;
};

/// Type-7 quantile of `sorted` (ascending, no NaN, not empty) at p in [0, 1].
double linearQuantile(const std::vector<double>& sorted, double p);

/// Histogram of `values` (no NaN) with `params`. Fails with InvalidInput for bin_count < 1,
/// a negative or non-finite bin_width, a range with lo >= hi, or a bin_width so small that
/// more than 1e6 bins would be needed.
Result<Histogram> computeHistogram(const std::vector<double>& values,
                                   const HistogramParams& params = {});

/// Summary statistics of `values` (NaN = missing). Fails with InvalidInput for an infinite
/// value (a measurement gone wrong, not a missing one) or bad histogram parameters.
Result<SummaryStatistics> summarise(const std::vector<double>& values,
                                    const HistogramParams& params = {});

/// Summary per (batch, treatment) group, the seed papers' trait tables. Groups come out sorted
/// by batch, then treatment. Fails as summarise(), the message naming the group.
Result<std::vector<GroupStatistics>> computeBatchStatistics(const std::vector<GroupedValue>& values,
                                                            const HistogramParams& params = {});

}  // namespace phenoarm::core
