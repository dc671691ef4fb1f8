// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace phenoarm::core {

/// How loadSeg4MaizePlant finds the unit, the up direction and the stem base.
struct Seg4MaizeParams {
  /// The unit (m, cm or mm) is the one that makes the measured stem diameter closest, in
  /// log scale, to this: the geometric middle of maize stems from a V1 seedling (1.5 mm) to
  /// a mature plant (35 mm). The decades around it are a factor 10 apart, so a stem read in
  /// the wrong unit is 3.2 times or more off this value.
  double typical_stem_diameter_m = 0.0072;
  /// The stem is cut into this many slices along its axis; the diameter is the median,
  /// over the slices of its lower half, of the narrower width of each slice (a leaf sheath
  /// widens a slice in one direction only).
  int diameter_slices = 20;
  /// Stem points within this fraction of the stem length above its lowest point give the
  /// stem base's horizontal position.
  double base_fraction = 0.05;
};

/// One real maize plant of the seg4maize test samples as one labelled cloud, normalised to
/// the frame stem/leaf segmentation expects: metres, +z up along the stem's principal axis,
/// the stem base (its lowest point along the axis, centred on the stem) at the origin, so
/// the soil surface is the plane z = 0. The azimuth about z is that of the minimal rotation
/// taking the raw up direction to +z.
///
/// Uses the truth: the stem organ (1.ply by the dataset's convention) defines the up axis,
/// the base and the scale. That is acceptable to normalise a data set whose up axis and
/// units vary, but the segmentation must then be judged on the normalised points only.
struct Seg4MaizePlant {
  std::string name;                     ///< folder name, e.g. "plant_7"
  std::vector<Eigen::Vector3f> points;  ///< plant frame, metres (see above)
  /// Per point: kLabelStem for the stem organ, leafLabel(k) for the k-th leaf organ (files
  /// other than 1.ply in numeric order; this order is not the leaves' order on the plant).
  std::vector<std::uint32_t> truth_labels;
  std::vector<std::string> organ_files;  ///< organ_files[0] is the stem, then leaf k at [k]
  int leaf_count = 0;
  std::string unit;            ///< "mm", "cm" or "m": what the raw numbers were judged to be
  double metres_per_unit = 1;  ///< raw value * this = metres
  Eigen::Vector3d up_raw = Eigen::Vector3d::UnitZ();  ///< up, unit vector in the raw frame
  double stem_diameter_m = 0;                         ///< the thickness that chose the unit
  double stem_length_m = 0;                           ///< along the axis, of the stem organ
  double height_m = 0;                                ///< highest point of the plant above the base
  std::size_t points_below_base = 0;  ///< plant points more than 1 mm under z = 0 (drooping leaves)
};

/// Loads a seg4maize plant folder (1.ply the stem, every other N.ply a leaf; ASCII PLY, see
/// readPlyVertices) and normalises it as described at Seg4MaizePlant. Fails with NotFound
/// when the folder or its 1.ply is absent, InvalidInput when a file is malformed (the
/// reader's message), when there is no leaf file, or when the stem has fewer than 10 points
/// or no elongation to give an axis.
Result<Seg4MaizePlant> loadSeg4MaizePlant(const std::filesystem::path& folder,
                                          const Seg4MaizeParams& params = {});

/// The plant_N folders under `root`, sorted by N; empty when `root` is absent.
std::vector<std::filesystem::path> listSeg4MaizePlants(const std::filesystem::path& root);

}  // namespace phenoarm::core
