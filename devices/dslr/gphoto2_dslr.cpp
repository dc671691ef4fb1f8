// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/gphoto2_dslr.h"

#ifdef PHENOARM_HAVE_GPHOTO2

#include <gphoto2/gphoto2.h>

#include <cstdlib>
#include <cstring>

#include "core/file_io.h"
#include "core/image_io.h"

namespace phenoarm::devices {

struct Gphoto2Dslr::Impl {
  GPContext* context = nullptr;
  Camera* camera = nullptr;
  std::string model;
  std::string port;
  Gphoto2Params params;

  ~Impl() {
    if (camera) {
      gp_camera_exit(camera, context);
      gp_camera_unref(camera);
    }
    if (context) gp_context_unref(context);
  }
};

namespace {

core::Error gpError(int rc, const std::string& what) {
  std::string msg = "DSLR (libgphoto2): " + what + " failed: " + gp_result_as_string(rc) + " (" +
                    std::to_string(rc) + ")";
  core::ErrorCode code = core::ErrorCode::Device;
  if (rc == GP_ERROR_TIMEOUT) {
    code = core::ErrorCode::Timeout;
    msg += "; check the USB cable and that the camera is awake.";
  } else if (rc == GP_ERROR_IO_USB_CLAIM) {
    msg +=
        "; another program holds the camera (GNOME's gvfs): run 'gio mount -s gphoto2' and replug "
        "it.";
  } else if (rc == GP_ERROR_CAMERA_BUSY) {
    msg += "; the camera is busy: wait for the last shot to finish and retry.";
  } else if (rc == GP_ERROR_MODEL_NOT_FOUND) {
    code = core::ErrorCode::NotFound;
    msg += "; check the model name against 'gphoto2 --list-cameras'.";
  } else {
    msg += ".";
  }
  return core::makeError(code, msg);
}

// Sets capturetarget to the choice whose label mentions `want` ("card" -> "Memory card",
// "ram" -> "Internal RAM"); choice labels differ between bodies, so they are searched.
std::string setCaptureTarget(Gphoto2Dslr::Impl& d, const std::string& want) {
  CameraWidget* w = nullptr;
  if (gp_camera_get_single_config(d.camera, "capturetarget", &w, d.context) < GP_OK) {
    return "the camera has no 'capturetarget' setting; left as it is";
  }
  std::string chosen;
  const int n = gp_widget_count_choices(w);
  for (int i = 0; i < n; ++i) {
    const char* label = nullptr;
    if (gp_widget_get_choice(w, i, &label) < GP_OK || !label) continue;
    std::string lower(label);
    for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower.find(want) != std::string::npos) {
      chosen = label;
      break;
    }
  }
  std::string warning;
  if (chosen.empty()) {
    warning = "no capturetarget choice mentions '" + want + "'; left as it is";
  } else if (gp_widget_set_value(w, chosen.c_str()) < GP_OK ||
             gp_camera_set_single_config(d.camera, "capturetarget", w, d.context) < GP_OK) {
    warning = "could not set capturetarget to '" + chosen + "'";
  }
  gp_widget_free(w);
  // Read it back: one report has the target switching back to RAM on its own.
  if (warning.empty() &&
      gp_camera_get_single_config(d.camera, "capturetarget", &w, d.context) >= GP_OK) {
    const char* now = nullptr;
    if (gp_widget_get_value(w, &now) >= GP_OK && now && chosen != now) {
      warning = std::string("capturetarget reads back as '") + now + "', not '" + chosen + "'";
    }
    gp_widget_free(w);
  }
  return warning;
}

void drainEvents(Gphoto2Dslr::Impl& d) {
  int timeout = d.params.event_wait_ms;
  for (int guard = 0; guard < 100; ++guard) {
    CameraEventType type = GP_EVENT_UNKNOWN;
    void* data = nullptr;
    if (gp_camera_wait_for_event(d.camera, timeout, &type, &data, d.context) < GP_OK) break;
    std::free(data);  // the caller owns the event data (a path or a string)
    if (type == GP_EVENT_TIMEOUT) break;
    if (type == GP_EVENT_CAPTURE_COMPLETE) timeout = d.params.event_wait_after_complete_ms;
  }
}

}  // namespace

bool Gphoto2Dslr::available() {
  return true;
}

core::Result<std::unique_ptr<Gphoto2Dslr>> Gphoto2Dslr::open(const Gphoto2Params& params) {
  auto d = std::make_unique<Impl>();
  d->params = params;
  d->context = gp_context_new();
  int rc = gp_camera_new(&d->camera);
  if (rc < GP_OK) return gpError(rc, "creating the camera object");

  d->model = params.model;
  d->port = params.port;
  if (d->model.empty() || d->port.empty()) {
    CameraList* list = nullptr;
    gp_list_new(&list);
    rc = gp_camera_autodetect(list, d->context);
    const int count = rc < GP_OK ? 0 : gp_list_count(list);
    for (int i = 0; i < count; ++i) {
      const char* name = nullptr;
      const char* port = nullptr;
      gp_list_get_name(list, i, &name);
      gp_list_get_value(list, i, &port);
      if (!name || !port) continue;
      if (!d->model.empty() && d->model != name) continue;
      if (d->model.empty()) d->model = name;
      if (d->port.empty()) d->port = port;
      break;
    }
    gp_list_free(list);
    if (d->model.empty() || d->port.empty()) {
      return core::makeError(
          core::ErrorCode::NotFound,
          "DSLR (libgphoto2): no camera found" +
              (params.model.empty() ? std::string() : " of model '" + params.model + "'") +
              ": connect it by USB, switch it on (not in mass-storage mode) and close "
              "programs that hold it ('gio mount -s gphoto2').");
    }
  }

  CameraAbilitiesList* abilities = nullptr;
  gp_abilities_list_new(&abilities);
  gp_abilities_list_load(abilities, d->context);
  const int ai = gp_abilities_list_lookup_model(abilities, d->model.c_str());
  if (ai < GP_OK) {
    gp_abilities_list_free(abilities);
    return gpError(GP_ERROR_MODEL_NOT_FOUND, "looking up model '" + d->model + "'");
  }
  CameraAbilities a;
  gp_abilities_list_get_abilities(abilities, ai, &a);
  gp_abilities_list_free(abilities);
  gp_camera_set_abilities(d->camera, a);

  GPPortInfoList* ports = nullptr;
  gp_port_info_list_new(&ports);
  gp_port_info_list_load(ports);
  const int pi = gp_port_info_list_lookup_path(ports, d->port.c_str());
  if (pi < GP_OK) {
    gp_port_info_list_free(ports);
    return gpError(pi, "looking up port '" + d->port + "'");
  }
  GPPortInfo info;
  gp_port_info_list_get_info(ports, pi, &info);
  gp_camera_set_port_info(d->camera, info);
  gp_port_info_list_free(ports);

  // Init can take more than 10 s with a full card.
  rc = gp_camera_init(d->camera, d->context);
  if (rc < GP_OK) return gpError(rc, "opening " + d->model + " on " + d->port);

  std::unique_ptr<Gphoto2Dslr> dslr(new Gphoto2Dslr(std::move(d)));
  if (!params.capture_target.empty()) {
    const std::string w = setCaptureTarget(*dslr->impl_, params.capture_target);
    if (!w.empty()) dslr->warnings_.push_back(w);
  }
  return dslr;
}

core::Result<DslrImage> Gphoto2Dslr::capture() {
  Impl& d = *impl_;
  CameraFilePath path;
  std::memset(&path, 0, sizeof(path));
  int rc = gp_camera_capture(d.camera, GP_CAPTURE_IMAGE, &path, d.context);
  if (rc < GP_OK) return gpError(rc, "capture");

  CameraFile* file = nullptr;
  gp_file_new(&file);
  rc = gp_camera_file_get(d.camera, path.folder, path.name, GP_FILE_TYPE_NORMAL, file, d.context);
  if (rc < GP_OK) {
    gp_file_unref(file);
    drainEvents(d);
    return gpError(rc, std::string("downloading ") + path.folder + "/" + path.name);
  }
  const char* data = nullptr;
  unsigned long size = 0;
  gp_file_get_data_and_size(file, &data, &size);
  const std::string bytes(data ? data : "", data ? size : 0);
  gp_file_unref(file);
  if (d.params.delete_after_download)
    gp_camera_file_delete(d.camera, path.folder, path.name, d.context);
  drainEvents(d);

  const std::string origin = std::string(path.folder) + "/" + path.name;
  DslrImage out;
  out.metadata.camera = d.model;
  out.metadata.sequence = sequence_++;
  if (!d.params.download_dir.empty()) {
    const auto saved = d.params.download_dir / path.name;
    auto st = core::writeFileAtomically(saved, bytes);
    if (!st) return st.error();
    out.metadata.source = saved.string();
  } else {
    out.metadata.source = origin;
  }
  auto img = core::decodeImage(bytes, origin);
  if (!img) return img.error();
  out.rgb = std::move(img.value());
  return out;
}

std::string Gphoto2Dslr::describe() const {
  return "gphoto2 " + impl_->model + " on " + impl_->port;
}

}  // namespace phenoarm::devices

#else  // built without libgphoto2

namespace phenoarm::devices {

struct Gphoto2Dslr::Impl {};

bool Gphoto2Dslr::available() {
  return false;
}

core::Result<std::unique_ptr<Gphoto2Dslr>> Gphoto2Dslr::open(const Gphoto2Params&) {
  return core::makeError(
      core::ErrorCode::Unsupported,
      "This phenoarm was built without the libgphoto2 DSLR backend: install "
      "libgphoto2-dev and rebuild (devices/dslr/gphoto2.cmake), or use the sim or "
      "replay DSLR.");
}

core::Result<DslrImage> Gphoto2Dslr::capture() {
  return core::makeError(core::ErrorCode::Unsupported,
                         "Built without the libgphoto2 DSLR backend.");
}

std::string Gphoto2Dslr::describe() const {
  return "gphoto2 (not built)";
}

}  // namespace phenoarm::devices

#endif

namespace phenoarm::devices {

Gphoto2Dslr::Gphoto2Dslr(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Gphoto2Dslr::~Gphoto2Dslr() = default;

}  // namespace phenoarm::devices
