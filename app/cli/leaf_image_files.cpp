// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/leaf_image_files.h"

#include <algorithm>
#include <cctype>

#include "core/session.h"

namespace phenoarm::app {

bool isLeafImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff";
}

std::vector<std::filesystem::path> listLeafImages(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    if (e.is_regular_file(ec) && isLeafImageFile(e.path())) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string plantIdOfImage(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const auto cut = name.find('_');
  return cut == std::string::npos || cut == 0 ? std::string() : name.substr(0, cut);
}

core::Result<SessionLeafImages> sessionLeafImages(const std::filesystem::path& session_dir) {
  auto manifest = core::readSessionManifest(session_dir);
  if (!manifest) return manifest.error();
  SessionLeafImages out;
  out.session_id = manifest->id;
  out.plant_id = manifest->plant.id;
  for (const core::ImageRecord& r : manifest->images) {
    // The purpose core::diagnoseSessionImages reads (session format, images entries).
    if (r.purpose == "diagnosis") out.files.push_back(session_dir / r.file);
  }
  return out;
}

}  // namespace phenoarm::app
