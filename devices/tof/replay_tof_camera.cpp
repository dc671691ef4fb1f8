// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/tof/replay_tof_camera.h"

#include <cstdio>
#include <utility>

#include "core/pcd_io.h"

namespace phenoarm::devices {

namespace fs = std::filesystem;

ReplayTofCamera::ReplayTofCamera(fs::path session_dir) : dir_(std::move(session_dir)) {}

core::Status ReplayTofCamera::open() {
  if (session_) return core::Ok{};
  auto loaded = core::loadSession(dir_);
  if (!loaded)
    return core::makeError(loaded.error().code, "The replay ToF camera cannot play " +
                                                    dir_.string() + ": " + loaded.error().message);
  session_ = std::move(*loaded);
  next_ = 0;
  return core::Ok{};
}

core::Result<TofCapture> ReplayTofCamera::capture() {
  if (!session_)
    return core::makeError(core::ErrorCode::Device,
                           "The replay ToF camera is not open; call open() first.");
  if (next_ >= session_->views.size())
    return core::makeError(core::ErrorCode::NotFound, "The replay ToF camera has played all " +
                                                          std::to_string(session_->views.size()) +
                                                          " views of " + dir_.string() +
                                                          "; plan no more views than it holds.");
  TofCapture out;
  out.cloud = session_->views[next_];
  // Truth labels sit beside the views as truth/view_NN_labels.pcd when the session has them.
  const fs::path view_file = session_->manifest.views[next_].file;
  const fs::path labels = dir_ / "truth" / (view_file.stem().string() + "_labels.pcd");
  std::error_code ec;
  if (fs::is_regular_file(labels, ec)) {
    auto l = core::readLabelPcd(labels);
    if (!l) return l.error();
    out.labels = std::move(*l);
  }
  ++next_;
  return out;
}

core::DeviceInfo ReplayTofCamera::deviceInfo() const {
  core::DeviceInfo info{{"model", "SR4000"}, {"serial", ""}};
  if (session_) {
    auto it = session_->manifest.devices.find("tof");
    if (it != session_->manifest.devices.end()) info = it->second;
  }
  info["backend"] = "replay";
  info["source"] = dir_.string();
  return info;
}

std::size_t ReplayTofCamera::remaining() const {
  return session_ ? session_->views.size() - next_ : 0;
}

}  // namespace phenoarm::devices
