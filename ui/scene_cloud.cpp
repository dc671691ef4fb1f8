// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/scene_cloud.h"

#include "core/pcd_io.h"

namespace phenoarm::ui {
namespace {

std::filesystem::path labelPathFor(const core::LoadedSession& session,
                                   const std::string& view_file) {
  const std::string stem = std::filesystem::path(view_file).stem().string();
  return session.dir / "truth" / (stem + "_labels.pcd");
}

// All views' labels or none: a half-labelled scene would colour unlabelled views as
// background, which reads as a segmentation result rather than a missing file.
std::vector<core::LabelImage> readAllLabels(const core::LoadedSession& session, std::string& note) {
  std::vector<core::LabelImage> all;
  for (std::size_t i = 0; i < session.views.size(); ++i) {
    const auto path = labelPathFor(session, session.manifest.views[i].file);
    if (!std::filesystem::exists(path)) {
      note = "No truth labels: " + path.string() + " does not exist.";
      return {};
    }
    auto labels = core::readLabelPcd(path);
    if (!labels) {
      note = "Truth labels ignored: " + labels.error().message;
      return {};
    }
    if (labels->labels.size() != session.views[i].points.size()) {
      note = "Truth labels ignored: " + path.string() + " has " +
             std::to_string(labels->labels.size()) + " labels for a view of " +
             std::to_string(session.views[i].points.size()) + " pixels.";
      return {};
    }
    all.push_back(std::move(labels).value());
  }
  return all;
}

}  // namespace

SceneCloud buildSceneCloud(const core::LoadedSession& session) {
  SceneCloud scene;
  scene.workspace = session.manifest.workspace;
  const auto label_images = readAllLabels(session, scene.note);
  const bool with_labels = !label_images.empty() && !session.views.empty();

  std::size_t total = 0;
  for (const auto& view : session.views) total += view.points.size();
  scene.points_base.reserve(total);
  scene.view_index.reserve(total);
  if (with_labels) scene.labels.reserve(total);

  for (std::size_t i = 0; i < session.views.size(); ++i) {
    const core::Pose T_base_tof =
        session.manifest.views[i].T_base_flange * session.manifest.calibration.T_flange_tof;
    scene.T_base_tof.push_back(T_base_tof);
    scene.T_base_flange.push_back(session.manifest.views[i].T_base_flange);
    const Eigen::Matrix4f T = T_base_tof.matrix().cast<float>();
    const auto& points = session.views[i].points;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const core::TofPoint& p = points[k];
      if (!p.valid()) continue;
      scene.points_base.push_back((T * Eigen::Vector4f(p.x, p.y, p.z, 1.0f)).head<3>());
      scene.view_index.push_back(static_cast<std::uint16_t>(i));
      if (with_labels) scene.labels.push_back(label_images[i].labels[k]);
    }
  }
  return scene;
}

}  // namespace phenoarm::ui
