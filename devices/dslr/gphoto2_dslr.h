// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "devices/dslr/dslr.h"

namespace phenoarm::devices {

/// Settings of the real camera through libgphoto2.
struct Gphoto2Params {
  std::string model;  ///< e.g. "Canon EOS 6D"; empty = the first camera autodetect finds
  std::string port;   ///< e.g. "usb:001,005"; empty = the port autodetect reports
  /// "card" or "ram" (Canon's capturetarget; a RAM image must be downloaded at once, which
  /// capture() does anyway); empty leaves the camera's setting alone.
  std::string capture_target = "card";
  /// Where each downloaded file is kept as it came from the camera; empty keeps none.
  std::filesystem::path download_dir;
  bool delete_after_download = true;  ///< keeps the card from filling up over a session
  /// Events are drained after every shot until the camera is quiet, as gphoto2-timelapser
  /// does (two captures without this can hang the camera): first wait, then the wait after
  /// GP_EVENT_CAPTURE_COMPLETE.
  int event_wait_ms = 2000;
  int event_wait_after_complete_ms = 100;
};

/// The Canon DSLR through Debian's libgphoto2 (2.5.30): autodetect or explicit model and
/// port, capture target, capture, download, optional delete, and draining the camera's
/// events between shots. The library stays inside gphoto2_dslr.cpp. Built for real only when
/// the build defines PHENOARM_HAVE_GPHOTO2 (devices/dslr/gphoto2.cmake, when libgphoto2-dev is
/// found); otherwise open() fails with Unsupported. NOT RUN AGAINST A CAMERA: written from the
/// libgphoto2 headers and ../shared/docs/dslr-gphoto2.md, compiled and run only up to "no
/// camera found" on a machine without one.
class Gphoto2Dslr : public Dslr {
 public:
  /// True when this build has the libgphoto2 backend.
  static bool available();
  /// Opens the camera. Fails with Unsupported when built without libgphoto2, NotFound when
  /// no camera is detected or the model is unknown, Device for anything the camera refuses
  /// (the message names the libgphoto2 error and, for a USB claim error, the gvfs workaround).
  static core::Result<std::unique_ptr<Gphoto2Dslr>> open(const Gphoto2Params& params = {});
  ~Gphoto2Dslr() override;

  /// Captures, downloads and decodes one JPEG; drains the camera's events before returning.
  core::Result<DslrImage> capture() override;
  std::string describe() const override;
  /// Problems that did not stop open(), e.g. a capture target that would not stick.
  const std::vector<std::string>& warnings() const { return warnings_; }

  struct Impl;

 private:
  explicit Gphoto2Dslr(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> warnings_;
  std::uint64_t sequence_ = 0;
};

}  // namespace phenoarm::devices
