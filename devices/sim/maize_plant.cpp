// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/maize_plant.h"

#include "core/units.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include <Eigen/Geometry>

#include "core/types.h"
#include "devices/sim/leaf_blade.h"
#include "devices/sim/plant_infection.h"
#include "devices/sim/seeded_random.h"
#include "devices/sim/stem_tube.h"

// Morphology, loosely after published seedling measurements (e.g. Abendroth et al. 2011,
// "Corn Growth and Development", Iowa State PMR 1009; leaf area ~ 0.75 L W, Montgomery
// 1911): lower leaves are short and flat-set, each later rank longer and more upright;
// two ranks of leaves about 180 deg apart; the youngest leaf stands rolled in the whorl.

namespace phenoarm::devices::sim {

using core::kPi;
namespace {


/// Final blade length of leaf rank 1..6 for a plant of vigour 1, metres.
constexpr std::array<double, 6> kNominalLengthM{0.080, 0.125, 0.200, 0.290, 0.400, 0.520};
constexpr double kVigourLo = 0.85;
constexpr double kVigourHi = 1.12;
constexpr double kStemBelowSoilM = 0.003;  ///< hides the stem-soil junction on bumpy soil
constexpr double kSoilClearanceM = 0.004;  ///< drooping leaves keep their midrib this high

/// Per stage: soil-to-top-collar height and mid-height stem diameter ranges, metres.
struct StageRanges {
  double stem_height_lo, stem_height_hi;
  double diameter_lo, diameter_hi;
};

StageRanges stageRanges(int collared) {
  switch (collared) {
    case 2:
      return {0.032, 0.065, 0.0042, 0.0065};
    case 3:
      return {0.050, 0.100, 0.0055, 0.0090};
    case 4:
      return {0.075, 0.150, 0.0075, 0.0120};
    default:
      return {0.105, 0.215, 0.0095, 0.0145};
  }
}

double lerp(double lo, double hi, double f) {
  return lo + (hi - lo) * std::clamp(f, 0.0, 1.0);
}

/// Vertical collar heights above the soil, bottom to top; the last is `stem_height`.
std::vector<double> collarHeights(SeededRandom& rng, int collared, double stem_height) {
  constexpr double kMinGapM = 0.004;
  std::vector<double> h(collared);
  const double first_fraction = rng.uniform(0.10, 0.20);
  const double first_offset = rng.uniform(0.003, 0.008);
  h[0] = first_fraction * stem_height + first_offset;
  h[collared - 1] = stem_height;
  // Sheaths lengthen up the plant, so the spacing widens upwards (exponent > 1).
  const double gamma = rng.uniform(1.1, 1.5);
  for (int k = 1; k + 1 < collared; ++k) {
    const double f = std::pow(static_cast<double>(k) / (collared - 1), gamma);
    const double gap = (stem_height - h[0]) / (collared - 1);
    const double jitter = rng.normalClipped(0.0, 0.08 * gap, 0.15 * gap);
    h[k] = std::clamp(h[0] + (stem_height - h[0]) * f + jitter, h[k - 1] + kMinGapM,
                      stem_height - kMinGapM * (collared - 1 - k));
  }
  return h;
}

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

/// Lowers the droop until the midrib stays above the soil (deterministic, no draws).
void keepAboveSoil(LeafBladeShape& shape, double soil_z) {
  for (int attempt = 0; attempt < 30; ++attempt) {
    const std::vector<Eigen::Vector3d> midrib = leafMidrib(shape);
    const double min_z =
        std::min_element(midrib.begin(), midrib.end(), [](const auto& a, const auto& b) {
          return a.z() < b.z();
        })->z();
    if (min_z >= soil_z + kSoilClearanceM) return;
    shape.droop_rad *= 0.8;
  }
}

LeafBladeShape collaredLeafShape(SeededRandom& rng, int rank, int collared, double vigour) {
  LeafBladeShape s;
  const double jitter = rng.normalClipped(1.0, 0.035, 0.07);
  s.length_m = std::clamp(kNominalLengthM[rank - 1] * vigour * jitter, 0.02, 0.56);
  const double width_ratio = rng.uniform(0.08, 0.12);
  s.max_width_m = std::max(0.005, width_ratio * s.length_m);
  s.base_width_fraction = rng.uniform(0.30, 0.42);
  s.widest_at = rng.uniform(0.50, 0.60);
  s.tip_exponent = rng.uniform(0.9, 1.3);
  // Lower ranks are set flatter; each later rank rises more steeply from its collar.
  const double rank_fraction = collared > 1 ? (rank - 1.0) / (collared - 1.0) : 1.0;
  s.insertion_elevation_rad = lerp(0.55, 0.95, rank_fraction) + rng.uniform(-0.15, 0.15);
  // Long blades bend further under their own weight.
  const double droop_scale = rng.uniform(0.5, 1.1);
  s.droop_rad = std::clamp(droop_scale * std::pow(s.length_m / 0.25, 0.5), 0.15, 2.2);
  s.droop_exponent = rng.uniform(1.6, 2.6);
  s.azimuth_drift_rad = rng.normalClipped(0.0, 0.08, 0.2);
  s.twist_rad = rng.normalClipped(0.0, 0.3, 0.7);
  s.fold_rad = rng.uniform(0.06, 0.20);
  s.roll_base_rad = rng.uniform(0.0, 0.3);
  s.roll_tip_rad = s.roll_base_rad;
  // Margin waves of 0.5..2 mm, smaller on narrow blades.
  s.wave_amplitude_m = std::min(rng.uniform(0.0005, 0.002), 0.1 * s.max_width_m);
  s.wave_length_m = rng.uniform(0.03, 0.06);
  s.wave_phase_rad = rng.uniform(0.0, 2.0 * kPi);
  s.reflectivity = static_cast<float>(rng.uniform(0.55, 0.68));
  return s;
}

LeafBladeShape whorlLeafShape(SeededRandom& rng, int rank, double vigour) {
  LeafBladeShape s;
  const double jitter = rng.normalClipped(1.0, 0.035, 0.07);
  const double emerged = rng.uniform(0.35, 0.75);  // visible part of the final length
  s.length_m = std::clamp(kNominalLengthM[rank - 1] * vigour * jitter * emerged, 0.02, 0.56);
  const double width_ratio = rng.uniform(0.08, 0.12);
  s.max_width_m = std::max(0.005, width_ratio * s.length_m);
  s.base_width_fraction = rng.uniform(0.45, 0.60);
  s.widest_at = rng.uniform(0.50, 0.60);
  s.tip_exponent = rng.uniform(0.9, 1.3);
  s.insertion_elevation_rad = rng.uniform(1.36, 1.54);  // 78..88 deg: nearly upright
  s.droop_rad = rng.uniform(0.05, 0.45);
  s.droop_exponent = rng.uniform(2.0, 3.0);
  s.azimuth_drift_rad = rng.normalClipped(0.0, 0.05, 0.1);
  s.twist_rad = rng.normalClipped(0.0, 0.5, 1.2);
  s.fold_rad = 0.0;
  // Rolled into a near tube where it leaves the whorl, opening towards the tip.
  s.roll_base_rad = rng.uniform(1.3 * kPi, 1.7 * kPi);
  s.roll_tip_rad = rng.uniform(0.2 * kPi, 0.5 * kPi);
  s.reflectivity = static_cast<float>(rng.uniform(0.58, 0.70));
  return s;
}

double triangleAreaSum(const Mesh& mesh) {
  double area = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

core::LeafTruth leafTruth(int index, const LeafBlade& blade) {
  core::LeafTruth t;
  t.index = index;
  t.midrib_base = blade.midrib_base;
  const std::vector<Eigen::Vector3d>& m = blade.midrib_base;
  for (std::size_t i = 1; i < m.size(); ++i) t.length_m += (m[i] - m[i - 1]).norm();
  t.width_m = blade.max_width_m;
  t.area_m2 = triangleAreaSum(blade.mesh);
  t.base_base = m.front();
  t.tip_base = m.back();
  const Eigen::Vector3d chord = t.tip_base - t.base_base;
  t.inclination_rad = std::atan2(chord.z(), chord.head<2>().norm());
  t.azimuth_rad = std::atan2(chord.y(), chord.x());
  double to_go = 0.5 * t.length_m;
  t.center_base = m.back();
  for (std::size_t i = 1; i < m.size(); ++i) {
    const double seg = (m[i] - m[i - 1]).norm();
    if (seg >= to_go && seg > 0) {
      t.center_base = m[i - 1] + (to_go / seg) * (m[i] - m[i - 1]);
      break;
    }
    to_go -= seg;
  }
  return t;
}

}  // namespace

core::Result<GrowthStage> parseGrowthStage(const std::string& text) {
  std::string upper = text;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper == "V2") return GrowthStage::V2;
  if (upper == "V3") return GrowthStage::V3;
  if (upper == "V4") return GrowthStage::V4;
  if (upper == "V5") return GrowthStage::V5;
  return core::makeError(
      core::ErrorCode::InvalidInput,
      "Growth stage '" + text + "' is not simulated; use one of V2, V3, V4, V5.");
}

MaizePlant generateMaizePlant(const MaizePlantParams& params, std::uint64_t seed) {
  SeededRandom rng(seed);
  const int collared = static_cast<int>(params.stage);
  const StageRanges ranges = stageRanges(collared);
  const double soil_z = params.stem_base_base.z();

  // One vigour draw makes stem, diameter and leaves of a plant grow together.
  const double vigour = rng.uniform(kVigourLo, kVigourHi);
  const double vigour_fraction = (vigour - kVigourLo) / (kVigourHi - kVigourLo);
  const double height_noise = rng.uniform(0.0, 1.0);
  const double stem_height = lerp(ranges.stem_height_lo, ranges.stem_height_hi,
                                  0.6 * vigour_fraction + 0.4 * height_noise);
  const double diameter_noise = rng.uniform(0.0, 1.0);
  const double mid_diameter =
      lerp(ranges.diameter_lo, ranges.diameter_hi, 0.6 * vigour_fraction + 0.4 * diameter_noise);
  const double tilt = rng.uniform(0.0, params.max_stem_tilt_rad);
  const double tilt_azimuth = rng.uniform(-kPi, kPi);
  const double first_azimuth = rng.uniform(-kPi, kPi);

  StemShape stem;
  stem.base_base = params.stem_base_base;
  stem.axis = Eigen::Vector3d(std::sin(tilt) * std::cos(tilt_azimuth),
                              std::sin(tilt) * std::sin(tilt_azimuth), std::cos(tilt));
  const Eigen::Vector3d leaf_plane(std::cos(first_azimuth), std::sin(first_azimuth), 0.0);
  // The seedling's sheath bundle is flattened in the plane of its two leaf ranks.
  stem.major_dir = (leaf_plane - leaf_plane.dot(stem.axis) * stem.axis).normalized();
  stem.ellipticity = rng.uniform(1.0, 1.2);
  stem.taper = rng.uniform(0.20, 0.35);
  stem.reflectivity = static_cast<float>(rng.uniform(0.50, 0.60));

  const std::vector<double> heights = collarHeights(rng, collared, stem_height);
  const double top_collar_axial = stem_height / std::cos(tilt);
  stem.taper_length_m = top_collar_axial;
  const double root = std::sqrt(stem.ellipticity);
  const double mid_radius = mid_diameter / (root + 1.0 / root);
  stem.radius_m = mid_radius / (1.0 - 0.5 * stem.taper);
  // The whorl leaf leaves the stem axis just above the top collar: high enough that its
  // base is above the collar's even on the low side of a tilted stem.
  const double top_major_radius = stem.radius_m * (1.0 - stem.taper) * root;
  const double whorl_axial = top_collar_axial + 0.002 + top_major_radius * std::tan(tilt);
  stem.bottom_m = -kStemBelowSoilM;
  stem.top_m = whorl_axial + 0.002;

  std::vector<LeafBladeShape> shapes;
  for (int rank = 1; rank <= collared + 1; ++rank) {
    const bool whorl = rank == collared + 1;
    LeafBladeShape s =
        whorl ? whorlLeafShape(rng, rank, vigour) : collaredLeafShape(rng, rank, collared, vigour);
    // Two ranks (distichous), +-20 deg.
    const double jitter = rng.normalClipped(0.0, 0.12, 20.0 * kPi / 180.0);
    s.azimuth_rad = wrapAngle(first_azimuth + (rank - 1) * kPi + jitter);
    if (whorl) {
      s.base_base = stemAxisPoint(stem, whorl_axial);
    } else {
      const double axial = heights[rank - 1] / std::cos(tilt);
      s.base_base = stemSurfacePoint(stem, axial, s.azimuth_rad - first_azimuth);
    }
    keepAboveSoil(s, soil_z);
    shapes.push_back(s);
  }
  // Ranks already rise with the base, but on a strongly tilted stem the side a collar sits
  // on can outweigh a small height gap; the whorl base stays highest (see whorl_axial), so
  // after the sort index `collared` is still the top collar.
  std::stable_sort(shapes.begin(), shapes.end(),
                   [](const auto& a, const auto& b) { return a.base_base.z() < b.base_base.z(); });

  MaizePlant plant;
  plant.truth.simulation_seed = seed;
  plant.mesh = buildStemTube(stem, core::kLabelStem);
  plant.truth.leaf_count = static_cast<int>(shapes.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const int index = static_cast<int>(i) + 1;
    const LeafBlade blade = buildLeafBlade(shapes[i], core::leafLabel(index));
    plant.truth.leaves.push_back(leafTruth(index, blade));
    plant.mesh.append(blade.mesh);
  }
  // Top collar = base of the highest collared leaf (the whorl leaf is the last one).
  plant.truth.stem_height_m = plant.truth.leaves[collared - 1].base_base.z() - soil_z;
  // Diameter at mid-height between the soil and the top collar, mean of the ellipse axes.
  plant.truth.stem_diameter_m = stemMeanDiameter(stem, 0.5 * top_collar_axial);
  float top_z = static_cast<float>(soil_z);
  for (const Eigen::Vector3f& v : plant.mesh.vertices) top_z = std::max(top_z, v.z());
  plant.truth.plant_height_m = static_cast<double>(top_z) - soil_z;
  const PlantInfection infection = simulatedInfection(seed);
  plant.truth.infected = infection.infected;
  plant.truth.infection_severity = infection.severity;
  return plant;
}

}  // namespace phenoarm::devices::sim
