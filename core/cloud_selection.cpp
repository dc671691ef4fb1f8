// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/cloud_selection.h"

#include <stdexcept>
#include <string>

namespace phenoarm::core {
namespace {

template <class T>
void checkParallel(const std::vector<T>& array, std::size_t n, const char* name) {
  if (!array.empty() && array.size() != n) {
    throw std::invalid_argument(std::string("MergedCloud::") + name + " has " +
                                std::to_string(array.size()) + " entries for " + std::to_string(n) +
                                " points");
  }
}

template <class T>
void gather(const std::vector<T>& from, const std::vector<std::size_t>& indices,
            std::vector<T>& to) {
  if (from.empty()) return;
  to.reserve(indices.size());
  for (std::size_t i : indices) to.push_back(from[i]);
}

}  // namespace

MergedCloud selectPoints(const MergedCloud& cloud, const std::vector<std::size_t>& indices) {
  const std::size_t n = cloud.points_base.size();
  checkParallel(cloud.view_index, n, "view_index");
  checkParallel(cloud.pixel_index, n, "pixel_index");
  checkParallel(cloud.confidence, n, "confidence");
  checkParallel(cloud.amplitude, n, "amplitude");
  for (std::size_t i : indices) {
    if (i >= n) {
      throw std::out_of_range("selectPoints: index " + std::to_string(i) + " past the end of " +
                              std::to_string(n) + " points");
    }
  }
  MergedCloud out;
  out.raw_samples = cloud.raw_samples;
  out.invalid_samples = cloud.invalid_samples;
  out.rejected_samples = cloud.rejected_samples;
  gather(cloud.points_base, indices, out.points_base);
  gather(cloud.view_index, indices, out.view_index);
  gather(cloud.pixel_index, indices, out.pixel_index);
  gather(cloud.confidence, indices, out.confidence);
  gather(cloud.amplitude, indices, out.amplitude);
  return out;
}

MergedCloud selectPoints(const MergedCloud& cloud, const std::vector<std::uint8_t>& keep) {
  if (keep.size() != cloud.points_base.size()) {
    throw std::invalid_argument("selectPoints: mask has " + std::to_string(keep.size()) +
                                " entries for " + std::to_string(cloud.points_base.size()) +
                                " points");
  }
  return selectPoints(cloud, maskToIndices(keep));
}

std::vector<std::size_t> maskToIndices(const std::vector<std::uint8_t>& mask) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) indices.push_back(i);
  }
  return indices;
}

}  // namespace phenoarm::core
