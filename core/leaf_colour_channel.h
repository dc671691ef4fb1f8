// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/image8.h"

namespace phenoarm::core {

/// A colour channel in which the mosaic's chlorotic (paler, yellow-green) streaks stand out.
/// The grey image keeps little of their contrast once the leaf's shading varies; a
/// chromaticity does not change with the light's strength, only with the colour.
enum class ColourChannel {
  None,        ///< grey only
  Greenness,   ///< normalised greenness g / (r + g + b) of the 8-bit (sRGB) values, 0..1
  Hue,         ///< HSV hue in degrees (OpenCV's, 0..360; leaves sit near 60..130)
  LabA,        ///< CIELAB a* (green negative, red positive; OpenCV's D65 sRGB conversion)
  LabB,        ///< CIELAB b* (blue negative, yellow positive)
  Saturation,  ///< HSV saturation, 0..1
};

/// The channel's name in model files and on the command line: "none", "greenness", "hue",
/// "lab_a", "lab_b", "saturation".
const char* colourChannelName(ColourChannel channel);
/// The channel of `name` (as colourChannelName gives it), or nothing.
std::optional<ColourChannel> colourChannelFromName(const std::string& name);
/// All channels other than None, in the enum's order.
const std::vector<ColourChannel>& colourChannels();

/// The span of channel values that fills the 8-bit range when a window is turned into grey
/// levels (colourWindowToGrey): about twice the difference between a healthy blade and a
/// strong streak in the simulated DSLR images (healthy sRGB ~(89, 149, 63), chlorotic
/// ~(174, 188, 89)), so mild streaks still span several of 32 levels and strong ones are
/// not clipped. Greenness 0.3 (streaks are ~0.08 less green), hue 45 deg (~33 deg; strong
/// streaks clip, but on bench-diagnosis's 3d renders 45 deg did better than 90 with two seeds:
/// per plant 87.5 % and 85.4 % against 85.4 % and 81.2 %), a* 60 (~16), b* 60 (~8),
/// saturation 0.6. A fixed span, not the leaf's own range: stretching each leaf to the full
/// range would make a uniform healthy leaf's noise look like streaks.
double colourChannelSpan(ColourChannel channel);

/// The channel's value at every pixel of an RGB image (row-major, width * height floats).
/// An empty vector for None or a non-RGB image.
std::vector<float> computeColourChannel(const Image8& rgb, ColourChannel channel);

/// Turns a window's channel values (side * side, row-major) into 8-bit grey for the GLCM:
/// centred on the median over the mask's pixels (robust to a few background pixels and to
/// specular spots) at 128, `span` channel units over the 256 grey values, clamped. The
/// median removes the leaf-to-leaf offset (a more or less yellow variety), leaving the
/// streaks' contrast in absolute units. `mask` is side x side, non-zero = leaf; with no
/// leaf pixel the window centres on 0.
Image8 colourWindowToGrey(const std::vector<float>& values, const Image8& mask, double span);

}  // namespace phenoarm::core
