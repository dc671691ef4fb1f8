// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/dslr/sim_plant_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace phenoarm::devices {

SimPlantFrame rasterizeSimPlant(const SimPlantSurface& surface, const core::Pose& T_dslr_base,
                                const DslrIntrinsics& K) {
  SimPlantFrame f;
  f.width = K.width;
  f.height = K.height;
  const std::size_t n = static_cast<std::size_t>(K.width) * K.height;
  f.depth.assign(n, std::numeric_limits<float>::infinity());
  f.label.assign(n, core::kLabelBackground);
  f.surface_mm.assign(n, Eigen::Vector2f::Zero());
  f.normal_dslr.assign(n, Eigen::Vector3f::UnitZ());

  const sim::Mesh& mesh = surface.mesh;
  const Eigen::Matrix3f R = T_dslr_base.linear().cast<float>();
  const Eigen::Vector3f t = T_dslr_base.translation().cast<float>();
  std::vector<Eigen::Vector3f> cam(mesh.vertices.size());
  for (std::size_t i = 0; i < cam.size(); ++i) cam[i] = R * mesh.vertices[i] + t;
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy);
  const float cx = static_cast<float>(K.cx), cy = static_cast<float>(K.cy);

  for (std::size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const Eigen::Vector3i& tri = mesh.triangles[ti];
    Eigen::Vector3f p[3];
    float inv_z[3];
    bool near = false;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& c = cam[tri[k]];
      if (c.z() < kSimDslrNearM) near = true;
      inv_z[k] = 1.0f / c.z();
      p[k] = Eigen::Vector3f(fx * c.x() * inv_z[k] + cx, fy * c.y() * inv_z[k] + cy, 0);
    }
    if (near) continue;
    const float area = (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) -
                       (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
    if (std::abs(area) < 1e-12f) continue;  // seen edge-on
    const int x0 =
        std::max(0, static_cast<int>(std::ceil(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int x1 = std::min(K.width - 1,
                            static_cast<int>(std::floor(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int y0 =
        std::max(0, static_cast<int>(std::ceil(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int y1 = std::min(K.height - 1,
                            static_cast<int>(std::floor(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    if (x0 > x1 || y0 > y1) continue;
    const float inv_area = 1.0f / area;
    Eigen::Vector3f nrm[3];
    for (int k = 0; k < 3; ++k) nrm[k] = R * surface.normals[tri[k]];
    const Eigen::Vector3f face =
        (cam[tri[1]] - cam[tri[0]]).cross(cam[tri[2]] - cam[tri[0]]).normalized();
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const float px = static_cast<float>(x), py = static_cast<float>(y);
        // Barycentric weights from the edge functions; both windings are drawn.
        const float w0 =
            ((p[1].x() - px) * (p[2].y() - py) - (p[2].x() - px) * (p[1].y() - py)) * inv_area;
        const float w1 =
            ((p[2].x() - px) * (p[0].y() - py) - (p[0].x() - px) * (p[2].y() - py)) * inv_area;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        // Perspective-correct: attributes over z interpolate linearly in the image.
        const float b0 = w0 * inv_z[0], b1 = w1 * inv_z[1], b2 = w2 * inv_z[2];
        const float sum = b0 + b1 + b2;
        const float z = 1.0f / sum;
        const std::size_t i = static_cast<std::size_t>(y) * K.width + x;
        if (z >= f.depth[i]) continue;
        f.depth[i] = z;
        f.label[i] = mesh.labels[ti];
        f.surface_mm[i] = (b0 * surface.surface_mm[tri[0]] + b1 * surface.surface_mm[tri[1]] +
                           b2 * surface.surface_mm[tri[2]]) *
                          z;
        const Eigen::Vector3f n = b0 * nrm[0] + b1 * nrm[1] + b2 * nrm[2];
        // Vertex normals that cancel (a fold's crest seen edge-on): the triangle's own.
        f.normal_dslr[i] = n.squaredNorm() > 1e-12f ? n.normalized() : face;
      }
    }
  }
  return f;
}

}  // namespace phenoarm::devices
