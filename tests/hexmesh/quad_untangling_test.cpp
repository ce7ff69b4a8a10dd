#include "hexmesh/quad_untangling.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "hexmesh/hex_extraction.h"
#include "support/test_support.h"
#include "top_face_grid.h"

namespace polyhex {
namespace {

constexpr int kN = test::kTopN;
using test::top_grid_vertex;

// The grid with two inner vertices of its top face pushed across their neighbours inside the face
// (their quads fold on the surface), the inner vertices of that face on the surface, the rest of
// the boundary fixed.
struct FoldedTop {
  HexMesh mesh = test::hex_grid(kN);
  std::vector<VertexRole> roles;
  TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kN));
  FoldedTop() {
    roles = test::top_face_roles(mesh);
    mesh.V(top_grid_vertex(2, 2, kN), 0) += 1.4;  // past (3, 2)
    mesh.V(top_grid_vertex(4, 3, kN), 1) -= 1.3;  // past (4, 2)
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
  test::expect_moved_on_top_face(s.mesh, s.roles, start);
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

TEST(QuadUntangling, OnlySeededFoldsStartRegions) {
  FoldedTop s;
  const Eigen::MatrixX3d start = s.mesh.V;
  const int folded = folded_quad_corners(s.mesh, s.box);
  std::vector<char> none(static_cast<size_t>(s.mesh.V.rows()), 0), all(none.size(), 1);
  const QuadUntangling unseeded = untangle_boundary_quads(s.mesh, s.roles, s.box, {}, &none);
  EXPECT_EQ(unseeded.moved, 0);
  EXPECT_EQ(unseeded.folded_after, folded);
  EXPECT_EQ(s.mesh.V, start);
  const QuadUntangling seeded = untangle_boundary_quads(s.mesh, s.roles, s.box, {}, &all);
  EXPECT_EQ(seeded.folded_after, 0);
  EXPECT_EQ(folded_quad_corners(s.mesh, s.box), 0);
  test::expect_moved_on_top_face(s.mesh, s.roles, start);
}

TEST(QuadUntangling, RolesAndSeedsMustMatch) {
  FoldedTop s;
  std::vector<char> seeds(static_cast<size_t>(s.mesh.V.rows()) - 1, 1);
  EXPECT_THROW(untangle_boundary_quads(s.mesh, s.roles, s.box, {}, &seeds), InvalidInput);
  s.roles.pop_back();
  EXPECT_THROW(untangle_boundary_quads(s.mesh, s.roles, s.box), InvalidInput);
}

}  // namespace
}  // namespace polyhex
