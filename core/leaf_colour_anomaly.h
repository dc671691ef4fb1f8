// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "core/image8.h"
#include "core/leaf_colour_channel.h"
#include "core/result.h"

namespace phenoarm::core {

/// Features of one whole segmented leaf (not of a window): how much of it is paler in colour
/// than the leaf about it. Mild mosaic shows as sparse chlorotic dashes that most texture
/// windows miss; over the whole leaf, even a few percent of paler pixels stand out against a
/// healthy leaf, whose chromaticity hardly varies (shading and the lighting's strength scale
/// all three colours alike and leave hue and greenness unchanged).
///
/// Each pixel's value is smoothed (a Gaussian of 1 px inside the leaf, against sensor noise;
/// the dashes are 4-8 px wide at the station's scale) and compared with a reference: the
/// leaf's mean about it (a Gaussian of 8 px inside the leaf, taken twice, the second time
/// without the pixels more than 0.1 span off the first, so that a streak does not pull its
/// own reference). A slow drift of colour along the leaf, or a neighbouring leaf of another
/// green left in the mask, is then no anomaly. The deviation is sign * (value - reference) /
/// span of the channel (colourChannelSpan), the sign making the chlorotic direction positive
/// (hue, greenness and saturation fall towards yellow, a* and b* rise). Only pixels of the
/// leaf eroded by 3 px count (defocused margins blend with the background). The columns,
/// named "leaf_<channel>:<name>":
/// - frac_pale_10/20/40: log10(share + 0.001) of the pixels deviating by more than 0.1, 0.2,
///   0.4 span;
/// - frac_dark_10/20: the same for the other direction (noise and shading artefacts fall on
///   both sides, streaks on one);
/// - p90, p97, p99: upper percentiles of the deviation, in spans.
std::vector<std::string> leafColourAnomalyNames(ColourChannel channel);

/// The columns of leafColourAnomalyNames for the leaf `mask` (1 channel, non-zero = leaf, the
/// size of the image `channel` was computed on: width * height values). Fails with
/// InvalidInput for ColourChannel::None, sizes that disagree or a leaf of fewer than 16
/// pixels.
Result<std::vector<double>> leafColourAnomalyFeatures(const std::vector<float>& channel,
                                                      const Image8& mask,
                                                      ColourChannel channel_kind);

}  // namespace phenoarm::core
