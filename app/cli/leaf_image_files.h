// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <string>
#include <vector>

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

}  // namespace phenoarm::app
