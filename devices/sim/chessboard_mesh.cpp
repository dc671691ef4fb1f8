// SPDX-License-Identifier: GPL-3.0-or-later
#include "devices/sim/chessboard_mesh.h"

#include <cmath>

namespace phenoarm::devices::sim {

namespace {

// Rectangle [x0, x1] x [y0, y1] of the board plane (board units: metres).
void addRect(Mesh& mesh, const core::Pose& T, double x0, double y0, double x1, double y1,
             float reflectivity) {
  const int first = static_cast<int>(mesh.vertices.size());
  for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}})
    mesh.vertices.push_back((T * Eigen::Vector3d(x, y, 0.0)).cast<float>());
  mesh.triangles.emplace_back(first, first + 1, first + 2);
  mesh.triangles.emplace_back(first, first + 2, first + 3);
  for (int k = 0; k < 2; ++k) {
    mesh.labels.push_back(core::kLabelBackground);
    mesh.reflectivity.push_back(reflectivity);
  }
}

}  // namespace

Mesh buildChessboardMesh(const ChessboardMeshParams& p, const core::Pose& T_base_board) {
  Mesh mesh;
  if (p.inner_cols < 1 || p.inner_rows < 1 || !(p.square_m > 0)) return mesh;
  const double s = p.square_m;
  for (int j = -1; j < p.inner_rows; ++j)
    for (int i = -1; i < p.inner_cols; ++i)
      addRect(mesh, T_base_board, i * s, j * s, (i + 1) * s, (j + 1) * s,
              (i + j) % 2 == 0 ? p.dark_reflectivity : p.light_reflectivity);  // (-1, -1) dark
  const double m = std::max(0.0, p.margin_squares) * s;
  if (m > 0) {
    const double lo_x = -s, hi_x = p.inner_cols * s, lo_y = -s, hi_y = p.inner_rows * s;
    const float w = p.light_reflectivity;
    addRect(mesh, T_base_board, lo_x - m, lo_y - m, hi_x + m, lo_y, w);  // below the first row
    addRect(mesh, T_base_board, lo_x - m, hi_y, hi_x + m, hi_y + m, w);  // after the last row
    addRect(mesh, T_base_board, lo_x - m, lo_y, lo_x, hi_y, w);
    addRect(mesh, T_base_board, hi_x, lo_y, hi_x + m, hi_y, w);
  }
  return mesh;
}

}  // namespace phenoarm::devices::sim
