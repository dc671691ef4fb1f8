// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>

#include "core/image8.h"
#include "core/result.h"

namespace phenoarm::core {

/// Reads a PNG, JPEG, TIFF or PGM file as RGB (3 channels) or, with `grey`, as 1 channel.
/// Fails with NotFound when the file is missing and InvalidInput when it is not an image.
Result<Image8> readImage(const std::filesystem::path& path, bool grey = false);

/// Decodes an encoded image held in memory (JPEG, PNG, TIFF) as RGB, e.g. a file downloaded
/// from a camera. `origin` names it in messages. Fails with InvalidInput when it cannot be
/// decoded (a RAW file: set the camera's image format to JPEG).
Result<Image8> decodeImage(const std::string& bytes, const std::string& origin);

/// Writes `image` (1 or 3 channels) in the format named by the extension (.png, .jpg, ...).
/// Creates missing parent folders. Fails with InvalidInput for an empty image or an unknown
/// extension, Io when the file cannot be written.
Status writeImage(const std::filesystem::path& path, const Image8& image);

}  // namespace phenoarm::core
