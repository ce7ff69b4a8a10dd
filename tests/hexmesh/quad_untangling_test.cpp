#include "hexmesh/quad_untangling.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "hexmesh/hex_extraction.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

constexpr int kN = 6;  // test::hex_grid(kN): the box [0, kN]^3

int vertex(int i, int j, int k) { return i + (kN + 1) * (j + (kN + 1) * k); }

// The grid with two inner vertices of its top face pushed across their neighbours inside the face
// (their quads fold on the surface), the inner vertices of that face on the surface, the rest of
// the boundary fixed.
struct FoldedTop {
  HexMesh mesh = test::hex_grid(kN);
  std::vector<VertexRole> roles;
  TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kN));
  FoldedTop() {
    roles.assign(mesh.V.rows(), VertexRole::Free);
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      for (int a = 0; a < 3; ++a)
        if (mesh.V(v, a) == 0 || mesh.V(v, a) == kN) roles[v] = VertexRole::Fixed;
    for (int j = 1; j < kN; ++j)
      for (int i = 1; i < kN; ++i) roles[vertex(i, j, kN)] = VertexRole::OnSurface;
    mesh.V(vertex(2, 2, kN), 0) += 1.4;  // past (3, 2)
    mesh.V(vertex(4, 3, kN), 1) -= 1.3;  // past (4, 2)
  }
};

TEST(QuadUntangling, FoldedFaceUnfoldsOnTheSurface) {
  FoldedTop s;
  const Eigen::MatrixX3d start = s.mesh.V;
  const int folded = folded_quad_corners(s.mesh, s.box);
  ASSERT_GE(folded, 2);
  const QuadUntangling r = untangle_boundary_quads(s.mesh, s.roles, s.box);
  EXPECT_EQ(r.folded_before, folded);
  EXPECT_EQ(r.folded_after, 0);
  EXPECT_EQ(folded_quad_corners(s.mesh, s.box), 0);
  EXPECT_GT(r.moved, 0);
  for (Eigen::Index v = 0; v < s.mesh.V.rows(); ++v) {
    if (s.roles[v] != VertexRole::OnSurface) {
      EXPECT_EQ(s.mesh.V.row(v), start.row(v)) << v;  // only the surface vertices move
      continue;
    }
    EXPECT_NEAR(s.mesh.V(v, 2), kN, 1e-12) << v;  // on the face
    EXPECT_GT(s.mesh.V(v, 0), 0);
    EXPECT_LT(s.mesh.V(v, 0), kN);
    EXPECT_GT(s.mesh.V(v, 1), 0);
    EXPECT_LT(s.mesh.V(v, 1), kN);
  }
  // Every top quad turns the right way round: positive area along the outward normal +z.
  const Eigen::MatrixX4i B = hex_boundary(s.mesh.H);
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d a = s.mesh.V.row(B(q, k)), b = s.mesh.V.row(B(q, (k + 1) % 4)), d = s.mesh.V.row(B(q, (k + 3) % 4));
      if (a.z() == kN && b.z() == kN && d.z() == kN) {
        EXPECT_GT((b - a).cross(d - a).z(), 0) << q;
      }
    }
}

TEST(QuadUntangling, UnfoldedGridIsLeftAlone) {
  FoldedTop s;
  s.mesh = test::hex_grid(kN);
  const Eigen::MatrixX3d start = s.mesh.V;
  const QuadUntangling r = untangle_boundary_quads(s.mesh, s.roles, s.box);
  EXPECT_EQ(r.folded_before, 0);
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(s.mesh.V, start);
}

TEST(QuadUntangling, RolesMustMatch) {
  FoldedTop s;
  s.roles.pop_back();
  EXPECT_THROW(untangle_boundary_quads(s.mesh, s.roles, s.box), InvalidInput);
}

}  // namespace
}  // namespace polyhex
