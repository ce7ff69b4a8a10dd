#include "volume/locked_refinement.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <vector>

#include "core/error.h"
#include "tet_grid.h"
#include "volume/harmonic_map.h"
#include "volume/presplit.h"
#include "volume/tet_laplacian.h"
#include "volume/untangle.h"

namespace polyhex {
namespace {

// The unit cube as a cone: the boundary triangles of tet_grid(n) / n joined to one vertex at the
// centre (vertex 0); the boundary vertices follow, fixed.
TetMesh cube_cone(int n) {
  const TetMesh grid = test::tet_grid(n, 1.0 / n);
  const Eigen::MatrixX3i B = boundary_faces(grid);
  std::map<int, int> index;
  for (Eigen::Index f = 0; f < B.rows(); ++f)
    for (int k = 0; k < 3; ++k) index.emplace(B(f, k), 0);
  TetMesh m;
  m.V.resize(static_cast<Eigen::Index>(index.size()) + 1, 3);
  m.V.row(0) << 0.5, 0.5, 0.5;
  int next = 1;
  for (auto& [v, i] : index) {
    i = next++;
    m.V.row(i) = grid.V.row(v);
  }
  m.T.resize(B.rows(), 4);
  for (Eigen::Index f = 0; f < B.rows(); ++f) {
    Eigen::RowVector4i t(0, index[B(f, 0)], index[B(f, 1)], index[B(f, 2)]);
    if (tet_signed_volume(m.V.row(t(0)), m.V.row(t(1)), m.V.row(t(2)), m.V.row(t(3))) < 0) std::swap(t(2), t(3));
    m.T.row(f) = t;
  }
  return m;
}

int vertex_at(const TetMesh& m, double x, double y, double z) {
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if ((m.V.row(v) - Eigen::RowVector3d(x, y, z)).norm() < 1e-12) return static_cast<int>(v);
  return -1;
}

TEST(SplitEdges, KeepsVolumeOrientationAndNumbersTheMidpoints) {
  const TetMesh m = test::tet_grid(2);
  // An interior edge of the grid and one on its boundary, both at the centre vertex.
  const int c = test::grid_vertex(2, 1, 1, 1), x = test::grid_vertex(2, 2, 1, 1), d = test::grid_vertex(2, 2, 2, 2);
  const EdgeSplitResult s = split_edges(m, {{c, x}, {c, d}});
  ASSERT_EQ(s.mesh.V.rows(), m.V.rows() + 2);
  EXPECT_TRUE(s.mesh.V.topRows(m.V.rows()).isApprox(m.V, 0));
  EXPECT_TRUE(s.mesh.V.row(m.V.rows()).isApprox(0.5 * (m.V.row(c) + m.V.row(x)), 0));
  EXPECT_TRUE(s.mesh.V.row(m.V.rows() + 1).isApprox(0.5 * (m.V.row(c) + m.V.row(d)), 0));
  EXPECT_NEAR(test::total_volume(s.mesh), test::total_volume(m), 1e-12);
  ASSERT_EQ(s.origin.size(), static_cast<size_t>(s.mesh.T.rows()));
  Eigen::VectorXd inside = Eigen::VectorXd::Zero(m.T.rows());  // volume of the pieces of each input tet
  for (Eigen::Index t = 0; t < s.mesh.T.rows(); ++t) {
    const double v = tet_signed_volume(s.mesh.V.row(s.mesh.T(t, 0)), s.mesh.V.row(s.mesh.T(t, 1)),
                                       s.mesh.V.row(s.mesh.T(t, 2)), s.mesh.V.row(s.mesh.T(t, 3)));
    EXPECT_GT(v, 0);
    inside(s.origin[static_cast<size_t>(t)]) += v;
  }
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    EXPECT_NEAR(inside(t), tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3))),
                1e-15);
  EXPECT_THROW(split_edges(m, {{c, x}, {c, x}}), InvalidInput);  // no longer an edge the second time
  EXPECT_THROW(split_edges(m, {{test::grid_vertex(2, 0, 0, 0), test::grid_vertex(2, 2, 2, 2)}}), InvalidInput);
  EXPECT_THROW(split_edges(m, {{-1, c}}), InvalidInput);
  EXPECT_THROW(split_edges(m, {{c, static_cast<int>(m.V.rows())}}), InvalidInput);
}

// A solid that no map with one free vertex can fill: the cube with a dent pushed into its top
// face over x < 1/2 and one into its bottom face over x > 1/2, down to z = 0.2 and up to 0.8, is
// not star-shaped (a point that sees into both dents would lie below 0.2 and above 0.8). The cone
// from the centre therefore keeps inverted tets whatever the untangling does; refined around them,
// its free vertices can fill the solid.
TEST(LockedRefinement, FreesATetThatItsFixedVerticesLock) {
  const TetMesh m = cube_cone(4);
  Eigen::MatrixX3d image = m.V;
  const int top = vertex_at(m, 0.25, 0.5, 1), bottom = vertex_at(m, 0.75, 0.5, 0);
  ASSERT_GE(top, 0);
  ASSERT_GE(bottom, 0);
  image(top, 2) = 0.2;
  image(bottom, 2) = 0.8;
  std::vector<char> is_fixed(static_cast<size_t>(m.V.rows()), 1);
  is_fixed[0] = 0;
  const UntangleResult once = untangle(m, image, is_fixed);
  ASSERT_GT(once.inverted_after, 0);
  std::cout << "locked cone: " << once.inverted_after << " of " << m.T.rows() << " tets inverted after untangling\n";

  Eigen::VectorXi region(m.T.rows());  // each tet its own label
  for (Eigen::Index t = 0; t < region.size(); ++t) region(t) = static_cast<int>(t);
  LockedRefinement r = refine_around_inverted(m, once.image, region, is_fixed);
  EXPECT_EQ(r.split_edges, static_cast<int>(m.V.rows()) - 1);  // every edge at the centre
  ASSERT_EQ(r.tets.V.rows(), m.V.rows() + r.split_edges);
  EXPECT_TRUE(r.image.topRows(m.V.rows()).isApprox(once.image, 0));
  EXPECT_NEAR(test::total_volume(r.tets), 1.0, 1e-12);
  // Halves keep the sign of their image tet: as many inverted as before times the pieces, none new.
  const Eigen::VectorXd before = image_volumes(m, once.image), after = image_volumes(r.tets, r.image);
  for (Eigen::Index t = 0; t < r.tets.T.rows(); ++t) EXPECT_EQ(after(t) > 0, before(r.region(t)) > 0) << t;
  EXPECT_NEAR(after.sum(), before.sum(), 1e-12);

  is_fixed.resize(static_cast<size_t>(r.tets.V.rows()), 0);
  const UntangleResult twice = untangle(r.tets, r.image, is_fixed);
  EXPECT_EQ(twice.inverted_after, 0);
  std::cout << "refined: " << r.split_edges << " edges split, " << twice.inverted_after << " of " << r.tets.T.rows() << " inverted after untangling again (" << twice.iterations << " outer iterations)\n";
  for (Eigen::Index v = 1; v < m.V.rows(); ++v) EXPECT_TRUE(twice.image.row(v) == image.row(v));
}

TEST(LockedRefinement, LeavesAMapWithoutInvertedTetsAsItIs) {
  const TetMesh m = test::tet_grid(2);
  std::vector<char> is_fixed(static_cast<size_t>(m.V.rows()), 1);
  is_fixed[static_cast<size_t>(test::grid_vertex(2, 1, 1, 1))] = 0;
  const LockedRefinement r = refine_around_inverted(m, m.V, Eigen::VectorXi::Zero(m.T.rows()), is_fixed);
  EXPECT_EQ(r.split_edges, 0);
  EXPECT_EQ(r.tets.T, m.T);
  EXPECT_THROW(refine_around_inverted(m, m.V.topRows(3), Eigen::VectorXi::Zero(m.T.rows()), is_fixed), InvalidInput);
}

}  // namespace
}  // namespace polyhex
