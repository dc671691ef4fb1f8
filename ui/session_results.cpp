// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/session_results.h"

#include "core/pcd_io.h"

namespace phenoarm::ui {
namespace {

// core's messages do not always end a sentence; the advice appended must start a new one.
std::string withAdvice(std::string message, const std::string& advice) {
  if (!message.empty() && message.back() != '.') message += '.';
  return message + " " + advice;
}

}  // namespace

core::Result<std::optional<SessionResults>> loadSessionResults(const std::filesystem::path& session_dir) {
  const std::filesystem::path results = session_dir / "results";
  if (!std::filesystem::exists(results / "traits.json")) return std::optional<SessionResults>{};
  auto traits = core::readTraits(session_dir);
  if (!traits) {
    return core::makeError(traits.error().code,
                           withAdvice(traits.error().message, "Process the session again to rewrite its results."));
  }
  SessionResults out;
  out.traits = std::move(traits).value();
  const std::filesystem::path cloud_path = results / "segmented.pcd";
  if (!std::filesystem::exists(cloud_path)) {
    out.segmented_note = cloud_path.string() + " does not exist; process the session again to show the segmentation.";
  } else if (auto cloud = core::readLabelledCloudPcd(cloud_path); !cloud) {
    out.segmented_note = withAdvice(cloud.error().message, "Process the session again to show the segmentation.");
  } else {
    out.segmented = std::move(cloud).value();
    if (out.segmented.empty()) out.segmented_note = cloud_path.string() + " holds no points: the pipeline kept none.";
  }
  return std::optional<SessionResults>(std::move(out));
}

}  // namespace phenoarm::ui
