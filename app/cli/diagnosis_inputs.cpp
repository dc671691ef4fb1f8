// SPDX-License-Identifier: GPL-3.0-or-later
#include "app/cli/diagnosis_inputs.h"

#include "app/cli/leaf_image_files.h"
#include "app/cli/session_dirs.h"
#include "core/image_io.h"

namespace phenoarm::app {

namespace fs = std::filesystem;

core::Result<DiagnosisInputs> collectDiagnosisInputs(const std::vector<std::string>& args,
                                                     const std::vector<std::string>& classes) {
  DiagnosisInputs out;
  std::error_code ec;
  for (const std::string& arg : args) {
    if (fs::is_directory(arg, ec) && fs::exists(fs::path(arg) / "session.json", ec)) {
      out.sessions.push_back(arg);
    } else if (fs::is_regular_file(arg, ec)) {
      out.images.push_back({arg, -1});
    } else if (fs::is_directory(arg, ec)) {
      const std::size_t before = out.images.size();
      for (const auto& f : listLeafImages(arg)) out.images.push_back({f, -1});
      for (std::size_t c = 0; c < classes.size(); ++c) {
        for (const auto& f : listLeafImages(fs::path(arg) / classes[c]))
          out.images.push_back({f, static_cast<int>(c)});
      }
      if (out.images.size() > before) continue;
      auto sessions = expandSessionDirs({arg});
      if (!sessions) {
        return core::makeError(core::ErrorCode::InvalidInput,
                               arg +
                                   " holds no leaf images (PNG, JPEG, TIFF), directly or in "
                                   "class subfolders (healthy/, infected/), nor sessions");
      }
      out.sessions.insert(out.sessions.end(), sessions->begin(), sessions->end());
    } else {
      return core::makeError(core::ErrorCode::NotFound,
                             arg +
                                 " does not exist; give leaf image files, folders of them, or "
                                 "session folders");
    }
  }
  return out;
}

core::Result<core::LeafDiagnosis> diagnoseImageFile(const core::DiagnosisModel& model,
                                                    const fs::path& file) {
  auto img = core::readImage(file);
  if (!img) return core::makeError(img.error().code, "unreadable: " + img.error().message);
  return core::diagnoseLeaf(model, *img);
}

}  // namespace phenoarm::app
