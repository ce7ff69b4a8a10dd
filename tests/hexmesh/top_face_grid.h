#pragma once
// The fixture of the boundary quad tests: test::hex_grid(kTopN), the box [0, kTopN]^3, whose top
// face (z = kTopN) has its inner vertices on the surface and the rest of its boundary fixed.
#include <gtest/gtest.h>

#include <vector>

#include "core/mesh.h"
#include "hexmesh/hex_optimization.h"

namespace polyhex::test {

constexpr int kTopN = 6;

inline int top_grid_vertex(int i, int j, int k) { return i + (kTopN + 1) * (j + (kTopN + 1) * k); }

/// Boundary vertices Fixed, the inner vertices of the top face OnSurface, the others Free.
inline std::vector<VertexRole> top_face_roles(const HexMesh& mesh) {
  std::vector<VertexRole> roles(mesh.V.rows(), VertexRole::Free);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    for (int a = 0; a < 3; ++a)
      if (mesh.V(v, a) == 0 || mesh.V(v, a) == kTopN) roles[v] = VertexRole::Fixed;
  for (int j = 1; j < kTopN; ++j)
    for (int i = 1; i < kTopN; ++i) roles[top_grid_vertex(i, j, kTopN)] = VertexRole::OnSurface;
  return roles;
}

/// Only the OnSurface vertices moved from `start`, and they are on the top face, inside it.
inline void expect_moved_on_top_face(const HexMesh& mesh, const std::vector<VertexRole>& roles,
                                     const Eigen::MatrixX3d& start) {
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    if (roles[v] != VertexRole::OnSurface) {
      EXPECT_EQ(mesh.V.row(v), start.row(v)) << v;
      continue;
    }
    EXPECT_NEAR(mesh.V(v, 2), kTopN, 1e-12) << v;
    for (int a = 0; a < 2; ++a) {
      EXPECT_GT(mesh.V(v, a), 0) << v;
      EXPECT_LT(mesh.V(v, a), kTopN) << v;
    }
  }
}

}  // namespace polyhex::test
