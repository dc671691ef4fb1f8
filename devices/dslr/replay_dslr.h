// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "devices/dslr/dslr.h"

namespace phenoarm::devices {

/// Replays the images of a folder (PNG, JPEG, TIFF; sorted by file name) as DSLR captures.
class ReplayDslr : public Dslr {
 public:
  /// Lists `folder`. Fails with NotFound when it does not exist or holds no image. With
  /// `loop` the images repeat; otherwise capture() after the last one fails with NotFound.
  static core::Result<ReplayDslr> open(const std::filesystem::path& folder, bool loop = false,
                                       std::optional<DslrIntrinsics> intrinsics = std::nullopt);

  core::Result<DslrImage> capture() override;
  std::string describe() const override { return "replay " + folder_.string(); }
  std::size_t imageCount() const { return files_.size(); }

 private:
  std::filesystem::path folder_;
  std::vector<std::filesystem::path> files_;
  bool loop_ = false;
  std::optional<DslrIntrinsics> intrinsics_;
  std::uint64_t next_ = 0;
};

}  // namespace phenoarm::devices
