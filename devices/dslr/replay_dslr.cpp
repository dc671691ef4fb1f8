// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/replay_dslr.h"

#include <algorithm>
#include <cctype>

#include "core/image_io.h"

namespace phenoarm::devices {

core::Result<ReplayDslr> ReplayDslr::open(const std::filesystem::path& folder, bool loop,
                                          std::optional<DslrIntrinsics> intrinsics) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return core::makeError(core::ErrorCode::NotFound, "DSLR replay folder " + folder.string() +
                                                          " does not exist; check the path.");
  }
  ReplayDslr dslr;
  dslr.folder_ = folder;
  dslr.loop_ = loop;
  dslr.intrinsics_ = intrinsics;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff") {
      dslr.files_.push_back(e.path());
    }
  }
  std::sort(dslr.files_.begin(), dslr.files_.end());
  if (dslr.files_.empty()) {
    return core::makeError(core::ErrorCode::NotFound, "DSLR replay folder " + folder.string() +
                                                          " holds no PNG, JPEG or TIFF image.");
  }
  return dslr;
}

core::Result<DslrImage> ReplayDslr::capture() {
  if (next_ >= files_.size() && !loop_) {
    return core::makeError(core::ErrorCode::NotFound, "DSLR replay of " + folder_.string() +
                                                          " has no more images (" +
                                                          std::to_string(files_.size()) +
                                                          " replayed); open it again or loop.");
  }
  const auto& path = files_[next_ % files_.size()];
  auto img = core::readImage(path);
  if (!img) return img.error();
  DslrImage out;
  out.rgb = std::move(img.value());
  out.metadata.camera = "replay";
  out.metadata.source = path.string();
  out.metadata.sequence = next_++;
  out.metadata.intrinsics = intrinsics_;
  return out;
}

}  // namespace phenoarm::devices
