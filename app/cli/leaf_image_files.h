// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/result.h"

namespace phenoarm::app {

/// True for the file extensions core::readImage reads as leaf images: .png, .jpg, .jpeg,
/// .tif, .tiff (any case).
bool isLeafImageFile(const std::filesystem::path& path);

/// The leaf image files directly inside `folder` (not in its subfolders), sorted by name;
/// empty when the folder is missing or holds none.
std::vector<std::filesystem::path> listLeafImages(const std::filesystem::path& folder);

/// The plant a leaf image names by the convention PLANTID_anything.ext: the file name up to
/// its first '_'. Empty when the name has no '_' or starts with one (the image names no plant).
std::string plantIdOfImage(const std::filesystem::path& path);

/// A session's leaf images for the diagnosis, as 'phenoarm-cli image-leaves' records them.
struct SessionLeafImages {
  std::string session_id;
  std::string plant_id;                      ///< session.json's plant.id
  std::vector<std::filesystem::path> files;  ///< purpose "diagnosis", acquisition order, full paths
};

/// Reads `<session_dir>/session.json` and lists its images with purpose "diagnosis" (the
/// session format's images entries; possibly none). Fails as core::readSessionManifest does.
core::Result<SessionLeafImages> sessionLeafImages(const std::filesystem::path& session_dir);

}  // namespace phenoarm::app
